"""What the recorder recognises in a percept and a controller, by shape rather than by type.

The recorder must not break, nor force an import cycle, when perception or
the controller change: it looks for attributes of a known shape and records
what it finds. Anything it does not recognise is left out, never an error.

A percept (``pico.perception.pipeline.Percept``; the value the perception
stage publishes, or that value's ``percept`` attribute) is read as:
  ``segments``  items with x0, y0, x1, y1           straight walls, robot frame
  ``nodes``     items with location.x/.y (or x, y) and a ``type`` (enum or str)
  ``doors``     items with ``end_wall`` (x0, y0, x1, y1), optional ``side_walls``, ``width``
  ``space``     an object with left/front/right (bool) and *_distance (m)

A controller may offer, as attributes or properties (all optional):
  ``pose_estimate``  a Pose2D in the map frame (else odometry stands in for it)
  ``state``          the task manager's state (an enum or a str); also found on
                     ``controller.manager`` or ``controller.tasks``
  ``occupancy``      an object with ``resolution`` (m per cell), ``origin``
                     ((x, y) of cell [0, 0]'s corner in the map frame) and a 2-D
                     ``probabilities`` array (0..1, NaN = unknown), rows along y
  ``planned_path``   a sequence of Pose2D or (x, y) in the map frame
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from pico.types import FloatArray, Pose2D

Line = tuple[float, float, float, float]
SIDES = ("left", "front", "right")


@dataclass(frozen=True, slots=True)
class NodeView:
    x: float
    y: float
    kind: str  # "corner", "end", or whatever the node's type says


@dataclass(frozen=True, slots=True)
class DoorView:
    end_wall: Line
    side_walls: tuple[Line, ...]
    width: float


@dataclass(frozen=True, slots=True)
class SpaceView:
    free: tuple[bool, bool, bool]  # left, front, right
    distance: tuple[float, float, float]


@dataclass(frozen=True, slots=True)
class GridView:
    resolution: float
    origin: tuple[float, float]
    probabilities: FloatArray  # (rows, cols), rows along +y, columns along +x


_REAL = (int, float, np.floating, np.integer)


def _num(value: object) -> float | None:
    """A finite number as float (numpy scalars too, bools not), else None."""
    if type(value) is not float:  # the common case first: this runs for every node of every scan
        if isinstance(value, bool) or not isinstance(value, _REAL):
            return None
        value = float(value)
    return value if math.isfinite(value) else None


def _nums(values: object, n: int) -> tuple[float, ...] | None:
    if not isinstance(values, (tuple, list, np.ndarray)) or len(values) != n:
        return None
    out = []
    for v in values:
        x = _num(v)
        if x is None:
            return None
        out.append(x)
    return tuple(out)


def _line(obj: object) -> Line | None:
    values = _nums(obj, 4) or _nums([getattr(obj, name, None) for name in ("x0", "y0", "x1", "y1")], 4)
    return None if values is None else (values[0], values[1], values[2], values[3])


def _items(obj: object, name: str) -> tuple[Any, ...]:
    value = getattr(obj, name, None)
    return tuple(value) if isinstance(value, (tuple, list)) else ()


def percept_of(value: object) -> object:
    """The percept inside what the perception stage published (the value itself, or its ``percept``)."""
    if any(hasattr(value, name) for name in ("segments", "nodes", "doors")):
        return value
    return getattr(value, "percept", value)


def label(value: object) -> str:
    """An enum's value, or the text of anything else."""
    return str(value.value) if isinstance(value, enum.Enum) else str(value)


def segments(percept: object) -> list[Line]:
    return [line for s in _items(percept, "segments") if (line := _line(s)) is not None]


def nodes(percept: object) -> list[NodeView]:
    found = []
    for n in _items(percept, "nodes"):
        where = getattr(n, "location", n)
        x, y = _num(getattr(where, "x", None)), _num(getattr(where, "y", None))
        if x is not None and y is not None:
            found.append(NodeView(x, y, label(getattr(n, "type", "node"))))
    return found


def doors(percept: object) -> list[DoorView]:
    found = []
    for d in _items(percept, "doors"):
        end = _line(getattr(d, "end_wall", None))
        if end is None:
            continue
        sides = tuple(s for w in _items(d, "side_walls") if (s := _line(w)) is not None)
        width = _num(getattr(d, "width", None))
        found.append(DoorView(end, sides, math.dist(end[:2], end[2:]) if width is None else width))
    return found


def space(percept: object) -> SpaceView | None:
    s = getattr(percept, "space", None)
    if s is None:
        return None
    flags = [getattr(s, side, None) for side in SIDES]
    dists = _nums([getattr(s, f"{side}_distance", None) for side in SIDES], 3)
    if dists is None or not all(isinstance(f, (bool, np.bool_)) for f in flags):
        return None
    return SpaceView((bool(flags[0]), bool(flags[1]), bool(flags[2])), (dists[0], dists[1], dists[2]))


def pose_estimate(controller: object) -> Pose2D | None:
    pose = getattr(controller, "pose_estimate", None)
    return pose if isinstance(pose, Pose2D) else None


def state(controller: object) -> str | None:
    for holder in (controller, getattr(controller, "manager", None), getattr(controller, "tasks", None)):
        value = getattr(holder, "state", None) if holder is not None else None
        if isinstance(value, (enum.Enum, str)):
            return label(value)
    return None


def occupancy(controller: object) -> GridView | None:
    grid = getattr(controller, "occupancy", None)
    if grid is None:
        return None
    resolution = _num(getattr(grid, "resolution", None))
    origin = _nums(getattr(grid, "origin", None), 2)
    cells = getattr(grid, "probabilities", None)
    if resolution is None or resolution <= 0.0 or origin is None:
        return None
    if not (isinstance(cells, np.ndarray) and cells.ndim == 2 and cells.size > 0):
        return None
    return GridView(resolution, (origin[0], origin[1]), cells)


def planned_path(controller: object) -> tuple[object, list[Pose2D]] | None:
    """The path and its identity (to tell a new plan from the same one), or None."""
    path = getattr(controller, "planned_path", None)
    if not isinstance(path, (tuple, list)):
        return None
    poses = []
    for p in path:
        if isinstance(p, Pose2D):
            poses.append(p)
        elif (xy := _nums(p[:2] if isinstance(p, (tuple, list)) else None, 2)) is not None:
            poses.append(Pose2D(xy[0], xy[1], 0.0))
    return path, poses
