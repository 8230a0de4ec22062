"""Loop closure: keyframes bounded by the area, a drifted return to old ground corrected, a misfit refused."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from pico.mapping.anchor import AxisSighting, HeadingAnchor
from pico.mapping.grid import scan_points
from pico.mapping.localiser import Localiser, Verdict
from pico.mapping.localiser import scan_points as localiser_points
from pico.mapping.loops import LoopCloser
from pico.mapping.params import anchor_params, localiser_params, loop_params
from pico.maze import Finish, FinishKind, World
from pico.perception.scan import CleanScan, clean_scan
from pico.types import Odometry, Pose2D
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


def test_a_loop_match_below_the_loops_own_fit_closes_nothing() -> None:
    _, est, scans = _tour()
    loops = _closer(min_travel=4.0, min_inliers=1.01)  # no match fits that well (with 0.85 one closes)
    assert all(loops.observe(p, s, SIGMA) is None for p, s in zip(est, scans, strict=True))
    assert loops.closures == 0 and loops.rejected == 0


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


def _ring() -> World:
    """A square ring corridor 1.2 m wide round a 2.6 m block, with stubs on the outer wall so
    that no straight stretch is a featureless corridor."""
    t = 0.05
    walls = [
        (-2.5, -2.5, 2.5, -2.5), (2.5, -2.5, 2.5, 2.5), (2.5, 2.5, -2.5, 2.5), (-2.5, 2.5, -2.5, -2.5),
        (-1.3, -1.3, 1.3, -1.3), (1.3, -1.3, 1.3, 1.3), (1.3, 1.3, -1.3, 1.3), (-1.3, 1.3, -1.3, -1.3),
        (-0.4, -2.5, -0.4, -2.2), (2.5, 0.7, 2.2, 0.7), (0.9, 2.5, 0.9, 2.2), (-2.5, -0.2, -2.2, -0.2),
    ]  # fmt: skip
    return World(
        "ring",
        np.array([(*w, t) for w in walls]),
        (),
        Pose2D(-1.9, -1.9, 0.0),
        Finish(FinishKind.OUTSIDE_BBOX),
    )


def _laps(laps: float, step: float) -> list[Pose2D]:
    """Poses along the corridor's middle (a 3.8 m square), anticlockwise, heading along it."""
    corners = [(-1.9, -1.9), (1.9, -1.9), (1.9, 1.9), (-1.9, 1.9)]
    out = []
    for k in range(round(laps * 15.2 / step)):
        d = (k * step) % 15.2
        side, along = int(d // 3.8), d % 3.8
        (x0, y0), (x1, y1) = corners[side], corners[(side + 1) % 4]
        a = math.atan2(y1 - y0, x1 - x0)
        out.append(Pose2D(x0 + along * math.cos(a), y0 + along * math.sin(a), a))
    return out


def test_round_a_ring_the_closed_loop_keeps_the_second_lap_off_the_first_laps_drift() -> None:
    """Odometry drifting 3 cm per metre sideways and 0.02 rad per lap (3x the degraded profile's
    and more). Matching against its own map the estimate is 5.4 cm off late in the first lap,
    and without loop closure (or without the rebuild) 5 cm again on the second, where the map
    it built is bent; the closed loop rebuilds the map and the second lap stays within 2 cm.
    After a closure the estimate is the closure's pose, on the rebuilt grid (when it moved the
    keyframes more than loop_rebuild_move), and matches fit."""
    # Without face_by_normal and walls_stop_beams (on since stop 29), whose map holds the first lap
    # within 2.6 cm here: this keeps the drift the test was written for, 5.4 cm, for the loop to undo.
    cfg = load_sim_run_config(
        overrides=[
            "mapping.scan_matching=true",
            "mapping.loop_closure=true",
            "matching.face_by_normal=false",
            "occupancy.walls_stop_beams=false",
        ]
    )
    truth = _laps(1.9, 0.15)
    las = laser(_ring(), cfg.sim.laser, seed=2, dropout=0.02, outlier=0.01)
    loc = Localiser(localiser_params(cfg), cfg.occupancy, cfg.matching, HeadingAnchor(anchor_params(cfg)))
    assert loc.loops is not None
    errors: list[float] = []
    odometry_errors: list[float] = []
    closed_at: int | None = None
    rebuilds = 0
    for t, p in enumerate(truth):
        s = 0.15 * t
        o = Pose2D(0.0, 0.03 * s, 0.02 * s / 15.2).compose(p)  # odometry's error grows with travel
        odom = Odometry(o.x, o.y, o.a, float(t))
        scan = clean_scan(
            las.scan(p, float(t)), cfg.perception.range_step, past_dropouts=cfg.perception.mend_past_dropouts
        )
        assert isinstance(scan, CleanScan)
        for _ in range(cfg.mapping.grid_every):  # one grid update a step
            grid, closure = loc.grid, loc.closure
            verdict = loc.update(localiser_points(scan), AxisSighting(None, 0.0, 0.0), odom)
            if loc.closure is not closure:
                assert loc.closure is not None
                here = loc.correction.apply(odom)
                assert math.hypot(here.x - loc.closure.pose.x, here.y - loc.closure.pose.y) < 1e-9
                if loc.closure.moved > cfg.mapping.loop_rebuild_move:
                    assert loc.grid is not grid and loc.field is None  # rebuilt; the field follows
                    rebuilds += 1
                else:
                    assert loc.grid is grid  # a closure that moved the keyframes by a few mm: not worth it
                closed_at = len(errors) if closed_at is None else closed_at
            elif closed_at is not None:
                assert verdict is not Verdict.POOR
        est = loc.correction.apply(odom)
        errors.append(math.hypot(est.x - p.x, est.y - p.y))
        odometry_errors.append(math.hypot(o.x - p.x, o.y - p.y))
    assert max(odometry_errors) > 0.3
    assert rebuilds >= 1
    assert closed_at is not None and 0.9 * 15.2 / 0.15 < closed_at < 1.1 * 15.2 / 0.15  # near the start again
    assert max(errors[:closed_at]) > 0.03  # the drift the loop undoes
    assert max(errors[closed_at:]) < 0.02
