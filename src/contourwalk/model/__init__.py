"""The plant: the biped's MJCF and parameters, MuJoCo's C API for compiled code, kinematics, coordinates, the foot, the impact map."""

from contourwalk.config.jitcache import check_once

check_once()  # Numba's cache, deleted if a compiled source changed since it was written (contourwalk.config.jitcache)
