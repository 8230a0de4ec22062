"""A sight makes the tasks' part of a scan when they first read it, once, and the same as at once."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import pico.brain
from pico.brain import door_walls, heading_error, make_controller
from pico.config import default_config
from pico.perception.pipeline import perceive_walls, walls_from_lines
from pico.perception.scan import CleanScan, clean_scan
from pico.skills.params import view_params
from pico.skills.view import corridor_view
from pico.strategy.way_out import void_runs
from tests.synthetic import ascii_walls, in_cell, scan_from

MAZE = """
+--+--+--+
|        |
+--+  +--+
   |  |
   +  +
"""


def test_the_scene_is_made_on_first_reading_once_and_as_it_would_be_at_once(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    cfg = default_config()
    brain = make_controller(cfg, "pledge", np.random.default_rng(0))
    scan = scan_from(ascii_walls(MAZE), in_cell(1, 0, 90.0, dx=0.1), stamp=3.0)
    made = []

    def counted(*args: object) -> object:
        made.append(args)
        return corridor_view(*args)  # type: ignore[arg-type]

    def nodes_counted(*args: object) -> object:
        made.append(args)
        return walls_from_lines(*args)  # type: ignore[arg-type]

    monkeypatch.setattr(pico.brain, "corridor_view", counted)
    monkeypatch.setattr(pico.brain, "walls_from_lines", nodes_counted)
    sight = brain.perceive(scan)
    assert sight is not None
    assert sight.points.stamp == 3.0 and sight.axes.stamp == 3.0  # localisation's, at once
    assert made == []  # a sight no tick reads costs no view, no nodes, no doors
    view, doors, voids, reach = sight.view, sight.doors, sight.voids, sight.door_in_reach
    assert sight.view is view and len(made) == 2  # made once

    cleaned = clean_scan(scan, cfg.perception.range_step, past_dropouts=cfg.perception.mend_past_dropouts)
    assert isinstance(cleaned, CleanScan)
    percept = perceive_walls(cleaned, cfg.perception)
    now = corridor_view(cleaned, heading_error(cleaned, percept.dominant_direction), view_params(cfg))
    assert pickle.dumps(view) == pickle.dumps(now)  # to the bit, arrays and all
    assert np.array_equal(doors, door_walls(percept))
    min_beams = cfg.strategy.way_out.min_beams
    assert np.array_equal(voids, void_runs(cleaned.valid, cleaned.angles, cleaned.ranges, min_beams))
    assert reach == any(d.robot_in_area for d in percept.doors)


def test_no_door_seen_is_an_empty_table_of_two_columns() -> None:
    cfg = default_config()
    corridor = ascii_walls("\n+--+--+--+--+\n\n+--+--+--+--+\n")  # open at both ends: no dead end
    cleaned = clean_scan(
        scan_from(corridor, in_cell(1, 0, 0.0)),
        cfg.perception.range_step,
        past_dropouts=cfg.perception.mend_past_dropouts,
    )
    assert isinstance(cleaned, CleanScan)
    percept = perceive_walls(cleaned, cfg.perception)
    assert not percept.doors
    doors = door_walls(percept)
    assert doors.shape == (0, 2) and doors.dtype == np.float64
