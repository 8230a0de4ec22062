"""The schedule's gate: travel, turning (either way) and time since the last event make the next due."""

from __future__ import annotations

from pico.mapping.schedule import MotionGate, SinceLast


def test_the_next_is_due_after_enough_path_or_turning_either_way_or_time_and_a_mark_starts_afresh() -> None:
    since = SinceLast(MotionGate(travel=0.05, turn=0.1, period=0.5))
    assert since.due(0.0)  # none yet: the first is due
    since.mark(0.0)
    for _ in range(4):
        since.move(0.01, 0.0)  # 4 cm: short of 5
    assert not since.due(0.1)
    since.move(0.01, 0.0)
    assert since.due(0.1)  # the path, not the place: 5 cm
    since.mark(0.1)
    since.move(0.0, 0.06)
    since.move(0.0, -0.06)  # a wiggle back: no net turn, but 0.12 rad turned
    assert since.due(0.25)
    since.mark(0.25)
    since.move(0.001, 0.001)
    assert not since.due(0.74) and since.due(0.75)  # standing: the clock alone
