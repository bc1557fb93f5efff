"""A sweep's results.csv: a row per finished run, appended and flushed (to the disk) the moment the run
finishes, so that a sweep stopped at any moment (Ctrl-C, ``kill -9``, a power cut) keeps every finished
run; rewritten sorted by index, atomically, when the sweep ends.  ``contourwalk sweep --resume`` reads
the rows back (:func:`resume_rows`) and runs only the points that have none.
"""

from __future__ import annotations

import csv
import io
import json
import math
import os
from pathlib import Path

from contourwalk.config.atomic import atomic_write
from contourwalk.config.errors import ConfigError

ROW_FIELDS = ("success", "stop_reason", "sim_time", "steps", "contour_error_final", "position_error_final",
              "contour_error_max_window", "position_error_max_window", "feet_gap_min", "wall_time", "cpu_time",
              "message")
ADDED_FIELDS = ("feet_gap_min",)  # columns that a results.csv of an older version lacks: --resume reads it still
TEXT_FIELDS = ("stop_reason", "message")
RERUN = ("interrupted", "worker_error")  # rows of runs that did not finish: not kept, run again by --resume


def columns(parameters) -> list[str]:
    """results.csv's columns: the run's index, the parameters' key paths, then ROW_FIELDS."""
    return ["index", *parameters, *ROW_FIELDS]


def csv_value(v):
    """A value as results.csv writes it: floats exactly (repr), lists and mappings as JSON, None empty."""
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v) if math.isfinite(v) else ""
    if isinstance(v, (list, dict)):
        return json.dumps(v)
    return v


def _line(cols: list[str], row: dict) -> str:
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerow([csv_value(row.get(c)) for c in cols])
    return buf.getvalue()


def write_results(path: Path, cols: list[str], rows: list[dict]) -> None:
    """The whole file, rows sorted by index, written atomically."""
    atomic_write(path, _line(cols, dict(zip(cols, cols))) +
                 "".join(_line(cols, r) for r in sorted(rows, key=lambda r: r["index"])))


class ResultsFile:
    """results.csv while the sweep runs: starts with the header and the rows kept (a resumed sweep's), then
    :meth:`append` adds each finished run's row, flushed and synced to the disk at once."""

    def __init__(self, path: Path, cols: list[str], kept: list[dict]):
        self.path, self.cols = Path(path), cols
        write_results(self.path, cols, kept)  # (a torn last line of a killed sweep is gone)
        self._f = open(self.path, "a", encoding="utf-8", newline="")  # noqa: SIM115 - open while the sweep runs

    def append(self, row: dict) -> None:
        self._f.write(_line(self.cols, row))  # one write of one whole line
        self._f.flush()
        os.fsync(self._f.fileno())

    def close(self) -> None:
        if not self._f.closed:
            self._f.close()


def read_results(path: str | Path) -> list[dict]:
    """results.csv back as dicts of strings."""
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def _parsed(name: str, text: str):
    if name in TEXT_FIELDS:
        return text
    if text == "":
        return None
    if name == "success":
        if text not in ("True", "False"):
            raise ValueError(text)
        return text == "True"
    return int(text) if name == "steps" else float(text)


def resume_rows(path: Path, parameters, points: list[dict]) -> list[dict]:
    """The finished runs' rows of an earlier results.csv of this sweep (none if there is no file), typed as
    the runs gave them; rows of runs that did not finish (interrupted, a worker lost) and a torn last line
    are left out, to be run again.  ConfigError if the file is another sweep's."""
    path = Path(path)
    if not path.exists():
        return []
    cols = columns(parameters)
    text = path.read_text(encoding="utf-8")
    if not text.endswith("\n"):  # a line torn by a kill in the middle of its write: that run is run again
        text = text[:text.rfind("\n") + 1]
    try:
        header, *lines = list(csv.reader(io.StringIO(text))) or [[]]
    except csv.Error as exc:
        raise ConfigError(str(path), None, f"--resume: not a CSV file ({exc})") from None
    if header != cols and header == [c for c in cols if c not in ADDED_FIELDS]:  # an older version's file
        lines = [dict(zip(header, cells)) if len(cells) == len(header) else cells for cells in lines]
        lines = [[c.get(k, "") for k in cols] if isinstance(c, dict) else c for c in lines]
        header = cols
    if header != cols:
        raise ConfigError(str(path), None, f"--resume: expected the columns of this sweep ({', '.join(cols)}), "
                                           f"got {', '.join(header) or 'none'}: another sweep's results")
    kept: dict[int, dict] = {}
    for n, cells in enumerate(lines):
        if len(cells) != len(cols):
            raise ConfigError(str(path), f"line {n + 2}", f"--resume: expected {len(cols)} columns, got {len(cells)}")
        cell = dict(zip(cols, cells))
        try:
            i = int(cell["index"])
            point = points[i]
            row = {"index": i, **point, **{k: _parsed(k, cell[k]) for k in ROW_FIELDS}}
        except (ValueError, IndexError):
            raise ConfigError(str(path), f"line {n + 2}", "--resume: not a row of this sweep (index or values "
                                                          "unreadable, or the index beyond its points)") from None
        differ = [p for p in parameters if cell[p] != str(csv_value(point[p]))]
        if differ:
            raise ConfigError(str(path), f"line {n + 2}", f"--resume: point {i} has {differ[0]} = {cell[differ[0]]}"
                                                          f", this sweep's is {csv_value(point[differ[0]])}: "
                                                          "another sweep's results")
        if row["stop_reason"] not in RERUN:
            kept[i] = row
    return [kept[i] for i in sorted(kept)]
