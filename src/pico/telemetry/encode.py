"""pico's values as Foxglove's well-known messages (pure: values in, messages out).

Every builder is cheap enough to run on the control loop: the per-beam work
is one vectorised mask and one ``tolist``; the rest is a handful of small
objects that foxglove-sdk encodes in Rust.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from collections.abc import Sequence

import numpy as np
from foxglove.messages import (
    ArrowPrimitive,
    Color,
    CubePrimitive,
    FrameTransform,
    FrameTransforms,
    Grid,
    LinePrimitive,
    LinePrimitiveLineType,
    Log,
    LogLevel,
    PackedElementField,
    PackedElementFieldNumericType,
    Point3,
    Pose,
    PosesInFrame,
    Quaternion,
    SceneEntity,
    SceneUpdate,
    SpherePrimitive,
    TextPrimitive,
    Timestamp,
    Vector2,
    Vector3,
)

from pico.maze import World, door_rows
from pico.telemetry import probe, wire
from pico.telemetry import topics as t
from pico.types import LaserScan, Pose2D

WALL_HEIGHT = 0.3  # m: tall enough to read as walls in 3D, low enough to see over
NODE_SIZE = 0.08  # m: sphere diameter of a node
SPACE_ARROW_MAX = 1.5  # m: longer free space is drawn this long
DEG90 = 0.5 * math.pi
UNROTATED = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
NODE_BOX = Vector3(x=NODE_SIZE, y=NODE_SIZE, z=NODE_SIZE)

COLOURS = {
    "wall": Color(r=0.55, g=0.57, b=0.62, a=1.0),
    "world_door": Color(r=0.95, g=0.55, b=0.1, a=0.9),
    "segment": Color(r=1.0, g=0.85, b=0.1, a=1.0),
    "corner": Color(r=0.9, g=0.15, b=0.15, a=1.0),
    "end": Color(r=0.2, g=0.45, b=1.0, a=1.0),
    "node": Color(r=0.8, g=0.3, b=0.9, a=1.0),
    "door": Color(r=0.1, g=0.85, b=0.3, a=1.0),
    "door_side": Color(r=0.1, g=0.6, b=0.25, a=0.8),
    "free": Color(r=0.2, g=0.8, b=0.3, a=0.7),
    "blocked": Color(r=0.9, g=0.25, b=0.2, a=0.7),
    "robot": Color(r=0.25, g=0.55, b=1.0, a=0.5),
    "truth": Color(r=0.2, g=0.2, b=0.2, a=0.35),
}

_LOG_LEVELS = (
    (logging.CRITICAL, LogLevel.Fatal),
    (logging.ERROR, LogLevel.Error),
    (logging.WARNING, LogLevel.Warning),
    (logging.INFO, LogLevel.Info),
)


def nanoseconds(stamp: float) -> int:
    """Seconds (loop time) as integer nanoseconds, the unit of MCAP log times."""
    return max(0, round(stamp * 1e9))


def timestamp(stamp: float) -> Timestamp:
    sec, nsec = divmod(nanoseconds(stamp), 1_000_000_000)
    return Timestamp(sec, nsec)


def yaw_quaternion(a: float) -> Quaternion:
    return Quaternion(x=0.0, y=0.0, z=math.sin(0.5 * a), w=math.cos(0.5 * a))


def pose(p: Pose2D, z: float = 0.0) -> Pose:
    return Pose(position=Vector3(x=p.x, y=p.y, z=z), orientation=yaw_quaternion(p.a))


def poses_in_frame(frame: str, poses: Sequence[Pose2D], stamp: float) -> PosesInFrame:
    return PosesInFrame(timestamp=timestamp(stamp), frame_id=frame, poses=[pose(p) for p in poses])


def laser_scan(scan: LaserScan, stamp: float) -> bytes:
    """The scan in base_link as foxglove.LaserScan wire bytes; beams without a return become NaN.

    (A 2017-style miss reads ~0 m and would otherwise be a point on the robot.)
    Foxglove spaces the beams evenly from start_angle to end_angle, so the end
    angle is derived from the beam count rather than taken from angle_max.
    """
    ranges = scan.ranges.astype("<f8")
    # NaN compares false, so it stays NaN; +-inf and 0 fall outside [range_min, range_max].
    ranges[(ranges < scan.range_min) | (ranges > scan.range_max)] = np.nan
    end = scan.angle_min + scan.angle_increment * max(0, scan.ranges.size - 1)
    return wire.laser_scan_bytes(nanoseconds(stamp), t.BASE, scan.angle_min, end, ranges)


SPACE_POSES = tuple(
    pose(Pose2D(0.0, 0.0, heading), 0.1) for heading in (DEG90, 0.0, -DEG90)
)  # left, front, right


def transforms(items: Sequence[tuple[str, str, Pose2D]], stamp: float) -> FrameTransforms:
    """Each (parent, child, pose of child in parent) at ``stamp``, as one message."""
    ts = timestamp(stamp)
    return FrameTransforms(
        transforms=[
            FrameTransform(
                timestamp=ts,
                parent_frame_id=parent,
                child_frame_id=child,
                translation=Vector3(x=p.x, y=p.y, z=0.0),
                rotation=yaw_quaternion(p.a),
            )
            for parent, child, p in items
        ]
    )


def _point(x: float, y: float, z: float = 0.0) -> Point3:
    return Point3(x=x, y=y, z=z)


def _lines(lines: Sequence[probe.Line], colour: str, thickness: float) -> LinePrimitive:
    points = []
    for x0, y0, x1, y1 in lines:
        points += [_point(x0, y0, 0.02), _point(x1, y1, 0.02)]
    return LinePrimitive(
        type=LinePrimitiveLineType.LineList, thickness=thickness, points=points, color=COLOURS[colour]
    )


def _entity(entity_id: str, frame: str, stamp: float | Timestamp, **primitives: object) -> SceneEntity:
    ts = stamp if isinstance(stamp, Timestamp) else timestamp(stamp)
    return SceneEntity(timestamp=ts, frame_id=frame, id=entity_id, **primitives)  # type: ignore[arg-type]


def _at(x: float, y: float, z: float) -> Pose:
    """A pose without rotation (a sphere, a label): the quaternion is a shared constant."""
    return Pose(position=Vector3(x=x, y=y, z=z), orientation=UNROTATED)


def percept_scene(percept: object, stamp: float) -> SceneUpdate:
    """Segments, nodes, doors and free space of one scan, in base_link at the scan's time.

    Every entity is sent each time, empty when there is nothing, so that a
    door seen a moment ago does not linger in the view.
    """
    percept = probe.percept_of(percept)
    ts = timestamp(stamp)  # one for every entity of the scene
    nodes_by_kind: dict[str, list[probe.NodeView]] = {"corner": [], "end": []}
    for node in probe.nodes(percept):
        nodes_by_kind.setdefault(node.kind, []).append(node)
    entities = [
        _entity(t.ENTITY_SEGMENTS, t.BASE, ts, lines=[_lines(probe.segments(percept), "segment", 0.03)])
    ]
    for kind, found in nodes_by_kind.items():
        colour = COLOURS.get(kind, COLOURS["node"])
        spheres = [SpherePrimitive(pose=_at(n.x, n.y, 0.05), size=NODE_BOX, color=colour) for n in found]
        entities.append(_entity(f"{t.ENTITY_NODES}.{kind}", t.BASE, ts, spheres=spheres))
    doors = probe.doors(percept)
    door_texts = [
        TextPrimitive(
            pose=_at(0.5 * (d.end_wall[0] + d.end_wall[2]), 0.5 * (d.end_wall[1] + d.end_wall[3]), 0.3),
            billboard=True,
            font_size=14.0,
            scale_invariant=True,
            color=COLOURS["door"],
            text=f"door {d.width:.2f} m",
        )
        for d in doors
    ]
    door_lines = [
        _lines([d.end_wall for d in doors], "door", 0.08),
        _lines([s for d in doors for s in d.side_walls], "door_side", 0.04),
    ]
    entities.append(_entity(t.ENTITY_DOORS, t.BASE, ts, lines=door_lines, texts=door_texts))
    space = probe.space(percept)
    arrows = []
    if space is not None:
        for heading, free, dist in zip(SPACE_POSES, space.free, space.distance, strict=True):
            length = max(0.1, min(SPACE_ARROW_MAX, dist))
            arrows.append(
                ArrowPrimitive(
                    pose=heading,
                    shaft_length=0.8 * length,
                    shaft_diameter=0.03,
                    head_length=0.2 * length,
                    head_diameter=0.08,
                    color=COLOURS["free" if free else "blocked"],
                )
            )
    entities.append(_entity(t.ENTITY_SPACE, t.BASE, ts, arrows=arrows))
    return SceneUpdate(entities=entities)


def _cubes(rows: np.ndarray, colour: str) -> list[CubePrimitive]:
    cubes = []
    for x0, y0, x1, y1, thickness in np.asarray(rows, dtype=np.float64).reshape(-1, 5):
        length = math.hypot(x1 - x0, y1 - y0)
        centre = Pose2D(0.5 * (x0 + x1), 0.5 * (y0 + y1), math.atan2(y1 - y0, x1 - x0) if length > 0 else 0.0)
        cubes.append(
            CubePrimitive(
                pose=pose(centre, 0.5 * WALL_HEIGHT),
                # A zero-length wall is a square post of side ``thickness`` (pico.maze).
                size=Vector3(x=max(length, thickness), y=thickness, z=WALL_HEIGHT),
                color=COLOURS[colour],
            )
        )
    return cubes


def world_scene(world: World, stamp: float, opened: frozenset[int] = frozenset()) -> SceneUpdate:
    """The maze: walls and the doors not in ``opened`` (indices) as boxes in the world frame."""
    closed = tuple(d for i, d in enumerate(world.doors) if i not in opened)
    return SceneUpdate(
        entities=[
            _entity(t.ENTITY_WALLS, t.WORLD, stamp, cubes=_cubes(world.walls, "wall")),
            _entity(t.ENTITY_WORLD_DOORS, t.WORLD, stamp, cubes=_cubes(door_rows(closed), "world_door")),
        ]
    )


def robot_scene(footprint: tuple[float, float], stamp: float, with_truth: bool) -> SceneUpdate:
    """PICO's box in base_link (where it believes it is) and in truth (where it is)."""
    size = Vector3(x=footprint[0], y=footprint[1], z=0.25)
    frames = [(t.BASE, "robot"), (t.TRUTH, "truth")] if with_truth else [(t.BASE, "robot")]
    return SceneUpdate(
        entities=[
            _entity(
                f"footprint.{frame}",
                frame,
                stamp,
                frame_locked=True,
                cubes=[CubePrimitive(pose=pose(Pose2D(), 0.125), size=size, color=COLOURS[colour])],
            )
            for frame, colour in frames
        ]
    )


def occupancy_grid(grid: probe.GridView, stamp: float) -> Grid:
    """The map as a uint8 occupancy grid (0..100 percent, 255 unknown), ROS-map style."""
    p = np.asarray(grid.probabilities, dtype=np.float64)
    cells = np.where(np.isfinite(p), np.clip(np.rint(p * 100.0), 0, 100), 255).astype(np.uint8)
    cols = cells.shape[1]
    return Grid(
        timestamp=timestamp(stamp),
        frame_id=t.MAP,
        pose=pose(Pose2D(grid.origin[0], grid.origin[1])),
        column_count=cols,
        cell_size=Vector2(x=grid.resolution, y=grid.resolution),
        row_stride=cols,
        cell_stride=1,
        fields=[PackedElementField(name="occupancy", offset=0, type=PackedElementFieldNumericType.Uint8)],
        data=np.ascontiguousarray(cells).tobytes(),
    )


def log_entry(record: logging.LogRecord, stamp: float) -> Log:
    level = next((lv for threshold, lv in _LOG_LEVELS if record.levelno >= threshold), LogLevel.Debug)
    return Log(
        timestamp=timestamp(stamp),
        level=level,
        message=record.getMessage(),
        name=record.name,
        file=record.pathname,
        line=record.lineno,
    )


def json_record(value: object) -> dict[str, object]:
    """``json_value`` as a JSON object (what a JSON channel carries): a non-dataclass is wrapped."""
    out = json_value(value)
    return out if isinstance(out, dict) else {"kind": type(value).__name__, "value": out}


def json_value(value: object) -> object:
    """A dataclass (an intent, a twist) as plain JSON data, tagged with its kind; enums by value."""
    if dataclasses.is_dataclass(value) and not isinstance(value, type):
        out: dict[str, object] = {"kind": type(value).__name__}
        for f in dataclasses.fields(value):
            out[f.name] = json_value(getattr(value, f.name))
        return out
    if isinstance(value, (bool, int, str)) or value is None:
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, (tuple, list)):
        return [json_value(v) for v in value]
    return probe.label(value)
