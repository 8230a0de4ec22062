"""Micromouse maze text files (the "o---o" format of micromouseonline/mazefiles).

A maze W cells wide and H cells tall is 2H+1 lines of 4W+1 characters. Even
lines hold posts ``o`` with ``---`` (a wall) or three spaces between them;
odd lines hold ``|`` (a wall) or a space every four columns, and cell
markers (``S`` start, ``G`` goal) at the cell centres. The file's first line
is the north edge and cell (0, 0), the start, is the south-west corner.

World frame: **north is +x** and west is +y, so facing north is heading 0,
as at an EMC heightmap's start. The world origin is the centre of the goal
region, where the robot starts: the "escape" task, the maze-challenge
situation of being inside and having to get out. The goal region is the
cells marked ``G`` (the classic centre 2x2, or a half-size maze's goal
rectangle); a file with no ``G`` uses the centre 2x2 by the classic
convention. The exit is the start cell's south wall, opened; the attempt
finishes with the whole robot outside the walls' bounding box.

The maze is scaled to PICO: ``pitch`` metres per cell and walls
``wall_thickness`` thick. Walls on one line are merged into one segment
per run, and every segment is extended by half the thickness at both ends
so that corners and T-junctions are closed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pico.errors import WorldError
from pico.maze import Finish, FinishKind, World
from pico.types import FloatArray, Pose2D
from sim.config import MicromouseConfig
from sim.formats.raster import BoolArray, row_runs


@dataclass(frozen=True, slots=True)
class MazeGrid:
    """A parsed maze in the file's orientation: index 0 is the file's top (north).

    ``horizontal[k, i]``: a wall on post line k (0 = north edge) above cell column i.
    ``vertical[k, i]``: a wall on cell line k left of post column i (0 = west edge).
    Cells are (east, north) with (0, 0) in the south-west corner.
    """

    width: int
    height: int
    horizontal: BoolArray  # (height + 1, width)
    vertical: BoolArray  # (height, width + 1)
    starts: tuple[tuple[int, int], ...]
    goals: tuple[tuple[int, int], ...]


def load_micromouse(path: Path, cfg: MicromouseConfig) -> World:
    try:
        text = path.read_bytes().decode("utf-8")
    except OSError as exc:
        raise WorldError(f"cannot read the maze file ({exc.strerror})", source=str(path)) from None
    except UnicodeDecodeError:
        raise WorldError(
            "not a text maze file (binary .maz files are not supported)", source=str(path)
        ) from None
    grid = parse_maze(text, str(path))
    return escape_world(grid, cfg, name=path.stem, source=str(path))


def parse_maze(text: str, source: str) -> MazeGrid:
    lines = text.replace("\r\n", "\n").replace("\r", "\n").split("\n")
    while lines and not lines[-1].strip():
        lines.pop()
    if len(lines) < 3 or len(lines) % 2 == 0:
        raise WorldError(
            f"expected 2 x height + 1 lines (odd, at least 3), found {len(lines)}", source=source
        )
    chars = len(lines[0])
    if chars < 5 or (chars - 1) % 4:
        raise WorldError(
            f"expected 4 x width + 1 characters per line, found {chars}", source=source, where="line 1"
        )
    for number, line in enumerate(lines, start=1):
        if len(line) != chars:
            raise WorldError(
                f"ragged maze: {len(line)} characters where line 1 has {chars}",
                source=source,
                where=f"line {number}",
            )
    width, height = (chars - 1) // 4, (len(lines) - 1) // 2
    table = np.array([list(line) for line in lines])
    posts = table[0::2]
    cells = table[1::2]
    spans = posts[:, 1:].reshape(height + 1, width, 4)[:, :, :3]
    horizontal = (spans == "-").all(axis=2)
    _reject(~horizontal & ~(spans == " ").all(axis=2), "a wall is '---' or three spaces", source, 0, 1)
    bars = cells[:, 0::4]
    vertical = bars == "|"
    _reject(~vertical & (bars != " "), "a wall here is '|' or a space", source, 1, 0)
    inner = cells[:, 1:].reshape(height, width, 4)[:, :, :3]
    _reject(
        (inner[:, :, 0] != " ") | (inner[:, :, 2] != " "),
        "inside a cell only the centre holds a mark",
        source,
        1,
        1,
    )
    marks = inner[:, :, 1]
    _reject(~np.isin(marks, [" ", "S", "G"]), "a cell mark is S, G or a space", source, 1, 2)
    return MazeGrid(
        width=width,
        height=height,
        horizontal=horizontal,
        vertical=vertical,
        starts=_cells_marked(marks, "S", height),
        goals=_cells_marked(marks, "G", height),
    )


def _reject(bad: BoolArray, expected: str, source: str, line0: int, col0: int) -> None:
    """Raise for the first True in ``bad``, a grid sampled every 2 lines and 4 columns."""
    if bad.any():
        k, i = (int(v) for v in np.argwhere(bad)[0])
        raise WorldError(
            expected, source=source, where=f"line {line0 + 2 * k + 1}, column {col0 + 4 * i + 1}"
        )


def _cells_marked(marks: npt.NDArray[np.str_], mark: str, height: int) -> tuple[tuple[int, int], ...]:
    rows, cols = np.nonzero(marks == mark)
    return tuple((int(i), height - 1 - int(k)) for k, i in zip(rows, cols, strict=True))


def escape_world(grid: MazeGrid, cfg: MicromouseConfig, name: str, source: str) -> World:
    """The "escape" task: start in the goal facing north, leave through the opened start cell."""
    if len(grid.starts) > 1:
        raise WorldError(f"{len(grid.starts)} cells are marked S; a maze has one start", source=source)
    start_cell = grid.starts[0] if grid.starts else (0, 0)  # the format's start is the south-west cell
    if start_cell[1] != 0:
        raise WorldError(
            f"start cell {start_cell} is not on the south edge: the escape task opens its south wall",
            source=source,
        )
    horizontal = grid.horizontal.copy()
    horizontal[grid.height, start_cell[0]] = False  # the post line at the file's bottom is the south edge
    east0, east1, north0, north1 = _goal_bounds(grid, source)
    centre_east, centre_north = 0.5 * (east0 + east1), 0.5 * (north0 + north1)
    # Runs in grid units: horizontal walls along east, vertical walls along north.
    line, first, after = row_runs(horizontal)
    h_north = (grid.height - line).astype(np.float64)
    h_rows = np.stack([first, h_north, after, h_north], axis=1).astype(np.float64)
    col, first_k, after_k = row_runs(np.ascontiguousarray(grid.vertical.T))
    v_east = col.astype(np.float64)
    v_rows = np.stack([v_east, grid.height - after_k, v_east, grid.height - first_k], axis=1).astype(
        np.float64
    )
    walls = _to_world(np.concatenate([h_rows, v_rows]), centre_east, centre_north, cfg)
    return World(
        name=name,
        walls=walls,
        doors=(),
        start=Pose2D(0.0, 0.0, 0.0),
        finish=Finish(FinishKind.OUTSIDE_BBOX, margin=0.0),
        source=source,
        meta={
            "format": "micromouse",
            "cells": f"{grid.width}x{grid.height}",
            "start_cell": f"{start_cell[0]},{start_cell[1]}",
            "goal_cells": f"{east0},{north0}..{east1 - 1},{north1 - 1}",
        },
    )


def _goal_bounds(grid: MazeGrid, source: str) -> tuple[int, int, int, int]:
    """(east0, east1, north0, north1), ends exclusive, of the goal region."""
    if grid.goals:
        east = [g[0] for g in grid.goals]
        north = [g[1] for g in grid.goals]
        return min(east), max(east) + 1, min(north), max(north) + 1
    if grid.width < 2 or grid.height < 2:
        raise WorldError("no goal (G) is marked and the maze is too small for a centre 2x2", source=source)
    e0, n0 = (grid.width - 1) // 2, (grid.height - 1) // 2
    return e0, e0 + 2 - grid.width % 2, n0, n0 + 2 - grid.height % 2


def _to_world(
    grid_rows: FloatArray, centre_east: float, centre_north: float, cfg: MicromouseConfig
) -> FloatArray:
    """Grid segments (east0, north0, east1, north1) to thick world rows, ends extended.

    Each grid segment runs from its lower to its higher coordinate, so pushing
    the first end back and the second forward by half the thickness closes
    the corners.
    """
    e0, n0, e1, n1 = grid_rows.T
    half = 0.5 * cfg.wall_thickness / cfg.pitch
    along_east = n0 == n1
    e0 = np.where(along_east, e0 - half, e0)
    e1 = np.where(along_east, e1 + half, e1)
    n0 = np.where(along_east, n0, n0 - half)
    n1 = np.where(along_east, n1, n1 + half)
    x0, x1 = (n0 - centre_north) * cfg.pitch, (n1 - centre_north) * cfg.pitch
    y0, y1 = -(e0 - centre_east) * cfg.pitch, -(e1 - centre_east) * cfg.pitch
    thickness = np.full(x0.shape, cfg.wall_thickness)
    return np.stack([x0, y0, x1, y1, thickness], axis=1)
