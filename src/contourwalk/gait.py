"""The walking pattern (Sec. III.2): h_c(q) - phi(theta) = 0 with phi a Bezier polynomial (eq. 9).

A gait file (YAML) holds the order M, theta_0 and theta^* (m), the coefficients a_k of the left
stance for each of the seven rows of h_c (eq. 8), the robot parameters and model hash it was
made for, and the constraint margins it achieved.  phi_1 = phi_2 = phi_3 = 0 (trunk joint, hip
roll, trunk pitch); phi_5 is mirrored between the stances (eq. 10: phi_5R = -phi_5L).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .bezier import Bezier
from .errors import ConfigError
from .outputs import PATTERN_NAMES
from .yamlio import atomic_write_yaml, load_yaml


def _gait_dir() -> Path:
    """controllers/gaits: the installed subpackage contourwalk.controllers.gaits, or the source tree's."""
    try:
        from .controllers import gaits
    except ImportError:  # the source tree on sys.path without the package mapping of pyproject.toml
        return Path(__file__).resolve().parents[2] / "controllers" / "gaits"
    return Path(gaits.__file__).resolve().parent


GAIT_DIR = _gait_dir()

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

    @property
    def order(self) -> int:
        return self.a.shape[1] - 1

    @property
    def step_length(self) -> float:
        """Distance between consecutive stance feet along X (m): theta^* - theta_0 on the gait."""
        return self.theta_end - self.theta0

    def a_for(self, stance: str) -> np.ndarray:
        a = self.a.copy()
        if stance == "R":
            a[MIRROR_ROW] *= -1.0
        return a

    def phi(self, stance: str) -> Bezier:
        """phi(theta) for a stance leg ('L' or 'R'), eq. (9)-(10)."""
        return Bezier(self.a_for(stance), self.theta0, self.theta_end)

    def phis(self) -> dict[str, Bezier]:
        return {"L": self.phi("L"), "R": self.phi("R")}

    @property
    def y_std(self) -> float:
        """y_std := phi_5(theta^*) of Theorem 2 (left stance): the landing foot's lateral offset."""
        return float(self.phi("L")(self.theta_end)[MIRROR_ROW])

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
        }

    def save(self, path: str | Path) -> None:
        header = ("# contourwalk gait: Bezier walking pattern phi(theta) of eq. (9), left stance.\n"
                  "# rows of h_c (eq. 8): q9, theta_rh, theta_ph (rad), x_h2sw, y_h2sw, z_sw, z_h (m);\n"
                  "# theta0, theta_end (m): phase theta = x_h - x_st at the start / planned end of a step.\n")
        atomic_write_yaml(path, self.to_dict(), header=header)

    @classmethod
    def from_dict(cls, data: dict, source: str | None = None) -> Gait:
        from .schema import GaitFile, validate

        f = validate(GaitFile, data, source)
        rows = [getattr(f.coefficients, k) for k in ROW_KEYS]
        name, theta0, theta_end, robot, model_hash, margins, notes = (f.name, f.theta0, f.theta_end, f.robot,
                                                                      f.model_hash, f.margins, f.notes)
        return cls(np.array(rows), theta0, theta_end, name=name, robot=robot, model_hash=model_hash,
                   margins=margins, notes=notes)

    @classmethod
    def load(cls, path: str | Path, expect_hash: str | None = None) -> Gait:
        """Load and validate a gait file; ``expect_hash`` refuses a gait made for another model."""
        data = load_yaml(path)
        g = cls.from_dict(data, str(path))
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
