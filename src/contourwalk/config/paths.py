"""Where the shipped scenario and gait files are, and finding a scenario by name (no MuJoCo import here)."""

from __future__ import annotations

from pathlib import Path

from contourwalk.config.errors import ConfigError

SCENARIO_DIR = Path(__file__).resolve().parents[1] / "scenarios"
if not SCENARIO_DIR.exists():  # editable install / source checkout: scenarios/ at the repository top
    SCENARIO_DIR = Path(__file__).resolve().parents[3] / "scenarios"
# controllers/gaits: installed as contourwalk.controllers.gaits (pyproject's package-dir), or the source tree's
GAIT_DIR = Path(__file__).resolve().parents[1] / "controllers" / "gaits"
if not GAIT_DIR.exists():  # editable install / source checkout: controllers/ at the repository top
    GAIT_DIR = Path(__file__).resolve().parents[3] / "controllers" / "gaits"


def shipped_scenarios() -> list[str]:
    """Names of the shipped scenarios (scenarios/*.yaml, not the sweep files)."""
    return sorted(p.stem for p in SCENARIO_DIR.glob("*.yaml") if not p.stem.startswith("sweep_"))


def resolve_scenario_path(name_or_path: str | Path) -> Path:
    """A file as given if it exists; else a shipped scenario by name (``compare``) or by its path in the
    repository (``scenarios/compare.yaml``), from any directory."""
    p = Path(name_or_path)
    if p.exists():
        return p
    bare = p.suffix not in (".yaml", ".yml") and len(p.parts) == 1
    if bare and (SCENARIO_DIR / f"{p.name}.yaml").exists():
        return SCENARIO_DIR / f"{p.name}.yaml"
    if p.parent in (Path("."), Path("scenarios")) and (SCENARIO_DIR / p.name).exists():
        return SCENARIO_DIR / p.name
    if bare:
        raise ConfigError(str(p), None, f"no such file, and no shipped scenario of that name (shipped: "
                                        f"{', '.join(shipped_scenarios())})")
    return p
