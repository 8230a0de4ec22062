"""The controller the runtime drives: perception and the corridor view per scan, the task manager per tick.

``make_controller(cfg, strategy_name, rng)`` builds it from the run's
configuration; the only randomness is ``rng`` (random mouse's choices).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any, Generic, Protocol, TypeVar

import numpy as np

from pico.config import Config
from pico.controller import Inputs, Outcome
from pico.errors import UserError
from pico.intent import ActuationFeedback, Intent
from pico.mapping.anchor import AxisSighting, HeadingAnchor, axis_scatter, axis_support
from pico.mapping.grid import OccupancyGrid
from pico.mapping.history import OdometryHistory
from pico.mapping.localiser import Localiser, scan_points
from pico.mapping.params import anchor_params, localiser_params
from pico.perception.pipeline import Lines, Percept, Walls, perceive_lines, walls_from_lines
from pico.perception.scan import CleanScan, Rejected, clean_scan
from pico.scan_rejects import RejectLog
from pico.skills.alignment import nearest_right_wall_error
from pico.skills.params import view_params
from pico.skills.view import corridor_view
from pico.strategy import MAP_STRATEGY, Pledge, make_strategy
from pico.strategy.way_out import void_runs
from pico.tasks.explore import Explorer
from pico.tasks.known_way import KnownWay
from pico.tasks.manager import Scene, Sight, TaskManager
from pico.tasks.params import explore_params, known_way_params, manager_params
from pico.tasks.way_watch import WayWatch
from pico.types import FloatArray, LaserScan, Odometry, Pose2D
from pico.way_notes import WayNotes


class Tasks(Protocol):
    """What the brain drives per tick: the 2017 task manager, or the map-based explorer."""

    outcome_done: bool

    def tick(
        self, now: float, sight: Sight | None, odom: Odometry | None, feedback: ActuationFeedback
    ) -> Intent: ...

    def request_nudge(self) -> None: ...

    def request_replan(self, until: float) -> None: ...


T = TypeVar("T", bound=Tasks)


class Brain(Generic[T]):
    """The 2017 design's controller: pure perception per scan, localisation once per scan, the task
    manager per tick.

    The task manager sees odometry through the localiser's map -> odom
    correction (``to_map``), so its legs, junctions and turns, and Pledge's
    counter with them, are measured in the maze's frame. ``grid`` is a map
    loaded from a file (a later attempt); without it the map starts empty.
    ``tasks`` makes what runs per tick from the brain's localiser: the task manager, or the
    map-based explorer (``--strategy tremaux``), which reads the localiser's map.
    """

    def __init__(
        self, cfg: Config, tasks: Callable[[Localiser], T], grid: OccupancyGrid | None = None
    ) -> None:
        self.cfg = cfg
        self._view = view_params(cfg)
        self.localiser = Localiser(
            localiser_params(cfg), cfg.occupancy, cfg.matching, HeadingAnchor(anchor_params(cfg)), grid
        )
        self.tasks = tasks(self.localiser)
        self._history = OdometryHistory(cfg.mapping.odometry_kept)
        self._odom: Odometry | None = None
        self._rejects = RejectLog(cfg.perception.reject_log_every)

    def perceive(self, scan: LaserScan) -> Sight | None:
        """What one scan shows; None for a scan whose header is unusable (as if none had come)."""
        cleaned = clean_scan(
            scan, self.cfg.perception.range_step, past_dropouts=self.cfg.perception.mend_past_dropouts
        )
        if isinstance(cleaned, Rejected):
            self._rejects.rejected(cleaned.reason)
            return None
        self._rejects.accepted()
        lines = perceive_lines(cleaned, self.cfg.perception)  # no space beams: nothing reads them

        def scene() -> Scene:  # made when the tasks first read it: a third of the scans reach no tick
            percept = walls_from_lines(lines, self.cfg.perception)
            return Scene(
                corridor_view(cleaned, heading_error(cleaned, lines.dominant_direction), self._view),
                any(d.robot_in_area for d in percept.doors),
                door_walls(percept),
                void_runs(cleaned.valid, cleaned.angles, cleaned.ranges, self.cfg.strategy.way_out.min_beams),
            )

        return Sight(axes_seen(lines, self.cfg), scan_points(cleaned), scene)

    def localise(self, sight: Sight, odometry: Odometry | None) -> None:
        """Match one scan, once, right after its perception (the runtime calls it per scan, at 30 Hz,
        with the newest odometry: the control stage's 20 Hz would skip every third scan)."""
        if odometry is not None:
            self._history.add(odometry)
        then = self._history.pose_at(sight.points.stamp)
        if then is not None:
            self.localiser.update(sight.points, sight.axes, then)

    def decide(self, inputs: Inputs[Sight]) -> Intent:
        if inputs.odometry is not None:
            self._odom = inputs.odometry.value
            self._history.add(self._odom)
        sample = inputs.percept
        sight = None if sample is None else sample.value
        odom = None if self._odom is None else self.to_map(self._odom)
        return self.tasks.tick(inputs.now, sight, odom, inputs.feedback)

    def to_map(self, odom: Odometry) -> Odometry:
        """``odom`` in the map frame, by the newest correction (the actuator's rotations use it too)."""
        return self.localiser.correction.apply(odom)

    @property
    def pose_estimate(self) -> Pose2D | None:
        """The newest pose in the map frame, for recordings."""
        if self._odom is None:
            return None
        p = self.to_map(self._odom)
        return Pose2D(p.x, p.y, p.a)

    @property
    def occupancy(self) -> OccupancyGrid:
        """The map being built, for recordings (``/map``) and the map file."""
        return self.localiser.grid

    def on_standstill(self, now: float) -> None:
        self.tasks.request_nudge()

    def on_no_progress(self, now: float) -> None:
        self.tasks.request_replan(now + self.cfg.watchdog.progress_escape_time)

    @property
    def outcome(self) -> Outcome | None:
        if self.tasks.outcome_done:
            return Outcome.DONE
        # Only a task given a WayWatch (when_known, with an attempt left) ever wants a restart.
        return Outcome.RESTART if getattr(self.tasks, "restart_wanted", False) else None

    @property
    def way_notes(self) -> WayNotes | None:
        """What the next attempt needs besides the grid (doors seen open, the outside seen), if any."""
        notes = getattr(self.tasks, "way_notes", None)
        return notes if isinstance(notes, WayNotes) else None


def heading_error(scan: CleanScan, dominant_direction: float | None) -> float:
    """PICO's heading minus the nearest maze axis (rad).

    Perception's dominant direction is the maze's axes in the robot frame,
    from every wall seen: the heading error is minus that. Without it, the
    seed's nearest right wall; without that, PICO is taken as aligned.
    """
    if dominant_direction is not None:
        return -dominant_direction
    correction = nearest_right_wall_error(np.where(scan.valid, scan.ranges, np.inf), scan.beams)
    return 0.0 if correction is None else -correction


def axes_seen(percept: Percept | Walls | Lines, cfg: Config) -> AxisSighting:
    """The maze's axes in this scan, with the wall length that supports them."""
    d = percept.dominant_direction
    segments = percept.segments
    angles, lengths = [g.angle for g in segments], [g.length for g in segments]
    window = math.radians(cfg.perception.snap_tolerance)
    support = axis_support(angles, lengths, d, window)
    return AxisSighting(d, support, percept.timestamp, *axis_scatter(angles, lengths, d, window))


def door_walls(percept: Walls) -> FloatArray:
    """The midpoints of the recognised doors' end walls, (N, 2) in the robot frame."""
    if not percept.doors:  # most ticks: no array made from an empty list
        return np.empty((0, 2))
    walls = [d.end_wall for d in percept.doors]
    mid = [((x0 + x1) / 2.0, (y0 + y1) / 2.0) for x0, y0, x1, y1 in walls]
    return np.array(mid, dtype=np.float64).reshape(-1, 2)


def make_controller(
    cfg: Config,
    strategy_name: str,
    rng: np.random.Generator,
    grid: OccupancyGrid | None = None,
    *,
    notes: WayNotes | None = None,
    may_restart: bool = False,
) -> Brain[Any]:
    """The controller for one attempt; ``strategy_name`` "" means the configured default; ``grid`` a
    loaded map and ``notes`` what came with it; ``may_restart``: the map-based strategy ends the
    attempt with a restart once it knows a way out (``strategy.restart = "when_known"`` with an
    attempt left)."""
    name = strategy_name or cfg.strategy.name
    if name == MAP_STRATEGY:
        require_map(cfg, f"--strategy {name}")
        if grid is not None and notes is not None and notes.knows_a_way:
            known = notes
            return Brain(
                cfg,
                lambda localiser: KnownWay(
                    known_way_params(cfg),
                    known,
                    lambda: localiser.grid,
                    lambda: explorer(cfg, localiser, may_restart),
                ),
                grid,
            )
        return Brain(cfg, lambda localiser: explorer(cfg, localiser, may_restart), grid)
    strategy = make_strategy(name, rng)
    return Brain(cfg, lambda _: TaskManager(strategy, manager_params(cfg)), grid)


def explorer(cfg: Config, localiser: Localiser, may_restart: bool = False) -> Explorer:
    """The tremaux task on the localiser's map, with Pledge's task manager for when it is lost, and
    the watch for a way out when it may call a restart."""
    s = cfg.strategy
    return Explorer(
        explore_params(cfg),
        lambda: localiser.grid,
        lambda: localiser.lost,
        lambda: TaskManager(Pledge(), manager_params(cfg)),
        WayWatch(s.way_out, s.planner) if may_restart else None,
    )


def require_map(cfg: Config, what: str) -> None:
    """The user's error when ``what`` needs the map and scan matching, which builds it, is off."""
    if not cfg.mapping.scan_matching:
        raise UserError(
            f"{what}: no map is built without scan matching "
            "(set mapping.scan_matching = true, e.g. --set mapping.scan_matching=true)"
        )
