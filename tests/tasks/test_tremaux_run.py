"""``--strategy tremaux`` end to end on a small world, in virtual time: explore, ring, get out."""

from __future__ import annotations

from sim.config import load_sim_run_config
from sim.referee import Result
from sim.session import simulate_spec

CFG = load_sim_run_config([], ["mapping.scan_matching=true", "strategy.tremaux.ring=last"])


def test_tremaux_rings_at_the_dead_ends_only_once_the_map_shows_no_other_way_and_gets_out() -> None:
    """``ring = "last"`` on the tiny door world: a corridor closed behind PICO and by the door ahead.
    Once both ends are seen closed, the explorer rings at each (the nearer first) and leaves through
    the door."""
    (report,) = simulate_spec("tiny_door", CFG, strategy="tremaux", seed=3, attempts=1, time_budget=60.0)
    assert report.result is Result.EXITED
    assert report.door_opened and report.door_requests <= 2
    assert report.min_clearance_m >= 0.10
    assert report.violations == 0


def test_tremaux_rings_on_the_pass_drives_on_and_notices_the_door_open_behind_it() -> None:
    """``ring = "passing"`` on the tiny door world: PICO rings at the door on its way (no wait), drives
    on to the dead end behind it and rings there too, each once; it then sees from there that the first
    one opened and leaves through it, with no third ring (Pledge would ring again). Seen from there
    it is out in about 17 s; left to the map clearing the door's cells, 21 s."""
    cfg = load_sim_run_config([], ["mapping.scan_matching=true", "strategy.tremaux.ring=passing"])
    (report,) = simulate_spec("tiny_door", cfg, strategy="tremaux", seed=3, attempts=1, time_budget=60.0)
    assert report.result is Result.EXITED
    assert report.door_opened and report.door_requests == 2
    assert report.sim_time_s < 19.0
    assert report.min_clearance_m >= 0.10
    assert report.violations == 0
