"""The telemetry of one mission: ``--record``, ``--live`` and ``--render`` wired to its runtimes.

A mission is one or more attempts, each with its own Runtime (and, when
simulated, its own Simulation). One ``Telemetry`` spans the mission: one
MCAP file, one live server, one picture; attempts follow one another on the
recording's timeline. How a session uses it::

    telemetry = Telemetry.from_args(args, cfg, world=world, run_info={...})
    for each attempt:
        stages = telemetry.stages(runtime, sim=sim, attempt=number)
        runtime.run(extra_stages=[*other_stages, *stages])
        telemetry.end_attempt(report.to_dict())
    telemetry.close()            # also on failure: it finishes the file

``--render`` without ``--record`` records to a temporary file and draws from
it, so a picture made during a run and one made later with ``pico render``
from its recording are the same picture.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import tempfile
import time
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

from pico.config import Config
from pico.errors import UserError
from pico.maze import World
from pico.runtime.rate import StepFn
from pico.runtime.runner import Runtime
from pico.telemetry import topics as t

if TYPE_CHECKING:  # the modules that import foxglove-sdk load only when telemetry is on
    import foxglove
    from foxglove.mcap import MCAPWriter

    from pico.telemetry.live import LiveView
    from pico.telemetry.recorder import LogBuffer, Recorder, TruthSource
    from pico.telemetry.sink import FoxgloveSink

log = logging.getLogger("pico.telemetry")


class Telemetry:
    """Sinks for a mission (created only for the options given) and a recorder per attempt."""

    def __init__(
        self,
        cfg: Config,
        *,
        record: Path | None = None,
        live: bool = False,
        render: Path | None = None,
        world: World | None = None,
        run_info: Mapping[str, object] | None = None,
        live_port: int | None = None,
    ) -> None:
        self.cfg = cfg
        self.render_path = render
        self.record_path = record
        self.enabled = record is not None or live or render is not None
        self._temporary: Path | None = None
        self._writer: MCAPWriter | None = None
        self._live: LiveView | None = None
        self._recorder: Recorder | None = None
        self._attempt_number = 0
        self.mcap_path: Path | None = None
        self._attempt_start = 0.0
        self._timeline = 0.0  # mission time at which the next attempt starts
        self._closed = False
        if not self.enabled:
            return
        import foxglove

        from pico.telemetry.live import LiveView
        from pico.telemetry.recorder import LogBuffer
        from pico.telemetry.sink import FoxgloveSink

        self.sink: FoxgloveSink = FoxgloveSink(foxglove.Context())
        path = record
        if path is None and render is not None:
            fd, name = tempfile.mkstemp(prefix="pico-render-", suffix=".mcap")
            os.close(fd)
            path = self._temporary = Path(name)
        self.mcap_path = path
        if path is not None:
            self._writer = _open_mcap(path, self.sink.context)
            self._writer.write_metadata(t.META_RUN, {k: str(v) for k, v in (run_info or {}).items()})
            if world is not None:
                from pico.telemetry.worldmeta import world_to_json

                self._writer.write_metadata(t.META_WORLD, {"json": world_to_json(world)})
        if live:
            self._live = LiveView(self.sink, cfg.telemetry.live_port if live_port is None else live_port)
        self.logs: LogBuffer = LogBuffer()
        logging.getLogger().addHandler(self.logs)

    @classmethod
    def from_args(
        cls,
        args: argparse.Namespace,
        cfg: Config,
        *,
        world: World | None = None,
        run_info: Mapping[str, object] | None = None,
    ) -> Telemetry:
        """From the run options ``--record FILE``, ``--live`` and ``--render PNG`` (any may be absent)."""
        return cls(
            cfg,
            record=getattr(args, "record", None),
            live=bool(getattr(args, "live", False)),
            render=getattr(args, "render", None),
            world=world,
            run_info=run_info,
        )

    @property
    def live_url(self) -> str | None:
        return None if self._live is None else self._live.url

    def stages(
        self, runtime: Runtime[Any], *, sim: TruthSource | None = None, attempt: int = 1
    ) -> list[tuple[str, float, StepFn]]:
        """The extra stage that records this attempt (none when telemetry is off).

        ``sim`` is the attempt's Simulation (anything with ``world`` and
        ``true_pose``) or None on the robot. Call it before ``runtime.run``:
        the recorder taps the runtime's channels, so it misses no sample
        although its stage runs only every ``telemetry.record_period``.
        """
        if not self.enabled:
            return []
        from pico.telemetry.recorder import Recorder

        tc = self.cfg.telemetry
        hz = 1.0 / (tc.live_period if self._live is not None else tc.record_period)
        # On the robot the timeline is the wall clock (the recording then shows
        # the date and time of the run); a simulated mission starts at 0.
        base = time.time() if sim is None and self._timeline == 0.0 else self._timeline
        robot = runtime.cfg.robot  # the [robot] footprint, the same on the robot and in the simulator
        self._recorder = Recorder(
            runtime,
            self.sink,
            self.logs,
            self.cfg.telemetry,
            truth=sim,
            base=base,
            footprint=(robot.length, robot.width),
        )
        self._attempt_number = attempt
        self._attempt_start = base
        return [self._recorder.stage(hz)]

    def end_attempt(self, report: Mapping[str, object] | None = None) -> None:
        """Close the attempt on the timeline; ``report`` (the JSON attempt report) heads the picture."""
        if not self.enabled or self._recorder is None:
            return
        recorder, self._recorder = self._recorder, None
        recorder.flush()
        end = recorder.last_time
        if self._writer is not None:
            self._writer.write_metadata(
                f"{t.META_RESULT}.{self._attempt_number}",
                {
                    "attempt": str(self._attempt_number),
                    "start": repr(self._attempt_start),
                    "end": repr(end),
                    "report": json.dumps(dict(report or {})),
                },
            )
        self._timeline = end

    def close(self) -> list[Path]:
        """Finish the file, stop the server, draw the picture; returns the files written."""
        if not self.enabled or self._closed:
            return []
        self._closed = True
        if self._recorder is not None:
            self.end_attempt(None)
        logging.getLogger().removeHandler(self.logs)
        written: list[Path] = []
        if self._live is not None:
            self._live.stop()
        if self._writer is not None:
            self._writer.close()
            if self._temporary is None and self.record_path is not None:
                written.append(self.record_path)
                log.info("recording written to %s", self.record_path)
        try:
            if self.render_path is not None and self.mcap_path is not None:
                from pico.telemetry.commands import render_recording

                render_recording(self.mcap_path, self.render_path, self.cfg)
                written.append(self.render_path)
                log.info("picture written to %s", self.render_path)
        finally:
            if self._temporary is not None:
                self._temporary.unlink(missing_ok=True)
        return written


def _open_mcap(path: Path, context: foxglove.Context) -> MCAPWriter:
    import foxglove

    try:
        return foxglove.open_mcap(path, allow_overwrite=True, context=context)
    except Exception as exc:  # foxglove-sdk raises its own error type for an unwritable path
        raise UserError(f"cannot write the recording: {exc}", source=str(path)) from exc
