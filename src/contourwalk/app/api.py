"""The Python API (re-exported from ``contourwalk``): scenarios in, results out.

    import contourwalk as cw

    scn = cw.load("paper", duration=3.0, controller__kp=400.0)   # a file, a shipped name or a dict
    res = cw.run(scn)                                            # writes nothing unless out_dir is given
    res.summary["contour_error_max_last_5s"], res.log["y"][:, 1], res.figures("figs/")

    sim = cw.simulation(scn, controller=MyController)            # the loop with your controller (class or object)
    sim.run(probe=lambda sim, row: ...)                          # called after every physics step

    st = cw.Stepper(scn)                                         # MuJoCo's model and data, stepped by you
    for _ in range(100):
        st.step()

Keys of a scenario: docs/scenario.md.  The log's arrays: README, "What a run gives".
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import numpy as np

from contourwalk.app.scenario import Scenario, load_scenario, scenario_from_dict
from contourwalk.config.errors import ConfigError

__all__ = ["Stepper", "load", "run", "simulation"]


def load(source: str | Path | dict | Scenario | None = None, /, **overrides: Any) -> Scenario:
    """A validated scenario from a file, a shipped scenario's name (``"paper"``, ``"compare"``, ...), a mapping
    with the file's keys, or None (the paper's).  ``overrides`` by dotted key path, ``__`` for the dots:
    ``load("paper", duration=2.0, initial__errors__contour=0.0)``.  ConfigError names a bad key.  The keys are
    in ``scn.file`` (the validated :class:`~contourwalk.config.schema.ScenarioFile`)."""
    if isinstance(source, Scenario):
        if not overrides:
            return source
        return source.replace(**overrides)
    if isinstance(source, dict):
        return scenario_from_dict(copy.deepcopy(source), None, **overrides)
    return load_scenario(source if source is not None else "paper", **overrides)


def simulation(scenario: Scenario | str | dict | None = None, *, controller=None, duration: float | None = None):
    """The scenario's closed loop (contourwalk.hybrid.simulation.Simulation), ready to ``run()``.

    ``controller``: your own controller class (a contourwalk.controllers.base.Controller, built on this run's
    plant as ``cls(biped, gait, s_d, kp=, kd=)``) or object, instead of the scenario's; it gets the plant's
    MjData in ``compute(t, data)``.
    """
    from contourwalk.app.runner import build_simulation

    scn = load(scenario)
    return build_simulation(scn, duration, controller=controller)


def run(scenario: Scenario | str | dict | None = None, *, controller=None, duration: float | None = None,
        out_dir: str | Path | None = None, figures: bool = False, video: str | Path | bool = False,
        progress: bool = False, **overrides: Any):
    """Run a scenario; a :class:`contourwalk.app.runner.RunResult` (``summary``, ``log``, ``figures()``).

    Nothing is written unless ``out_dir`` is given (then summary.json, log.npz, and the figures and the
    video if asked for, as ``contourwalk run`` does).
    """
    from contourwalk.app.runner import run_scenario

    scn = load(scenario, **overrides)
    return run_scenario(scn, out_dir=out_dir, video=video if out_dir is not None else False, duration=duration,
                        progress=progress, figures=figures, write=out_dir is not None, controller=controller)


class Stepper:
    """Step the plant yourself: MuJoCo's ``model`` and ``data`` at the scenario's initial state, and a
    ``controller`` (the scenario's, or yours) whose torques each :meth:`step` applies.

    Only physics and the controller run here: no touchdown guard, no stance switch (call
    ``controller.set_stance`` yourself), no log.  The initial stance foot is held when the scenario's
    support is ``held``.  For the whole hybrid loop use :func:`simulation`.
    """

    def __init__(self, scenario: Scenario | str | dict | None = None, controller=None):
        import mujoco

        from contourwalk.app.assemble import initial_state, load_gait_for, make_controller
        from contourwalk.hybrid.support import Support
        from contourwalk.model.biped import Biped

        self.scenario = scn = load(scenario)
        if scn.file.initial.standing is not None:  # (its double support is a domain of the loop, not a controller)
            raise ConfigError(scn.source, "initial.standing", "Stepper starts in single support; a standing start's "
                              "double support runs in the hybrid loop: use contourwalk.simulation or run")
        self.plant = Biped(scn.model, support=scn.support)
        self.model = self.plant.model
        self.data = mujoco.MjData(self.model)
        self.gait = load_gait_for(scn, self.plant)
        if controller is None or isinstance(controller, type):
            controller = make_controller(scn, self.plant, self.gait, controller)[0]
        self.controller = controller
        # (a gait family: the controller's gait, the blend it starts with, as the loop's initial state uses)
        self.data.qpos[:], self.data.qvel[:] = initial_state(scn, self.plant, getattr(controller, "gait", self.gait))
        mujoco.mj_forward(self.model, self.data)
        sole = self.data.site_xpos[self.plant.sole["L"]]
        Support(self.plant, scn.support).hold(self.data, "L")
        self.controller.reset(self.data, "L", float(sole[0]), float(sole[1]), 0.0)

    @property
    def time(self) -> float:
        return float(self.data.time)

    def step(self, n: int = 1) -> np.ndarray:
        """``n`` physics steps, each ``mj_step1``, ``data.ctrl = controller.compute(t, data)``, ``mj_step2``;
        the last torques (N·m, 11)."""
        import mujoco

        m, d = self.model, self.data
        for _ in range(n):
            mujoco.mj_step1(m, d)
            d.ctrl[:] = self.controller.compute(d.time, d)
            mujoco.mj_step2(m, d)
        return d.ctrl.copy()
