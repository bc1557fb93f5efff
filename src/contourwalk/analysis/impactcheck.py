"""`contourwalk impact-check`: MuJoCo's touchdowns against the analytic rigid impact map (eq. 2-3).

Each case is a gait-like pre-impact state (gravity off, no actuation, the old stance foot without
contact) dropped onto the floor; MuJoCo's post-impact velocity at the landing foot's slowest moment
and its contact impulse are compared with :func:`contourwalk.model.impact.rigid_impact` at the contact's
onset, for every timestep x contact-parameter row.  The method, the error measures and the table:
docs/impact.md.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import mujoco
import numpy as np

from contourwalk.config.model_params import solref_rule
from contourwalk.model import coords
from contourwalk.model.biped import Biped, ModelParams, other
from contourwalk.model.foot import cop_from_wrench
from contourwalk.model.impact import ImpactResult, rigid_impact, sole_corners
from contourwalk.model.kinematics import Kinematics

SOFT = (0.9, 0.95, 0.001, 0.5, 2.0)  # MuJoCo's default solimp
HARD = (0.99, 0.999, 0.0005, 0.5, 2.0)
HARDEST = (0.999, 0.9999, 0.001, 0.5, 2.0)


@dataclass(frozen=True)
class ContactSet:
    """A row's contact parameters (applied to floor and feet alike)."""

    solref: tuple[float, float]
    solimp: tuple[float, ...]

    @property
    def label(self) -> str:
        a, b = self.solref
        ref = f"tc={a:g} z={b:g}" if a > 0 else f"k={-a:g} b={-b:g}"
        return f"{ref:<17s} imp={self.solimp[0]:g}/{self.solimp[1]:g}/{self.solimp[2]:g}"

    def invalid_for(self, timestep: float) -> str:
        """Why the set cannot be used with this timestep ('' if it can): the rule of ModelParams'
        solref it breaks (contourwalk.config.model_params.solref_rule)."""
        return solref_rule(self.solref, timestep)


DEFAULT_TIMESTEPS = (0.001, 0.0005, 0.00025)
DEFAULT_SETS = (
    ContactSet((0.02, 1.0), SOFT),  # MuJoCo's defaults
    ContactSet((0.005, 1.0), SOFT),
    ContactSet((0.005, 1.0), HARD),  # the project's contact parameters before this table
    ContactSet((0.002, 1.0), HARD),
    ContactSet((0.002, 2.0), HARD),
    ContactSet((0.002, 2.5), HARD),
    ContactSet((0.002, 3.0), HARD),
    ContactSet((0.002, 2.5), HARDEST),
    ContactSet((0.001, 1.0), HARD),
    ContactSet((0.001, 2.5), HARD),
    ContactSet((-40000.0, -400.0), HARD),  # direct form of tc = 5 ms, dampratio 1 (= row 3)
    ContactSet((-250000.0, -1000.0), HARD),  # direct form of tc = 2 ms, dampratio 1 (= row 4)
    ContactSet((-20000.0, -1000.0), HARD),  # b = 1/(1 ms), weak spring
    ContactSet((-50000.0, -1000.0), HARD),
    ContactSet((-100000.0, -2000.0), HARD),  # b = 1/(0.5 ms): at dt = 1 ms b dt = 2, elastic (refused)
)


@dataclass
class DropCase:
    """A seeded pre-impact state (MuJoCo qpos/qvel) and the foot that lands."""

    landing: str
    qpos: np.ndarray
    qvel: np.ndarray
    vz: float  # m/s, the landing sole's downward speed
    pose: dict = field(default_factory=dict)  # the inverse-map arguments


@dataclass
class DropOutcome:
    """What one touchdown gave in MuJoCo, against the analytic map at the onset state."""

    ok: bool  # contact happened and the map's assumptions hold at onset
    reason: str = ""
    qvel_err: float = np.nan
    energy_err: float = np.nan
    impulse_err: float = np.nan
    cop_err_mm: float = np.nan
    steps: int = 0  # steps from onset to the end of the transient (inclusive)
    impulse: np.ndarray | None = None  # MuJoCo's [F; moment about the onset sole point]
    qvel_end: np.ndarray | None = None
    analytic: ImpactResult | None = None


def experiment_biped(params: ModelParams | None = None) -> Biped:
    """The biped for touchdown experiments: ``params`` with gravity off (outside a scenario's limits,
    gravity > 0: set here without them)."""
    return Biped((params or ModelParams()).model_copy(update={"gravity": 0.0}))


def sample_case(biped: Biped, rng: np.random.Generator, landing: str) -> DropCase:
    """One gait-like pre-impact state with ``landing`` about to touch down.

    Pose: hip height 0.72-0.80 m; hip 0.05-0.20 m ahead of the stance foot and the landing foot
    0.05-0.20 m ahead of the hip; hip 0.10-0.18 m and landing sole 0.12-0.30 m to the side of the
    stance foot and of the hip; knees bent at least 0.15 rad; landing sole level, 0.5-1 mm up.
    Velocity: q̇11 ~ N(0, 0.5 rad/s) with the stance foot at rest (the pinned model's velocities),
    corrected by the least change that gives the landing sole a downward speed v_z of 0.1-0.6 m/s,
    horizontal speeds up to 0.2 v_z and tilt rates (about x and y) up to 0.3 v_z (rad/s, v_z in
    m/s).  The sole's yaw rate is left as it comes: the legs have no yaw joint, so it is not free.
    Poses whose correction is not moderate (a joint rate above 3 rad/s) are drawn again.
    """
    stance = other(landing)
    sg = 1.0 if stance == "L" else -1.0  # the stance foot's side
    m = biped.model
    d = mujoco.MjData(m)
    kin = Kinematics(biped)
    while True:
        zh = rng.uniform(0.72, 0.80)
        xbar, xsw = rng.uniform(0.05, 0.20), rng.uniform(0.05, 0.20)
        ybar, ysw = -sg * rng.uniform(0.10, 0.18), -sg * rng.uniform(0.12, 0.30)
        gap = rng.uniform(0.5e-3, 1.0e-3)
        vz = rng.uniform(0.1, 0.6)
        try:
            q = coords.inverse_map(biped, xbar, ybar, [0, 0, 0, xsw, ysw, gap, zh], stance)
        except ValueError:
            continue
        if q[2] < 0.15 or q[7] < 0.15:  # knees: keep away from the straight-leg singularity
            continue
        coords.qpos_from_paper(biped, q, stance, data=d)
        mujoco.mj_forward(m, d)
        kin.update(d)
        T, _ = coords.pinned_basis(biped, kin, stance)
        J, _ = kin.foot_jacobian(landing)
        A = (J @ T)[:5]  # landing sole: v_x, v_y, v_z, w_x, w_y
        target = np.concatenate([rng.uniform(-0.2, 0.2, 2) * vz, [-vz], rng.uniform(-0.3, 0.3, 2) * vz])
        qd11 = rng.normal(0.0, 0.5, 11)
        qd11 += np.linalg.lstsq(A, target - A @ qd11, rcond=None)[0]
        if np.abs(qd11).max() > 3.0:  # an ill-conditioned pose: the correction is not moderate
            continue
        pose = {"xbar_h": xbar, "ybar_h": ybar, "x_h2sw": xsw, "y_h2sw": ysw, "z_sw": gap, "z_h": zh}
        return DropCase(landing, d.qpos.copy(), T @ qd11, vz, pose)


def make_cases(n: int, seed: int = 0, params: ModelParams | None = None,
               max_tries: int = 100000) -> tuple[list[DropCase], dict[str, int]]:
    """n seeded cases inside the rigid map's assumptions (landing foot alternating R, L, ...).

    Returns (cases, rejected): ``rejected`` counts the sampled states dropped, by their violations.
    """
    biped = experiment_biped(params)
    rng = np.random.default_rng(seed)
    d = mujoco.MjData(biped.model)
    cases: list[DropCase] = []
    rejected: dict[str, int] = {}
    tries = 0
    while len(cases) < n:
        tries += 1
        if tries > max_tries:
            raise RuntimeError(f"only {len(cases)} of {n} touchdown cases inside the map's assumptions")
        c = sample_case(biped, rng, "RL"[len(cases) % 2])
        d.qpos[:], d.qvel[:] = c.qpos, c.qvel
        res = rigid_impact(biped, d, c.landing)
        if res.assumptions_hold:
            cases.append(c)
        else:  # one count per state, keyed by the kinds of violation
            key = " + ".join(_violation_kind(v) for v in res.violations)
            rejected[key] = rejected.get(key, 0) + 1
    return cases, rejected


def _violation_kind(v: str) -> str:
    """A violation message of impact.rigid_impact without its numbers."""
    if v.startswith("friction"):
        return "friction ratio > mu"
    if "outside the sole" in v:
        return "centre of pressure outside the sole"
    return v.split(" (")[0]


class DropExperiment:
    """Runs touchdown cases on one model (one timestep x contact-parameter row)."""

    def __init__(self, biped: Biped, window: float = 0.06, stop_fraction: float = 0.3):
        """window: longest simulated time after onset (s); stop_fraction: the transient ends at the
        first local minimum of the foot's speed below this fraction of its touchdown speed."""
        self.biped = biped
        self.m = biped.model
        self.d = mujoco.MjData(self.m)
        self.kin = Kinematics(biped)
        self.window = window
        self.stop_fraction = stop_fraction
        self.M = np.zeros((self.m.nv, self.m.nv))
        self._Jp = np.zeros((3, self.m.nv))
        self._Jr = np.zeros((3, self.m.nv))
        self._f = np.zeros(6)

    def _foot_speed(self, landing: str) -> float:
        """RMS speed (m/s) of the landing sole's four corners; kinematics must be current."""
        return self._foot_speed_at(self.d, landing)

    def _foot_speed_at(self, d: mujoco.MjData, landing: str) -> float:
        m, b = self.m, self.biped
        site = b.sole[landing]
        mujoco.mj_jacSite(m, d, self._Jp, self._Jr, site)
        v, w = self._Jp @ d.qvel, self._Jr @ d.qvel
        R = d.xmat[b.foot[landing]].reshape(3, 3)
        r = (sole_corners(b, landing) - [0.0, 0.0, -b.params.foot_thickness]) @ R.T
        vc = v + np.cross(w, r)
        return float(np.sqrt(np.mean(np.sum(vc * vc, axis=1))))

    def _contact_wrench(self, landing: str, p0: np.ndarray) -> np.ndarray:
        """Contact force (N) and moment about p0 (N·m) on the landing foot, world axes."""
        m, d = self.m, self.d
        g = self.biped.foot_geom[landing]
        out = np.zeros(6)
        for i in range(d.ncon):
            c = d.contact[i]
            if g not in (c.geom1, c.geom2):
                continue
            mujoco.mj_contactForce(m, d, i, self._f)
            fr = c.frame.reshape(3, 3)  # rows: normal, tangent 1, tangent 2 (world)
            sgn = 1.0 if c.geom2 == g else -1.0  # the force acts on geom2 along the normal
            F, tau = sgn * (fr.T @ self._f[:3]), sgn * (fr.T @ self._f[3:])
            out[:3] += F
            out[3:] += np.cross(c.pos - p0, F) + tau
        return out

    def run(self, case: DropCase) -> DropOutcome:
        m, d, b = self.m, self.d, self.biped
        landing = case.landing
        m.geom_contype[b.foot_geom[landing]] = 1
        m.geom_contype[b.foot_geom[other(landing)]] = 0  # the old stance foot leaves: no contact
        mujoco.mj_resetData(m, d)
        d.qpos[:], d.qvel[:] = case.qpos, case.qvel
        d.ctrl[:] = 0.0
        d.eq_active[:] = 0
        mujoco.mj_forward(m, d)
        dt = m.opt.timestep
        # free flight to the contact's onset: remember the state at the start of each step
        onset = None
        for _ in range(int(0.05 / dt)):
            qpos, qvel = d.qpos.copy(), d.qvel.copy()
            mujoco.mj_step(m, d)
            if d.ncon:
                onset = (qpos, qvel)
                break
        if onset is None:
            return DropOutcome(False, "no contact within 50 ms")
        # the analytic map at onset (a second MjData keeps the experiment's state)
        da = mujoco.MjData(m)
        da.qpos[:], da.qvel[:] = onset
        mujoco.mj_forward(m, da)
        kin = Kinematics(b).update(da)
        res = rigid_impact(b, da, landing, kin=kin)
        if not res.assumptions_hold:
            return DropOutcome(False, "assumptions fail at onset: " + "; ".join(res.violations),
                               analytic=res)
        p0 = kin.points[f"sole_{landing}"].p.copy()
        mujoco.mj_fullM(m, da, self.M)
        # through the transient: the step just taken is the first with contact forces
        s_pre = self._foot_speed_at(da, landing)
        imp = np.zeros(6)
        best = (np.inf, 0, None, None)  # (speed, steps, impulse, qvel) at the running minimum
        k = 0
        while True:
            imp += self._contact_wrench(landing, p0) * dt  # forces of the step just taken
            mujoco.mj_kinematics(m, d)  # positions after the step, for the foot's speed
            mujoco.mj_comPos(m, d)
            s = self._foot_speed(landing)
            k += 1
            if s <= best[0]:
                best = (s, k, imp.copy(), d.qvel.copy())
            elif best[0] <= self.stop_fraction * s_pre:
                break  # the first local minimum once the foot has (nearly) stopped
            if k * dt >= self.window:
                break
            mujoco.mj_step(m, d)
            if not d.ncon:  # contact lost: the transient is over
                break
        _, steps, imp_end, qvel_end = best
        dq = res.qvel_post - res.qvel_pre
        e = qvel_end - res.qvel_post
        M = self.M
        lamF = res.impulse[:3]
        out = DropOutcome(True, steps=steps, impulse=imp_end, qvel_end=qvel_end, analytic=res)
        out.qvel_err = float(np.linalg.norm(e) / np.linalg.norm(dq))
        out.energy_err = float(np.sqrt((e @ M @ e) / (dq @ M @ dq)))
        out.impulse_err = float(np.linalg.norm(imp_end[:3] - lamF) / np.linalg.norm(lamF))
        out.cop_err_mm = 1e3 * float(np.linalg.norm(_cop_world(imp_end) - _cop_world(res.impulse)))
        return out


def _cop_world(w: np.ndarray) -> np.ndarray:
    """Horizontal centre of pressure (m, world axes, relative to the moment's reference point) of
    a wrench [F; moment] on a horizontal sole: the point where the normal force gives the moment."""
    return cop_from_wrench(w[:3], w[3:])


@dataclass
class Row:
    timestep: float
    contact: ContactSet
    kept: int = 0
    dropped: int = 0
    qvel_med: float = np.nan
    qvel_max: float = np.nan
    energy_med: float = np.nan
    energy_max: float = np.nan
    impulse_med: float = np.nan
    impulse_max: float = np.nan
    cop_med_mm: float = np.nan
    steps_med: float = np.nan
    seconds: float = 0.0
    valid: bool = True
    invalid: str = ""  # why the row was not run
    outcomes: list = field(default_factory=list)


def run_row(timestep: float, contact: ContactSet, cases: list[DropCase],
            base: ModelParams | None = None) -> Row:
    """All cases on the model with this timestep and contact parameters (gravity off)."""
    row = Row(timestep, contact)
    row.invalid = contact.invalid_for(timestep)
    if row.invalid:
        row.valid = False
        return row
    t0 = time.perf_counter()
    p = (base or ModelParams()).replace(timestep=timestep, contact_solref=tuple(contact.solref),
                                        contact_solimp=tuple(contact.solimp))
    exp = DropExperiment(experiment_biped(p))
    outs = [exp.run(c) for c in cases]
    good = [o for o in outs if o.ok]
    row.outcomes = outs
    row.kept, row.dropped = len(good), len(outs) - len(good)
    if good:
        col = lambda a: np.array([getattr(o, a) for o in good])
        row.qvel_med, row.qvel_max = float(np.median(col("qvel_err"))), float(col("qvel_err").max())
        row.energy_med, row.energy_max = (float(np.median(col("energy_err"))),
                                          float(col("energy_err").max()))
        row.impulse_med, row.impulse_max = (float(np.median(col("impulse_err"))),
                                            float(col("impulse_err").max()))
        row.cop_med_mm = float(np.median(col("cop_err_mm")))
        row.steps_med = float(np.median(col("steps")))
    row.seconds = time.perf_counter() - t0
    return row


def format_table(rows: list[Row]) -> str:
    """The table that ``main`` prints: one line per timestep x contact-parameter row."""
    cols = ("kept", "qvel med", "qvel max", "E med", "E max", "imp med", "imp max", "CoP mm", "steps")
    head = f"{'dt ms':>5s}  {'contact solref / solimp':<42s}" + "".join(f"{c:>9s}" for c in cols)
    lines = [head, "-" * len(head)]
    pct = lambda x: f"{100 * x:8.1f}%"
    for r in rows:
        lead = f"{1e3 * r.timestep:5.3g}  {r.contact.label:<42s}"
        if not r.valid:
            lines.append(f"{lead}{'n/a: ' + r.invalid:>36s}")
            continue
        lines.append(lead + f"{r.kept:9d}" + "".join(pct(x) for x in (
            r.qvel_med, r.qvel_max, r.energy_med, r.energy_max, r.impulse_med, r.impulse_max))
            + f"{r.cop_med_mm:9.2f}{r.steps_med:9.0f}")
    return "\n".join(lines)


@dataclass
class ImpactTable:
    """What ``contourwalk impact-check`` prints: the rows, the cases' count and the states rejected by the
    map's assumptions (by kind), the project's default parameters, and the time it took (s)."""

    rows: list[Row]
    cases: int
    rejected: dict[str, int]
    base: ModelParams
    default_set: ContactSet
    seconds: float


def impact_table(timesteps: list[float], cases: int, seed: int = 0, quick: bool = False,
                 defaults_only: bool = False) -> ImpactTable:
    """Every timestep x contact-parameter row (DEFAULT_SETS and the project's defaults) on ``cases`` seeded
    touchdowns; ``quick``: at most 8 cases, only MuJoCo's and the project's defaults; ``defaults_only``: only
    the project's default parameters and timestep."""
    base = ModelParams()
    default_set = ContactSet(tuple(base.contact_solref), tuple(base.contact_solimp))
    sets = list(DEFAULT_SETS)
    if default_set not in sets:
        sets.append(default_set)
    n = cases
    if quick:
        n = min(n, 8)
        sets = [DEFAULT_SETS[0], default_set]
    if defaults_only:
        sets, timesteps = [default_set], [base.timestep]
    t0 = time.perf_counter()
    drop_cases, rejected = make_cases(n, seed)
    rows = [run_row(dt, cs, drop_cases) for dt in timesteps for cs in sets]
    return ImpactTable(rows, n, rejected, base, default_set, time.perf_counter() - t0)
