"""The plant: the biped's MJCF and parameters, MuJoCo's C API for compiled code, kinematics, coordinates, the foot, the impact map."""
