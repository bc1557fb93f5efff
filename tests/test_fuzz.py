"""A seeded fuzz test: mutated scenario files either run (a summary.json, any stop_reason) or give
the one-line error of a bad file (status 2, no traceback); never an internal error."""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import yaml
from scenario_files import scenario, write

from contourwalk.app import cli

N_CASES = 200
STOP_REASONS = {"completed", "fell", "diverged", "mujoco_warning", "singular_decoupling", "controller_error",
                "error"}
ODD_VALUES = [None, True, "x", "", -1, 0, 1e9, -1e-9, 0.5, 3, [], [1, 2], {}, {"a": 1}, float("nan"),
              float("inf"), 1e-300, "841", [0.0] * 11]


def _paths(node, prefix=()):
    """Every key path of a nested mapping (lists: their indices too)."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield prefix + (k,)
            yield from _paths(v, prefix + (k,))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield prefix + (i,)
            yield from _paths(v, prefix + (i,))


def _get_parent(data, path):
    node = data
    for p in path[:-1]:
        node = node[p]
    return node


def mutate(data: dict, rng: np.random.Generator) -> dict:
    data = copy.deepcopy(data)
    for _ in range(1 if rng.random() < 0.7 else 2):
        paths = list(_paths(data))
        if not paths:
            break
        path = paths[int(rng.integers(len(paths)))]
        parent = _get_parent(data, path)
        key = path[-1]
        op = int(rng.choice([0, 1, 2, 3, 4, 4, 4, 5]))
        if op == 0 and isinstance(parent, dict):  # delete a key
            del parent[key]
        elif op == 1:  # an odd value
            parent[key] = copy.deepcopy(ODD_VALUES[int(rng.integers(len(ODD_VALUES)))])
        elif op == 2 and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = parent[key] * float(rng.choice([-1.0, 0.0, 0.5, 2.0, 1e3, 1e-3]))  # scale a number
        elif op == 3 and isinstance(parent, dict):  # an unknown key beside it
            parent[f"extra_{int(rng.integers(100))}"] = 1
        elif op == 4 and isinstance(parent[key], (int, float)) and not isinstance(parent[key], bool):
            parent[key] = float(parent[key]) + float(rng.normal(0.0, 0.1))  # a small change: often valid
        else:  # a mapping or list turned into a number, a number into a string
            parent[key] = "oops" if isinstance(parent[key], (int, float)) else 7
    return data


def _as_text(data: dict, rng: np.random.Generator) -> str:
    text = yaml.safe_dump(data, sort_keys=False)
    r = rng.random()
    if r < 0.08:  # a truncated file
        text = text[: int(rng.integers(1, len(text)))]
    elif r < 0.12:  # a stray character
        i = int(rng.integers(len(text)))
        text = text[:i] + str(rng.choice(["[", "{", ":", "\t", "'", "&", "*"])) + text[i:]
    return text


def test_mutated_scenarios_run_or_fail_cleanly(tmp_path, capsys):
    rng = np.random.default_rng(20241213)
    base = scenario(**{"disturbances.noise.q": 0.0001,
                       "disturbances.push": [{"magnitude": 60.0, "direction_deg": 90.0, "start": 0.01,
                                              "duration": 0.02}]})
    outcomes = {"ran": 0, "config_error": 0}
    for case in range(N_CASES):
        path = write(tmp_path / f"case{case:03d}.yaml", _as_text(mutate(base, rng), rng))
        out = tmp_path / f"out{case:03d}"
        rc = cli.main(["run", "--config", str(path), "--out", str(out), "--no-video", "--no-figures",
                       "--duration", "0.03", "--quiet"])
        cap = capsys.readouterr()
        where = f"case {case}: {path.read_text()!r}\nstdout {cap.out!r}\nstderr {cap.err!r}"
        assert "Traceback" not in cap.err and "internal error" not in cap.err, where
        if rc == 2:
            lines = cap.err.strip().splitlines()
            assert len(lines) == 1 and lines[0].startswith("contourwalk: "), where
            assert str(path) in lines[0] or "handmade.yaml" in lines[0] or "--duration" in lines[0], where
            assert not (out / "summary.json").exists(), where
            outcomes["config_error"] += 1
        else:
            assert rc in (0, 1), where
            summary = json.loads((out / "summary.json").read_text())
            assert summary["stop_reason"] in STOP_REASONS, where
            assert rc == (0 if summary["stop_reason"] == "completed" else 1), where
            assert math.isfinite(summary["sim_time"]), where
            assert np.load(out / "log.npz")["time"].shape[0] > 0 or summary["sim_time"] == 0, where
            outcomes["ran"] += 1
        assert not list(out.glob(".*.tmp")) if out.exists() else True, where
    print(outcomes)
    # the fuzzing reaches both sides
    assert outcomes["ran"] >= 10 and outcomes["config_error"] >= 30, outcomes
