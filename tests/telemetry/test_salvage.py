"""A recording never closed (the run killed, the power gone) is read up to its cut and drawn."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from pico.cli import main
from pico.telemetry.readback import JsonDecoderFactory, read_run
from pico.telemetry.salvage import closed, salvage
from pico.telemetry.session import Telemetry
from sim.config import default_sim_run_config
from sim.formats import load_world
from tests.telemetry.simrun import run_attempt

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"


def json_recording(path: Path, messages: int, chunk_size: int) -> None:
    """A metadata record, then ``messages`` JSON messages on one topic, in chunks of ``chunk_size`` bytes."""
    from mcap.writer import Writer

    with path.open("wb") as stream:
        writer = Writer(stream, chunk_size=chunk_size)
        writer.start()
        writer.add_metadata("pico.run", {"world": "test"})
        channel = writer.register_channel("/count", "json", 0)
        for k in range(messages):
            stamp = k * 10_000_000
            writer.add_message(channel, stamp, json.dumps({"k": k}).encode(), stamp)
        writer.finish()  # type: ignore[no-untyped-call]


def test_a_cut_file_gives_every_message_of_the_chunks_before_the_cut(tmp_path: Path) -> None:
    whole = tmp_path / "whole.mcap"
    json_recording(whole, 2000, chunk_size=2048)
    data = whole.read_bytes()
    assert closed(whole)
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    assert not closed(cut)
    found = salvage(cut, [JsonDecoderFactory()])
    counts = [message["k"] for _, _, message in found.messages]
    # Each message once, in order from the first, up to the chunk the cut fell in (half the
    # bytes hold more than half the messages: the indexes and the summary are at the end).
    assert 500 < len(counts) < 2000
    assert counts == list(range(len(counts)))
    assert found.metadata == {"pico.run": {"world": "test"}}
    assert found.cut  # says why reading stopped


def test_only_the_topics_asked_for_are_decoded(tmp_path: Path) -> None:
    whole = tmp_path / "whole.mcap"
    json_recording(whole, 50, chunk_size=2048)
    assert salvage(whole, [JsonDecoderFactory()], topics=["/other"]).messages == []
    assert len(salvage(whole, [JsonDecoderFactory()], topics=["/count"]).messages) == 50


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    cfg = default_sim_run_config()
    world = load_world(WORLDS / "tiny_corridor.toml", cfg.sim)
    path = tmp_path_factory.mktemp("salvage") / "run.mcap"
    telemetry = Telemetry(cfg, record=path, world=world, run_info={"world": world.name})
    run_attempt(world, cfg, time_budget=3.0, telemetry=telemetry)
    telemetry.close()
    return path


def test_a_run_cut_in_its_summary_reads_as_the_whole_run_without_its_result(
    recording: Path, tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    data = recording.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[:-40])  # the footer and the end of the summary gone
    whole, part = read_run(recording), read_run(cut)
    assert part.world is not None and part.world.name == whole.world.name  # type: ignore[union-attr]
    np.testing.assert_array_equal(part.truth.x, whole.truth.x)
    np.testing.assert_array_equal(part.estimate.y, whole.estimate.y)
    assert "never closed" in caplog.text


def test_render_draws_a_cut_run_and_refuses_one_cut_before_any_record(
    recording: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    data = recording.read_bytes()
    cut = tmp_path / "cut.mcap"
    cut.write_bytes(data[: len(data) // 2])
    assert main(["render", str(cut), "-o", str(tmp_path / "cut.png")]) == 0
    assert (tmp_path / "cut.png").stat().st_size > 0
    capsys.readouterr()
    bare = tmp_path / "bare.mcap"
    bare.write_bytes(data[:12])  # the magic and a few bytes of the header
    assert main(["render", str(bare), "-o", str(tmp_path / "bare.png")]) == 2
    assert "bare.mcap: not a readable MCAP recording (cut short before any record" in capsys.readouterr().err
