"""``--live``: the run's channels on a Foxglove WebSocket at 127.0.0.1, for the Foxglove app.

foxglove-sdk's server runs on its own (Rust) threads: the control loop only
logs to channels, and a channel no client subscribes to has no sink, so
nothing is built or sent for it. The server listens on the loopback
interface only: the robot's view is not published to the network.
"""

from __future__ import annotations

import logging

import foxglove
from foxglove.websocket import ChannelView, Client, ServerListener, WebSocketServer

from pico.errors import UserError
from pico.telemetry import topics as t
from pico.telemetry.sink import FoxgloveSink

log = logging.getLogger("pico.telemetry.live")

HOST = "127.0.0.1"
# Topics whose messages are sent once (or rarely): a client that subscribes
# later gets them again.
LATCHED = frozenset({t.WORLD_SCENE, t.ROBOT_SCENE, t.MAP_GRID})


class _Listener(ServerListener):
    """Called by the server's thread: only flags the sink, the loop does the sending."""

    def __init__(self, sink: FoxgloveSink) -> None:
        self.sink = sink

    def on_subscribe(self, client: Client, channel: ChannelView) -> None:
        if channel.topic in LATCHED:
            self.sink.request_resend()


class LiveView:
    """A running WebSocket server bound to ``sink``'s context; ``stop()`` ends it."""

    def __init__(self, sink: FoxgloveSink, port: int, name: str = "pico") -> None:
        try:
            self.server: WebSocketServer = foxglove.start_server(
                name=name, host=HOST, port=port, context=sink.context, server_listener=_Listener(sink)
            )
        except Exception as exc:  # the SDK raises its own error types for a port in use
            raise UserError(f"cannot serve the live view on {HOST}:{port}: {exc}", source="--live") from exc
        self.port = self.server.port
        log.info("live view on ws://%s:%d (Foxglove: Open connection -> Foxglove WebSocket)", HOST, self.port)

    @property
    def url(self) -> str:
        return f"ws://{HOST}:{self.port}"

    def stop(self) -> None:
        self.server.stop()
