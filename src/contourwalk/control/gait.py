"""The walking pattern (Sec. III.2): h_c(q) - phi(theta) = 0 with phi a Bezier polynomial (eq. 9).

A gait file (YAML) holds the order M, theta_0 and theta^* (m), the coefficients a_k of the left
stance for each of the seven rows of h_c (eq. 8), the robot parameters and model hash it was
made for, and the constraint margins it achieved.  phi_1 = phi_2 = phi_3 = 0 (trunk joint, hip
roll, trunk pitch); phi_5 is mirrored between the stances (eq. 10: phi_5R = -phi_5L).

Beyond the paper, a gait may carry a lateral sway sigma(theta) of the hip (``sway``, m, a Bezier of
the same order over the same phase): the contour output becomes y_h - sigma(theta), mirrored with the
stance leg like phi_5 (sigma_R = -sigma_L).  sigma = 0 (the default) is exactly the paper's y_h.
``support`` says which support the gait was made for (held: the paper's weld; contact: the ground).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from contourwalk.config.errors import ConfigError
from contourwalk.config.names import PATTERN_NAMES
from contourwalk.config.paths import GAIT_DIR
from contourwalk.config.yamlio import atomic_write_yaml, load_yaml
from contourwalk.control.bezier import Bezier

ROW_KEYS = ("q9", "theta_rh", "theta_ph", "x_h2sw", "y_h2sw", "z_sw", "z_h")
ZERO_ROWS = (0, 1, 2)  # phi_1 = phi_2 = phi_3 = 0
MIRROR_ROW = 4  # phi_5: y_h2sw


@dataclass
class Gait:
    """A symmetric gait: phi for the left stance; the right stance mirrors row 5 (eq. 10)."""

    a: np.ndarray  # (7, M+1) coefficients a_k, left stance
    theta0: float  # m, phase at the start of a step
    theta_end: float  # m, theta^*, phase at the planned touchdown
    name: str = "gait"
    robot: dict = field(default_factory=dict)
    model_hash: str = ""
    margins: dict = field(default_factory=dict)
    notes: str = ""
    sway: np.ndarray | None = None  # (M+1,) coefficients of sigma(theta), m, left stance; None: zero
    support: str = "held"  # the support it was made for: held | contact
    speed: float | None = None  # m/s, the hip speed it was made for (a member of a gait family)
    a_right: np.ndarray | None = None  # (7, M+1) the right stance's own coefficients; None: mirrored (eq. 10)
    curvature: float | None = None  # 1/m, the circle it was made for (a member of a family over curvature)

    def __post_init__(self) -> None:
        self.a = np.asarray(self.a, dtype=float)
        self.sway = np.zeros(self.a.shape[1]) if self.sway is None else np.asarray(self.sway, dtype=float)

    @property
    def order(self) -> int:
        return self.a.shape[1] - 1

    @property
    def step_length(self) -> float:
        """Distance between consecutive stance feet along X (m): theta^* - theta_0 on the gait."""
        return self.theta_end - self.theta0

    def a_for(self, stance: str) -> np.ndarray:
        if stance == "R" and self.a_right is not None:  # a curved member: the inner and outer feet differ
            return np.array(self.a_right, dtype=float)
        a = self.a.copy()
        if stance == "R":
            a[MIRROR_ROW] *= -1.0
        return a

    def phi(self, stance: str) -> Bezier:
        """phi(theta) for a stance leg ('L' or 'R'), eq. (9)-(10)."""
        return Bezier(self.a_for(stance), self.theta0, self.theta_end)

    def phis(self) -> dict[str, Bezier]:
        return {"L": self.phi("L"), "R": self.phi("R")}

    def sigma(self, stance: str) -> Bezier:
        """The hip's lateral sway sigma(theta) for a stance leg (one row, m); sigma_R = -sigma_L."""
        return Bezier((self.sway if stance == "L" else -self.sway)[None, :], self.theta0, self.theta_end)

    def sigmas(self) -> dict[str, Bezier]:
        return {"L": self.sigma("L"), "R": self.sigma("R")}

    @property
    def has_sway(self) -> bool:
        return bool(np.any(self.sway != 0.0))

    @property
    def y_std(self) -> float:
        """y_std := phi_5(theta^*) of Theorem 2 (left stance): the landing foot's lateral offset from the hip."""
        return float(self.phi("L")(self.theta_end)[MIRROR_ROW])

    @property
    def y_land(self) -> float:
        """The landing foot's lateral position from the line, sigma(theta*) + phi_5(theta*) (left stance,
        m): on the periodic gait the left stance foot is at y_st = -y_land.  y_std when sigma = 0."""
        return self.y_std + float(self.sway[-1])

    # ------------------------------------------------------------------ files
    def to_dict(self) -> dict:
        return {
            "name": self.name,
            "order": self.order,
            "theta0": float(self.theta0),
            "theta_end": float(self.theta_end),
            "coefficients": {k: [float(x) for x in self.a[i]] for i, k in enumerate(ROW_KEYS)},
            "robot": self.robot,
            "model_hash": self.model_hash,
            "margins": {k: float(v) for k, v in self.margins.items()},
            "notes": self.notes,
        } | ({"sway": [float(x) for x in self.sway], "support": self.support}
             if self.has_sway or self.support != "held" else {}) | (
            {"speed": float(self.speed)} if self.speed is not None else {}) | (
            {"curvature": float(self.curvature)} if self.curvature is not None else {}) | (
            {"coefficients_right": {k: [float(x) for x in self.a_right[i]] for i, k in enumerate(ROW_KEYS)}}
            if self.a_right is not None else {})

    def save(self, path: str | Path) -> None:
        header = ("# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.\n"
                  "# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);\n"
                  "# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.\n")
        atomic_write_yaml(path, self.to_dict(), header=header)

    @classmethod
    def from_dict(cls, data: dict, source: str | None = None) -> Gait:
        from contourwalk.config.schema import GaitFile, validate

        f = validate(GaitFile, data, source)
        rows = [getattr(f.coefficients, k) for k in ROW_KEYS]
        name, theta0, theta_end, robot, model_hash, margins, notes = (f.name, f.theta0, f.theta_end, f.robot,
                                                                      f.model_hash, f.margins, f.notes)
        sway, support, speed = f.sway, f.support, f.speed
        right = None if f.coefficients_right is None else np.array([getattr(f.coefficients_right, k) for k in ROW_KEYS])
        return cls(np.array(rows), theta0, theta_end, name=name, robot=robot, model_hash=model_hash,
                   margins=margins, notes=notes, sway=sway, support=support, speed=speed, a_right=right,
                   curvature=f.curvature)

    @classmethod
    def load(cls, path: str | Path, expect_hash: str | None = None, data: dict | None = None) -> Gait:
        """Load and validate a gait file; ``expect_hash`` refuses a gait made for another model;
        ``data``: the file's contents when already read."""
        g = cls.from_dict(load_yaml(path) if data is None else data, str(path))
        if expect_hash is not None and g.model_hash and g.model_hash != expect_hash:
            raise ConfigError(str(path), "model_hash",
                              f"gait was made for model {g.model_hash}, this model is {expect_hash} "
                              "(re-run `contourwalk gait optimize` for this robot)")
        return g


def resolve_gait_path(name_or_path: str, base_dir: Path | None = None) -> Path:
    """A gait given by name (a file in controllers/gaits) or by path (relative to base_dir)."""
    p = Path(name_or_path)
    if p.suffix in (".yaml", ".yml"):
        if not p.is_absolute() and base_dir is not None and not p.exists():
            p = base_dir / p
        return p
    return GAIT_DIR / f"{name_or_path}.yaml"


assert PATTERN_NAMES == ("q9", "theta_rh", "theta_ph", "x_h2sw", "y_h2sw", "z_sw", "z_h") == ROW_KEYS


@dataclass
class GaitFamily:
    """Gaits made for several hip speeds, blended by speed (a gait library, as in HZD work on MARLO
    and Cassie): ``at(v)`` interpolates the coefficients, theta_0, theta* and the sway linearly
    between the two members whose speeds bracket v (m/s), and holds the end members outside.
    The controller picks the blend once per step, at the touchdown (a blend is not itself hybrid
    invariant: what that costs at the touchdowns is in docs/ground.md)."""

    members: list[Gait]
    name: str = "family"
    source: str | None = None

    def __post_init__(self) -> None:
        # by speed (m/s), or by curvature (1/m: a family over curvature, docs/contours.md)
        self.key = "curvature" if self.members[0].curvature is not None else "speed"
        self.members = sorted(self.members, key=lambda g: getattr(g, self.key))
        self.values = np.array([getattr(g, self.key) for g in self.members])
        self.speeds = self.values if self.key == "speed" else None

    def at(self, x: float) -> Gait:
        """The blend for speed x (m/s), or for curvature x (1/m) in a family over curvature."""
        g, vals = self.members, self.values
        if len(g) == 1 or x <= vals[0]:
            return g[0]
        if x >= vals[-1]:
            return g[-1]
        j = int(np.searchsorted(vals, x)) - 1
        w = (x - vals[j]) / (vals[j + 1] - vals[j])
        a, b = g[j], g[j + 1]
        mix = lambda u, v: (1.0 - w) * u + w * v
        curved = self.key == "curvature"
        return Gait(mix(a.a, b.a), mix(a.theta0, b.theta0), mix(a.theta_end, b.theta_end),
                    name=f"{self.name}@{x:.3f}", robot=a.robot, model_hash=a.model_hash,
                    sway=mix(a.sway, b.sway), support=a.support, speed=None if curved else float(x),
                    a_right=mix(a.a_for("R"), b.a_for("R")) if curved else None,
                    curvature=float(x) if curved else None)

    @property
    def support(self) -> str:
        return self.members[0].support

    @property
    def model_hash(self) -> str:
        return self.members[0].model_hash

    @classmethod
    def load(cls, path: str | Path, expect_hash: str | None = None, data: dict | None = None) -> GaitFamily:
        """A family file: ``name``, ``members``: a list of gait files (relative to the family file);
        ``data``: the file's contents when already read."""
        from contourwalk.config.schema import GaitFamilyFile, validate

        path = Path(path)
        f = validate(GaitFamilyFile, load_yaml(path) if data is None else data, str(path))
        name, files = f.name or path.stem, f.members
        members = []
        for f in files:
            p = Path(f) if Path(f).is_absolute() else path.parent / f
            if not p.exists():
                raise ConfigError(str(path), "members", f"gait file not found: {p}")
            g = Gait.load(p, expect_hash=expect_hash)
            if g.speed is None and g.curvature is None:
                raise ConfigError(str(p), "speed", "a member of a gait family must say the speed (or the curvature) "
                                                   "it was made for")
            members.append(g)
        orders = {g.order for g in members}
        if len(orders) != 1:
            raise ConfigError(str(path), "members", f"members must have one Bezier order, got {sorted(orders)}")
        if len({(g.curvature is None) for g in members}) != 1:
            raise ConfigError(str(path), "members", "members must all say a speed, or all a curvature")
        if len({(g.speed, g.curvature) for g in members}) != len(members):
            raise ConfigError(str(path), "members", "two members were made for the same speed or curvature")
        return cls(members, name=name, source=str(path))


def load_gait_or_family(path: str | Path, expect_hash: str | None = None) -> Gait | GaitFamily:
    """A gait file, or a gait family file (one with a ``members`` key)."""
    data = load_yaml(path)
    if isinstance(data, dict) and "members" in data:
        return GaitFamily.load(path, expect_hash=expect_hash, data=data)
    return Gait.load(path, expect_hash=expect_hash, data=data)
