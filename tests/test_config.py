"""Config: the shipped file is complete and documented; every error names where and what."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from pico.cli import main
from pico.config import Config, load_config, shipped_config_path
from pico.errors import ConfigError

KEY_LINE = re.compile(r"^(?P<key>[a-z_]+)\s*=\s*(?P<value>[^#]+?)\s*(?:#\s*(?P<comment>.*))?$")


def test_shipped_config_loads_into_frozen_dataclasses() -> None:
    cfg = load_config()
    assert isinstance(cfg, Config)
    with pytest.raises(AttributeError):
        cfg.limits.max_speed = 1.0  # type: ignore[misc]


def test_every_key_has_a_unit_and_a_reason() -> None:
    for n, line in enumerate(shipped_config_path().read_text().splitlines(), 1):
        m = KEY_LINE.match(line)
        if not m:
            continue
        comment = m.group("comment") or ""
        assert re.match(r"\[[^\]]+\]\s+\S.{10,}", comment), (
            f"config.toml:{n}: '{m.group('key')}' needs '# [unit] reason'"
        )


def test_layers_override_in_order(tmp_path: Path) -> None:
    user = tmp_path / "mine.toml"
    user.write_text("[runtime]\ncontrol_hz = 25.0\nsense_hz = 40\n")
    cfg = load_config([user], ["runtime.control_hz=30"])
    assert cfg.runtime.control_hz == 30.0
    assert cfg.runtime.sense_hz == 40.0  # an integer is a fine number
    assert cfg.limits.max_speed == 0.5  # untouched keys keep the shipped value


@pytest.mark.parametrize(
    ("content", "overrides", "expect"),
    [
        (
            "[runtime]\ncontrol_hz = 'fast'\n",
            [],
            r"mine\.toml: runtime\.control_hz: expected a finite number, found str 'fast'",
        ),
        (
            "[runtime]\ncontrol_hz = -5\n",
            [],
            r"mine\.toml: runtime\.control_hz: expected a number in \[0\.1, 1000\], found int -5",
        ),
        (
            "[runtime]\ncontrl_hz = 5\n",
            [],
            r"mine\.toml: runtime\.contrl_hz: unknown key \(this table has: .*control_hz",
        ),
        ("[nosuchsection]\nx = 1\n", [], r"mine\.toml: nosuchsection: unknown key"),
        (
            "[limits]\nmax_speed = 0.9\n",
            [],
            r"mine\.toml: limits\.max_speed: expected a number in \[0, 0\.5\], found float 0\.9",
        ),
        (
            "[sim.laser]\nmiss = 'never'\n",
            [],
            r"mine\.toml: sim\.laser\.miss: expected one of 'zero', 'inf', 'nan'",
        ),
        (
            "[sim.laser]\nbeams = 10.5\n",
            [],
            r"mine\.toml: sim\.laser\.beams: expected an integer, found float 10\.5",
        ),
        ("runtime = 3\n", [], r"mine\.toml: runtime: expected a table, found int 3"),
        ("[runtime\n", [], r"mine\.toml: not valid TOML"),
        (
            "",
            ["runtime.control_hz=true"],
            r"--set runtime\.control_hz=true: runtime\.control_hz: expected a finite number, found boolean true",
        ),
        ("", ["justaword"], r"--set justaword: expected section\.key=value"),
        (
            "[perception]\nfootprint_x = 0.3\n",
            [],
            r"mine\.toml: perception\.footprint_x: unknown key",
        ),
        (
            "[perception.footprint]\nwidth = 0.5\n",
            [],
            r"mine\.toml: perception\.footprint: set \[robot\] instead: it is shared",
        ),
        ("[robot]\nwidth = 0\n", [], r"mine\.toml: robot\.width: expected a number in \[0\.01, 2\]"),
    ],
)
def test_each_error_names_the_file_the_key_and_what_was_wrong(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str, overrides: list[str], expect: str
) -> None:
    user = tmp_path / "mine.toml"
    user.write_text(content)
    argv = ["--config", str(user), "--sim"]
    for o in overrides:
        argv += ["--set", o]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert re.search(expect, err), err
    assert "Traceback" not in err


def test_a_missing_config_file_is_named(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--config", str(tmp_path / "nope.toml"), "--sim"]) == 2
    assert "nope.toml: cannot read config file" in capsys.readouterr().err


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--bogus"]) == 2
    assert "unrecognized arguments: --bogus" in capsys.readouterr().err
    assert main(["--laser", "/dev/pico-test-no-such-laser"]) == 2  # the robot backend, its laser absent
    assert "laser /dev/pico-test-no-such-laser: cannot open" in capsys.readouterr().err


def test_the_robot_config_leaves_the_sim_tables_to_the_simulator(tmp_path: Path) -> None:
    """The robot path loads config.toml with its [sim.*] tables unread; the simulator checks them."""
    from sim.config import load_sim_run_config

    user = tmp_path / "mine.toml"
    user.write_text("[sim.laser]\nbeems = 3\n")
    cfg = load_config([user])
    assert not hasattr(cfg, "sim")
    with pytest.raises(ConfigError, match=r"sim\.laser\.beems: unknown key"):
        load_sim_run_config([user])
    both = load_sim_run_config()
    assert both.runtime == cfg.runtime and both.sim.laser.beams > 0  # the same layers, plus the simulator's
