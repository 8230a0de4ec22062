"""The localiser's verdicts: a scan that does not fit moves nothing and, repeated, makes the estimate lost."""

from __future__ import annotations

import math

from pico.mapping.anchor import AxisSighting, HeadingAnchor
from pico.mapping.frame import MapFromOdom
from pico.mapping.localiser import Localiser, Verdict, scan_points
from pico.mapping.params import anchor_params, localiser_params
from pico.perception.scan import CleanScan, clean_scan
from pico.types import Odometry
from sim.config import load_sim_run_config
from tests.mapping.scenes import cell_centres, laser, mapped, world_of

CFG = load_sim_run_config(overrides=["mapping.scan_matching=true"])  # the localiser as it runs when on
NO_AXES = AxisSighting(None, 0.0, 0.0)  # the anchor stays out of it: only the matcher speaks


def cleaned(scan: object) -> CleanScan:
    c = clean_scan(scan, CFG.perception.range_step)  # type: ignore[arg-type]
    assert isinstance(c, CleanScan)
    return c


def test_poor_matches_leave_the_estimate_alone_lower_the_confidence_and_end_lost_until_one_fits() -> None:
    world = world_of(3, CFG)
    poses = cell_centres(world, CFG)
    loc = Localiser(
        localiser_params(CFG),
        CFG.occupancy,
        CFG.matching,
        HeadingAnchor(anchor_params(CFG)),
        mapped(world, CFG, poses),
    )
    here = poses[len(poses) // 2]
    odom = Odometry(here.x + 0.05, here.y - 0.04, here.a + math.radians(0.3), 0.0)  # 6 cm off
    other = laser(world_of(11, CFG), CFG.sim.laser, seed=2)  # another maze: a view that fits nowhere here
    n = CFG.mapping.lost_after
    for k in range(n):
        verdict = loc.update(scan_points(cleaned(other.scan(here, 0.0))), NO_AXES, odom)
        assert verdict is Verdict.POOR
        assert loc.correction == MapFromOdom()  # no jump on a poor match
        assert loc.confidence == 1.0 - (k + 1) / n
    assert loc.lost
    own = laser(world, CFG.sim.laser, seed=3)
    assert loc.update(scan_points(cleaned(own.scan(here, 0.0))), NO_AXES, odom) is Verdict.ACCEPTED
    assert not loc.lost and loc.confidence == 1.0
    fixed = loc.correction.apply(odom)
    assert math.hypot(fixed.x - here.x, fixed.y - here.y) < 0.015  # the full window found the truth
    assert abs(fixed.a - here.a) < math.radians(0.5)
