"""The closed loop: MuJoCo's physics with a controller as its brain (the hybrid system of eq. 4).

One physics step is ``mj_step1`` (position and velocity stages: kinematics, inertia, bias forces),
the controller (at the control rate, zero-order hold in between), ``mj_step2`` (constraints and
integration).  MuJoCo's contacts produce the touchdown; the loop detects it from the swing foot's
contact force and then switches the stance (``Controller.set_stance``) and, with ``support: held``,
the stance weld.  The paper's switching surface (z_sw = 0, ż_sw < 0, eq. 3) is logged beside it.

Everything is logged into preallocated arrays: per step the state (one ``mj_getState``), the
controller's vectors (one copy) and one gather of what the log's other columns are computed from
after the run, for all steps at once (``_derive_log``: stance measures, switching surface, ...).
A fault (fall, divergence, MuJoCo warning, near-singular decoupling matrix, an exception) ends the
run with a ``stop_reason`` and keeps the log up to that point, its derived columns included.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from math import inf, isfinite
from operator import itemgetter

import mujoco
import numpy as np

from .errors import SimulationFault
from .gather import Gather
from .impact import rigid_impact
from .model import SIDES, Biped, other
from .support import Support

STANCE_CODE = {"L": 0, "R": 1}
OBJ_SITE = int(mujoco.mjtObj.mjOBJ_SITE)
LOG_STATE = int(mujoco.mjtState.mjSTATE_TIME | mujoco.mjtState.mjSTATE_QPOS | mujoco.mjtState.mjSTATE_QVEL
                | mujoco.mjtState.mjSTATE_CTRL)  # Log.state's columns, in mj_getState's order
FAULT_WARNINGS = (mujoco.mjtWarning.mjWARN_BADQACC, mujoco.mjtWarning.mjWARN_BADQVEL,
                  mujoco.mjtWarning.mjWARN_BADQPOS, mujoco.mjtWarning.mjWARN_CNSTRFULL,
                  mujoco.mjtWarning.mjWARN_CONTACTFULL, mujoco.mjtWarning.mjWARN_BADCTRL)


@dataclass
class SimOptions:
    duration: float = 15.0  # s
    support: str = "held"
    control_dt: float | None = None  # s; None: every physics step
    touchdown_force: float = 20.0  # N (≈ 5 % of the weight) of normal contact force on the swing foot that,
    # with the sole moving down (ż_sw < 0, eq. 3), counts as touchdown; lighter touches are scuffs
    contact_force_min: float = 1.0  # N: past theta* any contact this firm counts as touchdown
    min_step_fraction: float = 0.5  # touchdown counts only past this fraction of the step's phase
    # held support: the landing foot is held at the end of the touchdown step (MuJoCo's contact has
    # arrested it within that step with the default contact parameters, see docs/impact.md); with a
    # number f instead, only when that step left its sole slower than f times its landing speed, and
    # otherwise at its slowest moment (soft contacts; the unheld steps in between are fragile)
    arrest_fraction: float | None = None
    settle_max: float = 0.03  # s: the weld goes on at the landing foot's slowest moment, at most this late
    fall_height: float = 0.45  # m: pelvis below this is a fall
    fall_tilt: float = 1.0  # rad: trunk tilt beyond this is a fall
    max_speed: float = 50.0  # rad/s or m/s: any |qvel| beyond this is divergence
    condition_max: float = 1e3  # cond([J_st; J_y]) beyond this stops the run (walking: 33-49; ~24/knee angle)
    condition_every: int = 50  # check the condition number every N control calls, every call above 10 % of max
    push: dict | list | None = None  # {"force": [Fx, Fy, Fz] N, "start": s, "duration": s} on the trunk, or a list
    noise_q: float = 0.0  # std of sensor noise on q (rad, m)
    noise_qd: float = 0.0  # std of sensor noise on q̇
    seed: int = 0


@dataclass
class Impact:
    """One touchdown: MuJoCo's impact against the analytic rigid map."""

    t: float
    landing: str
    qvel_pre: np.ndarray
    qvel_post_mujoco: np.ndarray | None = None
    qvel_post_analytic: np.ndarray | None = None
    impulse_analytic: np.ndarray | None = None
    impulse_mujoco: np.ndarray | None = None
    assumptions_hold: bool = False
    violations: list = field(default_factory=list)
    t_settled: float | None = None
    surface_time: float | None = None  # when z_sw <= 0 with ż_sw < 0 first held in this step

    @property
    def velocity_rel_error(self) -> float | None:
        if self.qvel_post_mujoco is None:
            return None
        den = np.linalg.norm(self.qvel_post_analytic - self.qvel_pre)
        return float(np.linalg.norm(self.qvel_post_mujoco - self.qvel_post_analytic) / max(den, 1e-12))


def sole_zdot(cvel, sole, com):
    """Vertical velocity (m/s) of a sole point p on a foot whose cvel = [ω; v_c] is given at the root's
    subtree com c: v = v_c + ω × (p - c), as mj_objectVelocity; one row or one per step (last axis)."""
    return (cvel[..., 5] + cvel[..., 0] * (sole[..., 1] - com[..., 1])
            - cvel[..., 1] * (sole[..., 0] - com[..., 0]))


class Log:
    """Preallocated per-step arrays (one row per physics step).

    ``t``, ``qpos``, ``qvel`` and ``u`` are column views of one block ``state`` = [t, qpos, qvel, ctrl],
    which the loop fills with one ``mj_getState`` per step; ``y``, ``ydot``, ``v``, ``qacc``,
    ``wrench_needed``, ``ydd`` and ``wrench`` are column views of ``vectors`` (the first five filled
    with one ``np.concatenate`` per step, ``ydd`` in place); the per-step scalars (``theta`` ...
    ``x_st``) and ``s_d`` are column views of ``scalars``.  The loop writes ``theta`` and
    ``swing_force``; the stance measures, the switching surface, ``stance``, ``x_st``, ``s_d`` and the
    measured ``wrench`` are computed after the run, for all steps at once, from what the loop gathered
    at each step (``Simulation._derive_log``).  ``arrays()`` gives the named arrays only.
    """

    SCALARS = ("theta", "z_sw", "zdot_sw", "cop_margin", "friction_ratio", "cop_margin_needed",
               "friction_ratio_needed", "slip", "rotation", "swing_force", "x_st")  # x_st: two columns
    BLOCKS = ("state", "vectors", "scalars")  # not logged arrays of their own

    def __init__(self, n: int, nq: int, nv: int, nu: int, ny: int):
        self.n = 0
        self.state = np.zeros((n, 1 + nq + nv + nu))
        self.t = self.state[:, 0]
        self.qpos = self.state[:, 1:1 + nq]
        self.qvel = self.state[:, 1 + nq:1 + nq + nv]
        self.u = self.state[:, 1 + nq + nv:]
        # the per-step vectors, [y, ydot, v, qacc, wrench_needed | ydd | wrench]: the columns before
        # the first "|" are filled with one concatenate, in this order (Log.n_concat of them), ydd in
        # place, the measured wrench after the run (Simulation._derive_log)
        widths = (("y", ny), ("ydot", ny), ("v", ny), ("qacc", nv), ("wrench_needed", 6), ("ydd", ny),
                  ("wrench", 6), ("weld_wrench", 6))
        self.vectors = np.zeros((n, sum(w for _, w in widths)))
        self.n_concat = 3 * ny + nv + 6
        cols, col = {}, 0
        for name, w in widths:
            cols[name] = self.vectors[:, col:col + w]
            col += w
        # [theta ... swing_force, x_st (2 columns), s_d (3 columns)], one row per step
        self.scalars = np.zeros((n, len(self.SCALARS) + 1 + 3))
        k = len(self.SCALARS) - 1
        # the named arrays, in the order log.npz has always had them
        self.qacc = cols["qacc"]
        self.y, self.ydot, self.v = cols["y"], cols["ydot"], cols["v"]
        self.ydd = cols["ydd"]  # ÿ from MuJoCo's qacc: J q̈ + drift
        self.stance = np.zeros(n, dtype=np.int8)
        self.s_d = self.scalars[:, k + 2:]
        self.wrench = cols["wrench"]  # the ground contacts' wrench on the stance foot [F; τ about sole point]
        self.weld_wrench = cols["weld_wrench"]  # the weld's wrench on it (held support; else 0)
        for j, name in enumerate(self.SCALARS[:-1]):
            setattr(self, name, self.scalars[:, j])
        self.x_st = self.scalars[:, k:k + 2]
        self.wrench_needed = cols["wrench_needed"]  # the ground wrench the controller's model needs (its λ)

    def arrays(self) -> dict[str, np.ndarray]:
        k = self.n
        return {name: val[:k] for name, val in vars(self).items()
                if isinstance(val, np.ndarray) and name not in self.BLOCKS}


class Simulation:
    """Runs a controller against MuJoCo from an initial state.

    ``plant`` is the biped that MuJoCo integrates; the controller may hold a different model.
    """

    def __init__(self, plant: Biped, controller, qpos0: np.ndarray, qvel0: np.ndarray,
                 stance: str, s_d, opts: SimOptions, controller_model: mujoco.MjModel | None = None):
        self.plant = plant
        self.m = plant.model
        self.d = mujoco.MjData(self.m)
        self.ctrl = controller
        self.s_d = s_d
        self.opts = opts
        self.stance = stance
        self.d.qpos[:] = qpos0
        self.d.qvel[:] = qvel0
        mujoco.mj_forward(self.m, self.d)
        self.support = Support(plant, opts.support)
        self.impacts: list[Impact] = []
        self.rng = np.random.default_rng(opts.seed)
        nsteps = round(opts.duration / self.m.opt.timestep) + 1
        self.log = Log(nsteps, self.m.nq, self.m.nv, self.m.nu, 11)
        self.stop_reason = "completed"
        self.stop_message = ""
        self.wall_time = 0.0
        self._trunk_body = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_BODY, "trunk")
        sole = self.d.site_xpos[plant.sole[stance]]
        self.x_st, self.y_st = float(sole[0]), float(sole[1])
        self.support.hold(self.d, stance)
        self.ctrl.reset(self.d, stance, self.x_st, self.y_st, 0.0)
        # the controller sees the plant's data, or its own copy: with sensor noise, or when its model
        # differs from the plant's (model mismatch: its inertia and bias forces come from its model)
        own = controller_model is not None and controller_model is not self.m
        self._ctrl_model = controller_model if own else self.m
        self._sensor = mujoco.MjData(self._ctrl_model) if (own or opts.noise_q or opts.noise_qd) else None
        pushes = [opts.push] if isinstance(opts.push, dict) else list(opts.push or [])
        self._pushes = [(float(p.get("start", 0.0)), float(p.get("start", 0.0)) + float(p.get("duration", 0.0)),
                         np.asarray(p.get("force", [0, 0, 0]), float)) for p in pushes]
        self._push_force = np.zeros(3)
        # the robot's non-foot geoms (capsules): any of them below the floor is a fall
        foot_geoms = set(plant.foot_geom.values()) | {plant.floor_geom}
        self._body_geoms = np.array([g for g in range(self.m.ngeom) if g not in foot_geoms
                                     and self.m.geom_type[g] == mujoco.mjtGeom.mjGEOM_CAPSULE
                                     and self.m.geom_bodyid[g] != 0], dtype=int)
        # for _faults_possible: views into d (MjData buffers never move), getters and constants
        d = self.d
        self._qpos, self._qvel, self._qacc = d.qpos, d.qvel, d.qacc
        self._speed2 = 0.999999 * opts.max_speed**2
        self._warning_number = d.warning.number
        self._get_warnings = itemgetter(*[int(w) for w in FAULT_WARNINGS])
        self._jac_foot = np.zeros((6, self.m.nv))
        self._build_gather(nsteps)
        # what the log's derived columns are measured from: (first row, stance, landing pose, x_st, y_st)
        self._segments: list[tuple] = []
        self._mark_segment(0)

    def _build_gather(self, nsteps: int) -> None:
        """What the loop copies out of MjData at every step (one Gather call into ``_raw``), and the
        affine map ``_W`` from such a row to the numbers the loop itself needs at once: each sole's
        height, the heights of each foot box's 8 corners above the floor (less the contact margin),
        and the fault margins (pelvis height, trunk tilt, hips, capsule ends; >= 0 when no fault)."""
        m, d, b, o = self.m, self.d, self.plant, self.opts
        fields = {}
        for s in SIDES:
            fb, site, g = b.foot[s], b.sole[s], b.foot_geom[s]
            root = int(m.body_rootid[fb])
            fields.update({
                f"sole_{s}": (d.site_xpos, [3 * site + k for k in range(3)]),
                f"pos_{s}": (d.xpos, [3 * fb + k for k in range(3)]),
                f"quat_{s}": (d.xquat, [4 * fb + k for k in range(4)]),
                f"mat_{s}": (d.xmat, [9 * fb + k for k in range(9)]),
                f"cfrc_{s}": (d.cfrc_ext, [6 * fb + k for k in range(6)]),  # after mj_rnePostConstraint
                f"com_{s}": (d.subtree_com, [3 * root + k for k in range(3)]),
                f"cvel_{s}": (d.cvel, [6 * fb + k for k in range(6)]),  # [ω; v at the root's subtree com]
                f"gz_{s}": (d.geom_xpos, [3 * g + 2]),
                f"gR_{s}": (d.geom_xmat, [9 * g + 6, 9 * g + 7, 9 * g + 8]),  # the box's row 2 of R
            })
        caps = [int(g) for g in self._body_geoms]
        fields.update({
            "pelvis_z": (d.xpos, [3 * b.pelvis + 2]),
            "trunk_zz": (d.xmat, [9 * self._trunk_body + 8]),
            "hip_z": (d.site_xpos, [3 * b.hip_site[s] + 2 for s in SIDES]),
            "caps_z": (d.geom_xpos, [3 * g + 2 for g in caps]),
            "caps_zz": (d.geom_xmat, [9 * g + 8 for g in caps]),
        })
        self._gather = g = Gather(d, fields)
        c = g.cols
        self._raw = np.zeros((nsteps, g.size + 1))
        self._raw[:, -1] = 1.0  # the constant column of the affine map
        one = g.size  # the row's constant column
        rows = []

        def row(coefs: dict[int, float], const: float = 0.0) -> None:
            """One affine row: sum of coef * gathered[col], plus const."""
            r = np.zeros(g.size + 1)
            for col, coef in coefs.items():
                r[col] = coef
            r[one] = const
            rows.append(r)

        for s in SIDES:  # the sole's height z_sw (eq. 3)
            row({c[f"sole_{s}"].start + 2: 1.0})
        # the lowest corner of a box foot is above the floor: no contact is possible (MuJoCo keeps a
        # contact from a distance below the pair's margin); else the loop sums the contact forces
        fz = float(d.geom_xpos[b.floor_geom][2])
        flat = bool(np.allclose(d.geom_xmat[b.floor_geom], np.eye(3).ravel()))
        for s in SIDES:
            g_id = b.foot_geom[s]
            margin = max(float(m.geom_margin[g_id]), float(m.geom_margin[b.floor_geom]))
            box = m.geom_type[g_id] == mujoco.mjtGeom.mjGEOM_BOX and flat
            for eps in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).reshape(3, -1).T:
                if box:  # z of the corner eps * half sizes: z_c + sum_j R[2, j] eps_j h_j
                    corner = {c[f"gz_{s}"].start: 1.0}
                    corner.update(zip(range(c[f"gR_{s}"].start, c[f"gR_{s}"].stop), eps * m.geom_size[g_id]))
                    row(corner, -(fz + margin + 1e-9))
                else:
                    row({}, -1.0)  # (not a box on a horizontal floor: always sum the forces)
        self._corner_rows = {s: slice(2 + 8 * i, 10 + 8 * i) for i, s in enumerate(SIDES)}
        self._zrow = {s: i for i, s in enumerate(SIDES)}
        # fault margins: arccos(z) > fall_tilt  <=>  z < cos(fall_tilt); the margin keeps the test safe
        cos_tilt = float(np.cos(o.fall_tilt)) + 1e-12 if o.fall_tilt < np.pi else -np.inf
        fault_start = len(rows)
        row({c["pelvis_z"].start: 1.0}, -o.fall_height)
        if np.isfinite(cos_tilt):
            row({c["trunk_zz"].start: 1.0}, -cos_tilt)
        for k in range(2):
            row({c["hip_z"].start + k: 1.0}, -0.3)
        for k, gid in enumerate(caps):  # a capsule's lower end z - |cos| h, as two linear margins z -/+ h cos
            h = float(self.m.geom_size[gid, 1])
            for sign in (-1.0, 1.0):
                row({c["caps_z"].start + k: 1.0, c["caps_zz"].start + k: sign * h})
        self._fault_rows = slice(fault_start, len(rows))
        self._W = np.array(rows)
        self._affine = np.zeros(len(rows))
        self._scratch = np.zeros(g.size + 1)
        self._scratch[-1] = 1.0

    def _mark_segment(self, row: int) -> None:
        """From log row ``row`` on, the stance, its landing pose and (x_st, y_st) are the current ones."""
        sup, st = self.support, self.stance
        self._segments.append((row, STANCE_CODE[st], sup.landing_pos[st].copy(), sup.landing_quat[st].copy(),
                               self.x_st, self.y_st))

    # ------------------------------------------------------------------ helpers
    def _controller_data(self):
        """The state the controller sees: the plant's, or a noisy copy (sensor noise)."""
        if self._sensor is None:
            return self.d
        s, o = self._sensor, self.opts
        s.qpos[:] = self.d.qpos
        s.qvel[:] = self.d.qvel
        if o.noise_q:
            s.qpos[7:] += self.rng.normal(0.0, o.noise_q, self.m.nq - 7)
        if o.noise_qd:
            s.qvel[6:] += self.rng.normal(0.0, o.noise_qd, self.m.nv - 6)
        s.time = self.d.time
        mujoco.mj_fwdPosition(self._ctrl_model, s)
        mujoco.mj_fwdVelocity(self._ctrl_model, s)
        return s

    def _faults_possible(self, affine: list | None = None) -> bool:
        """One cheap test that is true whenever :meth:`_check_faults` could raise (it may also be
        true when it does not): the per-step fault check of the loop, in a few C-level calls.
        ``affine``: this step's ``_W @ row`` as a list (the loop has it); else it is computed now."""
        if affine is None:
            self._gather(self._scratch[:-1])
            affine = np.dot(self._W, self._scratch, out=self._affine).tolist()
        qvel = self._qvel  # NaN, inf or any |q̇_i| > max_speed make q̇·q̇ exceed max_speed²
        if not (qvel.dot(qvel) <= self._speed2) or not isfinite(self._qacc.dot(self._qacc) + self._qpos.dot(self._qpos)):
            return True
        if any(self._get_warnings(self._warning_number.tolist())):
            return True
        margins = affine[self._fault_rows]
        total = sum(margins)  # (Python's min skips a NaN that is not first; a sum keeps it)
        return not (min(margins) >= 0.0 and total < inf)

    def _check_faults(self) -> None:
        d, o = self.d, self.opts
        if not (np.all(np.isfinite(d.qpos)) and np.all(np.isfinite(d.qvel)) and np.all(np.isfinite(d.qacc))
                and np.all(np.isfinite(d.xpos)) and np.all(np.isfinite(d.geom_xpos))):
            raise SimulationFault("diverged", "state, acceleration or positions are not finite")
        if np.max(np.abs(d.qvel)) > o.max_speed:
            raise SimulationFault("diverged", f"|q̇| reached {np.max(np.abs(d.qvel)):.1f} > {o.max_speed}")
        for w in FAULT_WARNINGS:
            if d.warning[int(w)].number > 0:
                raise SimulationFault("mujoco_warning", f"MuJoCo warning {w.name}")
        if d.xpos[self.plant.pelvis][2] < o.fall_height:
            raise SimulationFault("fell", f"pelvis height {d.xpos[self.plant.pelvis][2]:.3f} m < {o.fall_height}")
        z = d.xmat[self._trunk_body].reshape(3, 3)[2, 2]
        if np.arccos(np.clip(z, -1, 1)) > o.fall_tilt:
            raise SimulationFault("fell", f"trunk tilt {np.degrees(np.arccos(z)):.0f} deg")
        for s in ("L", "R"):
            if d.site_xpos[self.plant.hip_site[s]][2] < 0.3:
                raise SimulationFault("fell", "a hip reached the ground")
        if len(self._body_geoms):
            g = self._body_geoms  # a link's axis (capsule: centre ± half-length along its z) below the floor
            low = d.geom_xpos[g, 2] - np.abs(d.geom_xmat[g, 8]) * self.m.geom_size[g, 1]
            if np.min(low) < 0.0:
                b = self.m.geom_bodyid[g[int(np.argmin(low))]]
                raise SimulationFault("fell", f"the {mujoco.mj_id2name(self.m, mujoco.mjtObj.mjOBJ_BODY, b)} "
                                              "touched the ground (a contact other than the feet)")

    def _watch_condition(self, cond: float) -> None:
        """Near a singular pose the condition number grows within milliseconds (a knee snapping
        straight): above 10 % of the threshold the controller checks it at every call."""
        if not hasattr(self.ctrl, "check_condition_every"):
            return
        every = 1 if cond > 0.1 * self.opts.condition_max else self.opts.condition_every
        if self.ctrl.check_condition_every != every:
            self.ctrl.check_condition_every = every

    def _push_at(self, t: float) -> np.ndarray:
        """The sum of the pushes active at time t (N, world axes)."""
        f = self._push_force
        f[:] = 0.0
        for t0, t1, force in self._pushes:
            if t0 <= t < t1:
                f += force
        return f

    def _swing_zdot(self, row: np.ndarray, swing: str) -> float:
        """ż_sw of the switching surface (eq. 3) from a gathered row (_derive_log computes the same
        for every step)."""
        c = self._gather.cols
        return float(sole_zdot(row[c[f"cvel_{swing}"]], row[c[f"sole_{swing}"]], row[c[f"com_{swing}"]]))

    # ------------------------------------------------------------------ loop
    def run(self, progress=None, probe=None) -> Simulation:
        """Run to the end (or a fault).  ``probe(sim, row)``, if given, is called after each step's
        row is written, before the fault test and the touchdown logic (tests compare the log with
        reference measures made there)."""
        m, d, o, log = self.m, self.d, self.opts, self.log
        dt = m.opt.timestep
        n_total = log.t.shape[0] - 1
        ctrl_every = 1 if not o.control_dt else max(1, round(o.control_dt / dt))
        gait = getattr(self.ctrl, "gait", None)
        ctrl_in, qacc = d.ctrl, d.qacc  # views (MjData buffers never move)
        last_condition = None
        lifted = False
        settling: Impact | None = None
        settle_speed = np.inf
        surface_time = None
        force_control = False  # a touchdown or a weld switch: recompute the control now (event-triggered)
        # the hot loop's names bound once (attribute lookups cost as much as the small calls they
        # feed); these are read at run() start, so wrappers installed before run() are used
        step1, step2, get_state = mujoco.mj_step1, mujoco.mj_step2, mujoco.mj_getState
        rne_post = mujoco.mj_rnePostConstraint
        compute, controller_data = self.ctrl.compute, self._controller_data
        own_data = self._sensor is not None  # else the controller reads d itself
        contact_normal, stance_wrench = self.support.foot_contact_normal, self.support.contact_wrench
        gather, W, affine = self._gather, self._W, self._affine
        swing_zdot, faults_possible = self._swing_zdot, self._faults_possible
        pushes, concat, dot = self._pushes, np.concatenate, np.dot
        state_rows, vector_rows, raw_rows = log.state, log.vectors, self._raw
        log_qvel, log_ydd, log_theta, log_fsw, log_wrench = log.qvel, log.ydd, log.theta, log.swing_force, log.wrench
        n_concat, n_raw = log.n_concat, gather.size
        condition_max, touchdown_force, force_min = o.condition_max, o.touchdown_force, o.contact_force_min
        min_fraction = o.min_step_fraction
        theta0, step_length = (gait.theta0, gait.step_length) if gait is not None else (0.0, 1.0)
        stance = self.stance  # stance-dependent names, renewed at each touchdown
        swing = other(stance)
        zrow, corners = self._zrow[swing], self._corner_rows[swing]
        t0 = time.perf_counter()
        step = 0
        try:
            for step in range(n_total):
                t = d.time
                step1(m, d)
                if force_control or step % ctrl_every == 0:
                    force_control = False
                    u = compute(t, controller_data() if own_data else d)
                    ctrl_in[:] = u
                    dg = self.ctrl.diagnostics
                    if dg.condition > condition_max:
                        raise SimulationFault("singular_decoupling",
                                              f"cond([J_st; J_y]) = {dg.condition:.3g} > {condition_max:g}")
                    if dg.condition != last_condition:
                        self._watch_condition(dg.condition)
                        last_condition = dg.condition
                if pushes:
                    d.xfrc_applied[self._trunk_body, :3] = self._push_at(t)
                i = log.n
                # every row: the state at the start of the step, [t, qpos, qvel, ctrl] in one call
                get_state(m, d, state_rows[i], LOG_STATE)
                step2(m, d)
                # ---- log the step.  After mj_step2 MjData still holds the kinematics and velocities
                # of the step's start (mj_step2 integrates qpos, qvel only) and this step's contact
                # and constraint forces: one gather takes what the log's derived columns need
                rne_post(m, d)  # cfrc_ext: contacts + weld on the stance foot
                stance_wrench(d, stance, log_wrench[i])  # the contacts' part
                row = raw_rows[i]
                gather(row[:n_raw])
                aff = dot(W, row, out=affine).tolist()
                dg = self.ctrl.diagnostics
                # y, ẏ, v, q̈, the wrench the controller needs: one copy into the row (Log.vectors' order)
                concat((dg.y, dg.ydot, dg.v, qacc, dg.wrench), out=vector_rows[i, :n_concat])
                if dg.J is not None:
                    ydd = log_ydd[i]
                    dot(dg.J, qacc, out=ydd)
                    ydd += dg.drift
                theta = log_theta[i] = dg.theta
                z_sw = aff[zrow]
                # the swing foot's normal contact force: 0 while all its box corners are above the floor
                low = aff[corners]
                fsw = log_fsw[i] = 0.0 if min(low) > 0.0 and sum(low) < inf else contact_normal(d, swing)
                log.n = i + 1
                if probe is not None:
                    probe(self, i)
                if faults_possible(aff):
                    self._check_faults()
                # ---- contact transient of the last touchdown: weld at the slowest moment
                if settling is not None:
                    fb = self.plant.foot[self.stance]
                    vel = np.zeros(6)
                    mujoco.mj_objectVelocity(m, d, mujoco.mjtObj.mjOBJ_BODY, fb, vel, 0)
                    speed = float(np.linalg.norm(vel[3:]) + 0.5 * self.plant.params.foot_length
                                  * np.linalg.norm(vel[:3]))
                    # mj_objectVelocity reads cvel of mj_step1: the speed at this step's start
                    if speed < settle_speed:  # slower than ever since touchdown
                        settle_speed = speed
                        settling.qvel_post_mujoco = log_qvel[i].copy()
                        settling.t_settled = t
                    else:  # the landing foot's slowest moment has passed: hold it there
                        self.support.hold(d, self.stance)
                        settling, force_control = None, True
                        self._mark_segment(i + 1)
                    if settling is not None and d.time - settling.t >= o.settle_max:
                        self.support.hold(d, self.stance)
                        settling, force_control = None, True
                        self._mark_segment(i + 1)
                # ---- touchdown detection (MuJoCo's contact force on the swing foot)
                frac = 1.0 if gait is None else (theta - theta0) / step_length
                if not lifted and fsw == 0.0 and z_sw > 0.002:
                    lifted = True
                if lifted and surface_time is None and z_sw <= 0.0 and swing_zdot(row, swing) < 0.0:
                    surface_time = t
                # touchdown: a landing (a firm contact force with the sole moving down) past half the
                # step, or any contact once the phase has passed theta* (a gentle, late landing)
                if lifted and frac > min_fraction and (
                        (fsw > touchdown_force and swing_zdot(row, swing) < 0.0) or (fsw > force_min and frac >= 1.0)):
                    settling = self._touchdown(t, log_qvel[i], surface_time)
                    stance = self.stance
                    swing = other(stance)
                    zrow, corners = self._zrow[swing], self._corner_rows[swing]
                    settle_speed = np.inf
                    lifted = False
                    surface_time = None
                    force_control = True
                    if self._arrested(settling):  # the contact stopped the foot within this step
                        settling.qvel_post_mujoco = d.qvel.copy()
                        settling.t_settled = d.time
                        self.support.hold(d, self.stance)
                        settling = None
                    self._mark_segment(i + 1)
                if progress is not None and step % 200 == 0:
                    progress(d.time, o.duration, len(self.impacts))
        except SimulationFault as f:
            self.stop_reason, self.stop_message = f.reason, str(f)
        except KeyboardInterrupt:
            self.stop_reason, self.stop_message = "interrupted", "interrupted by the user"
        except (np.linalg.LinAlgError, FloatingPointError, ValueError) as exc:
            self.stop_reason, self.stop_message = "controller_error", f"{type(exc).__name__}: {exc}"
        except Exception as exc:  # noqa: BLE001 - any other fault inside the loop: end the run, keep the log
            self.stop_reason, self.stop_message = "error", f"{type(exc).__name__}: {exc}"
        try:
            self._derive_log()
        except KeyboardInterrupt:  # (an interrupt in these few ms: finish them, the run ends as interrupted)
            self.stop_reason, self.stop_message = "interrupted", "interrupted by the user"
            self._derive_log()
        self.wall_time = time.perf_counter() - t0  # (the derived columns included)
        if progress is not None:
            progress(d.time, o.duration, len(self.impacts), done=True)
        return self

    def _derive_log(self) -> None:
        """The log's columns that nothing in the loop decides on, for all rows at once, from the
        rows gathered at each step: the stance measures (Support.measure_rows: slip, rotation, the
        measured wrench, CoP margin, friction ratio), the same for the wrench the controller needed,
        the switching surface z_sw, ż_sw (eq. 3), the stance, x_st and s_d(t)."""
        with np.errstate(invalid="ignore", divide="ignore"):  # (a diverged run's NaN rows stay NaN, quietly)
            self._derive_rows()

    def _derive_rows(self) -> None:
        log, n = self.log, self.log.n
        if n == 0:
            return
        starts = np.array([seg[0] for seg in self._segments])
        k = np.searchsorted(starts, np.arange(n), side="right") - 1  # the segment of each row
        side = np.array([seg[1] for seg in self._segments], dtype=np.int8)[k]
        landing_pos = np.array([seg[2] for seg in self._segments])[k]
        landing_quat = np.array([seg[3] for seg in self._segments])[k]
        log.stance[:n] = side
        log.x_st[:n] = np.array([seg[4:6] for seg in self._segments])[k]
        raw, c = self._raw[:n], self._gather.cols
        st = (side == 0)[:, None]

        def stance_foot(name):
            return np.where(st, raw[:, c[f"{name}_L"]], raw[:, c[f"{name}_R"]])

        def swing_foot(name):
            return np.where(st, raw[:, c[f"{name}_R"]], raw[:, c[f"{name}_L"]])

        sup = self.support
        mat = stance_foot("mat")
        meas = sup.measure_rows(side, log.wrench[:n], stance_foot("cfrc"), stance_foot("com"), stance_foot("sole"),
                                stance_foot("pos"), stance_foot("quat"), mat, landing_pos, landing_quat)
        for name in ("slip", "rotation", "cop_margin", "friction_ratio", "weld_wrench"):
            getattr(log, name)[:n] = meas[name]
        log.cop_margin_needed[:n], log.friction_ratio_needed[:n] = sup.cop_friction_rows(
            side, mat, log.wrench_needed[:n])
        sole = swing_foot("sole")
        log.z_sw[:n] = sole[:, 2]
        log.zdot_sw[:n] = sole_zdot(swing_foot("cvel"), sole, swing_foot("com"))
        log.s_d[:n] = [self.s_d(t) for t in log.t[:n].tolist()]

    def _arrested(self, imp: Impact) -> bool:
        """Whether the landing foot is held at once (held support): always by default, or when its
        sole speed after the touchdown step is below ``arrest_fraction`` of its speed before it.
        Holding at once leaves the controller's new-stance torques no unheld step to roll the foot in."""
        if self.opts.support != "held":
            return False
        if self.opts.arrest_fraction is None:
            return True
        J = self._jac_foot
        mujoco.mj_jacBody(self.m, self.d, J[:3], J[3:], self.plant.foot[self.stance])
        half = 0.5 * self.plant.params.foot_length

        def speed(qv):
            v = J @ qv
            return float(np.linalg.norm(v[:3]) + half * np.linalg.norm(v[3:]))

        before = speed(imp.qvel_pre)
        return before > 0 and speed(self.d.qvel) <= self.opts.arrest_fraction * before

    def _touchdown(self, t: float, qvel_pre: np.ndarray, surface_time) -> Impact:
        """The swing foot touched down in the step that just ended: compare with the analytic map,
        switch the stance."""
        new = other(self.stance)
        scratch = mujoco.MjData(self.m)
        scratch.qpos[:] = self.log.qpos[self.log.n - 1]
        scratch.qvel[:] = qvel_pre
        mujoco.mj_forward(self.m, scratch)
        res = rigid_impact(self.plant, scratch, landing=new)
        imp = Impact(t=t, landing=new, qvel_pre=qvel_pre.copy(), qvel_post_analytic=res.qvel_post,
                     impulse_analytic=res.impulse, assumptions_hold=res.assumptions_hold,
                     violations=list(res.violations), surface_time=surface_time)
        self.impacts.append(imp)
        self.support.release(self.d, self.stance)
        self.stance = new
        sole = self.d.site_xpos[self.plant.sole[new]]
        self.x_st, self.y_st = float(sole[0]), float(sole[1])
        self.support.mark_landing(self.d, new)
        self.ctrl.set_stance(new, self.x_st, self.y_st, self.d.time)
        return imp
