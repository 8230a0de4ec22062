"""``pico world``: describes good worlds, names the problem in bad ones, exit 0 / 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from pico.cli import main

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"


def test_shipped_worlds_are_valid_and_described(capsys: pytest.CaptureFixture[str]) -> None:
    files = sorted(str(p) for p in WORLDS.glob("*.toml"))
    assert main(["world", *files, "--json"]) == 0
    described = json.loads(capsys.readouterr().out)
    assert len(described) == len(files)
    for d in described:
        assert d["valid"] is True
        assert d["oracle"]["length_m"] > 0
    default = next(d for d in described if d["source"].endswith("default.toml"))
    assert len(default["doors"]) == 1


def test_a_bad_world_is_named_and_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "broken.pgm"
    bad.write_bytes(b"not an image")
    assert main(["world", str(WORLDS / "tiny_room.toml"), str(bad)]) == 2
    captured = capsys.readouterr()
    assert "tiny room" in captured.out
    assert "broken.pgm" in captured.err
    assert "Traceback" not in captured.err


def test_a_missing_file_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["world", str(tmp_path / "nowhere.toml")]) == 2
    assert "nowhere.toml" in capsys.readouterr().err
