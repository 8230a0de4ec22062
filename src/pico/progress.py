"""Progress of a long job (a simulated run, a bench): a bar on a terminal, plain lines elsewhere.

On a terminal the bar is redrawn in place (carriage return, no newline), at
most ``redraw_interval`` seconds apart so that a fast loop does not spend its
time writing to the screen. Anywhere else (a pipe, a CI log, a file) a bar
would be noise, so one plain line is written each time another
``line_step`` of the job is done, and one at the end.

The clock is wall time and only paces the output; it can be injected so that
tests need not wait.
"""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from typing import TextIO

BAR_WIDTH = 28  # characters of the bar itself; the whole line stays well inside 80 columns


class Progress:
    """``Progress(total, label, stream)``; ``update(n, detail)`` adds ``n`` done; ``close()``.

    ``total`` is in any unit (runs, simulated seconds); ``update`` takes a
    step in the same unit, like tqdm's. Done never exceeds ``total``.
    """

    def __init__(
        self,
        total: float,
        label: str,
        stream: TextIO | None = None,
        *,
        redraw_interval: float = 0.1,
        line_step: float = 0.1,
        clock: Callable[[], float] = time.monotonic,
        tty: bool | None = None,
    ) -> None:
        if not (math.isfinite(total) and total > 0.0):
            raise ValueError(f"progress total must be a positive number, not {total!r}")
        self.total = float(total)
        self.label = label
        self.done = 0.0
        self.stream = sys.stderr if stream is None else stream
        self._tty = _is_tty(self.stream) if tty is None else tty
        self._clock = clock
        self._started = clock()
        self._redraw_interval = redraw_interval
        self._line_step = line_step
        self._last_draw = -math.inf
        self._next_line = line_step
        self._detail = ""
        self._closed = False

    @property
    def fraction(self) -> float:
        return self.done / self.total

    def update(self, n: float = 1.0, detail: str = "") -> None:
        """Count ``n`` more done; ``detail`` (e.g. the current world) is shown beside the bar."""
        if self._closed:
            return
        self.done = min(self.total, self.done + n)
        if detail:
            self._detail = detail
        if self._tty:
            now = self._clock()
            if now - self._last_draw >= self._redraw_interval or self.done >= self.total:
                self._last_draw = now
                self._write("\r" + self._bar_line() + "\x1b[K")
        elif self.fraction + 1e-12 >= self._next_line and self.done < self.total:
            # Several steps may be crossed by one update: write one line, skip to the next step.
            self._next_line = (math.floor(self.fraction / self._line_step + 1e-9) + 1) * self._line_step
            self._write(self._plain_line() + "\n")

    def close(self, detail: str = "") -> None:
        """Finish the output: the final state on its own line (whether or not all was done)."""
        if self._closed:
            return
        self._closed = True
        if detail:
            self._detail = detail
        if self._tty:
            self._write("\r" + self._bar_line() + "\x1b[K\n")
        else:
            self._write(self._plain_line() + "\n")

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _bar_line(self) -> str:
        filled = round(BAR_WIDTH * self.fraction)
        bar = "#" * filled + "-" * (BAR_WIDTH - filled)
        return f"{self.label} [{bar}] {self._counts()} {self._eta()}{self._suffix()}"

    def _plain_line(self) -> str:
        return f"{self.label}: {self._counts()} {self._eta()}{self._suffix()}"

    def _counts(self) -> str:
        return f"{_number(self.done)}/{_number(self.total)} ({100.0 * self.fraction:3.0f}%)"

    def _eta(self) -> str:
        elapsed = self._clock() - self._started
        if self.done >= self.total or self.done <= 0.0:
            return f"{elapsed:.1f} s"
        remaining = elapsed * (self.total - self.done) / self.done
        return f"{elapsed:.1f} s, ~{remaining:.0f} s left"

    def _suffix(self) -> str:
        return f"  {self._detail}" if self._detail else ""

    def _write(self, text: str) -> None:
        self.stream.write(text)
        self.stream.flush()


def _number(x: float) -> str:
    return str(int(x)) if float(x).is_integer() else f"{x:.1f}"


def _is_tty(stream: TextIO) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty()) if isatty is not None else False
    except ValueError:  # a closed stream
        return False


def ticker(progress: Progress) -> Callable[[float], None]:
    """A stage step (``now`` in loop time) that advances ``progress`` by the time since its last call.

    For a simulated run: ``Progress(time_budget, "sim")`` and the stage
    ``("progress", 2.0, ticker(progress))`` show simulated seconds done.
    """
    last: list[float] = []

    def step(now: float) -> None:
        if last:
            progress.update(now - last[0])
            last[0] = now
        else:
            last.append(now)

    return step
