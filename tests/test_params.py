"""Config reaches the skills and the task manager through their factories, each value from one place."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import pytest

from pico.config import Config, default_config, load_config
from pico.footprint import Footprint
from pico.perception.pipeline import perceive
from pico.skills.params import view_params
from pico.tasks.params import manager_params
from tests.perception.scenes import cast, dead_end

BASE = default_config()


def built(cfg: Config) -> tuple[Any, ...]:
    return (view_params(cfg), manager_params(cfg))


def test_one_footprint_reaches_every_layer() -> None:
    cfg = load_config(overrides=["robot.length=0.3", "robot.width=0.5"])
    clearance = cfg.skills.clearance
    view, manager = view_params(cfg), manager_params(cfg)
    assert (cfg.perception.footprint.length, cfg.perception.footprint.width) == (0.3, 0.5)
    assert (view.repulsion.half_length, view.repulsion.half_width) == (0.15, 0.25)
    assert (manager.drive.half_length, manager.drive.half_width) == (0.15, 0.25)
    assert manager.turn.sweep_radius == pytest.approx(math.hypot(0.15, 0.25))
    # one lane width, one formula, for the lanes and the junctions
    assert view.lanes.lane_width == manager.junctions.lane_width == pytest.approx(0.5 + 2.0 * clearance)
    assert view.lanes.near_depth == pytest.approx(0.25 + clearance)


def _nudged(value: object) -> object:
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise TypeError(f"no nudge for {value!r}")
    return value + 1 if isinstance(value, int) else value * 1.5 + 0.01


@pytest.mark.parametrize("section", ["robot", "skills", "tasks"])
def test_every_key_of_the_controllers_sections_reaches_a_parameter_object(section: str) -> None:
    # A key that no factory reads would be a tunable that tunes nothing.
    table = getattr(BASE, section)
    before = built(BASE)
    dead = []
    # [robot] also names the devices and their answer timeout: the link's, not the controller's.
    keys = dataclasses.fields(Footprint) if section == "robot" else dataclasses.fields(table)
    for f in keys:
        changed = dataclasses.replace(table, **{f.name: _nudged(getattr(table, f.name))})
        cfg = dataclasses.replace(BASE, **{section: changed})
        if built(cfg) == before:
            dead.append(f.name)
    assert not dead, f"[{section}] keys that reach no parameter object: {dead}"


def test_perception_takes_the_same_footprint() -> None:
    # 0.3 m before a door, a 0.2 m long PICO is inside the door area; a 1.5 m long
    # one (set in the same [robot] table) reaches too far back to ring.
    scan = cast(dead_end(1.0), pose=(0.6, 0.0, 0.0))
    (short,) = perceive(scan, BASE.perception).doors
    (long,) = perceive(scan, load_config(overrides=["robot.length=1.5"]).perception).doors
    assert short.robot_in_area and not long.robot_in_area
