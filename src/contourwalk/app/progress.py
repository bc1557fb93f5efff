"""Progress on stderr: tqdm bars on a terminal; in a pipe or a CI log one line when done (a bar's
carriage-return updates would be hundreds of lines there)."""

from __future__ import annotations

import sys
import time


def on_terminal() -> bool:
    """Whether stderr is a terminal: progress bars there; in a pipe or a CI log one line at the end instead
    (a bar's carriage-return updates would be hundreds of lines)."""
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class Progress:
    """The simulation's progress bar (tqdm, on stderr) on a terminal: simulated seconds, steps, wall time;
    elsewhere one line when it is done."""

    def __init__(self, enabled: bool = True, desc: str = "  sim"):
        self.enabled, self.desc = enabled, desc
        self.bar = None
        self.terminal = on_terminal()
        self.t0 = None

    def __call__(self, t, total, steps, done=False):
        if not self.enabled:
            return
        if not self.terminal:
            import time

            self.t0 = self.t0 if self.t0 is not None else time.perf_counter()
            if done:
                print(f"{self.desc}: {min(t, total):.2f}/{total:.2f} s simulated, steps {steps}, "
                      f"{time.perf_counter() - self.t0:.1f} s wall", file=sys.stderr, flush=True)
            return
        if self.bar is None:
            from tqdm import tqdm

            self.bar = tqdm(total=round(total, 3), desc=self.desc, unit="s", file=sys.stderr, leave=True,
                            bar_format="{desc} |{bar:30}| {n:.2f}/{total:.2f} s simulated, {postfix} "
                                       "[{elapsed}<{remaining}]", mininterval=0.2)
        self.bar.n = round(min(t, total), 3)
        self.bar.set_postfix_str(f"steps {steps}", refresh=False)
        self.bar.refresh() if done else self.bar.update(0)
        if done:
            self.bar.close()
            self.bar = None


class LineProgress:
    """In place of a tqdm bar off a terminal: ``update(n)``, ``close()``; one line at the close."""

    def __init__(self, total: int, desc: str, unit: str):
        import time

        self.total, self.desc, self.unit, self.n, self.t0 = total, desc, unit, 0, time.perf_counter()

    def update(self, n: int = 1) -> None:
        self.n += n

    def close(self) -> None:
        import time

        print(f"{self.desc}: {self.n}/{self.total} {self.unit}s, {time.perf_counter() - self.t0:.1f} s",
              file=sys.stderr, flush=True)


def video_progress_bar(frames: int):
    """The video's progress bar (tqdm, on stderr) over ``frames`` frames (render.render_video's progress); off
    a terminal one line at the end."""
    if not on_terminal():
        return LineProgress(frames, "  video", "frame")
    from tqdm import tqdm

    return tqdm(total=frames, desc="  video", unit="frame", file=sys.stderr, mininterval=0.3)


def status(msg: str, enabled: bool = True) -> None:
    """A progress line on stderr (figures, video)."""
    if enabled:
        print(f"  {msg}", file=sys.stderr, flush=True)


class SweepProgress:
    """The sweep's progress bar (tqdm, on stderr) on a terminal: runs done, successes, failures, rate and ETA;
    elsewhere one line at the end."""

    def __init__(self, total: int, enabled: bool = True):
        self.total, self.enabled = total, enabled
        self.bar = None
        self.t0 = time.perf_counter()
        self.line = enabled and not on_terminal()
        if enabled and not self.line:
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc="  sweep", unit="run", file=sys.stderr, mininterval=0.25)

    def __call__(self, done: int, ok: int, final: bool = False) -> None:
        if self.line and final:
            print(f"  sweep: {done}/{self.total} runs, ok {ok}, failed {done - ok}, "
                  f"{time.perf_counter() - self.t0:.1f} s", file=sys.stderr, flush=True)
        if self.bar is None:
            return
        self.bar.n = done
        self.bar.set_postfix_str(f"ok {ok}, failed {done - ok}", refresh=False)
        self.bar.refresh()
        if final:
            self.bar.close()
            self.bar = None
