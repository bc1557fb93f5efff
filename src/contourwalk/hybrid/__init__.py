"""The hybrid loop of eq. (4): the compiled flow, the guard, the reset, the fault monitor, the log, the support."""

from contourwalk.config.jitcache import check_once

check_once()  # Numba's cache, deleted if a compiled source changed since it was written (contourwalk.config.jitcache)
