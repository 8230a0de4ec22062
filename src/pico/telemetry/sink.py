"""The channels of a run, in one foxglove-sdk Context: an MCAP file and a live server are its sinks.

A channel without a sink (live view, nobody connected, no file) drops what
is logged on it; the recorder asks ``has_sinks()`` first and so does not even
build the message.
"""

from __future__ import annotations

import threading
from typing import Any

import foxglove
from foxglove.channels import (
    FrameTransformsChannel,
    GridChannel,
    LogChannel,
    PosesInFrameChannel,
    SceneUpdateChannel,
)
from foxglove.messages import LaserScan

from pico.telemetry import topics as t

_NUMBER = {"type": "number"}

COMMAND_SCHEMA: dict[str, Any] = {
    "title": "pico.BaseCommand",
    "description": "Velocity sent to the base, robot frame (m/s, m/s, rad/s)",
    "type": "object",
    "properties": {"vx": _NUMBER, "vy": _NUMBER, "va": _NUMBER},
}
INTENT_SCHEMA: dict[str, Any] = {
    "title": "pico.Intent",
    "description": "What the task manager asked of the actuation layer; 'kind' names the intent",
    "type": "object",
    "properties": {"kind": {"type": "string"}},
}
STATE_SCHEMA: dict[str, Any] = {
    "title": "pico.TaskState",
    "description": "The task manager's state, logged when it changes",
    "type": "object",
    "properties": {"state": {"type": "string"}},
}


class FoxgloveSink:
    """Every channel pico records, created in ``context``."""

    def __init__(self, context: foxglove.Context) -> None:
        self.context = context
        # Scans arrive as ready-made wire bytes (telemetry.wire) under foxglove's own schema.
        self.scan = foxglove.Channel(
            t.SCAN, schema=LaserScan.get_schema(), message_encoding="protobuf", context=context
        )
        self.tf = FrameTransformsChannel(t.TF, context=context)
        self.pose_estimate = PosesInFrameChannel(t.POSE_ESTIMATE, context=context)
        self.pose_truth = PosesInFrameChannel(t.POSE_TRUTH, context=context)
        self.plan = PosesInFrameChannel(t.PLAN, context=context)
        self.perception = SceneUpdateChannel(t.PERCEPTION, context=context)
        self.world = SceneUpdateChannel(t.WORLD_SCENE, context=context)
        self.robot = SceneUpdateChannel(t.ROBOT_SCENE, context=context)
        self.map = GridChannel(t.MAP_GRID, context=context)
        self.log = LogChannel(t.LOG, context=context)
        self.command = foxglove.Channel(t.COMMAND, schema=COMMAND_SCHEMA, context=context)
        self.intent = foxglove.Channel(t.INTENT, schema=INTENT_SCHEMA, context=context)
        self.state = foxglove.Channel(t.STATE, schema=STATE_SCHEMA, context=context)
        self._resend = threading.Event()

    # Messages sent once (the world, the footprint, the last map) would be
    # missed by a viewer that connects later; the live server asks for them
    # again from its own thread, and the recorder re-sends on its next tick.
    def request_resend(self) -> None:
        self._resend.set()

    def take_resend(self) -> bool:
        if not self._resend.is_set():
            return False
        self._resend.clear()
        return True
