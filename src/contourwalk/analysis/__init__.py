"""After a run: summary metrics, figures, footprints, videos, the impact check."""
