"""Trémaux's marks kept on the map, so that they survive every rebuild of the junction graph.

The graph is rebuilt from the grid as the map grows: a corridor seen
further becomes a longer edge, a junction appears in the middle of an edge
and splits it, and edge indices mean nothing from one graph to the next.
The ground PICO covered does not change. So the marks are kept per cell of
the map's lattice: a cell counts one pass each time it comes within
``radius`` of PICO's centre after being outside it. A graph's edge was
walked as often as the median count of its cells away from its end nodes
(junctions are crossed on every way through them), which ``marks_for``
turns into the ``Marks`` that ``tremaux`` reads.

Pure numpy per cell; the lattice grows by whole blocks, as the grid does.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from pico.strategy.graph import JunctionGraph
from pico.strategy.tremaux import Marks
from pico.types import FloatArray

_BLOCK = 64  # cells the lattice grows by at once


class PassMarks:
    """Passes per map cell (lattice-aligned with the occupancy grid)."""

    def __init__(self, resolution: float, radius: float) -> None:
        self.resolution = resolution
        self.cell0 = (0, 0)  # lattice (x, y) of counts[0, 0]
        self.counts = np.zeros((0, 0), dtype=np.int32)
        k = math.ceil(radius / resolution)
        dy, dx = np.mgrid[-k : k + 1, -k : k + 1]
        inside = (dx * dx + dy * dy) * resolution * resolution <= radius * radius
        self._disc = (dx[inside], dy[inside])
        self._near: set[tuple[int, int]] = set()
        self._centre: tuple[int, int] | None = None  # the lattice cell of the last visit

    def visit(self, x: float, y: float) -> None:
        """PICO's centre is at (x, y) (map frame): the cells newly within the radius count a pass."""
        cx, cy = math.floor(x / self.resolution), math.floor(y / self.resolution)
        if (cx, cy) == self._centre:
            return  # the same disc: no cell came newly within it (PICO moves a cell in 2-3 ticks)
        self._centre = (cx, cy)
        lx, ly = self._disc[0] + cx, self._disc[1] + cy
        self._cover(int(lx.min()), int(ly.min()), int(lx.max()), int(ly.max()))
        keys = set(zip(lx.tolist(), ly.tolist(), strict=True))
        new = keys - self._near
        self._near = keys
        if new:
            nx_, ny_ = np.array(list(new)).T
            self.counts[ny_ - self.cell0[1], nx_ - self.cell0[0]] += 1

    def at(self, points: FloatArray) -> npt.NDArray[np.int32]:
        """Passes at map-frame points (N, 2); 0 where PICO never came."""
        lx = np.floor(points[:, 0] / self.resolution).astype(np.intp) - self.cell0[0]
        ly = np.floor(points[:, 1] / self.resolution).astype(np.intp) - self.cell0[1]
        ny, nx = self.counts.shape
        inside = (lx >= 0) & (lx < nx) & (ly >= 0) & (ly < ny)
        out = np.zeros(len(points), dtype=np.int32)
        out[inside] = self.counts[ly[inside], lx[inside]]
        return out

    def _cover(self, x0: int, y0: int, x1: int, y1: int) -> None:
        ny, nx = self.counts.shape
        hx, hy = self.cell0[0] + nx, self.cell0[1] + ny
        if nx and x0 >= self.cell0[0] and y0 >= self.cell0[1] and x1 < hx and y1 < hy:
            return
        lo_x = min(self.cell0[0], x0 - _BLOCK) if nx else x0 - _BLOCK
        lo_y = min(self.cell0[1], y0 - _BLOCK) if nx else y0 - _BLOCK
        hi_x = max(hx, x1 + _BLOCK) if nx else x1 + _BLOCK
        hi_y = max(hy, y1 + _BLOCK) if nx else y1 + _BLOCK
        counts = np.zeros((hi_y - lo_y, hi_x - lo_x), dtype=np.int32)
        if nx:
            counts[self.cell0[1] - lo_y : hy - lo_y, self.cell0[0] - lo_x : hx - lo_x] = self.counts
        self.cell0, self.counts = (lo_x, lo_y), counts


def edge_walks(graph: JunctionGraph, passes: PassMarks) -> tuple[int, ...]:
    """How often each edge was walked: the median passes of its cells beyond its end nodes' clearance."""
    edges = graph.edges
    if not edges:
        return ()
    # All edges' cells at once (a loop per edge cost 6 ms a rebuild on japan11's 16 m maze).
    sizes = np.array([len(e.points) for e in edges])
    edge = np.repeat(np.arange(len(edges)), sizes)
    pts = np.concatenate([e.points for e in edges])
    keep = np.ones(len(pts), dtype=bool)
    for end in ("a", "b"):
        nodes = [graph.nodes[getattr(e, end)] for e in edges]
        nx_ = np.repeat(np.array([n.x for n in nodes]), sizes)
        ny_ = np.repeat(np.array([n.y for n in nodes]), sizes)
        reach = np.repeat(np.array([n.clearance for n in nodes]), sizes)
        keep &= np.hypot(pts[:, 0] - nx_, pts[:, 1] - ny_) > reach
    # An edge with no cell beyond its ends' clearance counts all of its cells.
    some = np.bincount(edge, weights=keep, minlength=len(edges)) > 0
    use = keep | ~some[edge]
    walks, edge = passes.at(pts[use]), edge[use]
    ordered = walks[np.lexsort((walks, edge))]
    count = np.bincount(edge, minlength=len(edges))
    start = np.cumsum(count) - count
    # The median of integers, as int(np.median(...)) gives it: the two middle values' mean, floored.
    low, high = ordered[start + (count - 1) // 2], ordered[start + count // 2]
    return tuple(int(v) for v in (low + high) // 2)


def marks_for(
    graph: JunctionGraph,
    passes: PassMarks,
    rung_at: list[tuple[float, float]],
    rung_radius: float,
    door_found: bool,
) -> Marks:
    """The graph's ``Marks``: its edges' walks, the door candidates rung (within ``rung_radius`` of
    where PICO rang), whether the door was found, and how many rings were made (each of ``rung_at``)."""
    rung = frozenset(
        i
        for i, n in enumerate(graph.nodes)
        if any(math.hypot(n.x - x, n.y - y) <= rung_radius for x, y in rung_at)
    )
    return Marks(walked=edge_walks(graph, passes), rung=rung, door_found=door_found, rings=len(rung_at))
