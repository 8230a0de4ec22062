"""The scan matcher: it recovers known offsets, says when a scan does not fit, and flags a corridor."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico.mapping.field import DistanceField, FieldMemo, distance_field
from pico.mapping.grid import OccupancyGrid, scan_points
from pico.mapping.matcher import _lines, _refine, _sides, match, match_points
from pico.types import FloatArray, LaserScan, Pose2D, wrap_angle
from sim.config import default_sim_run_config
from tests.mapping.scenes import cell_centres, laser, mapped, world_of
from tests.sim.sim_builders import make_world

CFG = default_sim_run_config()
OFFSETS = [(0.3, 0.0, 0.0), (0.0, -0.3, 0.0), (0.0, 0.0, 5.0), (-0.2, 0.2, -5.0), (0.21, 0.21, 4.0)]


@pytest.fixture(scope="module")
def maze() -> tuple[list[Pose2D], DistanceField]:
    world = world_of(3, CFG)
    poses = cell_centres(world, CFG)
    return poses, distance_field(mapped(world, CFG, poses), CFG.matching)


def errors(got: Pose2D, truth: Pose2D) -> tuple[float, float]:
    return math.hypot(got.x - truth.x, got.y - truth.y), math.degrees(abs(wrap_angle(got.a - truth.a)))


@pytest.mark.parametrize("degraded", [False, True], ids=["clean", "degraded"])
@pytest.mark.parametrize("offset", OFFSETS, ids=lambda o: f"{o[0]}m,{o[1]}m,{o[2]}deg")
def test_known_offsets_are_recovered(
    maze: tuple[list[Pose2D], DistanceField], offset: tuple[float, float, float], degraded: bool
) -> None:
    poses, field = maze
    las = laser(
        world_of(3, CFG),
        CFG.sim.laser,
        seed=5,
        dropout=0.02 if degraded else 0.0,
        outlier=0.01 if degraded else 0.0,
    )
    rng = np.random.default_rng(7)
    accepted = 0
    for p in poses[::3]:
        truth = Pose2D(
            p.x + rng.uniform(-0.15, 0.15), p.y + rng.uniform(-0.15, 0.15), rng.uniform(-math.pi, math.pi)
        )
        guess = Pose2D(truth.x + offset[0], truth.y + offset[1], truth.a + math.radians(offset[2]))
        m = match(field, las.scan(truth, 0.0), guess, CFG.matching)
        if m.accepted:
            accepted += 1
            dist, ang = errors(m.pose, truth)
            assert dist < 0.02 and ang < 0.5, (truth, m)
    assert accepted >= 0.8 * len(poses[::3])


def test_a_scan_of_another_world_is_rejected(maze: tuple[list[Pose2D], DistanceField]) -> None:
    _, field = maze
    other = world_of(11, CFG)
    las = laser(other, CFG.sim.laser, seed=6)
    verdicts = [match(field, las.scan(p, 0.0), p, CFG.matching) for p in cell_centres(other, CFG)]
    assert not any(m.accepted for m in verdicts), [m for m in verdicts if m.accepted]


def test_a_scan_of_junk_is_rejected(maze: tuple[list[Pose2D], DistanceField]) -> None:
    poses, field = maze
    lc = CFG.sim.laser
    rng = np.random.default_rng(3)
    for p in poses[::4]:
        ranges = rng.uniform(lc.range_min, lc.range_max, lc.beams).astype(np.float32)
        scan = LaserScan(
            lc.range_min,
            lc.range_max,
            lc.angle_min,
            lc.angle_max,
            (lc.angle_max - lc.angle_min) / (lc.beams - 1),
            ranges,
            0.0,
        )
        m = match(field, scan, p, CFG.matching)
        assert not m.accepted and m.inlier_fraction < CFG.matching.min_inlier_fraction


def test_a_scan_without_returns_is_rejected_and_keeps_the_guess(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    _, field = maze
    lc = CFG.sim.laser
    scan = LaserScan(lc.range_min, lc.range_max, -2.0, 2.0, 0.004, np.zeros(1000, dtype=np.float32), 0.0)
    guess = Pose2D(1.0, 2.0, 0.5)
    m = match(field, scan, guess, CFG.matching)
    assert not m.accepted and m.pose == guess and "no valid beams" in m.reason


def test_a_long_corridor_is_flagged_and_its_length_left_alone() -> None:
    # Longer than the laser sees either way: nothing along it to match.
    walls = np.array([[-15.0, -0.55, 15.0, -0.55, 0.05], [-15.0, 0.55, 15.0, 0.55, 0.05]])
    world = make_world(walls)
    grid = OccupancyGrid(CFG.occupancy)
    las = laser(world, CFG.sim.laser, seed=8)
    for x in np.arange(-3.0, 3.01, 0.5):
        for a in (0.0, math.pi):
            pose = Pose2D(float(x), 0.0, a)
            grid.integrate(las.scan(pose, 0.0), pose)
    field = distance_field(grid, CFG.matching)
    truth = Pose2D(0.2, 0.1, 0.05)
    guess = Pose2D(0.35, 0.2, 0.05)  # 15 cm off along the corridor, 10 cm across
    m = match(field, las.scan(truth, 0.0), guess, CFG.matching)
    assert not m.accepted and "poorly constrained" in m.reason
    assert abs(m.pose.y - truth.y) < 0.02  # across: pinned by the walls
    # Along: it stays near the guess, neither the coarse search (near-equal peaks all
    # along) nor the refinement jumps.
    assert abs(m.pose.x - guess.x) < 0.06  # a cell
    coarse = match(field, las.scan(truth, 0.0), guess, dataclasses.replace(CFG.matching, refine_iterations=0))
    assert abs(coarse.pose.x - guess.x) < 0.06


def test_a_corridor_on_a_loaded_map_leaves_its_length_free_without_failing() -> None:
    # A map file keeps cell centres only: exactly parallel walls, so the information along the
    # corridor is exactly zero, and an undamped step would be a singular solve.
    grid = OccupancyGrid(CFG.occupancy)
    logodds = np.full((40, 240), CFG.occupancy.logodds_min, dtype=np.float32)  # 12 m x 2 m, origin (-6, -1)
    logodds[[8, 31], :] = CFG.occupancy.logodds_max  # walls at y = -0.575 and +0.575
    grid.replace((-120, -20), logodds)
    field = distance_field(grid, CFG.matching)
    walls = np.array([[-6.0, -0.575, 6.0, -0.575, 0.05], [-6.0, 0.575, 6.0, 0.575, 0.05]])
    las = laser(make_world(walls), CFG.sim.laser, seed=4)
    truth = Pose2D(0.0, 0.05, 0.0)
    guess = Pose2D(0.1, 0.1, 0.02)
    m = match(field, las.scan(truth, 0.0), guess, CFG.matching)
    assert not m.accepted and "poorly constrained" in m.reason
    assert abs(m.pose.x - guess.x) < 0.06 and abs(m.pose.y - truth.y) < 0.03


def test_a_heading_prior_centres_the_search_and_pulls_the_refinement(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    poses, field = maze
    las = laser(world_of(3, CFG), CFG.sim.laser, seed=9)
    truth = Pose2D(poses[8].x, poses[8].y, 0.7)
    scan = las.scan(truth, 0.0)
    guess = Pose2D(truth.x + 0.1, truth.y - 0.1, truth.a + math.radians(40.0))
    without = match(field, scan, guess, CFG.matching)
    assert errors(without.pose, truth)[1] > 5.0  # 40 degrees off is out of reach alone
    good = match(field, scan, guess, CFG.matching, heading_prior=(truth.a, math.radians(1.0)))
    assert good.accepted
    dist, ang = errors(good.pose, truth)
    assert dist < 0.02 and ang < 0.5
    # A prior far surer than the scan wins: the heading follows it.
    biased = truth.a + math.radians(1.0)
    pulled = match(field, scan, truth, CFG.matching, heading_prior=(biased, math.radians(0.01)))
    assert abs(math.degrees(wrap_angle(pulled.pose.a - biased))) < 0.05


def test_a_loose_heading_prior_does_not_hold_the_heading_against_the_walls(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    # The localiser's use: the prior is the anchored heading, 2 degrees either way. Walls
    # pin the heading to a tenth of a degree, so a prior 1 degree off may pull it by a
    # fifth at most (it pulled by 0.98 degrees when it weighed as much as 500 beams).
    poses, field = maze
    las = laser(world_of(3, CFG), CFG.sim.laser, seed=11)
    for p in poses[2:40:6]:
        truth = Pose2D(p.x, p.y, 0.3)
        prior = (truth.a + math.radians(1.0), math.radians(2.0))
        m = match(field, las.scan(truth, 0.0), truth, CFG.matching, heading_prior=prior)
        assert m.accepted
        assert errors(m.pose, truth)[1] < 0.2, m


def test_a_refinement_that_leaves_the_search_window_is_not_accepted(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    # The pose the walls give lies 0.15 m from the seed: inside a 0.3 m window it is taken,
    # from a window of nothing (the coarse step cannot move) only the refinement gets there,
    # more than a cell out of the window: that is a slide, not this scan's peak.
    poses, field = maze
    las = laser(world_of(3, CFG), CFG.sim.laser, seed=12)
    truth = Pose2D(poses[14].x, poses[14].y, 0.2)
    guess = Pose2D(truth.x + 0.12, truth.y - 0.09, truth.a)
    scan = las.scan(truth, 0.0)
    wide = match(field, scan, guess, CFG.matching)
    assert wide.accepted and not wide.strayed and errors(wide.pose, truth)[0] < 0.02
    pinned = match(field, scan, guess, dataclasses.replace(CFG.matching, search_xy=0.0, search_angle=0.0))
    assert errors(pinned.pose, truth)[0] < 0.05  # the refinement alone got there
    assert pinned.strayed and not pinned.accepted and "left the search window" in pinned.reason


def test_a_refinement_that_turns_out_of_the_heading_window_is_not_accepted(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    # The walls' heading lies 3 degrees from the seed's. With the shipped 6-degree window it is
    # taken; from a window of nothing only the refinement turns there, more than heading_stray
    # past the window: refused, while the position stayed within its window. With the stray
    # allowed to 180 degrees (off) the same match is accepted.
    poses, field = maze
    las = laser(world_of(3, CFG), CFG.sim.laser, seed=13)
    truth = Pose2D(poses[20].x, poses[20].y, 0.4)
    guess = Pose2D(truth.x, truth.y, truth.a + math.radians(3.0))
    scan = las.scan(truth, 0.0)
    wide = match(field, scan, guess, CFG.matching)
    assert wide.accepted and not wide.turned and errors(wide.pose, truth)[1] < 0.3
    narrow = dataclasses.replace(CFG.matching, search_angle=0.0, heading_stray=1.0)
    pinned = match(field, scan, guess, narrow)
    assert errors(pinned.pose, truth)[1] < 0.5  # the refinement alone turned there
    assert pinned.turned and not pinned.strayed and not pinned.accepted
    assert "turned out of the search window" in pinned.reason
    free = match(field, scan, guess, dataclasses.replace(narrow, heading_stray=180.0))
    assert free.accepted and not free.turned and free.pose == pinned.pose


def test_the_coarse_search_alone_lands_within_a_cell_and_a_step(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    poses, field = maze
    las = laser(world_of(3, CFG), CFG.sim.laser, seed=10)
    cfg = dataclasses.replace(CFG.matching, refine_iterations=0)
    truth = Pose2D(poses[20].x, poses[20].y, -1.0)
    m = match(field, las.scan(truth, 0.0), Pose2D(truth.x - 0.25, truth.y + 0.15, truth.a - 0.07), cfg)
    dist, ang = errors(m.pose, truth)
    assert dist <= 0.05 * math.sqrt(2) and ang <= CFG.matching.angle_step


FIELD_ARRAYS = (
    "distance",
    "nearest_cell",
    "wall_row",
    "faces",
    "face_seen",
    "normals",
    "lined",
    "any_seen",
    "score",
)


def test_a_field_made_from_the_last_ones_memo_is_the_field_made_afresh_to_the_bit() -> None:
    """The memo fits again only the normals near a change and updates the transform only near
    one; every field of a tour through a maze (the grid growing, cells turning wall and free,
    returns moving) is the fresh field, array by array."""
    world = world_of(3, CFG)
    las = laser(world, CFG.sim.laser, 0)
    grid, memo = OccupancyGrid(CFG.occupancy), FieldMemo()
    refits = 0
    for i, p in enumerate(cell_centres(world, CFG)):
        for k in range(2):
            pose = Pose2D(p.x, p.y, p.a + k * math.pi + 0.3 * i)
            grid.integrate(las.scan(pose, 0.0), pose)
            kept, fresh = distance_field(grid, CFG.matching, memo), distance_field(grid, CFG.matching)
            for name in FIELD_ARRAYS:
                assert np.array_equal(getattr(kept, name), getattr(fresh, name)), name
            refits += int(memo.normals.wall.shape == grid.shape)
    assert refits > 10  # most fields were made from the memo, not afresh


def test_beams_on_posts_no_line_fits_through_are_left_out_of_the_fit() -> None:
    # A room with a post every 0.7 m: a post's cells hold no line, so a beam ending on one has no
    # face to be judged by. Counted as misfits they failed the true pose here (0.55-0.59 of the
    # beams fit, against 0.8), as in japan11's dead end at 74 s (an eighth of the beams), where the
    # grid then took no scan and PICO drove on unmapped ground, lost. Left out, the fit is judged on
    # the walls' beams, and a pose 15 cm off still fails. Only on an exact grid (``faceless_out``,
    # pico.mapping.axes_prior): elsewhere they count as before.
    t = 0.05
    room = [(-3, -3, 3, -3), (3, -3, 3, 3), (3, 3, -3, 3), (-3, 3, -3, -3)]
    lattice = np.arange(-2.5, 2.51, 0.7)
    posts = [(x - 0.025, y, x + 0.025, y) for x in lattice for y in lattice]
    world = make_world(np.array([(*w, t) for w in room + posts], dtype=np.float64))
    cells = np.arange(-1.15, 1.0, 0.7)  # between the posts, 5 cm off their midlines
    centres = [Pose2D(x, y, 0.0) for x in cells for y in cells]
    # Mapped with walls_stop_beams off: with it (on since stop 29) this room of posts is mapped so
    # that 0.20 of the beams at the true pose cross mapped walls and the crossing test refuses the
    # match (not traced further); the micromouse sample with it on kept its position within 5.0 cm
    # (docs/bench.md, def29).
    cfg = dataclasses.replace(CFG, occupancy=dataclasses.replace(CFG.occupancy, walls_stop_beams=False))
    field = distance_field(mapped(world, cfg, centres[::2]), CFG.matching)
    assert not field.lined.all()
    las = laser(world, CFG.sim.laser, seed=5)
    for c in centres[1:12:2]:
        here = Pose2D(c.x + 0.03, c.y - 0.02, 0.3)
        m = match(field, las.scan(here, 0.0), here, CFG.matching, faceless_out=True)
        assert m.accepted, m.reason
        assert m.inlier_fraction > 0.85 and errors(m.pose, here)[0] < 0.01
        counted = match(field, las.scan(here, 0.0), here, CFG.matching)
        assert counted.inlier_fraction < 0.7 and not counted.accepted  # the posts' beams as misfits
        off = Pose2D(here.x + 0.15, here.y, here.a)  # judged where the seed is, the window shut
        shut = dataclasses.replace(CFG.matching, search_xy=0.0, search_angle=0.0, refine_iterations=0)
        assert not match(field, las.scan(here, 0.0), off, shut, faceless_out=True).accepted


def _information_with_masks(
    field: DistanceField, local: np.ndarray, pose: Pose2D, scale: float
) -> np.ndarray:
    """The refinement's information at ``pose`` as it was computed before its pairing went by
    index: every beam's face and normal gathered (``_lines``), then the pairing ones masked."""
    c, s = math.cos(pose.a), math.sin(pose.a)
    lx, ly = np.ascontiguousarray(local[:, 0]), np.ascontiguousarray(local[:, 1])
    rx, ry = c * lx - s * ly, s * lx + c * ly
    m, n, found = _lines(field, pose.x + rx, pose.y + ry, *_sides(rx, ry))
    m, n, rx, ry = m[found], n[found], rx[found], ry[found]
    d = n[:, 0] * (pose.x + rx - m[:, 0]) + n[:, 1] * (pose.y + ry - m[:, 1])
    w = 1.0 / (1.0 + d * d / scale**2)
    jac = np.empty((d.size, 3))
    jac[:, 0], jac[:, 1], jac[:, 2] = n[:, 0], n[:, 1], -ry * n[:, 0] + rx * n[:, 1]
    info: np.ndarray = (jac * (w / scale**2)[:, None]).T @ jac
    return info


def test_the_refinements_pairing_by_index_is_the_masked_pairing_to_the_bit(
    maze: tuple[list[Pose2D], DistanceField],
) -> None:
    """The refinement gathers the faces and normals of the beams that pair alone; its information
    (no step taken) is the one of all gathered and then masked, also with beams that pair with
    nothing (past the map, or far from every wall)."""
    poses, field = maze
    las = laser(world_of(3, CFG), CFG.sim.laser, seed=5, outlier=0.05)
    cfg = dataclasses.replace(CFG.matching, refine_iterations=0)
    rng = np.random.default_rng(3)
    unpaired = 0
    for p in poses[::4]:
        pose = Pose2D(
            p.x + rng.uniform(-0.1, 0.1), p.y + rng.uniform(-0.1, 0.1), rng.uniform(-math.pi, math.pi)
        )
        local, _ = scan_points(las.scan(pose, 0.0))
        local = np.vstack((local, [[9.0, 9.0], [-20.0, 0.5]]))  # two ends far past the map
        _, info = _refine(field, local, pose, cfg, None)
        want = _information_with_masks(field, local, pose, cfg.robust_scale)
        assert info.tobytes() == want.tobytes()
        c, s = math.cos(pose.a), math.sin(pose.a)
        x, y = pose.x + c * local[:, 0] - s * local[:, 1], pose.y + s * local[:, 0] + c * local[:, 1]
        unpaired += int((~_lines(field, x, y, *_sides(x - pose.x, y - pose.y))[2]).sum())
    assert unpaired > 0  # the masked beams were there to be left out


def test_a_grazing_beam_pairs_with_its_own_face_of_a_thin_wall_with_face_by_normal() -> None:
    """loc28: a beam whose own quadrant of a wall cell has no returns pairs with a neighbouring
    quadrant. The neighbour along the beam's dominant direction is the wall's other face when the
    beam grazes the wall (more than 45 degrees off its normal): here 3 cm behind the face it ends
    on, as gen:70's map turned by such pairs. ``face_by_normal`` takes the neighbour on the same
    side of the wall's normal: the face the beam ends on."""
    south, north = 1.01, 1.04  # one row of 5 cm cells holds both faces of a 3 cm wall
    grid = OccupancyGrid(CFG.occupancy)
    xs = np.linspace(-0.6, 0.6, 121)
    for laser_at, y in (((-1.5, 0.4), south), ((1.5, 1.65), north)):
        # From the south-west only up-and-right beams (quadrant 3) see the south face; from the
        # north-east only down-and-left ones (quadrant 0) the north face.
        local = np.column_stack((xs - laser_at[0], np.full_like(xs, y - laser_at[1])))
        for _ in range(6):  # enough returns to make wall cells
            grid.integrate_points(local, np.hypot(local[:, 0], local[:, 1]), Pose2D(*laser_at, 0.0))
    end = np.array([[0.3, south]])
    d = end - np.array([1.5, 0.6])  # up and left (quadrant 1), 71 degrees off the normal
    faces = {}
    for on in (False, True):
        field = distance_field(grid, dataclasses.replace(CFG.matching, face_by_normal=on))
        m, n, found = _lines(field, end[:, 0], end[:, 1], *_sides(d[:, 0], d[:, 1]))
        assert found[0] and abs(n[0, 1]) > 0.99
        faces[on] = float(m[0, 1])
    assert abs(faces[True] - south) < 0.005  # the face it ends on
    assert CFG.matching.face_by_normal  # the default since stop 29 (docs/bench.md, def29)
    assert abs(faces[False] - north) < 0.005  # without: the other face, the wall's thickness behind


def test_with_face_fallback_a_grazing_beam_at_a_wall_seen_only_from_its_far_side_pairs_with_that_face() -> (
    None
):
    """fall29: a thin wall mapped only from the north (its south face never seen) and a beam from the
    south-east grazing its south face. Its own quadrant and the one on its side of the normal are
    both unseen: with face_by_normal alone it pairs with nothing (unseen gen:61 lost half its beams'
    pairs so); with face_fallback it takes the dominant neighbour, the north face, as without
    face_by_normal."""
    north = 1.04
    grid = OccupancyGrid(CFG.occupancy)
    xs = np.linspace(-0.6, 0.6, 121)
    laser_at = (1.5, 1.65)
    local = np.column_stack((xs - laser_at[0], np.full_like(xs, north - laser_at[1])))
    for _ in range(6):
        grid.integrate_points(local, np.hypot(local[:, 0], local[:, 1]), Pose2D(*laser_at, 0.0))
    end = np.array([[0.3, 1.01]])
    d = end - np.array([1.5, 0.6])  # up and left, 71 degrees off the normal
    paired = {}
    for by_normal, fallback in ((False, False), (True, False), (True, True)):
        m = dataclasses.replace(CFG.matching, face_by_normal=by_normal, face_fallback=fallback)
        lines, _, found = _lines(distance_field(grid, m), end[:, 0], end[:, 1], *_sides(d[:, 0], d[:, 1]))
        paired[(by_normal, fallback)] = float(lines[0, 1]) if found[0] else None
    assert paired[(True, False)] is None
    fell_back = paired[(True, True)]
    assert fell_back is not None and abs(fell_back - north) < 0.005
    assert paired[(False, False)] == paired[(True, True)]


def test_with_unseen_face_out_beams_at_a_wall_seen_only_from_its_far_side_are_new_ground() -> None:
    """unseen30: a corridor whose walls were mapped only from outside (the corridors beside it),
    and a scan from inside it at the true pose. Every beam ends by a wall whose faces towards it
    have no returns: counted as misfits, the match is poor (0 of the beams fit), and a poor match
    writes nothing, so it stays so; out of the verdict, too few beams are left on mapped cells for
    a verdict, as on new ground, and the grid takes the scan."""
    grid = OccupancyGrid(CFG.occupancy)
    xs = np.linspace(-1.5, 1.5, 301)
    for y, laser_y in ((0.5, 1.3), (-0.5, -1.3)):  # each wall seen from its outer side only
        local = np.column_stack((xs, np.full_like(xs, y - laser_y)))
        for _ in range(6):
            grid.integrate_points(local, np.hypot(local[:, 0], local[:, 1]), Pose2D(0.0, laser_y, 0.0))
    angles = np.linspace(-2.0, 2.0, 1000)
    angles = angles[np.abs(np.sin(angles)) > 0.3]  # the beams that reach a side wall within 1.7 m
    ranges = 0.5 / np.abs(np.sin(angles))
    inside = np.column_stack((ranges * np.cos(angles), ranges * np.sin(angles)))
    pose = Pose2D(0.0, 0.0, 0.0)
    verdicts = {}
    for out in ("off", "ground"):
        cfg = dataclasses.replace(CFG.matching, unseen_face_out=out)
        m = match_points(distance_field(grid, cfg), inside, pose, cfg)
        verdicts[out] = m
    assert verdicts["off"].mapped_beams >= CFG.matching.min_known_beams
    assert verdicts["off"].inlier_fraction < CFG.matching.min_inlier_fraction  # poor
    assert verdicts["ground"].mapped_beams < CFG.matching.min_known_beams  # new ground: no verdict
    assert CFG.matching.unseen_face_out == "tracking"  # since stop 39 (docs/mapping.md, "unseen39")


def _half_seen_corridor() -> tuple[OccupancyGrid, FloatArray]:
    """A corridor along x whose north wall was mapped from inside and whose south wall only from
    outside, and a scan from inside at the true pose (the origin): half its beams end by a face
    never seen."""
    grid = OccupancyGrid(CFG.occupancy)
    xs = np.linspace(-1.5, 1.5, 301)
    for y, laser_y in ((0.5, 0.0), (-0.5, -1.3)):
        local = np.column_stack((xs, np.full_like(xs, y - laser_y)))
        for _ in range(6):
            grid.integrate_points(local, np.hypot(local[:, 0], local[:, 1]), Pose2D(0.0, laser_y, 0.0))
    angles = np.linspace(-2.0, 2.0, 1000)
    angles = angles[np.abs(np.sin(angles)) > 0.3]
    ranges = 0.5 / np.abs(np.sin(angles))
    return grid, np.column_stack((ranges * np.cos(angles), ranges * np.sin(angles)))


def test_unseen_face_out_share_leaves_the_unseen_face_s_beams_out_of_the_fit_and_ground_does_not() -> None:
    """unseen30: with half the beams by a face never seen, "ground" keeps them misfits (the share
    under min_inlier_fraction: poor), "share" leaves them out (the other half fit: accepted)."""
    grid, inside = _half_seen_corridor()
    fraction = {}
    for out in ("ground", "share", "tracking"):
        cfg = dataclasses.replace(CFG.matching, unseen_face_out=out)
        fraction[out] = match_points(
            distance_field(grid, cfg), inside, Pose2D(0.0, 0.0, 0.0), cfg
        ).inlier_fraction
    assert fraction["ground"] < CFG.matching.min_inlier_fraction
    assert fraction["share"] > 0.95
    assert fraction["tracking"] == fraction["ground"]  # the stricter, outside the localiser
