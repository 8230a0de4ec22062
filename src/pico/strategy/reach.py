"""Where a plan can get to: the cells reachable from PICO, and the nearest of them that sees a point.

A frontier lies at the edge of the unknown, and the cell beside it that keeps the planner's
clearance may be unseen, or an island of clearance cut off by a narrow, half-seen gap: the
planner cannot end there, and the frontier was left aside for ``blocked_time`` while Pledge
drove (degraded gen:23 at 66.6 s: three frontiers 2-5 m off, 111 s of Pledge's spells). From
the nearest reachable cell that has it in sight, the laser sees on, as from the frontier itself.
"""

from __future__ import annotations

import numpy as np

from pico.mapping.grid import BoolArray, IntArray, segment_clear
from pico.strategy.planner import CostMap, enterable, start_floor


def reachable(costs: CostMap, start: tuple[float, float]) -> BoolArray:
    """The cells an 8-connected plan from ``start`` (map frame) reaches, as ``planner.plan`` walks."""
    ny, nx = costs.cost.shape
    row, col = costs.cell(*start)
    reached = np.zeros((ny, nx), dtype=np.bool_)
    if not (0 <= row < ny and 0 <= col < nx):
        return reached
    inside = enterable(costs, (row, col), start_floor(costs, start))
    if not inside[row, col]:
        return reached
    reached[row, col] = True
    # Runs of enterable cells along rows and columns fill at once, then one 3 x 3 step takes the
    # diagonals: it converges in about as many rounds as the way has turns, not cells.
    rows = _runs(inside)
    cols = _runs(inside.T)
    while True:
        before = int(reached.sum())
        reached = _fill(reached, inside, rows)
        reached = _fill(reached.T, inside.T, cols).T
        grown = reached.copy()
        grown[1:] |= reached[:-1]
        grown[:-1] |= reached[1:]
        step = grown.copy()
        step[:, 1:] |= grown[:, :-1]
        step[:, :-1] |= grown[:, 1:]
        reached = step & inside
        if int(reached.sum()) == before:
            return reached


def _runs(mask: BoolArray) -> IntArray:
    """Each cell's run number along its row (runs of True cells; 0 for False cells)."""
    flat = mask.reshape(-1)
    starts = flat.copy()
    starts[1:] &= ~flat[:-1]
    starts[:: mask.shape[1]] = flat[:: mask.shape[1]]  # a row's first cell starts a run
    ids = np.cumsum(starts, dtype=np.intp)
    ids[~flat] = 0
    out: IntArray = ids.reshape(mask.shape)
    return out


def _fill(reached: BoolArray, inside: BoolArray, runs: IntArray) -> BoolArray:
    hit = np.zeros(int(runs.max()) + 1, dtype=np.bool_)
    hit[runs[reached & inside]] = True
    hit[0] = False
    out: BoolArray = reached | hit[runs]
    return out


def nearest_seeing(
    costs: CostMap, walls: BoolArray, reached: BoolArray, at: tuple[float, float], radius: float
) -> tuple[float, float] | None:
    """The centre of the reached cell nearest ``at`` within ``radius`` (m) from which the straight
    line to ``at`` crosses no wall cell (``walls``, the grid's occupied cells); None if none does."""
    near = costs.square(at, radius)
    rows, cols = np.nonzero(reached[near])
    xs, ys = costs.centres(near, rows, cols)
    d = np.hypot(xs - at[0], ys - at[1])
    for i in np.argsort(d, kind="stable"):
        if d[i] > radius:
            break
        if _in_sight(costs, walls, (float(xs[i]), float(ys[i])), at):
            return (float(xs[i]), float(ys[i]))
    return None


def _in_sight(costs: CostMap, walls: BoolArray, a: tuple[float, float], b: tuple[float, float]) -> bool:
    """No wall cell on the segment from ``a`` to ``b``, sampled at half a cell."""
    return segment_clear(walls, costs.resolution, costs.origin, a, b)
