"""One laser scan in, the world as PICO sees it out: ``perceive``.

The controller's perception stage calls ``perceive`` once per scan. It is a
pure function (no IO, no clock, no state between scans), cheap enough for
the simulator to run the whole controller many times faster than real time,
and it never raises on a malformed scan: the result is then empty or partial.
The controller cleans each scan once (``pico.perception.scan``) and hands the
same ``CleanScan`` to ``perceive_clean`` and to the skills.
"""

from __future__ import annotations

from dataclasses import dataclass

from pico.perception.direction import dominant_direction
from pico.perception.doors import Door, find_doors
from pico.perception.nodes import Node, nodes_from_beams, nodes_from_segments, walls_of
from pico.perception.params import PerceptionConfig
from pico.perception.preprocess import preprocess
from pico.perception.runs import Runs, find_runs
from pico.perception.scan import CleanScan, Rejected, clean_scan, empty_scan
from pico.perception.segments import Segment, extract_segments
from pico.perception.space import Space, recognise_space
from pico.types import LaserScan


@dataclass(frozen=True, slots=True)
class Percept:
    """What one scan shows, in the robot frame at the scan's time."""

    timestamp: float
    segments: tuple[Segment, ...]  # straight walls, right to left
    nodes: tuple[Node, ...]  # corners and ends, ids right to left
    walls: tuple[tuple[int, int], ...]  # node ids joined by a wall
    doors: tuple[Door, ...]
    space: Space
    dominant_direction: float | None  # the maze's axes, rad in [-pi/4, pi/4); None without walls


def perceive(scan: LaserScan, params: PerceptionConfig) -> Percept:
    """The percept of a raw scan; a rejected scan gives an empty one (nothing seen, nothing free)."""
    cleaned = clean_scan(scan, params.range_step, past_dropouts=params.mend_past_dropouts)
    return perceive_clean(empty_scan(scan.timestamp) if isinstance(cleaned, Rejected) else cleaned, params)


@dataclass(frozen=True, slots=True)
class Walls:
    """The walls of one scan and what rests on them: all of a percept the controller reads.

    ``perceive_walls`` stops here; the controller calls it per scan and skips the
    space beams and the wall list, which it does not read (a twentieth of perception's cost).
    """

    timestamp: float
    points: CleanScan  # the scan the walls were fitted to (smoothed if configured)
    segments: tuple[Segment, ...]
    nodes: tuple[Node, ...]
    doors: tuple[Door, ...]
    dominant_direction: float | None


@dataclass(frozen=True, slots=True)
class Lines:
    """The straight walls of one scan and the maze's axes they show: what localisation reads of
    every scan. The nodes and doors (``walls_from_lines``) are for the tasks, which see a third
    of the scans fewer (``pico.tasks.manager.Sight``)."""

    timestamp: float
    points: CleanScan  # the scan the walls were fitted to (smoothed if configured)
    runs: Runs
    segments: tuple[Segment, ...]
    dominant_direction: float | None


def perceive_lines(scan: CleanScan, params: PerceptionConfig) -> Lines:
    """Segments and the dominant direction of a cleaned scan."""
    points = preprocess(scan, params)
    runs = find_runs(points, params)
    segments = extract_segments(runs, params)
    dominant = dominant_direction(
        [s.angle for s in segments], [s.length for s in segments], params.snap_tolerance
    )
    return Lines(scan.timestamp, points, runs, segments, dominant)


def walls_from_lines(lines: Lines, params: PerceptionConfig) -> Walls:
    """The nodes and doors that rest on a scan's lines."""
    points, segments, dominant = lines.points, lines.segments, lines.dominant_direction
    if params.node_method == "beams":
        nodes = nodes_from_beams(points, lines.runs, params)
    else:
        nodes = nodes_from_segments(segments, dominant, points.increment, params)
    return Walls(lines.timestamp, points, segments, nodes, find_doors(nodes, points, params), dominant)


def perceive_walls(scan: CleanScan, params: PerceptionConfig) -> Walls:
    """Segments, nodes, doors and the dominant direction of a cleaned scan."""
    return walls_from_lines(perceive_lines(scan, params), params)


def perceive_clean(scan: CleanScan, params: PerceptionConfig) -> Percept:
    w = perceive_walls(scan, params)
    return Percept(
        timestamp=w.timestamp,
        segments=w.segments,
        nodes=w.nodes,
        walls=walls_of(w.nodes),
        doors=w.doors,
        space=recognise_space(w.points, params),
        dominant_direction=w.dominant_direction,
    )
