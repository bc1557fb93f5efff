"""``python -m contourwalk.app.push_boundary RESULTS.csv [DURATION_S]``: a push sweep's boundary table
(contourwalk.analysis.push_boundary) on stdout, success_<direction>.png beside results.csv."""

from __future__ import annotations

import os
import sys
from pathlib import Path

from contourwalk.analysis.push_boundary import figures, read, table


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if not args or not Path(args[0]).is_file():
        print("usage: python -m contourwalk.app.push_boundary RESULTS.csv [PUSH_DURATION_S]", file=sys.stderr)
        return 2
    rows = read(args[0])
    duration = float(args[1]) if len(args) > 1 else 0.1
    _say("\n".join(table(rows, duration)))
    for p in figures(rows, Path(args[0]).parent, duration):  # written whether or not stdout is still read
        _say(f"wrote {p}")
    return 0


def _say(text: str) -> None:
    """print, but a stdout closed early (``| head``) is not an error: the rest goes to /dev/null."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())


if __name__ == "__main__":
    raise SystemExit(main())
