"""Loop closure: keyframes bounded by the area, a drifted return to old ground corrected, a misfit refused."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from pico.mapping.grid import scan_points
from pico.mapping.loops import LoopCloser
from pico.mapping.params import loop_params
from pico.types import Pose2D
from sim.config import load_sim_run_config
from tests.mapping.scenes import cell_centres, laser, world_of

CFG = load_sim_run_config(overrides=["mapping.scan_matching=true", "mapping.loop_closure=true"])
SIGMA = CFG.mapping.match_heading_sigma


def _closer(**changes: float) -> LoopCloser:  # only float fields are changed here
    return LoopCloser(dataclasses.replace(loop_params(CFG), **changes), CFG.occupancy, CFG.matching)  # type: ignore[arg-type]


def test_keyframes_grow_with_the_ground_covered_not_the_time_driven_in_circles() -> None:
    loops = _closer(min_travel=1e9)  # no loop matching: this counts keyframes only
    scan = np.random.default_rng(0).uniform(-3.0, 3.0, (400, 2))
    counts = []
    for _ in range(20):
        for a in np.linspace(0.0, 2.0 * math.pi, 60, endpoint=False):
            loops.observe(Pose2D(math.cos(a), math.sin(a), a + math.pi / 2), scan, SIGMA)
        counts.append(len(loops.keyframes))
    assert counts[0] >= 6  # a 6.3 m circle at 0.75 m spacing, headings turning
    assert counts[-1] == counts[0]  # 19 more laps add none
    assert max(len(k.scans) for k in loops.keyframes) <= CFG.mapping.keyframe_scans


def _tour(drift: float = 0.006) -> tuple[list[Pose2D], list[Pose2D], list[np.ndarray]]:
    """Out along a row of a generated maze's cells and back; the estimate drifts ``drift`` per metre across the row."""
    world = world_of(3, CFG)
    cells = cell_centres(world, CFG)[:6]  # one row of the maze
    truth = [*cells, *cells[-2::-1]]
    las = laser(world, CFG.sim.laser, seed=1)
    scans = [scan_points(las.scan(p, 0.0))[0] for p in truth]
    travel = np.concatenate(
        ([0.0], np.cumsum([math.hypot(b.x - a.x, b.y - a.y) for a, b in itertools.pairwise(truth)]))
    )
    est = [Pose2D(p.x, p.y + drift * t, p.a) for p, t in zip(truth, travel, strict=True)]
    return truth, est, scans


def test_back_on_old_ground_the_drifted_estimate_is_corrected_and_the_grid_rebuilt() -> None:
    truth, est, scans = _tour()
    loops = _closer(min_travel=4.0)  # the tour is 11 m long
    closures = [
        (k, c) for k, (p, s) in enumerate(zip(est, scans, strict=True)) if (c := loops.observe(p, s, SIGMA))
    ]
    assert closures, "no loop closed"
    k, c = closures[-1]
    before = math.hypot(est[k].x - truth[k].x, est[k].y - truth[k].y)
    after = math.hypot(c.pose.x - truth[k].x, c.pose.y - truth[k].y)
    assert before > 0.05 and after < 0.4 * before
    assert c.loop_chi2 < CFG.mapping.loop_max_chi2
    assert loops.rebuilt().occupied().sum() > 100


def test_a_loop_the_chain_cannot_take_is_refused_and_moves_no_keyframe() -> None:
    _, est, scans = _tour(drift=0.012)
    loops = _closer(
        min_travel=4.0, chain_drift=1e-4, chain_heading_drift=1e-5
    )  # a chain told it is exact: 5 cm off the old keyframes cannot fit
    for p, s in zip(est, scans, strict=True):
        kept = [k.pose.copy() for k in loops.keyframes]
        assert loops.observe(p, s, SIGMA) is None
        assert all(np.array_equal(a, k.pose) for a, k in zip(kept, loops.keyframes[: len(kept)], strict=True))
    assert loops.rejected >= 1 and loops.closures == 0
