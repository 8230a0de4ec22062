"""A recording round-trips: written during a simulated run, read back with mcap, counted and checked."""

from __future__ import annotations

import itertools
import logging
import math
from collections import Counter
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pico.controller import Inputs, Outcome
from pico.intent import Drive, Intent
from pico.maze import World
from pico.perception.pipeline import Percept, perceive
from pico.telemetry import encode, readback
from pico.telemetry import topics as t
from pico.telemetry.session import Telemetry
from pico.types import LaserScan, Pose2D, Twist
from sim.config import SimRunConfig, default_sim_run_config
from sim.formats import load_world
from sim.session import Attempt
from tests.telemetry.simrun import run_attempt

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"
SECONDS = 3.0


@dataclass
class Grid:
    resolution: float
    origin: tuple[float, float]
    probabilities: np.ndarray


class Watcher:
    """Creeps forward and perceives with the real pipeline, so percepts carry segments, nodes and doors.

    It also offers everything the recorder looks for on a controller: an
    estimate (odometry shifted 5 cm), a planned path and an occupancy grid.
    """

    def __init__(self, cfg: SimRunConfig) -> None:
        self.cfg = cfg
        self.planned_path = [(0.0, 0.0), (1.0, 0.0), (2.4, 0.0)]
        cells = np.full((24, 50), 0.5)
        cells[0, :] = 1.0
        cells[5, 5] = np.nan
        self.occupancy = Grid(0.05, (-0.5, -0.6), cells)
        self.pose_estimate: Pose2D | None = None

    def perceive(self, scan: LaserScan) -> Percept:
        return perceive(scan, self.cfg.perception)

    def decide(self, inputs: Inputs[Percept]) -> Intent:
        if inputs.odometry is not None:
            odom = inputs.odometry.value
            self.pose_estimate = Pose2D(odom.x, odom.y + 0.05, odom.a)
        return Drive(Twist(0.1, 0.0, 0.0))

    def on_standstill(self, now: float) -> None:
        pass

    @property
    def outcome(self) -> Outcome | None:
        return None


@dataclass
class Recorded:
    path: Path
    attempt: Attempt
    world: World
    cfg: SimRunConfig


def record(tmp: Path, controller: Any = None) -> Recorded:
    cfg = default_sim_run_config()
    world = load_world(WORLDS / "tiny_door.toml", cfg.sim)
    path = tmp / "run.mcap"
    root = logging.getLogger()
    level = root.level
    root.setLevel(logging.INFO)  # as the CLI runs by default: the run's info lines go into the recording
    try:
        telemetry = Telemetry(cfg, record=path, world=world, run_info={"world": world.name, "seed": 0})
        attempt = run_attempt(world, cfg, time_budget=SECONDS, telemetry=telemetry, controller=controller)
        assert telemetry.close() == [path]
    finally:
        root.setLevel(level)
    return Recorded(path, attempt, world, cfg)


@pytest.fixture(scope="module")
def watched(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    cfg = default_sim_run_config()
    return record(tmp_path_factory.mktemp("watched"), Watcher(cfg))


@pytest.fixture(scope="module")
def driven(tmp_path_factory: pytest.TempPathFactory) -> Recorded:
    return record(tmp_path_factory.mktemp("driven"))


def messages(path: Path) -> list[tuple[str, int, Any]]:
    return list(readback.decoded(path))


def test_every_scan_and_odometry_sample_is_recorded(watched: Recorded) -> None:
    counts = Counter(topic for topic, _, _ in messages(watched.path))
    runtime = watched.attempt.runtime
    assert runtime.scans.sample is not None and runtime.odometry.sample is not None
    assert counts[t.SCAN] == runtime.scans.sample.seq > 0.9 * SECONDS * 30
    assert counts[t.TF] == runtime.odometry.sample.seq + 1  # plus the fixed world -> map, once
    periods = watched.cfg.telemetry
    for topic, period in ((t.POSE_TRUTH, periods.pose_period), (t.PERCEPTION, periods.percept_period)):
        assert abs(counts[topic] - SECONDS / period) <= 2, topic
    assert counts[t.WORLD_SCENE] == 1 and counts[t.ROBOT_SCENE] == 1
    assert counts[t.PLAN] == 1  # the same path object: recorded once
    assert abs(counts[t.MAP_GRID] - SECONDS / periods.map_period) <= 1


def test_controller_extras_read_back(watched: Recorded) -> None:
    last: dict[str, Any] = {}
    for topic, _, msg in messages(watched.path):
        last[topic] = msg
    plan = last[t.PLAN]
    assert plan.frame_id == t.MAP and [(p.position.x, p.position.y) for p in plan.poses] == [
        (0.0, 0.0),
        (1.0, 0.0),
        (2.4, 0.0),
    ]
    grid = last[t.MAP_GRID]
    cells = np.frombuffer(grid.data, dtype=np.uint8).reshape(24, 50)
    assert grid.column_count == 50 and grid.cell_size.x == pytest.approx(0.05)
    assert cells[0, 0] == 100 and cells[1, 1] == 50 and cells[5, 5] == 255
    # The estimate is 5 cm to the left of odometry: map -> odom carries that correction.
    tf = {(f.parent_frame_id, f.child_frame_id): f for f in last[t.TF].transforms}
    assert tf[(t.MAP, t.ODOM)].translation.y == pytest.approx(0.05, abs=1e-6)


def test_channels_carry_foxglove_schemas(watched: Recorded) -> None:
    reader, stream = readback.open_reader(watched.path)
    with stream:
        summary = reader.get_summary()
    assert summary is not None
    schema_of = {c.topic: summary.schemas[c.schema_id].name for c in summary.channels.values()}
    assert schema_of[t.SCAN] == "foxglove.LaserScan"
    assert schema_of[t.TF] == "foxglove.FrameTransforms"
    assert (
        schema_of[t.POSE_ESTIMATE] == schema_of[t.POSE_TRUTH] == schema_of[t.PLAN] == "foxglove.PosesInFrame"
    )
    assert schema_of[t.PERCEPTION] == schema_of[t.WORLD_SCENE] == "foxglove.SceneUpdate"
    assert schema_of[t.MAP_GRID] == "foxglove.Grid"
    assert schema_of[t.LOG] == "foxglove.Log"
    assert schema_of[t.ROBOT_SCENE] == "foxglove.SceneUpdate"
    encodings = {c.topic: c.message_encoding for c in summary.channels.values()}
    assert encodings[t.SCAN] == "protobuf" and encodings[t.COMMAND] == "json"


def test_the_last_scan_reads_back_as_sent(watched: Recorded) -> None:
    scans = [(ns, m) for topic, ns, m in messages(watched.path) if topic == t.SCAN]
    sample = watched.attempt.runtime.scans.sample
    assert sample is not None
    ns, msg = scans[-1]
    scan: LaserScan = sample.value
    assert ns == encode.nanoseconds(sample.stamp)
    assert msg.frame_id == t.BASE
    assert msg.start_angle == pytest.approx(scan.angle_min)
    assert msg.end_angle == pytest.approx(scan.angle_min + scan.angle_increment * (scan.ranges.size - 1))
    got = np.array(msg.ranges)
    want = np.where(scan.valid(), scan.ranges, np.nan)
    np.testing.assert_array_equal(got, want.astype(np.float64))


def test_percepts_world_and_result_read_back(watched: Recorded) -> None:
    run = readback.read_run(watched.path)
    assert run.world is not None
    np.testing.assert_array_equal(run.world.walls, watched.world.walls)
    assert run.world.doors == watched.world.doors and run.world.start == watched.world.start
    assert run.run == {"world": "tiny door", "seed": "0"}
    # The door 2.5 m ahead is the end wall of a dead end: seen, and drawn where it is.
    assert run.doors, "the dead end's door was not recorded"
    x0, y0, x1, y1 = run.doors[0]
    assert 0.5 * (x0 + x1) == pytest.approx(2.5, abs=0.1) and 0.5 * (y0 + y1) == pytest.approx(0.0, abs=0.1)
    kinds = {kind for _, _, kind in run.nodes}
    assert "corner" in kinds
    (attempt,) = run.attempts
    assert attempt.report["result"] == watched.attempt.report.result.value
    _, x_end, y_end, _ = watched.attempt.trajectory[-1]
    assert run.truth.x[-1] == pytest.approx(x_end, abs=0.02) and run.truth.y[-1] == pytest.approx(
        y_end, abs=0.02
    )
    # The estimate (odometry 5 cm to the left) starts at the start pose and follows the truth closely.
    assert run.estimate.y[-1] - y_end == pytest.approx(0.05, abs=0.01)
    assert run.estimate.x[-1] == pytest.approx(x_end, abs=0.02)


def test_commands_intents_state_and_log_of_the_real_controller(driven: Recorded) -> None:
    by_topic: dict[str, list[Any]] = {}
    for topic, _, msg in messages(driven.path):
        by_topic.setdefault(topic, []).append(msg)
    limits = driven.cfg.limits
    commands = by_topic[t.COMMAND]
    assert commands[0] == {"vx": 0.0, "vy": 0.0, "va": 0.0}
    assert any(c["vx"] > 0.0 for c in commands)
    assert all(math.hypot(c["vx"], c["vy"]) <= limits.max_speed + 1e-9 for c in commands)
    assert {i["kind"] for i in by_topic[t.INTENT]} >= {"Drive"}
    states = [s["state"] for s in by_topic[t.STATE]]
    assert states and all(a != b for a, b in itertools.pairwise(states))  # logged on change only
    ended = [m for m in by_topic[t.LOG] if m.message.startswith("run ended")]
    assert len(ended) == 1 and ended[0].name == "pico.runtime" and ended[0].level == 2  # foxglove's INFO


def test_a_percept_of_unknown_shape_records_empty_entities() -> None:
    scene = encode.percept_scene(object(), 1.0)
    assert scene is not None  # nothing recognised: every entity sent, each empty, no error
    sight = type("Sight", (), {"percept": None, "view": 3})()
    assert encode.percept_scene(sight, 1.0) is not None


def test_attempts_follow_one_another_on_one_timeline(tmp_path: Path) -> None:
    cfg = default_sim_run_config()
    world = load_world(WORLDS / "tiny_corridor.toml", cfg.sim)
    path = tmp_path / "two.mcap"
    telemetry = Telemetry(cfg, record=path, world=world)
    for number in (1, 2):
        run_attempt(world, cfg, seed=number, time_budget=1.5, telemetry=telemetry, attempt=number)
    telemetry.close()
    run = readback.read_run(path)
    first, second = run.attempts
    assert (first.number, second.number) == (1, 2)
    assert first.start == 0.0 and first.end == pytest.approx(1.5, abs=0.05)
    assert second.start == first.end and second.end == pytest.approx(3.0, abs=0.1)
    assert first.report["attempt"] == 1 and second.report["attempt"] == 2
    # Each attempt starts at the start pose again; the picture draws them apart.
    assert run.truth.between(second.start, second.end).x[0] == pytest.approx(world.start.x, abs=0.02)
    assert np.all(np.diff(run.truth.t) > 0)
