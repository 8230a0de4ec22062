"""A picture of a run (or of a world alone) as a PNG, with Pillow.

Top-down, with the EMC convention: world +x points up the image and +y to
the left, as in the simulator's heightmaps (a micromouse maze's north is
up). Drawn back to front: walls and doors of the world (or, for a real run,
a sample of the walls the robot saw), the reference path, detected doors and
nodes, the estimated then the true trajectory, the collision point, the
start; a header above names the run and gives each attempt's result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt
from PIL import Image, ImageDraw, ImageFont

from pico.errors import UserError
from pico.maze import FinishKind, World, door_rows, wall_rectangles
from pico.telemetry.readback import EMPTY_TRACK, RunTrace, Track
from pico.types import FloatArray, Pose2D

RGB = tuple[int, int, int]

BACKGROUND: RGB = (255, 255, 255)
WALL: RGB = (60, 64, 72)
WORLD_DOOR: RGB = (150, 95, 45)  # brown: apart from the estimate's orange and the seen door's green
SEEN_WALL: RGB = (150, 150, 150)
FINISH: RGB = (30, 160, 60)
REFERENCE: RGB = (185, 185, 185)
TRUTH: RGB = (20, 90, 230)
ESTIMATE: RGB = (235, 120, 0)
CORNER: RGB = (215, 30, 30)
END: RGB = (140, 60, 200)
DOOR_SEEN: RGB = (0, 170, 70)
COLLISION: RGB = (230, 0, 0)
START: RGB = (0, 0, 0)
TEXT: RGB = (20, 20, 20)
HEADER_BG: RGB = (238, 240, 244)
MAP_UNKNOWN: RGB = (205, 205, 205)  # a saved map's unknown cells, the grey of its PGM

FONT_SIZE = 14
LINE_HEIGHT = 18
PAD = 8
MIN_WIDTH = 360  # px: room for the header's text


@dataclass(frozen=True, slots=True)
class RenderOptions:
    scale: float  # px per metre
    margin: float  # m of empty border around the drawing
    max_size: int  # px: the larger side of the map area never exceeds this (the scale shrinks)


@dataclass(frozen=True, slots=True)
class Projection:
    """World metres -> image pixels: column grows with -y, row grows with -x."""

    scale: float
    x_top: float  # world x at the top edge of the map area
    y_left: float  # world y at the left edge
    top: int  # px: where the map area starts below the header

    def px(self, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
        return (self.y_left - y) * self.scale, self.top + (self.x_top - x) * self.scale

    def point(self, x: float, y: float) -> tuple[float, float]:
        return ((self.y_left - y) * self.scale, self.top + (self.x_top - x) * self.scale)


def _extent(trace: RunTrace, reference: FloatArray | None) -> tuple[float, float, float, float]:
    xs: list[FloatArray] = []
    ys: list[FloatArray] = []
    if trace.world is not None and (trace.world.walls.size or trace.world.doors):
        x0, y0, x1, y1 = trace.world.bbox()
        xs.append(np.array([x0, x1]))
        ys.append(np.array([y0, y1]))
        if trace.world.finish.kind is FinishKind.LINE:
            f = trace.world.finish
            xs.append(np.array([f.a[0], f.b[0]]))
            ys.append(np.array([f.a[1], f.b[1]]))
    for track in (trace.truth, trace.estimate):
        xs.append(track.x)
        ys.append(track.y)
    for line in trace.seen_walls:
        xs.append(np.array([line[0], line[2]]))
        ys.append(np.array([line[1], line[3]]))
    if reference is not None:
        xs.append(reference[:, 0])
        ys.append(reference[:, 1])
    if trace.world is not None:
        xs.append(np.array([trace.world.start.x]))
        ys.append(np.array([trace.world.start.y]))
    x, y = np.concatenate(xs), np.concatenate(ys)
    x, y = x[np.isfinite(x)], y[np.isfinite(y)]
    if x.size == 0:
        return (-1.0, -1.0, 1.0, 1.0)
    return (float(x.min()), float(y.min()), float(x.max()), float(y.max()))


def header_lines(trace: RunTrace) -> list[str]:
    run = trace.run
    name = run.get("world") or (trace.world.name if trace.world is not None else "real run")
    first = f"pico: {name}"
    details = [f"{k} {run[k]}" for k in ("strategy", "seed") if run.get(k)]
    if details:
        first += "  |  " + ", ".join(details)
    lines = [first]
    for attempt in trace.attempts:
        lines.append(f"attempt {attempt.number}: " + _result_text(attempt.report))
    if not trace.attempts and (len(trace.truth) or len(trace.estimate)):
        lines.append("no result recorded (the run was cut short)")
    return lines


def _result_text(report: dict[str, object]) -> str:
    parts = [str(report.get("result", "?"))]

    def num(key: str, fmt: str) -> None:
        value = report.get(key)
        if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
            parts.append(fmt.format(value))

    num("sim_time_s", "in {:.1f} s")
    num("oracle_time_s", "(oracle {:.1f} s)")
    num("path_length_m", "path {:.1f} m")
    num("min_clearance_m", "min clearance {:.2f} m")
    if report.get("door_requests"):
        parts.append(
            f"bell x{report['door_requests']}" + (", door opened" if report.get("door_opened") else "")
        )
    point = report.get("collision_point")
    if isinstance(point, list) and len(point) == 2:
        parts.append(f"collision at ({float(point[0]):.2f}, {float(point[1]):.2f})")
    return " ".join(parts)


LEGEND: tuple[tuple[str, RGB], ...] = (
    ("true path", TRUTH),
    ("estimate", ESTIMATE),
    ("shortest", REFERENCE),
    ("door", WORLD_DOOR),
    ("corner", CORNER),
    ("end", END),
    ("door seen", DOOR_SEEN),
    ("collision", COLLISION),
)


Font = ImageFont.FreeTypeFont | ImageFont.ImageFont
LegendItem = tuple[float, int, str, RGB]  # x, row, label, colour


@dataclass(frozen=True, slots=True)
class Layout:
    projection: Projection
    width: int
    height: int
    lines: list[str]  # the header's text lines
    legend: list[LegendItem]


def _legend(font: Font, width: int) -> list[LegendItem]:
    """The legend's swatches, wrapped onto as many rows as the image's width needs."""
    items, x, row = [], float(PAD), 0
    for label, colour in LEGEND:
        size = 24 + font.getlength(label)
        if x > PAD and x + size > width - PAD:
            x, row = float(PAD), row + 1
        items.append((x, row, label, colour))
        x += size
    return items


def layout(trace: RunTrace, options: RenderOptions, reference: FloatArray | None = None) -> Layout:
    """Where everything goes: the image's size, the header and the world -> pixel projection."""
    lines = header_lines(trace)
    xmin, ymin, xmax, ymax = _extent(trace, reference)
    span = max(xmax - xmin, ymax - ymin) + 2.0 * options.margin
    scale = min(options.scale, options.max_size / max(span, 1e-6))
    font = ImageFont.load_default(size=FONT_SIZE)
    # Wide enough for the map and for the longest header line (a narrow world's run has long ones).
    text = max(font.getlength(line) for line in lines) + 2 * PAD
    width = max(MIN_WIDTH, math.ceil(text), math.ceil((ymax - ymin + 2.0 * options.margin) * scale))
    legend = _legend(font, width)
    header = PAD * 2 + LINE_HEIGHT * (len(lines) + 1 + legend[-1][1])
    height = header + math.ceil((xmax - xmin + 2.0 * options.margin) * scale)
    # Centre the drawing horizontally when the header asks for a wider image.
    extra = (width / scale - (ymax - ymin + 2.0 * options.margin)) / 2.0
    proj = Projection(scale, xmax + options.margin, ymax + options.margin + extra, header)
    return Layout(proj, width, height, lines, legend)


def render(trace: RunTrace, options: RenderOptions, reference: FloatArray | None = None) -> Image.Image:
    font = ImageFont.load_default(size=FONT_SIZE)
    frame = layout(trace, options, reference)
    proj, width, height, scale = frame.projection, frame.width, frame.height, frame.projection.scale
    image = Image.new("RGB", (width, height), BACKGROUND)
    draw = ImageDraw.Draw(image)
    _draw_header(draw, font, frame)
    _draw_world(draw, trace, proj)
    if reference is not None and len(reference) >= 2:
        _polyline(draw, proj, reference, REFERENCE, 2)
    for x0, y0, x1, y1 in trace.doors:
        draw.line([proj.point(x0, y0), proj.point(x1, y1)], fill=DOOR_SEEN, width=max(3, round(0.06 * scale)))
    dot = max(2.0, 0.035 * scale)
    for x, y, kind in trace.nodes:
        cx, cy = proj.point(x, y)
        draw.ellipse([cx - dot, cy - dot, cx + dot, cy + dot], fill=CORNER if kind == "corner" else END)
    for track, colour, width_px in ((trace.estimate, ESTIMATE, 2), (trace.truth, TRUTH, 3)):
        for part in _attempt_parts(trace, track):
            _polyline(draw, proj, np.stack([part.x, part.y], axis=1), colour, width_px)
    if trace.collision is not None:
        _cross(draw, proj.point(*trace.collision), max(6.0, 0.12 * scale))
    if trace.world is not None:
        _start_marker(draw, proj, trace.world.start, scale)
    draw.text((PAD, height - PAD - FONT_SIZE), "x up, y left", fill=SEEN_WALL, font=font)
    return image


def _draw_header(draw: ImageDraw.ImageDraw, font: Font, frame: Layout) -> None:
    draw.rectangle([0, 0, frame.width, frame.projection.top - 1], fill=HEADER_BG)
    for i, text in enumerate(frame.lines):
        draw.text((PAD, PAD + i * LINE_HEIGHT), text, fill=TEXT, font=font)
    top = PAD + len(frame.lines) * LINE_HEIGHT + 4
    for x, row, label, colour in frame.legend:
        y = top + row * LINE_HEIGHT
        draw.rectangle([x, y + 2, x + 10, y + 12], fill=colour)
        draw.text((x + 14, y - 1), label, fill=TEXT, font=font)


def _draw_world(draw: ImageDraw.ImageDraw, trace: RunTrace, proj: Projection) -> None:
    world = trace.world
    if world is None:
        for x0, y0, x1, y1 in trace.seen_walls:
            draw.line([proj.point(x0, y0), proj.point(x1, y1)], fill=SEEN_WALL, width=2)
        return
    for rows, colour in ((world.walls, WALL), (door_rows(world.doors), WORLD_DOOR)):
        for rect in wall_rectangles(rows):
            px, py = proj.px(rect[:, 0], rect[:, 1])
            draw.polygon(list(zip(px.tolist(), py.tolist(), strict=True)), fill=colour)
    if world.finish.kind is FinishKind.LINE:
        a, b = world.finish.a, world.finish.b
        draw.line([proj.point(*a), proj.point(*b)], fill=FINISH, width=3)


def _attempt_parts(trace: RunTrace, track: Track) -> list[Track]:
    """A track cut at attempt boundaries, so the jump back to the start is not drawn."""
    if len(trace.attempts) <= 1 or len(track) == 0:
        return [track] if len(track) else []
    parts = [track.between(a.start, a.end) for a in trace.attempts if math.isfinite(a.start + a.end)]
    return [p for p in parts if len(p)] or [track]


def _polyline(draw: ImageDraw.ImageDraw, proj: Projection, xy: FloatArray, colour: RGB, width: int) -> None:
    """A line through the (N, 2) world points ``xy``."""
    if len(xy) == 0:
        return
    px, py = proj.px(xy[:, 0], xy[:, 1])
    points = list(zip(px.tolist(), py.tolist(), strict=True))
    if len(points) == 1:
        points = points * 2
    draw.line(points, fill=colour, width=width, joint="curve")


def _cross(draw: ImageDraw.ImageDraw, centre: tuple[float, float], r: float) -> None:
    cx, cy = centre
    draw.ellipse([cx - r, cy - r, cx + r, cy + r], outline=COLLISION, width=2)
    draw.line([cx - r, cy - r, cx + r, cy + r], fill=COLLISION, width=2)
    draw.line([cx - r, cy + r, cx + r, cy - r], fill=COLLISION, width=2)


def _start_marker(draw: ImageDraw.ImageDraw, proj: Projection, start: Pose2D, scale: float) -> None:
    size = max(6.0, 0.15 * scale)
    tip = (start.x + size / scale * math.cos(start.a), start.y + size / scale * math.sin(start.a))
    back = start.a + math.pi
    left = (
        start.x + 0.5 * size / scale * math.cos(back + 0.6),
        start.y + 0.5 * size / scale * math.sin(back + 0.6),
    )
    right = (
        start.x + 0.5 * size / scale * math.cos(back - 0.6),
        start.y + 0.5 * size / scale * math.sin(back - 0.6),
    )
    draw.polygon([proj.point(*tip), proj.point(*left), proj.point(*right)], outline=START, width=2)


def render_grid(pixels: npt.NDArray[np.uint8], resolution: float, options: RenderOptions) -> Image.Image:
    """A saved map's trinary pixels (indexed [iy, ix], as the grid) drawn the way runs are: +x up, +y left."""
    wall, free = pixels == 0, pixels == 254
    rgb = np.full((*pixels.shape, 3), MAP_UNKNOWN, dtype=np.uint8)
    rgb[free] = BACKGROUND
    rgb[wall] = WALL
    image = Image.fromarray(np.ascontiguousarray(rgb[::-1, ::-1].transpose(1, 0, 2)), "RGB")
    scale = min(options.scale * resolution, options.max_size / max(image.size))
    size = (max(1, round(image.width * scale)), max(1, round(image.height * scale)))
    return image.resize(size, Image.Resampling.NEAREST)


def save_png(image: Image.Image, path: Path) -> None:
    try:
        image.save(path, format="PNG", optimize=True)
    except OSError as exc:
        raise UserError(f"cannot write the picture: {exc}", source=str(path)) from exc


def world_only(world: World) -> RunTrace:
    """A trace with a world and nothing else, for ``pico world FILE --render``."""
    return RunTrace(
        source=world.source,
        run={"world": world.name},
        world=world,
        truth=EMPTY_TRACK,
        estimate=EMPTY_TRACK,
        attempts=[],
        nodes=[],
        doors=[],
        seen_walls=[],
    )
