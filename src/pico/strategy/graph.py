"""The junction graph: the maze's topology read off the occupancy grid.

The free cells that PICO's centre may occupy (free, and at least
``clearance`` from every wall face or unseen cell) are thinned to a skeleton
(``skeleton.thin``). Skeleton cells where three or more lines meet are
junctions, line ends are dead ends or frontiers, and the lines between them
are the corridors (edges, with their length along the skeleton).

Thinning the band PICO's centre may use, rather than the free space, is what
keeps the skeleton clean: a recess narrower than twice the clearance never
reaches the band, and a wide end thins to one line (tests: 0.8, 1.5 and
2.5 m wide dead ends; a 0.7 m x 0.4 m recess, deep enough to hold a door,
does come out as a dead end). No fork pruning is needed for that reason.

An end is a *frontier* when free cells that border unseen cells lie within
its clearance plus ``frontier_reach`` of it, through free cells (the corridor goes on into the
unknown), a *dead end* otherwise (the laser shows it closed). A frontier within ``exit_margin`` of
the walls' bounding box, or outside it, is an *exit candidate*: the exit must
lie on the maze's outer boundary. Nodes with more than ``open_space_clearance``
to the nearest wall stand in open space. Door candidates are the dead ends
near a door that perception recognised (``mark_doors``).

Built from cells, so it has to be rebuilt when the grid changes; the per-cell
work (clearance, thinning, classification) is numpy, the walk along the
skeleton's few hundred line cells is plain Python.
"""

from __future__ import annotations

import enum
import math
from collections import deque
from dataclasses import dataclass, replace

import numpy as np

from pico.mapping.clearance import face_clearance
from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.strategy.config import GraphConfig
from pico.strategy.perimeter import open_edges, reach_field, straight_distance
from pico.strategy.pockets import Box, open_unseen
from pico.strategy.skeleton import RING, neighbourhood, thin
from pico.strategy.slivers import wall_strips
from pico.types import FloatArray

Cell = tuple[int, int]  # (row, column)


class NodeKind(enum.Enum):
    JUNCTION = "junction"
    DEAD_END = "dead end"
    FRONTIER = "frontier"


@dataclass(frozen=True, slots=True)
class GraphNode:
    kind: NodeKind
    x: float  # map frame (m)
    y: float
    clearance: float  # m from the node to the nearest wall face or unseen cell
    open_space: bool
    exit_candidate: bool
    boundary_distance: float  # m inside the walls' bounding box (negative outside it)
    # m to where the exit may be, as ``cfg.boundary`` reads it (``with_exit_distances``); None: unset
    exit_distance: float | None = None
    door_candidate: bool = False
    sealed: bool = False  # a dead end into unseen cells that seen ones ring round (``pockets``)
    outer_wall: bool = False  # a dead end whose end wall is the maze's outer wall (``outer``)

    @property
    def to_exit(self) -> float:
        """m to where the exit may be, the frontier heuristic's boundary term: ``exit_distance``, else
        how far inside the walls' bounding box the node lies."""
        return max(self.boundary_distance, 0.0) if self.exit_distance is None else self.exit_distance


@dataclass(frozen=True, slots=True, eq=False)
class GraphEdge:
    a: int  # node indices
    b: int
    length: float  # m along the skeleton
    points: FloatArray  # (K, 2) the skeleton cells' centres from a to b (map frame)

    def other(self, node: int) -> int:
        return self.b if node == self.a else self.a

    @property
    def midpoint(self) -> tuple[float, float]:
        x, y = self.points[len(self.points) // 2]
        return (float(x), float(y))


@dataclass(frozen=True, slots=True, eq=False)
class JunctionGraph:
    nodes: tuple[GraphNode, ...]
    edges: tuple[GraphEdge, ...]

    def incident(self, node: int) -> tuple[int, ...]:
        """The edges at ``node`` (a loop edge appears once)."""
        return tuple(i for i, e in enumerate(self.edges) if node in (e.a, e.b))

    def of_kind(self, kind: NodeKind) -> tuple[int, ...]:
        return tuple(i for i, n in enumerate(self.nodes) if n.kind is kind)

    @property
    def loops(self) -> int:
        """Independent cycles: edges - nodes + connected parts."""
        return len(self.edges) - len(self.nodes) + _parts(len(self.nodes), self.edges)

    def nearest_node(self, x: float, y: float) -> int:
        d = [math.hypot(n.x - x, n.y - y) for n in self.nodes]
        return int(np.argmin(d))


def build_graph(grid: OccupancyGrid, cfg: GraphConfig) -> JunctionGraph:
    """The junction graph of the grid's free space, for a centre kept ``cfg.clearance`` from walls."""
    if grid.shape[0] < 3 or grid.shape[1] < 3:
        return JunctionGraph((), ())
    free, known, wall = grid.free(), grid.known(), grid.occupied()
    if cfg.pinhole > 0.0:
        # A sliver the beams passed either side of is no way on: left unseen it holes the band,
        # and the skeleton rings round each hole instead of running on to the corridor's end.
        holes = pinholes(free, wall, round(cfg.pinhole / grid.resolution))
        free, known = free | holes, known | holes
    still_open = None
    if cfg.sealed_pockets:
        # Unseen cells ringed round by seen ones hold no exit: an end that borders only such a
        # pocket (a dead end's shadowed corners, a branch walled all round) is a dead end
        # (``beyond.sealed_ends`` tells which stay one).
        still_open = open_unseen(~free & ~wall, _wall_cells_box(wall))
    # Clearance from the walls alone: at an opening into the unseen the free cells
    # end, and the corridor's line runs on to their edge, where it is a frontier.
    reach = max(cfg.clearance, cfg.open_space_clearance) + grid.resolution
    clearance = face_clearance(wall, grid.resolution, reach)
    skeleton = thin(free & (clearance >= cfg.clearance))
    count, crossings = neighbourhood(skeleton)
    ends = skeleton & (count == 1)
    meets = skeleton & (count >= 3) & (crossings >= 3)
    node_of = _cluster(ends | meets)
    raw_edges = _trace(skeleton, node_of, cfg.enclosing_loops)
    # Thinning ends a line about its corridor's half-width short of the free space's
    # end, so an end's reach into the unknown grows with its clearance. The reach runs
    # through free cells: unseen space behind a dead end's wall is no way on.
    reach_on = reach + cfg.frontier_reach
    unseen, unseen_or_crossed = ~known, ~free & ~wall
    if cfg.sliver > 0.0:
        unseen = unseen & ~wall_strips(unseen, wall, round(cfg.sliver / grid.resolution))  # lead nowhere
    frontier = _through_free(free & _borders(unseen), free, reach_on, grid.resolution)
    open_border = None
    if still_open is not None:
        unseen, unseen_or_crossed = unseen & still_open, unseen_or_crossed & still_open
        open_border = free & _borders(unseen)
    box = _bbox(wall, grid)
    graph = _assemble(
        _placed(node_of, clearance),
        raw_edges,
        grid,
        clearance=clearance,
        frontier=frontier,
        open_border=None if open_border is None else (open_border, free),
        box=box,
        cfg=cfg,
    )
    if cfg.side_frontier > 0.0:
        # Beside cells not yet free nor a wall: the ones a ray or two crossed count as unseen here.
        border = free & _borders(unseen_or_crossed) & (clearance >= cfg.clearance)
        graph = _side_frontiers(graph, grid, border=border, clearance=clearance, box=box, cfg=cfg)
    return graph


def with_exit_distances(
    graph: JunctionGraph,
    grid: OccupancyGrid,
    wall: BoolArray,
    cfg: GraphConfig,
    doors: FloatArray | None = None,
) -> JunctionGraph:
    """The graph with each node's ``exit_distance`` as ``cfg.boundary`` reads it: "box" leaves the
    graph as built (``GraphNode.to_exit``: how far inside the walls' bounding box a node lies); "open"
    takes the straight way to the nearest stretch of the box's edges not seen walled
    (``perimeter``), "reach" the way there through the map (unseen cells passable, mapped walls
    not); the box's depth where no such stretch or way is, 0 outside the box. The wall cells within
    ``cfg.door_radius`` of ``doors`` ((N, 2) map frame: the end walls of candidates still to ring)
    count passable: each may be the door, and the exit lies behind it."""
    if cfg.boundary == "box" or not graph.nodes:
        return graph
    if doors is not None and len(doors):
        wall = _without(wall, grid, doors, cfg.door_radius)
    inside = np.array([max(n.boundary_distance, 0.0) for n in graph.nodes])
    near = _to_open_edges(np.array([(n.x, n.y) for n in graph.nodes]), grid, wall, cfg)
    far = np.where(np.isfinite(near) & (inside > 0.0), near, inside)
    nodes = tuple(replace(n, exit_distance=float(d)) for n, d in zip(graph.nodes, far, strict=True))
    return JunctionGraph(nodes, graph.edges)


def _to_open_edges(xy: FloatArray, grid: OccupancyGrid, wall: BoolArray, cfg: GraphConfig) -> FloatArray:
    """For each map-frame point of ``xy``, the way to the nearest open stretch of the wall cells'
    box (straight with "open", through the map with "reach"); inf where there is none."""
    r, (ox, oy) = grid.resolution, grid.origin
    box = _wall_cells_box(wall)
    edges = open_edges(wall, box, round(cfg.boundary_band / r), round(cfg.boundary_gap / r))
    if cfg.boundary == "open":
        return straight_distance(xy, np.column_stack((ox + edges[:, 1] * r, oy + edges[:, 0] * r)))
    k = max(1, round(cfg.boundary_cell / r))
    steps = reach_field(wall, box, edges, k)
    i = np.floor(((xy[:, 1] - oy) / r - box[0]) / k).astype(np.intp)
    j = np.floor(((xy[:, 0] - ox) / r - box[2]) / k).astype(np.intp)
    on = (i >= 0) & (i < steps.shape[0]) & (j >= 0) & (j < steps.shape[1])
    near = np.full(len(xy), np.inf)
    near[on] = steps[i[on], j[on]] * k * r
    return near


def mark_doors(graph: JunctionGraph, doors: FloatArray, radius: float) -> JunctionGraph:
    """The graph with ``door_candidate`` set on dead ends within ``radius`` of a recognised door's
    centre ((N, 2), map frame): a door sits at a dead end's end wall."""
    nodes = list(graph.nodes)
    for i, n in enumerate(nodes):
        if n.kind is NodeKind.DEAD_END and doors.size:
            d = np.hypot(doors[:, 0] - n.x, doors[:, 1] - n.y)
            if float(d.min()) <= radius:
                nodes[i] = replace(n, door_candidate=True)
    return JunctionGraph(tuple(nodes), graph.edges)


# --- cells to nodes and lines -----------------------------------------------------------------------


def _cluster(mask: BoolArray) -> dict[Cell, int]:
    """Node cells grouped into nodes: 8-connected node cells are one node."""
    cells = {(int(r), int(c)) for r, c in zip(*np.nonzero(mask), strict=True)}
    node_of: dict[Cell, int] = {}
    label = -1
    for start in sorted(cells):
        if start in node_of:
            continue
        label += 1
        queue = deque([start])
        node_of[start] = label
        while queue:
            r, c = queue.popleft()
            for dr, dc in RING:
                q = (r + dr, c + dc)
                if q in cells and q not in node_of:
                    node_of[q] = label
                    queue.append(q)
    return node_of


def _trace(
    skeleton: BoolArray, node_of: dict[Cell, int], enclosing: bool
) -> list[tuple[int, int, list[Cell]]]:
    """Every line of skeleton cells between two nodes, as (node, node, cells from the first to the last).

    A line that comes back to its own node closes a loop; with ``enclosing`` (``strategy.graph.
    enclosing_loops``) only once it is four cells out, the least that can go round a cell. Two cells
    out it can enclose nothing: it is a staircase's corner cell beside the node (the node, the line's
    first cell and its corner are three cells of one 2 x 2 block), and closing there made a 0.17 m
    loop and lost the corridor beyond, walked from its far end only up to the corner (degraded gen:51
    with walls_stop_beams: the door's corridor end a piece of junctions and loops, no dead end)."""
    closes = 3 if enclosing else 2  # a line back at its own node closes when it holds more cells than this
    # Steps along an axis first, so a staircase line visits its corner cells.
    order = sorted(RING, key=lambda d: abs(d[0]) + abs(d[1]))
    # The skeleton's cells as a set: a lookup per neighbour, not an index into the array (8 ms a
    # rebuild on gen:7 went to those).
    cells = {(int(r), int(c)) for r, c in zip(*np.nonzero(skeleton), strict=True)}

    def steps(cell: Cell) -> list[Cell]:
        r, c = cell
        return [(r + dr, c + dc) for dr, dc in order if (r + dr, c + dc) in cells]

    walked: set[Cell] = set()
    lines: list[tuple[int, int, list[Cell]]] = []
    seen_links: set[tuple[Cell, Cell]] = set()
    for cell, node in sorted(node_of.items()):
        for first in steps(cell):
            if first in walked or node_of.get(first) == node:
                continue
            if first in node_of:  # two nodes side by side: a line of no length
                link = (min(cell, first), max(cell, first))
                if link not in seen_links and node_of[first] != node:
                    seen_links.add(link)
                    lines.append((node, node_of[first], [cell, first]))
                continue
            path = [cell, first]
            walked.add(first)
            while True:
                here = path[-1]
                ahead = [q for q in steps(here) if q not in walked and q != path[-2]]
                nodes_ahead = [q for q in ahead if q in node_of]
                if nodes_ahead and (len(path) > closes or node_of[nodes_ahead[0]] != node):
                    path.append(nodes_ahead[0])
                    lines.append((node, node_of[nodes_ahead[0]], path))
                    break
                line_ahead = [q for q in ahead if q not in node_of]
                if not line_ahead:
                    break  # a ring with no node, or a line already walked from its other end
                walked.add(line_ahead[0])
                path.append(line_ahead[0])
    return lines


def _placed(node_of: dict[Cell, int], clearance: FloatArray) -> dict[int, Cell]:
    """Where each node stands: at its cell of most clearance."""
    where: dict[int, Cell] = {}
    for cell, node in node_of.items():
        if node not in where or clearance[cell] > clearance[where[node]]:
            where[node] = cell
    return where


def _assemble(
    where: dict[int, Cell],
    lines: list[tuple[int, int, list[Cell]]],
    grid: OccupancyGrid,
    *,
    clearance: FloatArray,
    frontier: FloatArray,
    open_border: tuple[BoolArray, BoolArray] | None,
    box: tuple[float, float, float, float],
    cfg: GraphConfig,
) -> JunctionGraph:
    """The nodes and edges. With sealed pockets, ``open_border`` is the free cells beside unseen ones
    that are not sealed, and the free cells: an end within ``frontier``'s reach but of no open border
    cell is a sealed dead end. Checked from the ends, in a stack of windows round them
    (``_reach_any``, about 1 ms): a second walk over the whole grid cost 15 ms a rebuild on a
    micromouse maze."""
    r = grid.resolution
    ox, oy = grid.origin
    used = sorted({a for a, _, _ in lines} | {b for _, b, _ in lines})
    index = {node: k for k, node in enumerate(used)}
    degree_of = {node: sum((a == node) + (b == node) for a, b, _ in lines) for node in used}
    reaches_open: dict[int, bool] = {}  # the frontier ends, with sealed pockets: is an open border near
    if open_border is not None:
        ends = [
            n
            for n in used
            if degree_of[n] == 1 and frontier[where[n]] <= clearance[where[n]] + cfg.frontier_reach
        ]
        near = _reach_any(
            *open_border,
            [where[n] for n in ends],
            [float(clearance[where[n]]) + cfg.frontier_reach for n in ends],
            r,
        )
        reaches_open = dict(zip(ends, (bool(v) for v in near), strict=True))
    nodes: list[GraphNode] = []
    for node in used:
        row, col = where[node]
        x, y = ox + (col + 0.5) * r, oy + (row + 0.5) * r
        inside = min(x - box[0], box[2] - x, y - box[1], box[3] - y)
        within = clearance[row, col] + cfg.frontier_reach
        into_pocket = False
        if degree_of[node] != 1:
            kind = NodeKind.JUNCTION
        elif frontier[row, col] <= within:
            kind = NodeKind.FRONTIER
            into_pocket = not reaches_open.get(node, True)
            if into_pocket:
                kind = NodeKind.DEAD_END
        else:
            kind = NodeKind.DEAD_END
        nodes.append(
            GraphNode(
                kind=kind,
                x=x,
                y=y,
                clearance=float(clearance[row, col]),
                open_space=bool(clearance[row, col] >= cfg.open_space_clearance),
                exit_candidate=kind is NodeKind.FRONTIER and inside <= cfg.exit_margin,
                boundary_distance=inside,
                sealed=into_pocket,
            )
        )
    edges = []
    for a, b, cells in lines:
        rc = np.array(cells, dtype=np.float64)
        points = np.column_stack((ox + (rc[:, 1] + 0.5) * r, oy + (rc[:, 0] + 0.5) * r))
        steps = np.diff(points, axis=0)
        edges.append(GraphEdge(index[a], index[b], float(np.hypot(steps[:, 0], steps[:, 1]).sum()), points))
    return JunctionGraph(tuple(nodes), tuple(edges))


def _side_frontiers(
    graph: JunctionGraph,
    grid: OccupancyGrid,
    *,
    border: BoolArray,
    clearance: FloatArray,
    box: tuple[float, float, float, float],
    cfg: GraphConfig,
) -> JunctionGraph:
    """The graph with a frontier node, on no edge, for each stretch of ``border`` (free cells with
    the clearance beside unseen ones) at least ``side_frontier`` long that no line's end reaches: the
    skeleton runs along such a stretch, not into it, so no end marks it (clean gen:12 with
    walls_stop_beams: a 3 m side of a room left unseen while the localiser was lost, "0 frontiers"
    from 87 s and Pledge's spells to the end). Such a node is stranded, tried by the planner."""
    r, (ox, oy) = grid.resolution, grid.origin
    rows, cols = np.nonzero(border)
    if rows.size == 0:
        return graph
    xs, ys = ox + (cols + 0.5) * r, oy + (rows + 0.5) * r
    keep = np.ones(rows.size, dtype=np.bool_)
    for n in graph.nodes:
        if n.kind is NodeKind.FRONTIER:
            keep &= np.hypot(xs - n.x, ys - n.y) > n.clearance + cfg.frontier_reach
    stretch = np.zeros_like(border)
    stretch[rows[keep], cols[keep]] = True
    groups: dict[int, list[Cell]] = {}
    for cell, label in _cluster(stretch).items():
        groups.setdefault(label, []).append(cell)
    added = []
    for cells in groups.values():
        rc = np.array(sorted(cells), dtype=np.float64)
        px, py = ox + (rc[:, 1] + 0.5) * r, oy + (rc[:, 0] + 0.5) * r
        if max(float(np.ptp(px)), float(np.ptp(py))) + r < cfg.side_frontier:
            continue
        k = int(np.argmin(np.hypot(px - px.mean(), py - py.mean())))
        x, y = float(px[k]), float(py[k])
        c = float(clearance[int(rc[k, 0]), int(rc[k, 1])])
        inside = min(x - box[0], box[2] - x, y - box[1], box[3] - y)
        added.append(
            GraphNode(
                kind=NodeKind.FRONTIER,
                x=x,
                y=y,
                clearance=c,
                open_space=c >= cfg.open_space_clearance,
                exit_candidate=inside <= cfg.exit_margin,
                boundary_distance=inside,
            )
        )
    return JunctionGraph(graph.nodes + tuple(added), graph.edges)


# --- masks --------------------------------------------------------------------------------------------


def pinholes(free: BoolArray, wall: BoolArray, cells: int) -> BoolArray:
    """Cells neither free nor a wall whose nearest free-or-wall cell is free, and within ``cells``,
    along each of the four axis directions: holes at most ``cells`` across both ways, inside free space.

    The grid clears one sample per cell along each beam, so between two diagonal beams, or beams
    fanned far apart, single cells and diagonal chains of them stay unseen inside a corridor the
    laser looked down (micromouse killer and japan2014-maze-finals: rings of the skeleton round
    them, the corridor's end no node, "0 frontiers" for the last 200 s; docs/strategy.md, pin34)."""
    unseen = ~free & ~wall
    ny, nx = unseen.shape
    # Padded so every shift is a view: past the grid's edge nothing is free nor seen.
    padded_free = np.pad(free, cells, constant_values=False)
    padded_seen = np.pad(~unseen, cells, constant_values=False)
    ok = unseen.copy()
    for dr, dc in ((1, 0), (-1, 0), (0, 1), (0, -1)):
        pending = unseen.copy()  # no seen cell met yet this way
        good = np.zeros_like(unseen)
        for k in range(1, cells + 1):
            there = (slice(cells + k * dr, cells + k * dr + ny), slice(cells + k * dc, cells + k * dc + nx))
            good |= pending & padded_free[there]
            pending &= ~padded_seen[there]
        ok &= good
    return ok


def _borders(mask: BoolArray) -> BoolArray:
    """Cells with a 4-neighbour in ``mask`` (cells past the grid's edge count as in it: never seen)."""
    p = np.pad(mask, 1, constant_values=True)
    out: BoolArray = p[:-2, 1:-1] | p[2:, 1:-1] | p[1:-1, :-2] | p[1:-1, 2:]
    return out


def _through_free(seed: BoolArray, free: BoolArray, reach: float, resolution: float) -> FloatArray:
    """Distance (m) from each cell to the nearest ``seed`` cell by 8-connected steps through free
    cells, each step counted a cell's length (diagonals: at most 29 % short), inf beyond ``reach``."""
    dist = np.where(seed, 0.0, np.inf)
    # Only free cells are reached (the seeds are free too), so the walk keeps to their box:
    # half the grid on the default world's maps, whose chunks run on into the unseen.
    rows, cols = np.flatnonzero(free.any(axis=1)), np.flatnonzero(free.any(axis=0))
    if rows.size == 0:
        return dist
    box = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    _walk(seed[box], free[box], dist[box], math.ceil(reach / resolution), resolution)
    return dist


def _reach_any(
    seed: BoolArray, free: BoolArray, cells: list[Cell], reach: list[float], resolution: float
) -> BoolArray:
    """For each of ``cells``, whether a ``seed`` cell lies within its ``reach`` by ``_through_free``'s
    steps (the same distance, walked the other way): all at once, in windows round the cells."""
    if not cells:
        return np.zeros(0, dtype=np.bool_)
    k = math.ceil(max(reach) / resolution)
    side = 2 * k + 1
    rows, cols = np.array(cells).T
    windows = np.lib.stride_tricks.sliding_window_view
    free_w = windows(np.pad(free, k, constant_values=False), (side, side))[rows, cols]
    seed_w = windows(np.pad(seed, k, constant_values=False), (side, side))[rows, cols]
    reached = np.zeros(free_w.shape, dtype=np.bool_)
    reached[:, k, k] = True
    dist = np.where(reached, 0.0, np.inf)
    for step in range(1, k + 1):  # the dilation of ``_walk``, on a stack of windows
        grown = reached.copy()
        grown[:, 1:] |= reached[:, :-1]
        grown[:, :-1] |= reached[:, 1:]
        wide = grown.copy()
        wide[:, :, 1:] |= grown[:, :, :-1]
        wide[:, :, :-1] |= grown[:, :, 1:]
        new = wide & free_w & ~reached
        if not new.any():
            break
        dist[new] = step * resolution
        reached |= new
    near = dist <= np.array(reach)[:, None, None]
    out: BoolArray = (seed_w & near).any(axis=(1, 2))
    return out


def _walk(seed: BoolArray, free: BoolArray, dist: FloatArray, steps: int, resolution: float) -> None:
    """``_through_free`` on a box of cells, writing into ``dist`` (a view)."""
    reached = seed.copy()
    for k in range(1, steps + 1):
        rows = reached.copy()  # one step in any of the eight directions: a 3 x 3 dilation, row then column
        rows[1:] |= reached[:-1]
        rows[:-1] |= reached[1:]
        grown = rows.copy()
        grown[:, 1:] |= rows[:, :-1]
        grown[:, :-1] |= rows[:, 1:]
        new = grown & free & ~reached
        if not new.any():
            break
        dist[new] = k * resolution
        reached |= new


def _without(wall: BoolArray, grid: OccupancyGrid, points: FloatArray, radius: float) -> BoolArray:
    """``wall`` with the cells whose centres lie within ``radius`` of any of ``points`` cleared."""
    r, (ox, oy) = grid.resolution, grid.origin
    out = wall.copy()
    ny, nx = wall.shape
    k = math.ceil(radius / r)
    for x, y in points:
        row, col = math.floor((y - oy) / r), math.floor((x - ox) / r)
        rows = slice(max(0, row - k), max(0, min(ny, row + k + 1)))
        cols = slice(max(0, col - k), max(0, min(nx, col + k + 1)))
        cy = oy + (np.arange(ny)[rows] + 0.5) * r
        cx = ox + (np.arange(nx)[cols] + 0.5) * r
        near = np.hypot(cx[None, :] - x, cy[:, None] - y) <= radius
        out[rows, cols] &= ~near
    return out


def _bbox(wall: BoolArray, grid: OccupancyGrid) -> tuple[float, float, float, float]:
    """The wall cells' bounding box (x0, y0, x1, y1) in the map frame; the grid's own when it has none."""
    r = grid.resolution
    ox, oy = grid.origin
    rows, cols = np.nonzero(wall)
    if rows.size == 0:
        ny, nx = grid.shape
        return (ox, oy, ox + nx * r, oy + ny * r)
    return (ox + cols.min() * r, oy + rows.min() * r, ox + (cols.max() + 1) * r, oy + (rows.max() + 1) * r)


def _wall_cells_box(wall: BoolArray) -> Box:
    """The wall cells' bounding box in cells (rows, then columns, ends exclusive); empty when none."""
    rows, cols = np.nonzero(wall)
    if rows.size == 0:
        return (0, 0, 0, 0)
    return (int(rows.min()), int(rows.max()) + 1, int(cols.min()), int(cols.max()) + 1)


def _parts(count: int, edges: tuple[GraphEdge, ...]) -> int:
    parent = list(range(count))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for e in edges:
        parent[root(e.a)] = root(e.b)
    return len({root(i) for i in range(count)})
