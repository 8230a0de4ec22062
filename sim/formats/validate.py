"""Is a loaded world a usable maze? The start must be clear and a way out must exist."""

from __future__ import annotations

import numpy as np

from pico.errors import WorldError
from pico.maze import World, door_rows, wall_rectangles
from sim.config import SimConfig
from sim.formats.heightmap import world_to_pixel
from sim.geometry import Boxes, boxes_overlap
from sim.oracle import shortest_path


def validate_world(world: World, cfg: SimConfig) -> None:
    """Raise WorldError unless the robot's footprint at the start touches nothing and
    the oracle (doors open) finds a way from the start to the finish."""
    hx, hy = 0.5 * cfg.robot.footprint_x, 0.5 * cfg.robot.footprint_y
    for kind, rows in (("wall", world.walls), ("door", door_rows(world.doors))):
        boxes = Boxes.from_corners(wall_rectangles(rows))
        hits = np.flatnonzero(boxes_overlap(world.start, hx, hy, boxes))
        if hits.size:
            x0, y0, x1, y1, _ = rows[hits[0]]
            raise WorldError(
                f"the robot's {cfg.robot.footprint_x:g} x {cfg.robot.footprint_y:g} m footprint at the start "
                f"touches {kind} {hits[0]} ({x0:.3f}, {y0:.3f})-({x1:.3f}, {y1:.3f})",
                source=world.source,
                where=_where(world),
            )
    if shortest_path(world, cfg.oracle) is None:
        raise WorldError(
            f"no way from the start to the finish ({world.finish.kind.value}) for a robot of radius "
            f"{cfg.oracle.robot_radius:g} m, even with every door open",
            source=world.source,
        )


def _where(world: World) -> str:
    """The start's pixel in a heightmap (what a user edits there), else its coordinates."""
    x, y = world.start.x, world.start.y
    pixels, res = world.meta.get("pixels"), world.meta.get("resolution")
    if world.meta.get("format") == "heightmap" and pixels and res:
        cols, rows = (int(v) for v in pixels.split("x"))
        col, row = world_to_pixel(x, y, (rows, cols), float(res))
        return f"pixel ({col}, {row})"
    return f"start ({x:.3f}, {y:.3f})"
