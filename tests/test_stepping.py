"""The loop stepped from outside (Simulation.advance, for contourwalk.envs) and eq. (13)'s residual."""

import numpy as np

import contourwalk as cw


def _equal(a: dict, b: dict) -> list[str]:
    return [k for k in a if not np.array_equal(a[k], b[k], equal_nan=a[k].dtype.kind == "f")]


def test_advance_in_chunks_gives_the_log_of_run():
    scn = cw.load("paper", duration=1.8)  # the first touchdown, at 1.68 s, inside
    whole = cw.simulation(scn).run()
    sim = cw.simulation(scn)
    chunks = 0
    while sim.advance(7):
        chunks += 1
        assert sim.log.n == 7 * chunks  # exactly the steps asked for, touchdowns included
    sim.finish()
    assert sim.stop_reason == whole.stop_reason == "completed" and len(sim.impacts) == len(whole.impacts) >= 1
    assert sim.log.n == whole.log.n and not sim.running and not sim.advance(5)
    a, b = whole.log.saved(whole.impacts), sim.log.saved(sim.impacts)
    assert set(a) == set(b) and _equal(a, b) == []


def test_a_residual_on_v_is_added_to_eq13s_command():
    scn = cw.load("paper", duration=0.05)
    sim = cw.simulation(scn)
    ctrl = sim.ctrl
    residual = np.linspace(-1.0, 1.0, 11)
    ctrl.terms.v_residual[:] = residual  # read by the compiled controller at every control update
    sim.advance(20)
    y, yd, v = sim.log.y[:20], sim.log.ydot[:20], sim.log.v[:20]
    np.testing.assert_allclose(v - (-ctrl.kp * y - ctrl.kd * yd), np.broadcast_to(residual, v.shape), atol=1e-9)
    # ... and moves the robot: against a zero residual the outputs' accelerations differ by about it
    ref = cw.simulation(scn)
    ref.advance(20)
    assert np.abs(sim.log.ydd[5:20] - ref.log.ydd[5:20]).max() > 0.1
