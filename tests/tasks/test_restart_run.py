"""The restart end to end, in virtual time: attempt 1 (tremaux) calls it once a way out is known,
attempt 2 drives that way from the saved map, rings once and gets out faster."""

from __future__ import annotations

import dataclasses
import math
import tempfile
from pathlib import Path

import numpy as np
import pytest

from pico.mapping.store import MapStore
from pico.strategy.way_out import DoorNote
from pico.tasks.explore import Explorer
from pico.tasks.known_way import KnownWay
from pico.way_notes import WayNotes, load_notes, save_notes
from sim.config import SimRunConfig, load_sim_run_config
from sim.referee import Result
from sim.session import controller_factory, prepare_world, simulate, simulate_spec

CFG = load_sim_run_config([], ["mapping.scan_matching=true", 'strategy.restart="when_known"'])


def with_restart(restart: str) -> SimRunConfig:
    return dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, restart=restart))  # type: ignore[arg-type]


def test_attempt_1_restarts_once_the_way_is_known_and_attempt_2_drives_it_out_faster() -> None:
    """tiny_restart: PICO starts facing a dead end; attempt 1 rings there first, then at the door,
    and restarts when the door opens onto the outside; attempt 2 goes straight to the door."""
    first, second = simulate_spec(
        "tiny_restart", CFG, strategy="tremaux", seed=0, attempts=2, time_budget=120.0
    )
    assert first.result is Result.RESTARTED and first.door_opened
    assert second.result is Result.EXITED
    assert second.sim_time_s < first.sim_time_s - 5.0  # no ring at the dead end, no search
    assert second.door_requests == 1 and second.door_opened
    assert second.min_clearance_m >= 0.10 and second.violations == 0
    assert second.mission_time_s == pytest.approx(first.sim_time_s + second.sim_time_s)


@pytest.mark.parametrize("restart", ["never", "on_failure"])
def test_only_when_known_lets_the_explorer_call_a_restart_and_never_in_the_last_attempt(restart: str) -> None:
    rng = np.random.default_rng(0)
    for cfg, attempt, may in ((with_restart(restart), 1, False), (CFG, 1, True), (CFG, 2, False)):
        tasks = controller_factory(cfg, "tremaux", None, 2)(attempt, rng).tasks  # type: ignore[attr-defined]
        assert isinstance(tasks, Explorer) and (tasks.watch is not None) is may
    assert not isinstance(tasks, KnownWay)  # no map loaded: nothing to drive but exploring


# map frame: PICO starts facing the world's -x, so the door at world x = 2.5 lies at map x = -2.5
WRONG_NOTES = {
    "none": None,
    "past": DoorNote(-4.0, 0.0, math.pi, -4.5, 0.0),  # gen:29: 1 m past, from a neighbouring candidate
    "short": DoorNote(-0.7, 0.0, math.pi, -1.2, 0.0),  # gen:26: the door credited to another dead end
}


@pytest.mark.parametrize("note", WRONG_NOTES)
def test_attempt_2_rings_where_its_way_is_shut_though_no_door_was_noted_there(note: str) -> None:
    """Attempt 1 saw the outside through the door open without noting a door (here: the world without
    it), or noted it where it was not (as a ring on the pass at a neighbouring candidate does);
    attempt 2 drives the map's own way and finds it shut where the map had free: the world's door,
    closed again. It rings there once and drives on through, instead of exploring or ringing at the
    note (gen:40: 183 s -> 25 s; gen:29, a note 1 m past: a timeout -> 41 s; gen:26, 2.6 m off:
    124 s -> 32 s)."""
    with_door = prepare_world(str(Path(__file__).with_name("long_restart.toml")), CFG.sim)
    without = dataclasses.replace(with_door, doors=())
    with tempfile.TemporaryDirectory(prefix="pico-test-map-") as folder:
        store = MapStore(Path(folder) / "map.yaml", CFG.occupancy)
        factory = controller_factory(CFG, "tremaux", store, 2)
        (first,) = simulate(without, CFG, factory, strategy="tremaux", seed=0, attempts=1, map_store=store)
        assert first.report.result is Result.RESTARTED and not load_notes(store.path).doors
        wrong = WRONG_NOTES[note]
        if wrong is not None:
            save_notes(store.path, WayNotes(doors=(wrong,)))
            assert load_notes(store.path).doors
        (second,) = simulate(
            with_door, CFG, lambda _, rng: factory(2, rng), strategy="tremaux", seed=0, attempts=1
        )
    assert isinstance(second.runtime.controller.tasks, KnownWay)  # type: ignore[attr-defined]
    report = second.report
    assert report.result is Result.EXITED and report.door_requests == 1 and report.door_opened
    assert report.sim_time_s < 25.0  # 8 m on from a turn about, and the door's 5 s
    assert report.min_clearance_m >= 0.10 and report.violations == 0
