"""Reading a recording back: MCAP -> the trajectories, detections and results of a run.

The ``mcap`` library reads the file; protobuf messages (Foxglove's schemas,
as foxglove-sdk wrote them) are decoded with ``mcap-protobuf-support`` from
the schemas stored in the file itself, JSON ones with ``json``. Detections
are recorded in the robot frame at the scan's time; here they are placed on
the map with the estimated pose at that time, interpolated, as the robot
itself would have placed them.
"""

from __future__ import annotations

import errno
import json
import logging
import math
import struct
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from mcap.decoder import DecoderFactory
from mcap.reader import McapReader, make_reader
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory as ProtobufDecoderFactory

from pico.errors import UserError
from pico.maze import World
from pico.telemetry import topics as t
from pico.telemetry.salvage import CUT, MCAP_MAGIC, closed, salvage
from pico.telemetry.worldmeta import world_from_json
from pico.types import FloatArray, Pose2D

# What salvage stops at (a record that does not parse, bytes that run out), and EINVAL from
# the seeking reader going to a footer before the start of a file shorter than one.
READ_ERRORS = (*CUT, OSError)

log = logging.getLogger("pico.telemetry")

NODE_MERGE = 0.05  # m: detections of one node from many scans fall within this; drawn once
DOOR_MERGE = 0.1  # m: the same for the middle of a door
SEEN_WALL_EVERY = 10  # keep the segments of one percept in this many (walls barely change between scans)


class JsonDecoderFactory(DecoderFactory):
    """JSON messages (pico's own small channels) as Python values."""

    def decoder_for(self, message_encoding: str, schema: Schema | None) -> Callable[[bytes], Any] | None:
        return json.loads if message_encoding == "json" else None


@dataclass(frozen=True, slots=True, eq=False)
class Track:
    """Poses over time: t (s), x, y (m), a (rad), sorted by t."""

    t: FloatArray
    x: FloatArray
    y: FloatArray
    a: FloatArray

    @classmethod
    def from_rows(cls, rows: list[tuple[float, float, float, float]]) -> Track:
        arr = np.array(rows, dtype=np.float64).reshape(-1, 4)
        arr = arr[np.argsort(arr[:, 0], kind="stable")]
        return cls(arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3])

    def __len__(self) -> int:
        return int(self.t.size)

    def at(self, times: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Interpolated poses at ``times`` (clamped to the ends); headings through the unwrapped angle."""
        return (
            np.interp(times, self.t, self.x),
            np.interp(times, self.t, self.y),
            np.interp(times, self.t, np.unwrap(self.a)),
        )

    def in_frame(self, frame: Pose2D) -> Track:
        """This track, given in ``frame``, expressed in the frame's parent."""
        c, s = math.cos(frame.a), math.sin(frame.a)
        return Track(
            self.t, frame.x + c * self.x - s * self.y, frame.y + s * self.x + c * self.y, self.a + frame.a
        )

    def between(self, start: float, end: float) -> Track:
        keep = (self.t >= start) & (self.t <= end)
        return Track(self.t[keep], self.x[keep], self.y[keep], self.a[keep])


EMPTY_TRACK = Track.from_rows([])


@dataclass(slots=True)
class AttemptTrace:
    number: int
    start: float  # s, on the recording's timeline
    end: float
    report: dict[str, Any] = field(default_factory=dict)


@dataclass(slots=True)
class RunTrace:
    """Everything a picture of the run needs, in one frame: the world's if there is one, else the map."""

    source: str
    run: dict[str, str]
    world: World | None
    truth: Track
    estimate: Track
    attempts: list[AttemptTrace]
    nodes: list[tuple[float, float, str]]  # merged detections: x, y, kind
    doors: list[tuple[float, float, float, float]]  # merged detected doors (end walls)
    seen_walls: list[tuple[float, float, float, float]]  # a sample of detected segments

    @property
    def collision(self) -> tuple[float, float] | None:
        for attempt in self.attempts:
            point = attempt.report.get("collision_point")
            if isinstance(point, list) and len(point) == 2:
                return (float(point[0]), float(point[1]))
        return None


def _factories() -> list[DecoderFactory]:
    return [ProtobufDecoderFactory(), JsonDecoderFactory()]


def _require_mcap(path: Path) -> None:
    """The file can be opened and begins as MCAP does; else the user's error, naming what it holds."""
    try:
        with path.open("rb") as stream:
            head = stream.read(len(MCAP_MAGIC))
    except OSError as exc:
        raise UserError(f"cannot open the recording: {exc.strerror}", source=str(path)) from exc
    if head != MCAP_MAGIC:
        raise UserError(
            f"not an MCAP recording: it starts with {head!r}, an MCAP file with {MCAP_MAGIC!r}",
            source=str(path),
        )


def open_reader(path: Path) -> tuple[McapReader, Any]:
    _require_mcap(path)
    stream = path.open("rb")
    try:
        reader = make_reader(stream, decoder_factories=_factories())
    except READ_ERRORS as exc:
        stream.close()
        raise UserError(f"not a readable MCAP recording ({_described(exc)})", source=str(path)) from exc
    return reader, stream


def _described(exc: Exception) -> str:
    # struct.error's text ("unpack requires a buffer of 8 bytes") says nothing of the file.
    short = isinstance(exc, struct.error | EOFError) or (
        isinstance(exc, OSError) and exc.errno == errno.EINVAL
    )
    return "cut short" if short else str(exc)


def decoded(path: Path, topics: Iterable[str] | None = None) -> Iterator[tuple[str, int, Any]]:
    """(topic, log time in ns, decoded message) for every message on ``topics``, in log-time order."""
    reader, stream = open_reader(path)
    try:
        for _schema, channel, message, value in reader.iter_decoded_messages(topics=topics):
            yield channel.topic, message.log_time, value
    except READ_ERRORS as exc:
        raise UserError(f"not a readable MCAP recording ({_described(exc)})", source=str(path)) from exc
    finally:
        stream.close()


def metadata(path: Path) -> dict[str, dict[str, str]]:
    reader, stream = open_reader(path)
    try:
        return {m.name: dict(m.metadata) for m in reader.iter_metadata()}
    except READ_ERRORS as exc:
        raise UserError(f"not a readable MCAP recording ({_described(exc)})", source=str(path)) from exc
    finally:
        stream.close()


def _pose_row(ns: int, msg: Any) -> tuple[float, float, float, float] | None:
    if not msg.poses:
        return None
    p = msg.poses[0]
    q = p.orientation
    yaw = 2.0 * math.atan2(q.z, q.w)  # poses are planar: a rotation about z only
    return (ns * 1e-9, p.position.x, p.position.y, yaw)


def _contents(
    path: Path, topics: list[str]
) -> tuple[dict[str, dict[str, str]], Iterable[tuple[str, int, Any]]]:
    """The metadata and the messages on ``topics``: the whole file, or what precedes a cut."""
    _require_mcap(path)
    if closed(path):
        return metadata(path), decoded(path, topics)
    found = salvage(path, _factories(), topics)
    if not found.metadata and not found.messages:
        raise UserError(
            f"not a readable MCAP recording (cut short before any record: {found.cut})", source=str(path)
        )
    last = found.messages[-1][1] * 1e-9 if found.messages else 0.0
    log.warning(
        "%s: never closed (the run was cut off); drawing what came before the cut, %d messages up to %.1f s (%s)",
        path,
        len(found.messages),
        last,
        found.cut,
    )
    return found.metadata, found.messages


def read_run(path: Path) -> RunTrace:
    meta, messages = _contents(path, [t.POSE_TRUTH, t.POSE_ESTIMATE, t.PERCEPTION])
    source = str(path)
    world = world_from_json(meta[t.META_WORLD]["json"], source) if t.META_WORLD in meta else None
    attempts = sorted(
        (_attempt(m) for name, m in meta.items() if name.startswith(t.META_RESULT + ".")),
        key=lambda a: a.number,
    )
    truth_rows: list[tuple[float, float, float, float]] = []
    estimate_rows: list[tuple[float, float, float, float]] = []
    seen: list[tuple[float, str, float, float]] = []  # t, kind, x, y (robot frame)
    door_seen: list[tuple[float, float, float, float, float]] = []
    walls_seen: list[tuple[float, float, float, float, float]] = []
    percepts = 0
    for topic, ns, msg in messages:
        if topic == t.PERCEPTION:
            stamp = ns * 1e-9
            for entity in msg.entities:
                if entity.id.startswith(t.ENTITY_NODES + "."):
                    kind = entity.id.split(".", 1)[1]
                    seen += [(stamp, kind, s.pose.position.x, s.pose.position.y) for s in entity.spheres]
                elif entity.id == t.ENTITY_DOORS and entity.lines:
                    door_seen += [(stamp, *line) for line in _line_list(entity.lines[0])]
                elif entity.id == t.ENTITY_SEGMENTS and entity.lines and percepts % SEEN_WALL_EVERY == 0:
                    walls_seen += [(stamp, *line) for line in _line_list(entity.lines[0])]
            percepts += 1
            continue
        row = _pose_row(ns, msg)
        if row is not None:
            (truth_rows if topic == t.POSE_TRUTH else estimate_rows).append(row)
    estimate = Track.from_rows(estimate_rows)
    frame = world.start if world is not None else Pose2D()
    return RunTrace(
        source=source,
        run=meta.get(t.META_RUN, {}),
        world=world,
        truth=Track.from_rows(truth_rows),
        estimate=estimate.in_frame(frame),
        attempts=attempts,
        nodes=_merged_nodes(seen, estimate, frame),
        doors=_merged_lines(door_seen, estimate, frame, DOOR_MERGE),
        seen_walls=[line for _, line in _placed_lines(walls_seen, estimate, frame)],
    )


def _attempt(meta: dict[str, str]) -> AttemptTrace:
    report = json.loads(meta.get("report", "{}"))
    return AttemptTrace(
        int(meta.get("attempt", "1")),
        float(meta.get("start", "nan")),
        float(meta.get("end", "nan")),
        report if isinstance(report, dict) else {},
    )


def _line_list(line: Any) -> list[tuple[float, float, float, float]]:
    pts = line.points
    return [(pts[i].x, pts[i].y, pts[i + 1].x, pts[i + 1].y) for i in range(0, len(pts) - 1, 2)]


def _place(
    stamps: FloatArray, x: FloatArray, y: FloatArray, estimate: Track, frame: Pose2D
) -> tuple[FloatArray, FloatArray]:
    """Robot-frame points seen at ``stamps`` -> the drawing frame, with the estimate of that time."""
    px, py, pa = estimate.at(stamps)
    c, s = np.cos(pa), np.sin(pa)
    mx, my = px + c * x - s * y, py + s * x + c * y
    fc, fs = math.cos(frame.a), math.sin(frame.a)
    return frame.x + fc * mx - fs * my, frame.y + fs * mx + fc * my


def _merged_nodes(
    seen: list[tuple[float, str, float, float]], estimate: Track, frame: Pose2D
) -> list[tuple[float, float, str]]:
    if not seen or len(estimate) == 0:
        return []
    stamps = np.array([s[0] for s in seen])
    kinds = np.array([s[1] for s in seen])
    wx, wy = _place(stamps, np.array([s[2] for s in seen]), np.array([s[3] for s in seen]), estimate, frame)
    out = []
    for kind in np.unique(kinds):
        mine = kinds == kind
        cells = np.unique(np.rint(np.stack([wx[mine], wy[mine]], axis=1) / NODE_MERGE), axis=0)
        out += [(float(cx * NODE_MERGE), float(cy * NODE_MERGE), str(kind)) for cx, cy in cells]
    return out


def _placed_lines(
    lines: list[tuple[float, float, float, float, float]], estimate: Track, frame: Pose2D
) -> list[tuple[float, tuple[float, float, float, float]]]:
    if not lines or len(estimate) == 0:
        return []
    arr = np.array(lines, dtype=np.float64)
    x0, y0 = _place(arr[:, 0], arr[:, 1], arr[:, 2], estimate, frame)
    x1, y1 = _place(arr[:, 0], arr[:, 3], arr[:, 4], estimate, frame)
    return [
        (float(st), (float(a), float(b), float(c), float(d)))
        for st, a, b, c, d in zip(arr[:, 0], x0, y0, x1, y1, strict=True)
    ]


def _merged_lines(
    lines: list[tuple[float, float, float, float, float]], estimate: Track, frame: Pose2D, merge: float
) -> list[tuple[float, float, float, float]]:
    """One line per place: lines whose middles fall in the same ``merge`` cell are one."""
    kept: dict[tuple[int, int], tuple[float, float, float, float]] = {}
    for _, (x0, y0, x1, y1) in _placed_lines(lines, estimate, frame):
        key = (round(0.5 * (x0 + x1) / merge), round(0.5 * (y0 + y1) / merge))
        kept.setdefault(key, (x0, y0, x1, y1))
    return list(kept.values())
