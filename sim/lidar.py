"""The simulated laser range finder: vectorised ray casting plus PICO's sensor model.

``RayCaster`` finds, for every beam of a scan, the distance to the nearest
rectangle edge; ``Laser`` turns those true distances into what PICO's laser
reports (noise, misses, dropouts, outliers) as a ``LaserScan``.

How a scan is cast, so that its cost stays flat as worlds grow:

1. A uniform grid over the rectangles returns those within ``range_max``.
2. Only edges that face the laser are kept: an edge seen from its back is
   always hidden behind another edge of the same (closed) rectangle.
3. Each edge subtends an angular interval, less than pi wide, as seen from
   the laser; that interval covers a contiguous run of beam indices (two runs
   when it straddles the +-pi seam of the beam angles).
4. The runs are expanded into (beam, edge) pairs with ``np.repeat`` and the
   ray-to-line distance is computed for those pairs only.
5. The nearest hit per beam is ``np.minimum.at`` over the pairs (fast since
   numpy 1.25; measured 2-3x faster here than sorting the pairs, and in a whole run
   8 us against 67 us for a stable sort and ``np.minimum.reduceat``).

The grid query bounds the work by what lies within ``range_max`` of the
laser, and the pairs by how many edges a beam crosses within that range, so
a 64x64 maze costs about what a 16x16 one does (benchmarks/sim_speed.py).

A laser exactly on a rectangle's boundary, or inside one, reads 0 on every
beam that enters it: it touches the wall.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.maze import rectangle_edges
from pico.types import FloatArray, LaserScan, Pose2D
from sim.config import LaserConfig
from sim.geometry import IntArray
from sim.spatial import RectangleSet

TWO_PI = 2.0 * math.pi

# A laser this close to an edge's line (m) is on the line: a nanometre is far
# below any distance the simulation resolves and far above float rounding
# at maze coordinates (~1e-15 m).
ON_LINE = 1e-9
# Beams this close (rad) outside an edge's angular interval are still cast
# against it, so that a beam through a corner shared by two edges cannot slip
# between them through rounding.
INTERVAL_SLACK = 1e-9
# The turns an edge's interval is cast at, one row each (a column against the edges' row).
SEAM_TURNS = np.array([[0.0], [-TWO_PI]])
FULL_TURNS = np.array([[0.0], [-TWO_PI], [TWO_PI]])
# A rectangle's four edge flags (bools, one byte each) read as one 32-bit word: all four set.
ALL_FOUR = np.frombuffer(np.ones(4, dtype=np.bool_).tobytes(), dtype=np.uint32)[0]


@dataclass(frozen=True, slots=True)
class BeamFan:
    """The beam directions of a scan in the laser frame: beam i at angle_min + i * increment."""

    angle_min: float
    increment: float
    count: int

    @classmethod
    def from_config(cls, cfg: LaserConfig) -> BeamFan:
        increment = (cfg.angle_max - cfg.angle_min) / (cfg.beams - 1) if cfg.beams > 1 else 0.0
        return cls(cfg.angle_min, increment, cfg.beams)

    @property
    def span(self) -> float:
        return self.increment * (self.count - 1)

    def angles(self) -> FloatArray:
        return self.angle_min + self.increment * np.arange(self.count, dtype=np.float64)


class RayCaster:
    """Nearest-edge distances along a fan of rays among the present rectangles of a set."""

    def __init__(self, rects: RectangleSet) -> None:
        self.rects = rects
        edges = rectangle_edges(rects.rects)  # edge 4 r + k is edge k of rectangle r
        self.ax, self.ay, self.bx, self.by = (np.ascontiguousarray(col) for col in edges.T)
        dx, dy = self.bx - self.ax, self.by - self.ay
        length = np.hypot(dx, dy)
        length[length == 0.0] = 1.0  # a degenerate edge never faces the laser: its normal is 0
        # Outward unit normal (right of a->b for a counter-clockwise polygon)
        # and offset, so that n . p - offset is p's signed distance to the line.
        self.nx, self.ny = dy / length, -dx / length
        self.offset = self.nx * self.ax + self.ny * self.ay
        self._table_for: IntArray | None = None
        self._table = np.empty((7, 0))
        # The last cast and what it was cast for (``_recast``): standing still (the start, a door's
        # wait), PICO's laser sees from the same pose scan after scan, some 15% of a run's scans.
        self._last_for: tuple[IntArray, str, str, str, BeamFan, float] | None = None
        self._last = np.empty(0)

    def cast(self, pose: Pose2D, fan: BeamFan, range_max: float) -> FloatArray:
        """True distance along every beam from ``pose`` (the laser) to the nearest edge.

        A beam with nothing within ``range_max`` reads +inf, or the distance to
        an edge beyond it: callers treat every reading above range_max as a miss.
        """
        px, py = pose.x, pose.y
        rects = self.rects.near(px - range_max, py - range_max, px + range_max, py + range_max)
        # The same rectangles (``near`` hands back a new array when a door changes), the same pose
        # to the bit and the same fan: the same distances (a copy each way, as the caller may
        # write to its own). The rectangles' array is held with the cast: its identity is not reused.
        key = (rects, px.hex(), py.hex(), pose.a.hex(), fan, range_max)
        last = self._last_for
        if last is not None and last[0] is rects and last[1:] == key[1:]:
            return self._last.copy()
        out = self._cast(rects, pose, fan, range_max)
        self._last_for, self._last = key, out.copy()
        return out

    def _cast(self, rects: IntArray, pose: Pose2D, fan: BeamFan, range_max: float) -> FloatArray:
        """``cast`` among ``rects`` (``RectangleSet.near``'s ids round the laser)."""
        n = fan.count
        out = np.empty(n)
        out.fill(np.inf)  # np.full's wrapper costs more than the fill
        px, py = pose.x, pose.y
        if rects.size == 0:
            return out
        table = self._edge_table(rects)
        # signed, positive in front of the edge: (-n) . (-p) is n . p to the bit
        dist = table[0] * -px + table[1] * -py - table[6]
        theta0 = pose.a + fan.angle_min
        beam_angle = theta0 + _beam_offsets(fan.increment, n)
        cos_sin = np.empty((2, n))  # one row each, so that one gather serves both
        cos_b, sin_b = np.cos(beam_angle, out=cos_sin[0]), np.sin(beam_angle, out=cos_sin[1])
        # The laser on or inside a rectangle touches it: rays into it read 0. The four flags of a
        # rectangle's edges are one 32-bit word, all set only there (one compare, not a reduction).
        on_or_behind = dist <= ON_LINE
        for r in (on_or_behind.view(np.uint32) == ALL_FOUR).nonzero()[0]:
            edge = slice(4 * r, 4 * r + 4)
            out[_entering(dist[edge], -table[0, edge], -table[1, edge], cos_b, sin_b)] = 0.0

        # The edges in front by index: one take of the table's columns costs about half
        # what a boolean mask over its rows does (some 90 of 180 edges kept).
        front = (~on_or_behind).nonzero()[0]
        rows = table.take(front, axis=1)
        dist = dist.take(front)
        ax, ay, bx, by = rows[2:6]
        # Seen from in front, a counter-clockwise edge a->b runs clockwise:
        # its rays span [angle(b), angle(b) + span] with 0 < span < pi.
        angle_a = np.arctan2(ay - py, ax - px)
        angle_b = np.arctan2(by - py, bx - px)
        span = np.mod(angle_a - angle_b, TWO_PI)
        start = np.mod(angle_b - theta0, TWO_PI)  # relative to beam 0, in [0, 2 pi)
        # The interval may also cover beams one turn lower (it straddles the
        # seam) and, for a full-circle fan, one turn higher: one row per turn.
        turns = FULL_TURNS if fan.span >= TWO_PI - INTERVAL_SLACK else SEAM_TURNS
        # A one-beam fan has no increment; any step works since only index 0 exists.
        inv = 1.0 / fan.increment if fan.increment > 0.0 else 1.0
        first = np.ceil((start + turns - INTERVAL_SLACK) * inv).ravel()
        last = np.floor((start + span + turns + INTERVAL_SLACK) * inv).ravel()
        # np.clip's wrapper costs more than the two ufuncs it amounts to (no NaN here)
        np.minimum(np.maximum(first, 0, out=first), n, out=first)
        np.minimum(np.maximum(last, -1, out=last), n - 1, out=last)
        counts = np.maximum(last - first + 1.0, 0.0).astype(np.intp)
        total = int(counts.sum())
        if total == 0:
            return out
        pair_edge = _interval_edges(dist.size, len(turns)).repeat(counts)
        run_start = counts.cumsum() - counts
        pair_beam = np.arange(total) + (first.astype(np.intp) - run_start).repeat(counts)

        # Ray p + t d meets the line n . x = offset at t = dist / (-n . d); the
        # denominator is positive for every ray inside the interval, and the
        # floor only keeps rounding at the slack from giving a negative t.
        # The table holds -n: (-a) b + (-c) d is -(a b + c d) to the bit, one negation fewer.
        terms = rows[:2].take(pair_edge, axis=1)
        terms *= cos_sin.take(pair_beam, axis=1)
        approach = np.add(terms[0], terms[1])
        np.maximum(approach, 1e-12, out=approach)
        t = dist[pair_edge] / approach
        np.minimum.at(out, pair_beam, t)
        return out

    def _edge_table(self, rects: IntArray) -> FloatArray:
        """Rows -nx, -ny, ax, ay, bx, by, offset of the edges of ``rects`` (read-only).

        ``RectangleSet.near`` hands back the same array while PICO stays within its cells and no
        door changes, so the gathered table is kept for it (one entry: the laser moves on).
        """
        if rects is not self._table_for:
            edges = (4 * rects[:, None] + np.arange(4)).ravel()
            cols = (-self.nx, -self.ny, self.ax, self.ay, self.bx, self.by, self.offset)
            table = np.stack([col[edges] for col in cols])
            table.flags.writeable = False
            self._table_for, self._table = rects, table
        return self._table


@functools.lru_cache(maxsize=64)
def _interval_edges(edges: int, turns: int) -> IntArray:
    """The edge of each interval row by row (``np.tile`` of the edges, read-only)."""
    index = np.arange(edges * turns) % edges
    index.flags.writeable = False
    return index


@functools.lru_cache(maxsize=4)
def _beam_offsets(increment: float, count: int) -> FloatArray:
    """Each beam's angle from beam 0 (read-only): the same for every scan of one fan."""
    offsets = increment * np.arange(count, dtype=np.float64)
    offsets.flags.writeable = False
    return offsets


def _entering(
    dist: FloatArray, nx: FloatArray, ny: FloatArray, cos_b: FloatArray, sin_b: FloatArray
) -> npt.NDArray[np.bool_]:
    """Beams that enter a rectangle containing the laser, given its four edges.

    Strictly inside, every beam does; on an edge (or a corner) only the beams
    pointing inwards across every edge it lies on.
    """
    enters = np.ones(cos_b.size, dtype=np.bool_)
    for k in (np.abs(dist) <= ON_LINE).nonzero()[0]:
        enters &= nx[k] * cos_b + ny[k] * sin_b < 0.0
    return enters


class Laser:
    """PICO's laser range finder in a world of rectangles (EMC simulator model).

    Each beam reads the true distance plus uniform noise of +-``noise``; a
    beam with no edge within ``range_max`` reads the configured miss value
    (0 as the 2017 simulator, +inf or NaN); optionally a beam drops out
    (reads 0 or NaN) or returns a uniformly random outlier in
    [range_min, range_max]. A reading is never negative.
    """

    def __init__(self, caster: RayCaster, cfg: LaserConfig, rng: np.random.Generator) -> None:
        self.caster = caster
        self.cfg = cfg
        self.fan = BeamFan.from_config(cfg)
        self.rng = rng
        self.miss_value = {"zero": 0.0, "inf": math.inf, "nan": math.nan}[cfg.miss]
        self.dropout_value = {"zero": 0.0, "nan": math.nan}[cfg.dropout_value]

    def scan(self, pose: Pose2D, timestamp: float) -> LaserScan:
        cfg, n = self.cfg, self.fan.count
        true = self.caster.cast(pose, self.fan, cfg.range_max)
        ranges = true + self.rng.uniform(-cfg.noise, cfg.noise, n)
        np.maximum(ranges, 0.0, out=ranges)
        ranges[~(true <= cfg.range_max)] = self.miss_value
        if cfg.outlier_probability > 0.0:
            outlier = self.rng.random(n) < cfg.outlier_probability
            ranges[outlier] = self.rng.uniform(cfg.range_min, cfg.range_max, int(outlier.sum()))
        if cfg.dropout_probability > 0.0:
            ranges[self.rng.random(n) < cfg.dropout_probability] = self.dropout_value
        readings = ranges.astype(np.float32)
        readings.flags.writeable = False
        return LaserScan(
            range_min=cfg.range_min,
            range_max=cfg.range_max,
            angle_min=cfg.angle_min,
            angle_max=cfg.angle_min + self.fan.span,
            angle_increment=self.fan.increment,
            ranges=readings,
            timestamp=timestamp,
        )
