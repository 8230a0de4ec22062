"""The beams that look through an opened door: through its cleared cells and, cleared at once, its whole span."""

from __future__ import annotations

import numpy as np
import pytest

from pico.mapping.grid import OccupancyGrid
from pico.mapping.opened import OpenedCells
from pico.types import Pose2D
from tests.mapping.test_grid import centres, room_grid

# From the room's left half, beams ending past the middle wall (the door): through its middle, which
# stays a wall (no ray with a return crossed it: those beams ran out of range), through its upper
# end, cleared, and one behind PICO that meets no door.
HERE = Pose2D(-0.6, 0.0, 0.0)
BEAMS = np.array([[1.6, 0.0], [1.6, 1.0], [-0.5, 0.3]])


def _door_with_its_ends_cleared() -> tuple[OccupancyGrid, np.ndarray, np.ndarray]:
    """The room's grid with the middle wall's cells beyond 0.3 m of its centre back to unseen, as
    ``door_cleared_at_once`` leaves a door whose middle only out-of-range beams looked through."""
    grid = room_grid()
    x, y = centres(grid, grid.occupied()).T
    door = (np.abs(x) < 0.06) & (np.abs(y) < 0.75)
    ends = door & (np.abs(y) > 0.3)
    grid.forget(x[ends], y[ends])
    ix, iy = grid.cells(np.array([0.0]), np.array([0.0]))
    assert grid.occupied()[iy, ix].all()  # the middle still a wall
    return grid, x[ends], y[ends]


@pytest.mark.parametrize("whole_door", [False, True])
def test_the_beams_through_a_cleared_door_are_those_through_its_cells_or_its_whole_span(
    whole_door: bool,
) -> None:
    grid, x, y = _door_with_its_ends_cleared()
    opened = OpenedCells(whole_door)
    opened.add(x, y)
    through = opened.beams_through(grid, BEAMS, HERE)
    # The middle's beam sees the ground behind the door as much as the upper one: on degraded gen:33
    # such beams, counted, turned the heading 2 degrees (docs/mapping.md, "doorhead25").
    assert through.tolist() == [whole_door, True, False]


def test_cleared_cells_that_lie_on_no_door_like_strip_span_nothing() -> None:
    grid, x, y = _door_with_its_ends_cleared()
    opened = OpenedCells(whole_door=True)
    # One more cell cleared on the room's top wall, 1.5 m off the door's line: no strip, no span.
    walls = centres(grid, grid.occupied())
    top = walls[np.argmax(walls[:, 1] - np.abs(walls[:, 0] - 1.0))]
    grid.forget(top[:1], top[1:])
    opened.add(np.append(x, top[0]), np.append(y, top[1]))
    assert opened.beams_through(grid, BEAMS, HERE).tolist() == [False, True, False]
