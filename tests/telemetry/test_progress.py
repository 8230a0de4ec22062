"""Progress: a bar redrawn in place on a terminal, plain lines elsewhere."""

from __future__ import annotations

import io

import pytest

from pico.progress import Progress, ticker


class Clock:
    def __init__(self) -> None:
        self.now = 0.0

    def __call__(self) -> float:
        return self.now


def test_plain_lines_one_per_tenth_and_one_at_the_end() -> None:
    out = io.StringIO()
    progress = Progress(20, "bench", out, clock=Clock())
    for _ in range(20):
        progress.update(1, detail="world-a")
    progress.close()
    lines = out.getvalue().splitlines()
    assert "\r" not in out.getvalue()
    assert len(lines) == 10  # 10%, 20%, ..., 90% while running, then the final line
    assert lines[0].startswith("bench: 2/20 ( 10%)")
    assert lines[-1].startswith("bench: 20/20 (100%)")
    assert all("world-a" in line for line in lines)


def test_one_big_step_writes_one_line() -> None:
    out = io.StringIO()
    progress = Progress(10, "run", out, clock=Clock())
    progress.update(7)  # crosses 10%, 20%, ..., 70% at once
    assert len(out.getvalue().splitlines()) == 1
    assert "7/10" in out.getvalue()
    progress.update(1)  # 80%: the next tenth after 70%
    assert len(out.getvalue().splitlines()) == 2


def test_terminal_bar_is_redrawn_in_place_and_throttled() -> None:
    out = io.StringIO()
    clock = Clock()
    progress = Progress(100, "sim", out, clock=clock, tty=True, redraw_interval=0.5)
    progress.update(1)
    first = out.getvalue()
    assert first.startswith("\rsim [") and "\n" not in first
    progress.update(1)  # no time has passed: not redrawn
    assert out.getvalue() == first
    clock.now = 1.0
    progress.update(48, detail="attempt 1")
    assert out.getvalue().count("\r") == 2
    assert "50/100 ( 50%)" in out.getvalue() and "attempt 1" in out.getvalue()
    assert "s left" in out.getvalue()
    progress.close()
    assert out.getvalue().endswith("\n")
    assert out.getvalue().count("\n") == 1


def test_done_never_exceeds_the_total_and_close_is_idempotent() -> None:
    out = io.StringIO()
    with Progress(3, "x", out, clock=Clock()) as progress:
        progress.update(5)
        assert progress.done == 3 and progress.fraction == 1.0
    progress.close()
    progress.update(1)
    assert out.getvalue().splitlines() == ["x: 3/3 (100%) 0.0 s"]


@pytest.mark.parametrize("total", [0, -1, float("nan"), float("inf")])
def test_a_total_must_be_a_positive_number(total: float) -> None:
    with pytest.raises(ValueError, match="positive"):
        Progress(total, "x", io.StringIO())


def test_ticker_counts_loop_time_between_calls() -> None:
    out = io.StringIO()
    progress = Progress(10.0, "sim", out, clock=Clock())
    step = ticker(progress)
    for now in (100.0, 100.5, 103.0, 104.0):
        step(now)
    assert progress.done == 4.0
