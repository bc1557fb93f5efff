"""The controller's math: the compiled kernel, the walking pattern (Bezier, gaits), s_d(t), the outputs, the stance solve, the contact QP."""
