"""Out of the maze: seeing it, and running out clear of it.

The seed's finish skill recognises that the finish line has been crossed.
Outside, most beams see nothing near: ``open_fraction`` of the view (beams
with no return within ``open_range``) stays high for a while. Then PICO runs
out away from the maze, because a maze's outline (a rotated one's box, the
EMC legacy maze's exit corridor) can reach metres past where its walls end:
it keeps one heading while the way ahead is clear and takes the most open
way again when it is not.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pico.skills.clearance import free_travel, freest_direction
from pico.skills.view import CorridorView
from pico.tasks.motion import DriveParams, capped
from pico.types import Odometry, Twist

# Ways PICO may run out: within its laser's view (+-114 degrees), every 15 degrees.
_DIRECTIONS = np.radians(np.arange(-105.0, 106.0, 15.0))


@dataclass(frozen=True, slots=True)
class FinishParams:
    open_fraction: float  # share of beams seeing open space that means PICO is out
    hold: float  # s it must last
    run_out: float  # m PICO drives on once out
    clear: float  # m of free way ahead PICO keeps its heading for
    confirm_void: float  # share of beams seeing nothing at all that confirms PICO is out


class ExitWatch:
    """True once the view has been open all around for ``hold`` seconds.

    Open means no return within ``open_range`` (a few metres): outside, the
    hall beyond a real maze may still be in the laser's range. A room inside
    the maze bigger than that looks the same, which the run-out's end shows
    (``is_out``); from then on the watch is ``strict`` and wants the view
    empty as far as the laser reaches, too, and (given a map) no mapped wall
    round PICO beyond its reach.
    """

    def __init__(self, p: FinishParams) -> None:
        self._p = p
        self._since: float | None = None
        self.strict = False

    def update(self, now: float, view: CorridorView, in_room: Callable[[], bool] | None = None) -> bool:
        """Whether PICO is out, on this view. ``in_room``, asked only once strict and the view passes:
        the map holds PICO in a room all the same (its void beams run into walls mapped beyond the
        laser's reach: micromouse ``empty``, a 16 m arena, read out in its middle and the run ended)."""
        if view.open_fraction < self._p.open_fraction or (
            self.strict and (not is_out(view, self._p) or (in_room is not None and in_room()))
        ):
            self._since = None
            return False
        if self._since is None:
            self._since = now
        return now - self._since >= self._p.hold


def is_out(view: CorridorView, p: FinishParams) -> bool:
    """Whether enough of the view is empty as far as the laser reaches: outside the maze, not in a room."""
    return view.void_fraction >= p.confirm_void


@dataclass(slots=True)
class RunOut:
    """The run-out in progress: the heading kept (odometry frame) and the distance covered."""

    heading: float
    travelled: float
    last: tuple[float, float]

    @classmethod
    def begin(cls, view: CorridorView, odom: Odometry, p: FinishParams, d: DriveParams) -> RunOut:
        return cls(odom.a + freest_way(view, p, d), 0.0, (odom.x, odom.y))

    def step(self, view: CorridorView, odom: Odometry, p: FinishParams, d: DriveParams) -> Twist | None:
        """The command for one tick; None once run out (or boxed in)."""
        here = (odom.x, odom.y)
        self.travelled += math.dist(self.last, here)
        self.last = here
        if self.travelled >= p.run_out:
            return None
        way = self.heading - odom.a
        grown_l, grown_w = d.half_length + d.safety_margin, d.half_width + d.safety_margin
        if (
            free_travel(view.x, view.y, math.cos(way), math.sin(way), half_length=grown_l, half_width=grown_w)
            < p.clear
        ):
            way = freest_way(view, p, d)
            self.heading = odom.a + way
        vx, vy = capped(view, d.max_speed * math.cos(way), d.max_speed * math.sin(way), d)
        if math.hypot(vx, vy) < d.approach_speed:
            return None  # boxed in: nothing more to gain, stop where it is clear
        return Twist(vx, vy, 0.0)


def freest_way(view: CorridorView, p: FinishParams, d: DriveParams) -> float:
    """The most open way within PICO's view (rad, robot frame)."""
    return freest_direction(
        view.x,
        view.y,
        _DIRECTIONS,
        half_length=d.half_length + d.safety_margin,
        half_width=d.half_width + d.safety_margin,
        enough=p.clear,
    )
