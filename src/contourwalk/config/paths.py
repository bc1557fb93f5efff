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


def shipped_sweeps() -> dict[str, Path]:
    """The shipped sweep files (scenarios/sweep_*.yaml) by the ``name:`` they give their runs (``push``)."""
    import re

    out = {}
    for p in sorted(SCENARIO_DIR.glob("sweep_*.yaml")):
        m = re.search(r"^name:\s*['\"]?([\w.-]+)", p.read_text(encoding="utf-8"), re.MULTILINE)
        out[m.group(1) if m else p.stem] = p
    return out


def resolve_sweep_path(name_or_path: str | Path) -> Path:
    """A file as given if it exists; else a shipped sweep by its ``name:`` (``push``), or by its file name or
    path in the repository (``sweep_push``, ``scenarios/sweep_push.yaml``), from any directory."""
    p = Path(name_or_path)
    if p.exists():
        return p
    sweeps = shipped_sweeps()
    if str(name_or_path) in sweeps:
        return sweeps[str(name_or_path)]
    bare = p.suffix not in (".yaml", ".yml") and len(p.parts) == 1
    if bare and not (SCENARIO_DIR / f"{p.name}.yaml").exists():
        shipped = ", ".join(f"{k} ({v.name})" for k, v in sweeps.items())
        raise ConfigError(str(p), None, f"no such file, and no shipped sweep of that name (shipped: {shipped})")
    return resolve_scenario_path(p)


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
