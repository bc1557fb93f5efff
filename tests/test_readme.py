"""What the README tells a user to write works: the example scenario runs, each s_d example is valid,
the outputs' table has the schema's keys in the log's column order."""

from __future__ import annotations

import re
from pathlib import Path

import yaml

import contourwalk as cw

README = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")


def section(title):
    return README.split(f"## {title}\n", 1)[1].split("\n## ", 1)[0]


def test_the_example_scenario_runs(tmp_path):
    text = re.search(r"```yaml\n(.*?)```", section("Write your own scenario"), re.DOTALL).group(1)
    path = tmp_path / "my_walk.yaml"
    path.write_text(text)
    res = cw.run(path, duration=0.5)
    assert res.summary["scenario"] == "my_walk" and res.summary["stop_reason"] == "completed"
    assert abs(res.log["y"][0, 1] - 0.01) < 1e-9  # initial.errors.contour
    assert res.log["s_d"][0, 1] == 0.5  # s_d: constant 0.5 m/s


def test_every_s_d_example_is_valid():
    examples = re.findall(r"`s_d: (\{.*?\})`", section("Write your own scenario"))
    assert len(examples) == 4
    for ex in examples:
        sd = yaml.safe_load(ex)
        scn = cw.load({"name": "x", "duration": 15.0, "s_d": sd})
        assert scn.s_d.params()["type"] == sd["type"]


def test_the_outputs_table_is_the_logs_column_order():
    rows = re.findall(r"^\| (\d+(?:, \d+)?) \| .*? \| (\S+) \| (.*?) \|$", section("Write your own scenario"), re.MULTILINE)
    keys = []
    for cols, _unit, key in rows:
        keys += re.findall(r"`(\w+)`", key)
    assert tuple(keys) == cw.ERROR_KEYS
    assert "`trunk`, `hip_roll_L`, `hip_pitch_L`, `knee_L`, `ankle_pitch_L`, `ankle_roll_L`" in README
    assert cw.HINGES[:6] == ("trunk", "hip_roll_L", "hip_pitch_L", "knee_L", "ankle_pitch_L", "ankle_roll_L")


def test_the_readme_links_the_key_reference():
    assert "[`docs/scenario.md`](docs/scenario.md)" in section("Write your own scenario")
    assert (Path(__file__).resolve().parents[1] / "docs" / "scenario.md").exists()


def test_the_layout_table_names_every_module():
    layout = README.split("## Layout\n", 1)[1].split("\n## ", 1)[0]
    src = Path(__file__).resolve().parents[1] / "src" / "contourwalk"
    missing = [p.stem for p in sorted(src.glob("*.py")) if p.stem != "__init__" and f"`{p.stem}`" not in layout]
    assert missing == [], f"README.md, Layout: add {missing}"
