"""Seeded EMC-style mazes: the 2017 maze challenge's kind of maze, a new one per seed.

A layout is a grid of square cells (pitch drawn from [cell_min, cell_max]):

* a perfect maze (randomised depth-first search) over every cell but two,
  plus ``extra_openings`` removed walls, each of which closes a loop;
* an open space: a block of cells about ``open_space`` metres square with
  its inner walls removed;
* the exit: cell X on the outer edge with its outer wall removed, and the
  door between X and its neighbour D. D is a dead end whose only opening,
  to P, is opposite the door, so from the maze the door looks like the end
  wall of a dead-end corridor (end wall = one cell, 1.0-1.5 m; side walls
  one cell long). X and D are kept out of the perfect maze, the loops and
  the open space, so X is reachable only through the door: the door is on
  every way out, as the rules have it.

The world is the layout with every wall post moved by up to ``jitter`` and
the whole rotated by a few degrees, so walls are only roughly axis aligned.
The start is a cell centre at least ``start_door_distance`` from the door,
the robot at the origin with heading 0, the layout turned so that the
robot faces along an open side of its cell (to within the rotation).

``python -m sim.generate --seed N OUT.toml`` (or ``OUT.pgm``) writes one.
"""

from __future__ import annotations

import argparse
import dataclasses
import math
import shlex
import sys
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pico.maze import Door, Finish, FinishKind, World
from pico.types import FloatArray, Pose2D
from sim.config import GeneratorConfig

Cell = tuple[int, int]  # (column, row): column grows along the layout's +u, row along +v
Edge = frozenset[Cell]  # two neighbouring cells, or a cell and an outside cell for the outer wall

# Sides in counter-clockwise order; side k faces the angle k * 90 degrees.
SIDES: tuple[Cell, ...] = ((1, 0), (0, 1), (-1, 0), (0, -1))


@dataclass(frozen=True, slots=True)
class Layout:
    """A maze on a grid, before jitter and rotation. ``open`` edges have no wall."""

    cols: int
    rows: int
    cell: float
    open: frozenset[Edge]
    door: Edge  # D-X: a door instead of a wall
    exit: Edge  # X and the outside cell beyond its outer wall
    dead_end: Cell  # D
    entrance: Cell  # P, D's only open neighbour, opposite the door
    start: Cell
    start_side: int  # index into SIDES the robot faces
    open_space: tuple[Cell, ...]

    def inside(self, c: Cell) -> bool:
        return 0 <= c[0] < self.cols and 0 <= c[1] < self.rows

    def neighbours(self, c: Cell) -> list[Cell]:
        """Cells reachable from ``c`` in one step through an open edge (doors closed)."""
        out = []
        for dc, dr in SIDES:
            n = (c[0] + dc, c[1] + dr)
            if self.inside(n) and frozenset((c, n)) in self.open:
                out.append(n)
        return out


def _step(c: Cell, side: int) -> Cell:
    return (c[0] + SIDES[side][0], c[1] + SIDES[side][1])


def generate(seed: int, cfg: GeneratorConfig) -> World:
    """The maze of ``seed``: the same seed and config give the identical world."""
    rng = np.random.default_rng(seed)
    layout = generate_layout(rng, cfg)
    return layout_to_world(layout, rng, cfg, name=f"generated-{seed}", source=f"generated seed {seed}")


def generate_layout(rng: np.random.Generator, cfg: GeneratorConfig) -> Layout:
    cols, rows = cfg.cols, cfg.rows
    cell = float(rng.uniform(min(cfg.cell_min, cfg.cell_max), max(cfg.cell_min, cfg.cell_max)))

    def inside(c: Cell) -> bool:
        return 0 <= c[0] < cols and 0 <= c[1] < rows

    # The exit cell X on the edge, its outer side, and the direction from X through D to P.
    choices = []
    for c in range(cols):
        for r in range(rows):
            x = (c, r)
            outer = [s for s in range(4) if not inside(_step(x, s))]
            for s_out in outer:
                for s_in in range(4):
                    d = _step(x, s_in)
                    if inside(d) and inside(_step(d, s_in)):
                        choices.append((x, s_out, s_in))
    x, s_out, s_in = choices[int(rng.integers(len(choices)))]
    d = _step(x, s_in)
    p = _step(d, s_in)

    open_edges = _perfect_maze(rng, cols, rows, exclude={x, d}, root=p)
    open_edges.add(frozenset((d, p)))
    reserved = {x, d}

    block = _open_space(rng, cols, rows, cell=cell, side_m=cfg.open_space, reserved=reserved)
    for a in block:
        for side in (0, 1):
            b = _step(a, side)
            if b in block:
                open_edges.add(frozenset((a, b)))

    closed = sorted(
        (tuple(sorted(e)) for e in _interior_edges(cols, rows) if e not in open_edges and not (e & reserved)),
    )
    count = min(cfg.extra_openings, len(closed))
    for i in sorted(rng.choice(len(closed), size=count, replace=False).tolist()):
        open_edges.add(frozenset(closed[i]))

    layout = Layout(
        cols=cols,
        rows=rows,
        cell=cell,
        open=frozenset(open_edges),
        door=frozenset((d, x)),
        exit=frozenset((x, _step(x, s_out))),
        dead_end=d,
        entrance=p,
        start=p,  # placeholder until the start is chosen on the finished maze
        start_side=0,
        open_space=tuple(sorted(block)),
    )
    start, side = _start(rng, layout, reserved | block, cfg.start_door_distance)
    return dataclasses.replace(layout, start=start, start_side=side)


def _interior_edges(cols: int, rows: int) -> list[Edge]:
    edges = []
    for c in range(cols):
        for r in range(rows):
            if c + 1 < cols:
                edges.append(frozenset(((c, r), (c + 1, r))))
            if r + 1 < rows:
                edges.append(frozenset(((c, r), (c, r + 1))))
    return edges


def _perfect_maze(
    rng: np.random.Generator, cols: int, rows: int, exclude: set[Cell], root: Cell
) -> set[Edge]:
    """Randomised depth-first search: a spanning tree of the grid without ``exclude``."""
    visited = {root}
    stack = [root]
    edges: set[Edge] = set()
    while stack:
        here = stack[-1]
        fresh = [
            n
            for n in (_step(here, s) for s in range(4))
            if 0 <= n[0] < cols and 0 <= n[1] < rows and n not in visited and n not in exclude
        ]
        if not fresh:
            stack.pop()
            continue
        nxt = fresh[int(rng.integers(len(fresh)))]
        edges.add(frozenset((here, nxt)))
        visited.add(nxt)
        stack.append(nxt)
    if len(visited) != cols * rows - len(exclude):
        raise RuntimeError("the maze grid is disconnected by the exit cells (grid too small?)")
    return edges


def _open_space(
    rng: np.random.Generator, cols: int, rows: int, *, cell: float, side_m: float, reserved: set[Cell]
) -> set[Cell]:
    """A k x k block of cells about ``side_m`` square that avoids the reserved cells (may be empty)."""
    k = max(2, round(side_m / cell)) if side_m > 0 else 0
    if k == 0 or k >= min(cols, rows):
        return set()
    spots = [
        (c, r)
        for c in range(cols - k + 1)
        for r in range(rows - k + 1)
        if not any((c + i, r + j) in reserved for i in range(k) for j in range(k))
    ]
    if not spots:
        return set()
    c0, r0 = spots[int(rng.integers(len(spots)))]
    return {(c0 + i, r0 + j) for i in range(k) for j in range(k)}


def _start(
    rng: np.random.Generator, layout: Layout, avoid: set[Cell], min_door_distance: float
) -> tuple[Cell, int]:
    """A start cell far from the door (by path, among those far enough by distance) and a side to face."""
    (dc, dr), (xc, xr) = sorted(layout.door)
    door_centre = np.array([(dc + xc + 1) * 0.5, (dr + xr + 1) * 0.5]) * layout.cell
    hops = _hops_from(layout, layout.dead_end)
    far = []
    for cell, h in hops.items():
        centre = (np.array(cell, dtype=np.float64) + 0.5) * layout.cell
        if cell not in avoid and float(np.hypot(*(centre - door_centre))) >= min_door_distance:
            far.append((h, cell))
    if not far:
        raise RuntimeError("no start cell far enough from the door: enlarge the maze")
    far.sort()
    cut = far[len(far) // 2][0]  # the farther half by path, so the robot has a maze to solve
    candidates = [c for h, c in far if h >= cut]
    start = candidates[int(rng.integers(len(candidates)))]
    sides = [s for s in range(4) if _step(start, s) in layout.neighbours(start)]
    return start, sides[int(rng.integers(len(sides)))]


def _hops_from(layout: Layout, origin: Cell) -> dict[Cell, int]:
    hops = {origin: 0}
    queue = deque([origin])
    while queue:
        here = queue.popleft()
        for n in layout.neighbours(here):
            if n not in hops:
                hops[n] = hops[here] + 1
                queue.append(n)
    return hops


def layout_to_world(
    layout: Layout, rng: np.random.Generator, cfg: GeneratorConfig, name: str, source: str
) -> World:
    """Walls between jittered posts, the whole turned so the robot starts at the origin facing +x."""
    posts = np.indices((layout.cols + 1, layout.rows + 1), dtype=np.float64).transpose(1, 2, 0) * layout.cell
    posts += rng.uniform(-cfg.jitter, cfg.jitter, size=posts.shape)
    sign = 1.0 if rng.random() < 0.5 else -1.0
    rotation = sign * math.radians(float(rng.uniform(cfg.rotation_min, cfg.rotation_max)))
    start_centre = (np.array(layout.start, dtype=np.float64) + 0.5) * layout.cell
    turn = rotation - layout.start_side * 0.5 * math.pi
    c, s = math.cos(turn), math.sin(turn)
    rot = np.array([[c, -s], [s, c]])
    points = (posts - start_centre) @ rot.T

    walls = []
    for edge in _all_edges(layout.cols, layout.rows):
        if edge in layout.open or edge in (layout.door, layout.exit):
            continue
        a, b = _edge_posts(edge)
        walls.append(_extended(points[a], points[b], cfg.wall_thickness))
    da, db = _edge_posts(layout.door)
    (x0, y0), (x1, y1) = points[da].tolist(), points[db].tolist()
    door = Door(x0, y0, x1, y1, cfg.door_thickness)
    return World(
        name=name,
        walls=np.array(walls),
        doors=(door,),
        start=Pose2D(0.0, 0.0, 0.0),
        finish=Finish(FinishKind.OUTSIDE_BBOX, margin=0.0),
        source=source,
        meta={
            "format": "generated",
            "cells": f"{layout.cols}x{layout.rows}",
            "cell_m": f"{layout.cell:.4f}",
            "rotation_deg": f"{math.degrees(rotation):.3f}",
        },
    )


def _all_edges(cols: int, rows: int) -> list[Edge]:
    """Every interior edge and every outer-wall edge (a cell with the outside cell beyond it)."""
    edges = _interior_edges(cols, rows)
    for c in range(cols):
        edges += [frozenset(((c, 0), (c, -1))), frozenset(((c, rows - 1), (c, rows)))]
    for r in range(rows):
        edges += [frozenset(((0, r), (-1, r))), frozenset(((cols - 1, r), (cols, r)))]
    return edges


def _edge_posts(edge: Edge) -> tuple[tuple[int, int], tuple[int, int]]:
    """The two post indices at the ends of the wall between two neighbouring cells."""
    (c0, r0), (c1, r1) = sorted(edge)
    if c0 != c1:  # side by side: the wall is the vertical line at column c1
        return (c1, r0), (c1, r0 + 1)
    return (c0, r1), (c0 + 1, r1)


def _extended(a: FloatArray, b: FloatArray, thickness: float) -> list[float]:
    """A wall row from post a to post b, both ends pushed out by half the thickness to close corners."""
    u = (b - a) / float(np.hypot(*(b - a)))
    p0, p1 = a - 0.5 * thickness * u, b + 0.5 * thickness * u
    return [float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1]), thickness]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m sim.generate", description="Write a seeded EMC-style maze."
    )
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--name", help="the world's name (default: generated-SEED)")
    parser.add_argument("out", type=Path, help="a .toml world or a .pgm heightmap")
    args = parser.parse_args(argv)

    from pico.errors import UserError
    from sim.config import default_sim_run_config
    from sim.formats.heightmap import write_heightmap
    from sim.formats.pico_toml import world_to_toml

    cfg = default_sim_run_config().sim
    world = generate(args.seed, cfg.generator)
    if args.name:
        world = dataclasses.replace(world, name=args.name)
    name_option = f" --name {shlex.quote(args.name)}" if args.name else ""
    settings = ", ".join(f"{k}={getattr(cfg.generator, k)}" for k in cfg.generator.__dataclass_fields__)
    header = (
        f"Generated by: python -m sim.generate --seed {args.seed}{name_option} {args.out}\n"
        f"with [sim.generator] {settings}\n"
        "Regenerate rather than edit: the generator guarantees the door is on the only way out."
    )
    try:
        if args.out.suffix.lower() == ".pgm":
            write_heightmap(world, args.out, cfg.heightmap.resolution, comment=header)
        else:
            args.out.write_text(world_to_toml(world, header), encoding="utf-8")
    except (OSError, UserError) as exc:
        print(f"python -m sim.generate: {exc}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
