"""What a world is, in numbers: for ``pico world FILE`` (text or JSON)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pico.maze import FinishKind, World, door_rows
from sim.config import SimConfig
from sim.geometry import point_segment_distance
from sim.oracle import shortest_path

NO_WAY_OUT = "no way out"


def describe_world(world: World, cfg: SimConfig) -> dict[str, Any]:
    """A JSON-ready summary; the oracle plans with every door open (see sim.oracle)."""
    xmin, ymin, xmax, ymax = world.bbox()
    start = world.start
    path = shortest_path(world, cfg.oracle)
    oracle: dict[str, Any] | str
    if path is None:
        oracle = NO_WAY_OUT
    else:
        oracle = {"length_m": round(path.length_m, 3), "time_s": round(path.time_s, 2)}
    doors = door_rows(world.doors)
    door_distance = point_segment_distance(np.array([[start.x, start.y]]), doors[:, 0:2], doors[:, 2:4])[0]
    finish: dict[str, Any] = {"kind": world.finish.kind.value}
    if world.finish.kind is FinishKind.LINE:
        finish["from"] = [round(v, 3) for v in world.finish.a]
        finish["to"] = [round(v, 3) for v in world.finish.b]
    else:
        finish["margin_m"] = world.finish.margin
    return {
        "name": world.name,
        "source": world.source,
        "format": world.meta.get("format", ""),
        "size_m": [round(xmax - xmin, 3), round(ymax - ymin, 3)],
        "bbox_m": [round(v, 3) for v in (xmin, ymin, xmax, ymax)],
        "walls": len(world.walls),
        "doors": [
            {
                "centre": [round(d.centre[0], 3), round(d.centre[1], 3)],
                "length_m": round(d.length, 3),
                "distance_from_start_m": round(float(distance), 3),
            }
            for d, distance in zip(world.doors, door_distance, strict=True)
        ],
        "start": {
            "x": round(start.x, 3),
            "y": round(start.y, 3),
            "heading_deg": round(math.degrees(start.a), 2),
        },
        "finish": finish,
        "oracle": oracle,
    }


def format_description(d: dict[str, Any]) -> str:
    """The summary as a few aligned lines of text."""
    lines = [f"{d['name']}  ({d['format'] or 'world'}: {d['source']})"]
    lines.append(f"  size      {d['size_m'][0]:.2f} x {d['size_m'][1]:.2f} m, {d['walls']} walls")
    if d["doors"]:
        for door in d["doors"]:
            cx, cy = door["centre"]
            lines.append(
                f"  door      at ({cx:.2f}, {cy:.2f}), {door['length_m']:.2f} m long, "
                f"{door['distance_from_start_m']:.2f} m from the start"
            )
    else:
        lines.append("  doors     none")
    s = d["start"]
    lines.append(f"  start     ({s['x']:.2f}, {s['y']:.2f}), heading {s['heading_deg']:.1f} deg")
    f = d["finish"]
    if f["kind"] == FinishKind.LINE.value:
        lines.append(
            f"  finish    line from ({f['from'][0]:.2f}, {f['from'][1]:.2f}) to ({f['to'][0]:.2f}, {f['to'][1]:.2f})"
        )
    else:
        lines.append(f"  finish    outside the walls' bounding box + {f['margin_m']:.2f} m")
    o = d["oracle"]
    if o == NO_WAY_OUT:
        lines.append(f"  oracle    {NO_WAY_OUT}")
    else:
        lines.append(f"  oracle    {o['length_m']:.2f} m, {o['time_s']:.1f} s")
    return "\n".join(lines)
