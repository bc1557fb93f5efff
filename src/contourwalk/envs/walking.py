"""The closed loop of a scenario as a Gymnasium environment: a policy adds to the paper's controller.

See :class:`WalkingEnv` (the observation, action, reward and episode end, with units) and docs/gym.md.
"""

from __future__ import annotations

import math
from typing import ClassVar

import gymnasium as gym
import numpy as np
from gymnasium import spaces

NY = 11  # outputs (README, "The 11 outputs")
NV = 17  # q̇: the pelvis's 6 + 11 hinges
OBSERVATION_NAMES = (
    *(f"y[{i}]" for i in range(NY)), *(f"ydot[{i}]" for i in range(NY)), "theta", "phase", "stance",
    *(f"qdot[{i}]" for i in range(NV)), "F_x", "F_y", "F_z", "tau_x", "tau_y", "tau_z")
ACTION_TYPES = ("v_residual", "torque")
REWARD_WEIGHTS = {"contour": 100.0, "position": 100.0, "torque": 1e-5}  # 1/m, 1/m, 1/(N·m)²
V_RESIDUAL_SCALE = 5.0  # m/s² (rad/s² for the angles, 1/s² for the tilt): the residual at action ±1
TORQUE_LIMIT = 400.0  # N·m: the torque action's bound per hinge
OBSERVATION_BOUND = 1e6  # no physical bound: the fault monitor ends a run long before (a diverged run's last row
# may lie outside)


class TorqueAction:
    """The scenario's controller with its torques replaced by the action's (``action_type="torque"``): it
    still computes the outputs, for the observation, the log and the touchdown guard; the loop calls it
    from Python (``compiled()`` is None)."""

    def __init__(self, controller, nu: int):
        self.inner = controller
        self.torque = np.zeros(nu)
        self.name = f"torque action ({getattr(controller, 'name', type(controller).__name__)} outputs)"

    def compute(self, t, data):
        self.inner.compute(t, data)
        return self.torque

    def compiled(self):
        return None

    def __getattr__(self, name):  # reset, set_stance, diagnostics, phase_fraction, gait, ...
        return getattr(self.inner, name)


class WalkingEnv(gym.Env):
    """A scenario's closed loop (contourwalk.hybrid.simulation.Simulation) as a Gymnasium environment.

    One environment step is ``frame_skip`` physics steps (MuJoCo's timestep, 1 ms in the shipped
    scenarios) of the hybrid loop: the controller at its control rate, MuJoCo's touchdowns, the stance
    switch, the fault monitor.  An episode is one run of the scenario, from its initial state to its
    ``duration``.

    **Action** (``action_type``):

    - ``"v_residual"`` (default): 11 values in [-1, 1], times ``residual_scale`` (default 5: m/s² for
      the rows in m, rad/s² for the angles, 1/s² for the swing foot's tilt), added to the commanded
      output accelerations of eq. (13): v = -Kp y - Kd ẏ + residual, in the order of the 11 outputs
      (README).  The controller turns v into torques (eq. 12); a zero action is exactly the paper's
      closed loop, the same log as ``contourwalk run`` (a test holds them equal).  With the contact QP
      (``support: contact``) the QP projects v_PD + residual onto what the foot can supply.
    - ``"torque"``: the 11 hinge torques, in [-1, 1] times ``torque_limit`` (default 400 N·m; ``cw.HINGES``
      order), instead of the controller's; the controller still computes the outputs for the observation and the
      touchdown guard.  A zero action lets the robot fall.

    The action is held over the ``frame_skip`` physics steps.

    **Observation** (float64, 48 values, :data:`OBSERVATION_NAMES`), at the start of the frame's last
    physics step, as the controller saw them:

    ===========  =====  ==========================================================================
    slice        size   what (unit)
    ===========  =====  ==========================================================================
    0:11         11     y, the outputs of eq. (11) (m, rad, -: README's table of the 11 outputs)
    11:22        11     ẏ (m/s, rad/s, 1/s)
    22           1      θ = x_h - x_st, the phase variable (m)
    23           1      the step's progress (θ - θ₀)/(θ* - θ₀) (-; 1 at the planned touchdown)
    24           1      the stance leg: +1 left, -1 right
    25:42        17     q̇: the pelvis's linear (m/s) and angular (rad/s) velocity, the 11 hinge rates (rad/s)
    42:48        6      the ground contacts' wrench on the stance foot: force (N), torque about the sole
                        point (N·m), world axes (log.npz's ``contact_wrench``; the weld of ``support:
                        held`` is not in it)
    ===========  =====  ==========================================================================

    **Reward** per step, the mean over its physics steps of
    ``-(w_contour |y_h| + w_position |x_h - s_d| + w_torque ‖u‖²)``, with |y_h| the contour error
    (y_h - σ with a swaying gait, m), |x_h - s_d| the position error (m) and u the torques (N·m);
    ``reward_weights`` default :data:`REWARD_WEIGHTS` (100 1/m, 100 1/m, 1e-5 1/(N·m)²): 1 cm of either
    error costs 1 per step.

    **Ends:** ``terminated`` when a fault stops the run (a fall, divergence, a MuJoCo warning, a
    near-singular decoupling matrix, the controller raising: ``info["stop_reason"]``); ``truncated`` at
    the scenario's ``duration``.

    **Rendering:** ``render_mode="rgb_array"``: an (height, width, 3) uint8 image of MuJoCo's offscreen
    renderer (the video's decorations: the contour in red, s_d(t) in blue; ``camera`` "follow", "side" or
    "ground").  Set ``MUJOCO_GL=egl`` (or osmesa) before MuJoCo is imported.

    ``scenario``: a file, a shipped name, a mapping or a Scenario (``cw.load``), with keyword
    ``overrides`` by key path (``initial__errors__contour=0.0``); ``support`` overrides the scenario's.
    """

    metadata: ClassVar[dict] = {"render_modes": ["rgb_array"], "render_fps": 30}

    def __init__(self, scenario="paper", *, support: str | None = None, action_type: str = "v_residual",
                 frame_skip: int = 10, residual_scale=V_RESIDUAL_SCALE, torque_limit: float = TORQUE_LIMIT,
                 reward_weights: dict | None = None, render_mode: str | None = None, width: int = 480,
                 height: int = 360, camera: str = "follow", duration: float | None = None, **overrides):
        import contourwalk as cw

        if action_type not in ACTION_TYPES:
            raise ValueError(f"action_type: expected one of {', '.join(ACTION_TYPES)}, got {action_type!r}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(f"render_mode: expected None or 'rgb_array', got {render_mode!r}")
        if int(frame_skip) < 1:
            raise ValueError(f"frame_skip: expected a positive number of physics steps, got {frame_skip}")
        if support is not None:
            overrides["support"] = support
        if duration is not None:
            overrides["duration"] = float(duration)
        self.scenario = cw.load(scenario, **overrides)
        self.action_type, self.frame_skip = action_type, int(frame_skip)
        self.residual_scale = np.broadcast_to(np.asarray(residual_scale, float), (NY,)).copy()
        self.torque_limit = float(torque_limit)
        unknown = set(reward_weights or {}) - set(REWARD_WEIGHTS)
        if unknown:
            raise ValueError(f"reward_weights: unknown {', '.join(sorted(unknown))}; expected "
                             f"{', '.join(REWARD_WEIGHTS)}")
        self.reward_weights = {**REWARD_WEIGHTS, **(reward_weights or {})}
        self.render_mode, self.width, self.height, self.camera = render_mode, int(width), int(height), camera
        self.action_space = spaces.Box(-1.0, 1.0, (NY,), np.float32)  # normalized: times the scale or the limit
        self.observation_space = spaces.Box(-OBSERVATION_BOUND, OBSERVATION_BOUND, (len(OBSERVATION_NAMES),),
                                            np.float64)
        self.sim = None
        self._renderer = None
        self._build()

    # ------------------------------------------------------------------ the run
    def _build(self, seed: int | None = None) -> None:
        from contourwalk.app.runner import build_simulation

        scn = self.scenario if seed is None else self.scenario.replace(disturbances__noise__seed=int(seed))
        sim = build_simulation(scn)
        if self.action_type == "torque":
            sim.ctrl = TorqueAction(sim.ctrl, sim.m.nu)
            self._torque = sim.ctrl.torque
        else:
            self._residual = sim.ctrl.terms.v_residual  # eq. (13)'s residual, read by the compiled controller
        self.sim = sim
        log = sim.log
        self._log = log
        self._state, self._vectors = log.state, log.vectors
        nq, nv = sim.m.nq, sim.m.nv
        self._qvel = slice(1 + nq, 1 + nq + nv)
        self._u = slice(1 + nq + nv, None)
        self._y = log.y
        w = self.reward_weights
        self._w = (w["contour"], w["position"], w["torque"])

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """A new run of the scenario from its initial state; its first physics step runs with a zero action,
        and its log row (the state at t = 0, as the controller saw it) is the first observation.  ``seed``
        seeds the scenario's sensor noise (``noise.seed``; without noise the run is deterministic)."""
        super().reset(seed=seed)
        self._build(seed)
        self.sim.advance(1)
        return self._observation(self.sim.log.n - 1), self._info()

    def step(self, action):
        sim = self.sim
        if self.action_type == "v_residual":
            np.multiply(np.clip(action, -1.0, 1.0), self.residual_scale, out=self._residual)
        else:
            np.multiply(np.clip(action, -1.0, 1.0), self.torque_limit, out=self._torque)
        first = sim.log.n
        sim.advance(self.frame_skip)
        last = sim.log.n
        ended = not sim.running
        completed = sim.stop_reason == "completed"
        if last == first:  # nothing ran: the run had already ended (or a fault at once)
            return self._observation(max(last - 1, 0)), 0.0, ended and not completed, ended and completed, \
                self._info()
        y = self._y[first:last]
        u = self._state[first:last, self._u]
        wc, wp, wu = self._w
        n = last - first
        reward = -(wc * float(np.abs(y[:, 1]).sum()) + wp * float(np.abs(y[:, 0]).sum())
                   + wu * float(np.einsum("ij,ij->", u, u))) / n
        return self._observation(last - 1), reward, ended and not completed, ended and completed, self._info()

    def _observation(self, i: int) -> np.ndarray:
        log, sim = self._log, self.sim
        theta = float(log.theta[i])
        gait = getattr(sim.ctrl, "gait", None)
        phase = (theta - gait.theta0) / gait.step_length if gait is not None else math.nan
        seg = log.segments[-1] if log.segments[-1][0] <= i else log.segments[-2]  # the row's stance leg
        return np.concatenate((self._y[i], log.ydot[i], (theta, phase, 1.0 - 2.0 * seg[1]),
                               self._state[i, self._qvel], log.wrench[i]))

    def _info(self) -> dict:
        sim = self.sim
        return {"time": float(sim.d.time), "steps": len(sim.impacts),
                "stop_reason": sim.stop_reason if not sim.running else "running", "message": sim.stop_message}

    # ------------------------------------------------------------------ results
    def log_arrays(self) -> dict[str, np.ndarray]:
        """The episode's log by log.npz's names (contourwalk run's), its derived columns filled in."""
        from contourwalk.app.runner import log_arrays

        self.sim.finish()
        return log_arrays(self.sim)

    # ------------------------------------------------------------------ rendering
    def render(self):
        if self.render_mode != "rgb_array":
            return None
        import mujoco

        from contourwalk.analysis import render as rd

        m = self.sim.m
        if self._renderer is None:
            self._renderer = rd._open_renderer(m, self.width, self.height)
            self._render_data = mujoco.MjData(m)
            self._cam = rd.make_camera(m, self.camera)
            self._opt = mujoco.MjvOption()
            self._opt.sitegroup[:] = 0
        d = self._render_data
        d.qpos[:] = self.sim.d.qpos
        mujoco.mj_forward(m, d)
        if not isinstance(self._cam, str):
            rd.aim(self._cam, d)
        r = self._renderer
        r.update_scene(d, camera=self._cam, scene_option=self._opt)
        r.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        r.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
        x = float(d.qpos[0])
        rd._add_decorations(r.scene, (x - rd.LINE_MARGIN, x + rd.LINE_MARGIN), float(self.sim.s_d(d.time)[0]))
        return r.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
