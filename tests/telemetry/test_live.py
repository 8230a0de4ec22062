"""--live: a Foxglove WebSocket on 127.0.0.1 that a client subscribes to and gets scans from.

A raw client speaks the protocol (foxglove.sdk.v1): serverInfo and advertise
come as JSON, a subscription is a JSON request, each message then comes as a
binary frame: opcode 1, subscription id (u32), log time (u64, ns), payload.
Real time, an ephemeral port, well under 5 s.
"""

from __future__ import annotations

import asyncio
import base64
import json
import struct
from typing import Any

import pytest
import websockets
from mcap.records import Schema
from mcap_protobuf.decoder import DecoderFactory

from pico.config import default_config
from pico.runtime.runner import EndReason, Runtime
from pico.telemetry import encode
from pico.telemetry import topics as t
from pico.telemetry.session import Telemetry
from pico.types import LaserScan
from tests.fakes import FakeRobot, ScriptedController

SUBSCRIPTION = 7
MESSAGE_DATA = 0x01


async def json_until(ws: Any, op: str) -> dict[str, Any]:
    while True:
        frame = await asyncio.wait_for(ws.recv(), 2.0)
        if isinstance(frame, str) and (message := json.loads(frame))["op"] == op:
            return dict(message)


async def run_for(runtime: Runtime[Any], telemetry: Telemetry, seconds: float) -> None:
    asyncio.get_running_loop().call_later(seconds, runtime.request_stop, EndReason.SIGNAL, "test over")
    # the run ends on the stop request; the limit makes a broken end fail instead of hang
    await asyncio.wait_for(runtime.run(extra_stages=telemetry.stages(runtime)), timeout=seconds + 10.0)


async def test_a_client_subscribes_and_receives_scans() -> None:
    cfg = default_config()
    telemetry = Telemetry(cfg, live=True, live_port=0)
    try:
        assert telemetry.live_url is not None and telemetry.live_url.startswith("ws://127.0.0.1:")
        runtime: Runtime[Any] = Runtime(FakeRobot(), ScriptedController(), cfg)
        async with websockets.connect(telemetry.live_url, subprotocols=["foxglove.sdk.v1"]) as ws:  # type: ignore[list-item]
            await json_until(ws, "serverInfo")
            channels = {c["topic"]: c for c in (await json_until(ws, "advertise"))["channels"]}
            scan = channels[t.SCAN]
            assert scan["schemaName"] == "foxglove.LaserScan" and scan["encoding"] == "protobuf"
            await ws.send(
                json.dumps(
                    {"op": "subscribe", "subscriptions": [{"id": SUBSCRIPTION, "channelId": scan["id"]}]}
                )
            )
            for _ in range(100):  # the server registers the subscription on its own thread
                if telemetry.sink.scan.has_sinks():
                    break
                await asyncio.sleep(0.01)
            runner = asyncio.ensure_future(run_for(runtime, telemetry, 0.5))
            frames: list[bytes] = []
            while len(frames) < 5:
                frame = await asyncio.wait_for(ws.recv(), 2.0)
                if isinstance(frame, bytes):
                    frames.append(frame)
            await runner
        decode = DecoderFactory().decoder_for(
            "protobuf",
            Schema(id=1, name=scan["schemaName"], encoding="protobuf", data=base64.b64decode(scan["schema"])),
        )
        assert decode is not None
        for frame in frames:
            opcode, subscription, log_time = struct.unpack_from("<BIQ", frame)
            assert (opcode, subscription) == (MESSAGE_DATA, SUBSCRIPTION)
            msg = decode(frame[13:])
            assert msg.frame_id == t.BASE and len(msg.ranges) == 1000 and set(msg.ranges) == {2.0}
            assert log_time > 0
    finally:
        telemetry.close()


async def test_nothing_is_built_while_nobody_watches(monkeypatch: pytest.MonkeyPatch) -> None:
    built: list[float] = []
    real = encode.laser_scan

    def counting(scan: LaserScan, stamp: float) -> bytes:
        built.append(stamp)
        return real(scan, stamp)

    monkeypatch.setattr(encode, "laser_scan", counting)
    cfg = default_config()
    telemetry = Telemetry(cfg, live=True, live_port=0)
    try:
        runtime: Runtime[Any] = Runtime(FakeRobot(), ScriptedController(), cfg)
        await run_for(runtime, telemetry, 0.3)
        assert runtime.scans.sample is not None and runtime.scans.sample.seq >= 5  # scans flowed
        assert built == []  # but no client: not one message was built
    finally:
        telemetry.close()
