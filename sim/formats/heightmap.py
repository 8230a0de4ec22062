"""EMC simulator heightmaps (PGM or PNG) to worlds and back.

The EMC simulator's convention (tue-robotics/emc_simulator, 2015-2021): one
pixel is ``resolution`` metres (0.025), the world origin is the image centre,
+x points up the image and +y to its left, and the robot starts at (0, 0)
facing +x. Grey levels:

* ``v <= 50``: wall (the simulator makes ``255 - v`` a height; these are tall);
* ``50 < v < 205``: door; each 4-connected grey region is one door;
* ``v >= 205``: free (at most a 0.2 m bump, below PICO's laser).

Walls become few thick segments: the wall pixels are covered by rectangles
(see ``raster.rectangle_cover``) and each rectangle is a wall along its
longer side, as thick as its shorter side, so the pixels' geometry is kept
exactly. A door region becomes a door along its principal axis, which also
handles doors drawn at a slant.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from pico.errors import WorldError
from pico.maze import Door, Finish, FinishKind, World, door_rows, wall_rectangles
from pico.types import FloatArray, Pose2D
from sim.config import HeightmapConfig
from sim.formats.images import GreyImage, encode_pgm, read_grey_image
from sim.formats.raster import IntArray, rectangle_cover, regions

WALL_MAX = 50  # grey levels up to this are walls
FREE_MIN = 205  # grey levels from this up are free; in between is a door
DOOR_GREY = 127  # what the writer paints doors with (EMC: < 128 opens in the negative direction)


def load_heightmap(path: Path, cfg: HeightmapConfig) -> World:
    grey = read_grey_image(path, cfg.max_pixels)
    return heightmap_world(grey, cfg.resolution, cfg.finish_margin, name=path.stem, source=str(path))


def heightmap_world(
    grey: GreyImage, resolution: float, finish_margin: float, name: str, source: str
) -> World:
    """The world an EMC heightmap describes; the start is the image centre, facing +x."""
    walls_mask = grey <= WALL_MAX
    if not walls_mask.any():
        raise WorldError(f"no wall pixels (grey <= {WALL_MAX}): not a maze", source=source)
    rows, cols = grey.shape
    walls = _rectangles_to_rows(rectangle_cover(walls_mask), rows, cols, resolution)
    doors = _doors(grey, resolution)
    return World(
        name=name,
        walls=walls,
        doors=doors,
        start=Pose2D(0.0, 0.0, 0.0),
        finish=Finish(FinishKind.OUTSIDE_BBOX, margin=finish_margin),
        source=source,
        meta={"format": "heightmap", "pixels": f"{cols}x{rows}", "resolution": f"{resolution:g}"},
    )


def world_to_pixel(x: float, y: float, shape: tuple[int, int], resolution: float) -> tuple[int, int]:
    """(column, row) of the pixel holding the world point, for messages."""
    rows, cols = shape
    return math.floor(cols / 2 - y / resolution), math.floor(rows / 2 - x / resolution)


def _rectangles_to_rows(rects: IntArray, rows: int, cols: int, res: float) -> FloatArray:
    """Pixel rectangles (row0, row1, col0, col1) to wall rows along their longer side."""
    r0, r1, c0, c1 = (rects[:, i].astype(np.float64) for i in range(4))
    x_lo, x_hi = (rows / 2 - r1) * res, (rows / 2 - r0) * res
    y_lo, y_hi = (cols / 2 - c1) * res, (cols / 2 - c0) * res
    along_x = (x_hi - x_lo) >= (y_hi - y_lo)
    xm, ym = 0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi)
    return np.stack(
        [
            np.where(along_x, x_lo, xm),
            np.where(along_x, ym, y_lo),
            np.where(along_x, x_hi, xm),
            np.where(along_x, ym, y_hi),
            np.where(along_x, y_hi - y_lo, x_hi - x_lo),
        ],
        axis=1,
    )


def _doors(grey: GreyImage, res: float) -> tuple[Door, ...]:
    label, count = regions((grey > WALL_MAX) & (grey < FREE_MIN))
    if count == 0:
        return ()
    rows, cols = grey.shape
    py, px = np.nonzero(label >= 0)
    which = label[py, px]
    x = (rows / 2 - py - 0.5) * res
    y = (cols / 2 - px - 0.5) * res
    doors = []
    for k in range(count):
        sel = which == k
        doors.append(_door_from_pixels(x[sel], y[sel], res))
    return tuple(doors)


def _door_from_pixels(x: FloatArray, y: FloatArray, res: float) -> Door:
    """The thick segment along the principal axis of a region's pixel centres."""
    cx, cy = float(x.mean()), float(y.mean())
    dx, dy = x - cx, y - cy
    sxx, syy, sxy = float(dx @ dx), float(dy @ dy), float(dx @ dy)
    if math.isclose(sxx, syy, rel_tol=1e-9, abs_tol=1e-12) and abs(sxy) < 1e-12:
        theta = 0.0 if np.ptp(x) >= np.ptp(y) else 0.5 * math.pi  # a square: no principal axis
    else:
        theta = 0.5 * math.atan2(2.0 * sxy, sxx - syy)
    ux, uy = math.cos(theta), math.sin(theta)
    along = dx * ux + dy * uy
    across = -dx * uy + dy * ux
    # Pixel centres span one pixel less than the pixels themselves.
    lo, hi = float(along.min()) - 0.5 * res, float(along.max()) + 0.5 * res
    mid_across = 0.5 * float(across.min() + across.max())
    thickness = float(np.ptp(across)) + res
    ox, oy = cx - mid_across * uy, cy + mid_across * ux
    return Door(ox + lo * ux, oy + lo * uy, ox + hi * ux, oy + hi * uy, thickness)


def world_to_heightmap(world: World, resolution: float) -> GreyImage:
    """Paint a world as an EMC heightmap: its start becomes the image centre, facing +x.

    Only an outside-the-box finish fits the format (it has no finish line).
    """
    if world.finish.kind is not FinishKind.OUTSIDE_BBOX:
        raise WorldError(
            "a heightmap has no finish line: only outside_bbox worlds can be written", source=world.source
        )
    to_start = world.start.inverse()
    wall_rects = _in_frame(wall_rectangles(world.walls), to_start.x, to_start.y, to_start.a)
    door_rects = _in_frame(wall_rectangles(door_rows(world.doors)), to_start.x, to_start.y, to_start.a)
    corners = np.concatenate([wall_rects, door_rects]).reshape(-1, 2)
    margin = 2  # pixels of free border around the outermost wall
    rows = 2 * (math.ceil(float(np.abs(corners[:, 0]).max()) / resolution) + margin)
    cols = 2 * (math.ceil(float(np.abs(corners[:, 1]).max()) / resolution) + margin)
    grey = np.full((rows, cols), 255, dtype=np.uint8)
    _paint(grey, door_rects, DOOR_GREY, resolution)
    _paint(grey, wall_rects, 0, resolution)  # walls win where a door's end overlaps them
    return grey


def write_heightmap(world: World, path: Path, resolution: float, comment: str = "") -> None:
    path.write_bytes(encode_pgm(world_to_heightmap(world, resolution), comment))


def _in_frame(rects: FloatArray, tx: float, ty: float, a: float) -> FloatArray:
    c, s = math.cos(a), math.sin(a)
    x, y = rects[..., 0], rects[..., 1]
    return np.stack([tx + c * x - s * y, ty + s * x + c * y], axis=-1)


def _paint(grey: GreyImage, rects: FloatArray, value: int, res: float) -> None:
    """Set every pixel whose centre lies inside a (counter-clockwise) rectangle."""
    rows, cols = grey.shape
    for rect in rects:
        x_lo, y_lo = rect.min(axis=0)
        x_hi, y_hi = rect.max(axis=0)
        r_lo, r_hi = (
            max(0, math.floor(rows / 2 - x_hi / res)),
            min(rows, math.ceil(rows / 2 - x_lo / res) + 1),
        )
        c_lo, c_hi = (
            max(0, math.floor(cols / 2 - y_hi / res)),
            min(cols, math.ceil(cols / 2 - y_lo / res) + 1),
        )
        pr, pc = np.mgrid[r_lo:r_hi, c_lo:c_hi]
        px = (rows / 2 - pr - 0.5) * res
        py = (cols / 2 - pc - 0.5) * res
        inside = np.ones(px.shape, dtype=bool)
        for i in range(4):
            (ax, ay), (bx, by) = rect[i], rect[(i + 1) % 4]
            inside &= (bx - ax) * (py - ay) - (by - ay) * (px - ax) >= 0.0
        grey[r_lo:r_hi, c_lo:c_hi][inside] = value
