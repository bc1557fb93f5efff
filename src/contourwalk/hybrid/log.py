"""The run's log: one row per physics step, preallocated; the columns derived after the run; log.npz.

The compiled loop (contourwalk.hybrid.flow) writes, per step, the state at the step's start, the
controller's vectors, the stance foot's contact wrench, the swing foot's contact force and the
feet's numbers that the derived columns need (``raw``, :data:`FOOT_FIELDS`).  ``derive`` fills the
rest for all rows at once: the stance measures, the switching surface, stance, x_st and s_d.
"""

from __future__ import annotations

import os

import numpy as np

from contourwalk.config.atomic import atomic_path
from contourwalk.hybrid.guard import sole_zdot_rows
from contourwalk.model.biped import SIDES, Biped

STANCE_CODE = {"L": 0, "R": 1}
# per foot, in this order (contourwalk.hybrid.flow copies them): the sole point, the foot's position,
# quaternion, rotation (row-major), cfrc_ext (after mj_rnePostConstraint), its root's subtree com, cvel
FOOT_FIELDS = (("sole", 3), ("pos", 3), ("quat", 4), ("mat", 9), ("cfrc", 6), ("com", 3), ("cvel", 6))


def _raw_columns() -> dict[str, slice]:
    cols, c = {}, 0
    for side in SIDES:
        for name, w in FOOT_FIELDS:
            cols[f"{name}_{side}"] = slice(c, c + w)
            c += w
    return cols


RAW_COLUMNS = _raw_columns()
# names in log.npz that differ from the attributes
SAVED_AS = {"t": "time", "qpos": "q", "qvel": "qdot", "wrench": "contact_wrench"}


class Log:
    """Per-step arrays of a run of at most ``n`` steps; ``arrays()`` gives the first ``self.n`` rows.

    ``t``, ``qpos``, ``qvel``, ``u`` are column views of ``state`` = [t, qpos, qvel, ctrl]; ``y``,
    ``ydot``, ``v``, ``qacc``, ``wrench_needed``, ``ydd``, ``wrench``, ``weld_wrench`` of ``vectors``;
    the per-step scalars (``theta`` ... ``x_st``) and ``s_d`` of ``scalars``.
    """

    SCALARS = ("theta", "z_sw", "zdot_sw", "cop_margin", "friction_ratio", "cop_margin_needed",
               "friction_ratio_needed", "slip", "rotation", "swing_force", "x_st")  # x_st: two columns
    BLOCKS = ("state", "vectors", "scalars", "raw")  # not logged arrays of their own

    def __init__(self, plant: Biped, n: int, ny: int = 11):
        m = plant.model
        nq, nv, nu = m.nq, m.nv, m.nu
        self.n = 0
        self.state = np.zeros((n, 1 + nq + nv + nu))
        self.t = self.state[:, 0]
        self.qpos = self.state[:, 1:1 + nq]
        self.qvel = self.state[:, 1 + nq:1 + nq + nv]
        self.u = self.state[:, 1 + nq + nv:]
        # [y, ydot, v, qacc, wrench_needed, ydd, wrench, weld_wrench]
        widths = (("y", ny), ("ydot", ny), ("v", ny), ("qacc", nv), ("wrench_needed", 6), ("ydd", ny),
                  ("wrench", 6), ("weld_wrench", 6))
        self.vectors = np.zeros((n, sum(w for _, w in widths)))
        cols, col = {}, 0
        for name, w in widths:
            cols[name] = self.vectors[:, col:col + w]
            col += w
        self.scalars = np.zeros((n, len(self.SCALARS) + 1 + 3))  # [theta ... swing_force, x_st (2), s_d (3)]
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
        self.raw = np.zeros((n, sum(w for _, w in FOOT_FIELDS) * len(SIDES)))
        self.segments: list[tuple] = []  # (first row, stance code, landing pos, landing quat, x_st, y_st)

    def segment(self, row: int, stance: str, landing_pos, landing_quat, x_st: float, y_st: float) -> None:
        """From ``row`` on, the stance leg, its landing pose and (x_st, y_st) are these."""
        self.segments.append((row, STANCE_CODE[stance], np.array(landing_pos), np.array(landing_quat), x_st, y_st))

    def prepare(self) -> None:
        """Load the compiled function :meth:`derive` calls (ż_sw of the rows) for its argument types."""
        sole_zdot_rows(np.zeros((0, 6)), np.zeros((0, 3)), np.zeros((0, 3)), self.zdot_sw[:0])

    def derive(self, support, s_d) -> None:
        """The columns nothing in the loop decides on, for all rows at once: the stance measures
        (``support.measure_rows``), the same for the wrench the controller needed, the switching
        surface z_sw, ż_sw (eq. 3), stance, x_st and s_d(t) (``s_d``: the trajectory, or its values
        at the rows' times)."""
        with np.errstate(invalid="ignore", divide="ignore"):  # (a diverged run's NaN rows stay NaN, quietly)
            self._derive(support, s_d)

    def _derive(self, support, s_d) -> None:
        n = self.n
        if n == 0:
            return
        segs = self.segments
        starts = np.array([seg[0] for seg in segs])
        k = np.searchsorted(starts, np.arange(n), side="right") - 1  # the segment of each row
        side = np.array([seg[1] for seg in segs], dtype=np.int8)[k]
        landing_pos = np.array([seg[2] for seg in segs])[k]
        landing_quat = np.array([seg[3] for seg in segs])[k]
        self.stance[:n] = side
        self.x_st[:n] = np.array([seg[4:6] for seg in segs])[k]
        raw, c = self.raw[:n], RAW_COLUMNS
        ends = [min(seg[0], n) for seg in segs[1:]] + [n]
        spans = [(min(seg[0], n), end, seg[1]) for seg, end in zip(segs, ends, strict=True) if end > seg[0]]

        def foot(name, stance):  # a foot's columns of every row, segment by segment (the stance is the segment's)
            width = c[f"{name}_L"].stop - c[f"{name}_L"].start
            out = np.empty((n, width))
            for r0, r1, code in spans:
                out[r0:r1] = raw[r0:r1, c[f"{name}_{SIDES[code if stance else 1 - code]}"]]
            return out

        def stance_foot(name):
            return foot(name, True)

        def swing_foot(name):
            return foot(name, False)

        mat = stance_foot("mat")
        meas = support.measure_rows(side, self.wrench[:n], stance_foot("cfrc"), stance_foot("com"),
                                    stance_foot("sole"), stance_foot("pos"), stance_foot("quat"), mat,
                                    landing_pos, landing_quat)
        for name in ("slip", "rotation", "cop_margin", "friction_ratio", "weld_wrench"):
            getattr(self, name)[:n] = meas[name]
        self.cop_margin_needed[:n], self.friction_ratio_needed[:n] = support.cop_friction_rows(
            side, mat, self.wrench_needed[:n])
        sole = swing_foot("sole")
        self.z_sw[:n] = sole[:, 2]
        sole_zdot_rows(swing_foot("cvel"), sole, swing_foot("com"), self.zdot_sw[:n])
        self.s_d[:n] = s_d[:n] if isinstance(s_d, np.ndarray) else [s_d(t) for t in self.t[:n].tolist()]

    def arrays(self) -> dict[str, np.ndarray]:
        """The logged arrays by attribute name, first ``n`` rows."""
        k = self.n
        return {name: val[:k] for name, val in vars(self).items()
                if isinstance(val, np.ndarray) and name not in self.BLOCKS}

    def saved(self, impacts: list) -> dict[str, np.ndarray]:
        """What log.npz holds: the per-step arrays (under their names in SAVED_AS) and per impact ``impact_*``."""
        arrays = {SAVED_AS.get(k, k): v for k, v in self.arrays().items()}
        nv = self.qvel.shape[1]
        arrays["impact_t"] = np.array([i.t for i in impacts])
        arrays["impact_landing"] = np.array([i.landing for i in impacts], dtype="U1")
        arrays["impact_qvel_pre"] = np.array([i.qvel_pre for i in impacts]).reshape(-1, nv)
        arrays["impact_qvel_post_analytic"] = np.array([i.qvel_post_analytic for i in impacts]).reshape(-1, nv)
        arrays["impact_qvel_post_mujoco"] = np.array(
            [i.qvel_post_mujoco if i.qvel_post_mujoco is not None else np.full(nv, np.nan) for i in impacts]
        ).reshape(-1, nv)
        arrays["impact_impulse_analytic"] = np.array([i.impulse_analytic for i in impacts]).reshape(-1, 6)
        return arrays

    def save(self, path, impacts: list, arrays: dict | None = None) -> None:
        """log.npz (:meth:`saved`, or ``arrays`` already made by it), written atomically, streamed into the
        temporary file.  Not compressed: float64 logs shrink by ~8 % under zlib, for 4 s per simulated minute."""
        with atomic_path(path) as tmp, open(tmp, "wb") as f:
            np.savez(f, **(arrays if arrays is not None else self.saved(impacts)))
            f.flush()
            os.fsync(f.fileno())
