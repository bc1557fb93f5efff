"""The controller's math: the compiled kernel, the walking pattern (Bezier, gaits), s_d(t), the outputs, the stance solve, the contact QP."""

from contourwalk.config.jitcache import check_once

check_once()  # Numba's cache, deleted if a compiled source changed since it was written (contourwalk.config.jitcache)
