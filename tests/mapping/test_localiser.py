"""The localiser's verdicts: a scan that does not fit moves nothing and, repeated, makes the estimate lost."""

from __future__ import annotations

import dataclasses
import math
from typing import Literal

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.anchor import AxisSighting
from pico.mapping.frame import MapFromOdom
from pico.mapping.grid import OccupancyGrid
from pico.mapping.localiser import Localiser, ScanPoints, Verdict, fused, scan_points
from pico.mapping.matcher import Match
from pico.maze import Door
from pico.types import Odometry, Pose2D, wrap_angle
from sim.config import SimRunConfig, load_sim_run_config
from tests.mapping.scenes import cell_centres, laser, localiser_on, mapped, world_of
from tests.perception.scenes import cleaned

# The localiser as it runs when on, but matching every scan (standing or not): these tests judge each
# scan's verdict.
CFG = load_sim_run_config(
    overrides=["mapping.scan_matching=true", "mapping.match_every=1", "mapping.match_travel=0"]
)
SHIPPED = load_sim_run_config(overrides=["mapping.scan_matching=true"])
# The motion schedule as measured at rtf13d (off in config.toml): a match per 2.5 cm, 3 deg or 0.5 s,
# a grid update per 5 cm, 6 deg or 1 s, no sooner than match_every / grid_every scans.
MOTION = load_sim_run_config(
    overrides=[
        "mapping.scan_matching=true",
        "mapping.match_travel=0.025",
        "mapping.match_turn=3",
        "mapping.match_period=0.5",
        "mapping.grid_travel=0.05",
        "mapping.grid_turn=6",
        "mapping.grid_period=1",
    ]
)
NO_AXES = AxisSighting(None, 0.0, 0.0)  # the anchor stays out of it: only the matcher speaks


def test_poor_matches_leave_the_estimate_alone_lower_the_confidence_and_end_lost_until_one_fits() -> None:
    world = world_of(3, CFG)
    poses = cell_centres(world, CFG)
    loc = localiser_on(CFG, mapped(world, CFG, poses))
    here = poses[len(poses) // 2]
    odom = Odometry(here.x + 0.05, here.y - 0.04, here.a + math.radians(0.3), 0.0)  # 6 cm off
    other = laser(world_of(11, CFG), CFG.sim.laser, seed=2)  # another maze: a view that fits nowhere here
    n = CFG.mapping.lost_after
    version = loc.grid.version
    for k in range(n):
        verdict = loc.update(scan_points(cleaned(other.scan(here, 0.0))), NO_AXES, odom)
        assert verdict is Verdict.POOR
        assert loc.correction == MapFromOdom()  # no jump on a poor match
        assert loc.confidence == 1.0 - (k + 1) / n
    assert loc.lost
    assert loc.grid.version == version  # nor clear walls: its other beams fit nowhere either
    own = laser(world, CFG.sim.laser, seed=3)
    assert loc.update(scan_points(cleaned(own.scan(here, 0.0))), NO_AXES, odom) is Verdict.ACCEPTED
    assert not loc.lost and loc.confidence == 1.0
    fixed = loc.correction.apply(odom)
    assert math.hypot(fixed.x - here.x, fixed.y - here.y) < 0.015  # the full window found the truth
    assert abs(fixed.a - here.a) < math.radians(0.5)


@pytest.mark.parametrize("rate", [0.0, 0.3, 1.2])
def test_matches_and_grid_updates_come_as_pico_turns_or_the_clock_runs_never_more_often_than_the_scan_count(
    rate: float,
) -> None:
    m = MOTION.mapping
    matched, written = _turning_on_the_spot(MOTION, rate)
    if rate == 0.0:  # standing: on the clock alone
        assert matched == every(round(m.match_period * 30)) and written == every(round(m.grid_period * 30))
    else:  # the turn since the last one, in scans; no sooner than the scan count
        match_gap = max(m.match_every, math.ceil(math.radians(m.match_turn) / (rate / 30) - 1e-9))
        grid_turn = math.ceil(math.radians(m.grid_turn) / (rate / 30) - 1e-9)
        grid_gap = match_gap * max(math.ceil(m.grid_every / match_gap), math.ceil(grid_turn / match_gap))
        assert matched == every(match_gap) and written == every(grid_gap)
    # The figures: at 1.2 rad/s the turn alone would match every 2nd scan and map every 3rd.
    assert (rate, len(matched), len(written)) in [(0.0, 5, 3), (0.3, 11, 6), (1.2, 21, 11)]


def test_standing_after_a_poor_match_matches_come_on_the_scan_count_so_lost_takes_as_long_as_driving() -> (
    None
):
    world = world_of(3, MOTION)
    poses = cell_centres(world, MOTION)
    loc = localiser_on(MOTION, mapped(world, MOTION, poses))
    here = poses[len(poses) // 2]
    odom = Odometry(here.x, here.y, here.a, 0.0)
    other = laser(world_of(11, MOTION), MOTION.sim.laser, seed=2)  # a view that fits nowhere here
    m = MOTION.mapping
    scans = 1 + (m.lost_after - 1) * m.match_every  # 28 scans, under a second: not the clock's 5 s
    for k in range(scans):
        assert not loc.lost
        loc.update(scan_points(cleaned(other.scan(here, k / 30.0))), NO_AXES, odom)
    assert loc.lost and loc.counts[Verdict.POOR] == m.lost_after


def _turning_on_the_spot(cfg: SimRunConfig, rate: float) -> tuple[list[int], list[int]]:
    """Two seconds turning on the spot at ``rate`` rad/s, a scan every 1/30 s: the scans matched and
    those mapped."""
    world = world_of(3, cfg)
    poses = cell_centres(world, cfg)
    loc = localiser_on(cfg, mapped(world, cfg, poses))
    here = poses[len(poses) // 2]
    own = laser(world, cfg.sim.laser, seed=3)
    matched, written = [], []
    for k in range(61):
        t = k / 30.0
        pose = Pose2D(here.x, here.y, here.a + rate * t)
        before, version = sum(loc.counts.values()), loc.grid.version
        verdict = loc.update(
            scan_points(cleaned(own.scan(pose, t))), NO_AXES, Odometry(pose.x, pose.y, pose.a, t)
        )
        assert verdict is Verdict.ACCEPTED
        if sum(loc.counts.values()) > before:
            matched.append(k)
        if loc.grid.version != version:
            written.append(k)
    return matched, written


def every(gap: int) -> list[int]:
    """The scans of those two seconds, one in ``gap``."""
    return list(range(0, 61, gap))


@dataclasses.dataclass(frozen=True)
class _OpenedDoor:
    """PICO at the cell centre nearest a door the map holds closed, facing it, the door now open."""

    grid: OccupancyGrid  # mapped with the door closed
    door: Door
    odom: Odometry  # the true pose: odometry without drift
    scan: ScanPoints  # the view through the opened door


def _facing_an_opened_door(cfg: SimRunConfig) -> _OpenedDoor:
    world = world_of(3, cfg)
    poses = cell_centres(world, cfg)
    grid = mapped(world, cfg, poses)
    door = world.doors[0]
    mx, my = 0.5 * (door.x0 + door.x1), 0.5 * (door.y0 + door.y1)
    near = min(poses, key=lambda p: math.hypot(p.x - mx, p.y - my))
    here = Pose2D(near.x, near.y, math.atan2(my - near.y, mx - near.x))
    opened = laser(dataclasses.replace(world, doors=()), cfg.sim.laser, seed=4)
    return _OpenedDoor(
        grid, door, Odometry(here.x, here.y, here.a, 0.0), scan_points(cleaned(opened.scan(here, 0.0)))
    )


def test_an_opened_door_is_cleared_from_the_map_without_moving_the_estimate() -> None:
    d = _facing_an_opened_door(CFG)
    grid, odom, scan = d.grid, d.odom, d.scan
    mx, my = 0.5 * (d.door.x0 + d.door.x1), 0.5 * (d.door.y0 + d.door.y1)
    door_cell = grid.cells(np.array([mx]), np.array([my]))
    assert grid.occupied()[door_cell[1][0], door_cell[0][0]]
    loc = localiser_on(CFG, grid)
    assert loc.update(scan, NO_AXES, odom) is Verdict.POOR  # the rays through the mapped door fail the match
    assert loc.last is not None and loc.last.crossing_fraction > CFG.matching.max_crossing_fraction
    for _ in range(12):  # 3.5 -> under 0.62 log-odds at -0.4 a scan: 8 scans
        loc.update(scan, NO_AXES, odom)
    assert not loc.grid.occupied()[door_cell[1][0], door_cell[0][0]]  # the door's cells were cleared
    _near_truth(loc, odom)  # poor matches moved nothing, the good ones after did not throw it off
    assert loc.last.crossing_fraction <= CFG.matching.max_crossing_fraction  # the field shows the door open


@pytest.mark.parametrize("cfg", [SHIPPED, MOTION], ids=["shipped", "motion schedule"])
def test_standing_in_an_opened_door_the_localiser_alone_frees_its_cells_and_matches_again(
    cfg: SimRunConfig,
) -> None:
    # The shipped schedule, for the 3 s tremaux's restart stands in a door it opened: the door's cells
    # must read free in the map saved at the end of attempt 1, or attempt 2 plans no way through it.
    # Nothing but the localiser writes the grid here. Before the beams through the door were left out
    # of the verdict, every match stayed poor (the ground behind misfits) and the door never read free.
    d = _facing_an_opened_door(cfg)
    door, odom, scan = d.door, d.odom, d.scan
    loc = localiser_on(cfg, d.grid)
    for k in range(90):  # 3 s at 30 Hz: standing, the schedule matches and maps on the clock
        loc.update(dataclasses.replace(scan, stamp=k / 30.0), NO_AXES, odom)
    door_cells = _along_door(loc, door)
    assert loc.grid.free()[door_cells[1], door_cells[0]].all()  # free, not just under the wall threshold
    assert loc.verdict is Verdict.ACCEPTED  # matching again, with the door open on the map
    _near_truth(loc, odom)


def _near_truth(loc: Localiser, odom: Odometry) -> None:
    """The estimate within the matcher's error of the true pose ``odom`` (the matches after the door
    opened are judged without the beams through it, hundreds fewer: 7-12 mm here)."""
    fixed = loc.correction.apply(odom)
    assert math.hypot(fixed.x - odom.x, fixed.y - odom.y) < 0.02
    assert abs(fixed.a - odom.a) < math.radians(0.5)


def _along_door(loc: Localiser, door: object) -> tuple[np.ndarray, np.ndarray]:
    """The grid cells of the door's middle half (its ends meet the posts, which stay walls)."""
    x0, y0, x1, y1 = (getattr(door, k) for k in ("x0", "y0", "x1", "y1"))
    t = np.linspace(0.25, 0.75, 9)
    return loc.grid.cells(x0 + t * (x1 - x0), y0 + t * (y1 - y0))


def _match_at(x: float, y: float, information: np.ndarray) -> Match:
    return Match(Pose2D(x, y, 0.01), True, "", 500, 0.95, 0.0, 1.0, information)


def test_a_match_is_fused_by_its_information_across_a_corridor_and_odometry_keeps_its_length() -> None:
    seed = Pose2D(1.0, 2.0, 0.0)
    odometry = np.eye(2) * 0.01**2  # 1 cm since the last match
    # Hundreds of beams on both axes (1 mm either way): the match's position, nearly whole.
    pose, after = fused(seed, odometry, _match_at(1.04, 1.97, np.diag([1e6, 1e6, 1e5])), pinned_only=False)
    assert abs(pose.x - 1.04) < 0.002 and abs(pose.y - 1.97) < 0.002 and pose.a == 0.01
    assert after[0, 0] < 0.001**2  # surer than either
    # A corridor along x: the walls pin y; x is the coarse step's guess, 30 cm out. Odometry keeps x.
    corridor = np.diag([500.0, 1e6, 1e5])
    pose, after = fused(seed, odometry, _match_at(1.3, 1.97, corridor), pinned_only=True)
    assert pose.x == pytest.approx(1.0, abs=1e-6) and abs(pose.y - 1.97) < 0.002
    assert after[0, 0] == pytest.approx(odometry[0, 0]) and after[1, 1] < 0.001**2
    # Few beams (the exit, 3 cm either way) against odometry sure to 5 mm: a little of the shift.
    pose, _ = fused(
        seed, np.eye(2) * 0.005**2, _match_at(1.04, 2.0, np.diag([1e3, 1e3, 1e3])), pinned_only=False
    )
    assert 0.0 < pose.x - 1.0 < 0.01
    # An exact seed (the start) does not move.
    pose, _ = fused(seed, np.zeros((2, 2)), _match_at(1.04, 2.0, np.diag([1e6, 1e6, 1e5])), pinned_only=False)
    assert abs(pose.x - 1.0) < 1e-6


def test_a_corridor_s_match_that_slid_is_partial_but_one_that_turned_out_of_the_window_is_poor() -> None:
    # A corridor (the conditioning failed) takes the match's heading whole and its position across
    # only: a slide along it (strayed) costs nothing, but a turn out of the heading window would be
    # taken whole (head27: gen:11's exit, 4.7 degrees). Accepted or corridor, a turned match is poor.
    loc = localiser_on(CFG)
    corridor = Match(
        Pose2D(1.3, 2.0, 0.0), False, "corridor", 500, 0.95, 0.0, 0.004, np.diag([500.0, 1e6, 1e5])
    )
    assert loc._judge(dataclasses.replace(corridor, strayed=True), 0.0) is Verdict.PARTIAL
    assert loc._judge(dataclasses.replace(corridor, turned=True), 0.0) is Verdict.POOR
    assert loc.poor_streak == 1
    walls = dataclasses.replace(corridor, conditioning=0.8, turned=True, reason="turned")
    assert loc._judge(walls, 0.0) is Verdict.POOR


def test_a_match_that_strayed_with_its_length_half_pinned_is_poor_under_stray_conditioning() -> None:
    # stray30: a corridor's free slide has a conditioning of 0.001-0.01; slides of 0.5-0.8 m into
    # another fit had 0.07-0.09, under min_conditioning (so a corridor, not a match) but pulled
    # along by what the scan does pin: with stray_conditioning at 0.03 such a slide is poor, a free
    # one still a corridor's match; at 0.1 (min_conditioning, the old rule) both are.
    slid = Match(Pose2D(1.8, 2.0, 0.0), False, "corridor", 500, 0.95, 0.0, 0.088, np.diag([500.0, 1e6, 1e5]))
    free = dataclasses.replace(slid, conditioning=0.004)
    verdicts = {}
    for stray in (0.1, 0.03):
        cfg = dataclasses.replace(CFG, matching=dataclasses.replace(CFG.matching, stray_conditioning=stray))
        loc = localiser_on(cfg)
        verdicts[stray] = [loc._judge(dataclasses.replace(m, strayed=True), 0.0) for m in (slid, free)]
    assert verdicts[0.1] == [Verdict.PARTIAL, Verdict.PARTIAL]
    assert verdicts[0.03] == [Verdict.POOR, Verdict.PARTIAL]
    assert CFG.matching.stray_conditioning == CFG.matching.min_conditioning  # off until benched


def test_a_match_that_jumps_in_heading_while_tracking_is_poor_with_heading_jump() -> None:
    # loc28: standing close to walls, one accepted match stepped 1.85 degrees from the seed's
    # heading (the next stepped back): another fit. With heading_jump a step past it is poor while
    # tracking; a smaller one, or one that ends a poor streak (the seed is in doubt), is judged as before.
    jumpy = dataclasses.replace(CFG, matching=dataclasses.replace(CFG.matching, heading_jump=1.5))
    off = dataclasses.replace(CFG, matching=dataclasses.replace(CFG.matching, heading_jump=180.0))
    walls = Match(
        Pose2D(1.3, 2.0, math.radians(1.85)), True, "", 800, 0.9, 0.0, 0.8, np.diag([1e5, 1e5, 1e5])
    )
    corridor = dataclasses.replace(walls, accepted=False, reason="corridor", conditioning=0.004)
    assert localiser_on(off)._judge(walls, 0.0) is Verdict.ACCEPTED  # off (180): as before
    assert localiser_on(CFG)._judge(walls, 0.0) is Verdict.POOR  # the default since stop 29 (def29)
    loc = localiser_on(jumpy)
    assert loc._judge(walls, 0.0) is Verdict.POOR
    assert loc.poor_streak == 1
    assert loc._judge(walls, 0.0) is Verdict.ACCEPTED  # after a poor match: not tracking
    assert loc._judge(corridor, 0.0) is Verdict.POOR
    loc.poor_streak = 0
    assert loc._judge(walls, math.radians(1.0)) is Verdict.ACCEPTED  # a step of 0.85 degrees
    unmapped = dataclasses.replace(corridor, mapped_beams=10)
    assert loc._judge(unmapped, 0.0) is Verdict.UNMAPPED  # no fit to jump to


def _mapped_turned(world: object, cfg: object, poses: list[Pose2D], turn: float) -> OccupancyGrid:
    """A grid of clean scans at the true poses written as if the map had turned ``turn`` rad about
    the map frame's origin: the map a heading error written into it makes."""
    grid = OccupancyGrid(CFG.occupancy)
    las = laser(world, CFG.sim.laser, 0)  # type: ignore[arg-type]
    c, s = math.cos(turn), math.sin(turn)
    for p in poses:
        for k in range(4):
            pose = Pose2D(p.x, p.y, p.a + k * math.pi / 2)
            written = Pose2D(c * p.x - s * p.y, s * p.x + c * p.y, pose.a + turn)
            grid.integrate(las.scan(pose, 0.0), written)
    return grid


def _heading_against_a_turned_map(scatter_deg: float) -> tuple[float, Odometry]:
    """The localiser's heading error (deg) after views whose walls scatter ``scatter_deg`` about
    the true axes (inf: too few walls to say), on a map turned 1 degree; its pose."""
    cfg = load_sim_run_config(
        overrides=[
            "mapping.scan_matching=true",
            "mapping.match_every=1",
            "mapping.axes_scatter_scans=10",  # a stretch of 10 views, not 300: the test stays quick
        ]
    )
    world = world_of(3, cfg)
    poses = cell_centres(world, cfg)
    turn = math.radians(1.0)
    loc = localiser_on(cfg, _mapped_turned(world, cfg, poses, turn))
    loc.anchor.axis = 0.0  # the maze's axes learned right: the generated maze is laid out along x and y
    here = poses[len(poses) // 2]
    c, s = math.cos(turn), math.sin(turn)
    on_map = Pose2D(c * here.x - s * here.y, s * here.x + c * here.y, here.a)  # where the map has it
    odom = Odometry(on_map.x, on_map.y, here.a, 0.0)
    own = laser(world, cfg.sim.laser, seed=3)
    for _ in range(12):
        # The true heading's axes, their walls scattering scatter_deg, six of them.
        axes = AxisSighting(wrap_angle(-here.a), 5.0, 0.0, math.radians(scatter_deg), 6.0)
        assert loc.update(scan_points(cleaned(own.scan(here, 0.0))), axes, odom) is Verdict.ACCEPTED
    pose = loc.correction.apply(odom)
    return math.degrees(wrap_angle(pose.a - here.a)), pose


@pytest.mark.parametrize("scatter_deg", [0.03, 0.5], ids=["exact-grid", "0.5-deg-off"])
def test_the_scan_s_axes_hold_the_heading_against_a_turned_map_only_where_the_walls_share_them(
    scatter_deg: float,
) -> None:
    # A map turned 1 degree (the heading error the walls alone let japan11's map take). Views whose
    # walls share the axes (a micromouse maze's, 0.03 degrees) hold the heading near the truth;
    # views whose walls are 0.5-1 degree off them (a generated maze's) leave it to the map's walls,
    # to the bit as views that show too few walls to open the gate.
    off, pose = _heading_against_a_turned_map(scatter_deg)
    if scatter_deg < SHIPPED.mapping.axes_exact_scatter:
        assert abs(off) < 0.4  # the walls' 1 degree mostly refused
    else:
        assert abs(off - 1.0) < 0.2  # the map's heading, the axes left out
        assert (off, pose) == _heading_against_a_turned_map(math.inf)


def _matching_every_scan(*overrides: str) -> SimRunConfig:
    """Matching on and a match every scan, whatever PICO's motion (no schedule between), and more."""
    return load_sim_run_config(
        overrides=[
            "mapping.scan_matching=true",
            "mapping.match_every=1",
            "mapping.match_travel=0",
            *overrides,
        ]
    )


@pytest.mark.parametrize("at_match", [True, False])
def test_an_accepted_scan_is_mapped_at_the_match_not_at_the_fused_estimate_when_asked(
    at_match: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    cfg = _matching_every_scan(f"mapping.write_at_match={str(at_match).lower()}")
    world = world_of(3, cfg)
    poses = cell_centres(world, cfg)
    loc = localiser_on(cfg, mapped(world, cfg, poses))
    here = poses[len(poses) // 2]
    odom = Odometry(here.x + 0.03, here.y - 0.02, here.a, 0.0)  # odometry 3.6 cm off
    # As in a run (docs/mapping.md): the fusion keeps about half of odometry's pose.
    loc.covariance = np.eye(2) * 0.003**2
    written: list[Pose2D] = []
    monkeypatch.setattr(loc.grid, "integrate_points", lambda local, ranges, pose: written.append(pose))
    own = laser(world, cfg.sim.laser, seed=3)
    assert loc.update(scan_points(cleaned(own.scan(here, 0.0))), NO_AXES, odom) is Verdict.ACCEPTED
    assert loc.last is not None and len(written) == 1
    matched, estimate = loc.last.pose, loc.correction.apply(odom)
    assert math.hypot(matched.x - estimate.x, matched.y - estimate.y) > 0.005  # the fusion kept some
    want = matched if at_match else estimate
    assert math.hypot(written[0].x - want.x, written[0].y - want.y) < 1e-9
    assert math.hypot(written[0].x - here.x, written[0].y - here.y) < (0.005 if at_match else 0.04)


@pytest.mark.parametrize("at_once", [False, True])
def test_a_door_found_open_is_cleared_at_once_when_asked_so_the_next_match_fits(at_once: bool) -> None:
    # One miss a poor match takes eight matches from the clamp under the wall threshold, odometry
    # alone carrying PICO meanwhile; at once, the next match fits and the grid maps through the door.
    assert default_config().mapping.door_cleared_at_once  # since stop 31 (docs/mapping.md, dcl31)
    cfg = _matching_every_scan(f"mapping.door_cleared_at_once={str(at_once).lower()}")
    d = _facing_an_opened_door(cfg)
    door, odom, scan = d.door, d.odom, d.scan
    loc = localiser_on(cfg, d.grid)
    assert loc.update(scan, NO_AXES, odom) is Verdict.POOR  # the rays through the mapped door
    door_cells = _along_door(loc, door)
    still = loc.grid.occupied()[door_cells[1], door_cells[0]]
    later = [loc.update(scan, NO_AXES, odom) for _ in range(3)]
    if not at_once:
        assert still.all() and later == [Verdict.POOR] * 3  # more poor matches to go
        return
    assert not still.any() and Verdict.POOR not in later  # matched on the rest from the next scan
    # Unseen, not free: were they free at once, the beams through them would count again and end on
    # the ground behind, which the map has not seen, and every match would stay poor.
    assert not loc.grid.free()[door_cells[1], door_cells[0]].all()
    for _ in range(40):
        loc.update(scan, NO_AXES, odom)
    assert loc.grid.free()[door_cells[1], door_cells[0]].all()  # the grid's own rays freed them
    _near_truth(loc, odom)


@pytest.mark.parametrize("min_rays", [3, 10000])
def test_cleared_at_once_only_the_cells_enough_rays_crossed_go_unseen_the_others_take_a_miss(
    min_rays: int,
) -> None:
    # A door's cells are crossed by many rays each (6-316 on degraded gen:19 and gen:33); a real wall's
    # cell one grazing ray crossed went unseen with them, and was no door (docs/mapping.md, "doorhead25").
    cfg = _matching_every_scan(
        "mapping.door_cleared_at_once=true", f"mapping.door_cleared_min_rays={min_rays}"
    )
    d = _facing_an_opened_door(cfg)
    loc = localiser_on(cfg, d.grid)
    door_cells = _along_door(loc, d.door)
    before = loc.grid.logodds[door_cells[1], door_cells[0]].copy()
    assert loc.update(d.scan, NO_AXES, d.odom) is Verdict.POOR  # the rays through the mapped door
    cells = loc.grid.logodds[door_cells[1], door_cells[0]]
    if min_rays <= 3:
        assert (cells == 0.0).all()  # each crossed by three rays or more: the door's, unseen
    else:
        # Fewer rays than asked: one miss each, as without door_cleared_at_once.
        assert np.allclose(cells, before + cfg.occupancy.miss_logodds) and (cells != 0.0).all()


@pytest.mark.parametrize("at_seed", [False, True], ids=["poor", "new ground at the seed"])
def test_a_poor_match_whose_scan_is_new_ground_at_the_seed_gives_no_verdict_with_new_ground_at_seed(
    at_seed: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    # seed30: past a door just opened the search slid 0.3-0.45 m to spurious fits among the few
    # walls known while, at the estimate, the scan saw new ground. The search is made to slide
    # here: the map holds one short wall, the scan a room of 4 m beyond it.
    cfg = dataclasses.replace(
        CFG, mapping=dataclasses.replace(CFG.mapping, new_ground_at_seed=at_seed, grid_every=1)
    )
    grid = OccupancyGrid(cfg.occupancy)
    xs = np.linspace(-0.5, 0.5, 101)
    wall = np.column_stack((np.full_like(xs, 0.6), xs))
    for _ in range(6):
        grid.integrate_points(wall, np.hypot(wall[:, 0], wall[:, 1]), Pose2D(0.0, 0.0, 0.0))
    loc = localiser_on(cfg, grid)
    angles = np.linspace(-2.0, 2.0, 800)
    room = np.column_stack((4.0 * np.cos(angles), 4.0 * np.sin(angles)))  # all past the known wall's reach
    slid = Match(Pose2D(0.4, 0.0, 0.0), False, "poor", 500, 0.3, 0.0, 0.5, np.eye(3))
    monkeypatch.setattr("pico.mapping.localiser.match_points", lambda *a, **k: slid)
    version = loc.grid.version
    points = ScanPoints(0.0, room, np.hypot(room[:, 0], room[:, 1]))
    verdict = loc.update(points, NO_AXES, Odometry(0.0, 0.0, 0.0, 0.0))
    if at_seed:
        assert verdict is Verdict.UNMAPPED and loc.poor_streak == 0
        assert loc.grid.version != version  # the grid took the scan at the estimate
    else:
        assert verdict is Verdict.POOR and loc.poor_streak == 1
        assert loc.grid.version == version
    assert loc.correction == MapFromOdom()  # the slid pose moved nothing either way
    assert not CFG.mapping.new_ground_at_seed  # off until benched (docs/mapping.md, "seed30")


def test_with_unseen_face_out_tracking_unseen_faces_leave_the_share_only_while_matches_fit() -> None:
    # unseen30: "share" while tracking kept unseen gen:61 on a thin wall first seen from its far
    # side (19.1 -> 2.0 cm); after a poor match "ground", as there the unseen faces hid a wrong
    # match's misfits (Pledge gen:21: accepted 7 cm along and 2.6 degrees round). The two modes'
    # verdicts are the matcher's tests; here, which one each window judges by.
    modes: list[tuple[Literal["off", "ground", "share", "tracking"], str, str]] = [
        ("tracking", "share", "ground"),
        ("share", "share", "share"),
        ("off", "off", "off"),
    ]
    for out, track, search in modes:
        cfg = dataclasses.replace(CFG, matching=dataclasses.replace(CFG.matching, unseen_face_out=out))
        loc = localiser_on(cfg)
        assert (loc._track.unseen_face_out, loc._search.unseen_face_out) == (track, search)
