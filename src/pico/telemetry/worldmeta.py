"""A World as JSON text and back, to travel inside a recording's metadata.

A recording carries the world it was made in exactly (not as the cubes drawn
for Foxglove), so ``pico render`` can draw the maze without its file.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from pico.errors import UserError
from pico.maze import Door, Finish, FinishKind, World
from pico.types import Pose2D


def world_to_json(world: World) -> str:
    return json.dumps(
        {
            "name": world.name,
            "source": world.source,
            "walls": np.asarray(world.walls).tolist(),
            "doors": [[d.x0, d.y0, d.x1, d.y1, d.thickness] for d in world.doors],
            "start": [world.start.x, world.start.y, world.start.a],
            "finish": {
                "kind": world.finish.kind.value,
                "a": list(world.finish.a),
                "b": list(world.finish.b),
                "margin": world.finish.margin,
            },
        },
        separators=(",", ":"),
    )


def world_from_json(text: str, source: str) -> World:
    """The world written by ``world_to_json``; a malformed one is the user's file to blame."""
    try:
        data: dict[str, Any] = json.loads(text)
        finish = data["finish"]
        return World(
            name=str(data["name"]),
            walls=np.array(data["walls"], dtype=np.float64).reshape(-1, 5),
            doors=tuple(Door(*(float(v) for v in row)) for row in data["doors"]),
            start=Pose2D(*(float(v) for v in data["start"])),
            finish=Finish(
                FinishKind(finish["kind"]),
                (float(finish["a"][0]), float(finish["a"][1])),
                (float(finish["b"][0]), float(finish["b"][1])),
                float(finish["margin"]),
            ),
            source=str(data.get("source", "")),
        )
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise UserError(f"the recorded world is malformed ({exc})", source=source) from exc
