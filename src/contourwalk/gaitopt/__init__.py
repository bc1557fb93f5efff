"""Gait optimization: hybrid-invariant Bezier gaits (gait optimize, gait check)."""
