"""Your own controller: the paper's contouring controller with its commanded output accelerations v
clipped (a torque-friendly variant).  Used three ways: as a class in the loop, by name from a scenario
(``controller.type: own_controller:ClippedContouring``, the module on the Python path), and stepped by hand.

    python examples/own_controller.py
"""

import numpy as np

import contourwalk as cw


class ClippedContouring(cw.ContouringController):
    """eq. (13)'s v = -Kp y - Kd ẏ, each row clipped to +-V_MAX (m/s², rad/s²)."""

    name = "clipped"
    V_MAX = 5.0

    def command(self, t, y, yd):
        return np.clip(super().command(t, y, yd), -self.V_MAX, self.V_MAX)


if __name__ == "__main__":
    scn = cw.load("paper", duration=2.0)
    # 1. a class: built on the run's plant, gait, s_d and gains, as the scenario's controller would be
    res = cw.run(scn, controller=ClippedContouring)
    print(f"class:    {res.summary['controller']}, {res.summary['stop_reason']}, {res.summary['steps']} steps, "
          f"max |u| {res.summary['torque_max']:.0f} N·m")
    # 2. by name, as a scenario file would say `controller: {type: own_controller:ClippedContouring}`
    res2 = cw.run(scn, controller__type="own_controller:ClippedContouring")
    print(f"by name:  {res2.summary['controller']}, {res2.summary['stop_reason']}, {res2.summary['steps']} steps")
    # 3. stepped by hand: physics and the controller only (no touchdown switch), 0.2 s
    st = cw.Stepper(scn, controller=ClippedContouring)
    while st.time < 0.2:
        u = st.step()
    print(f"by hand:  t = {st.time:.3f} s, y_h = {st.controller.diagnostics.y[1] * 1e3:.2f} mm, |u| <= "
          f"{abs(u).max():.0f} N·m")
