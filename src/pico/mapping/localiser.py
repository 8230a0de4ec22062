"""Localisation: each scan matched against the map built so far, and the map built at the corrected poses.

One ``Localiser`` owns the occupancy grid, its distance field, the heading
anchor and the schedule that keeps the cost per scan within budget
(docs/mapping.md, "Localisation in the controller"). Per scan, with the
odometry pose at the scan's time:

1. the heading anchor fuses the scan's maze axes into the map -> odom
   correction (heading only);
2. every ``match_every``-th scan (with the motion schedule on, ``schedule.py``: once
   PICO also drove, turned or waited enough since the last match) is matched
   against the field, seeded by the corrected odometry
   pose, with the anchored heading as the heading prior; the tracking window
   is narrow, the full ``[matching]`` window is used after a poor match;
3. the verdict decides what the correction takes:
   - accepted: the heading, and the position weighed against odometry's by
     their information (``fused``): the match's where hundreds of beams pin it;
     with ``heading_fusion`` the heading too, x, y and a jointly (``fusion.py``);
   - a corridor (only the conditioning failed): the same, with only the
     well-constrained direction's information, so the corridor's length stays
     odometry's;
   - too few beams on mapped cells (a new area, the open space past the
     exit): nothing, odometry carries the pose;
   - a poor fit (beams off the walls or through them): nothing, and it
     counts towards ``lost``;
4. every ``grid_every`` scans (with the motion schedule on: once PICO also
   drove, turned or waited enough since the last update) the grid takes a
   matched scan at the corrected pose, except after a poor fit (the pose is
   in doubt: it would smear the map); the field is rebuilt every
   ``field_every`` scans when the grid changed;
5. with loop closure on, each mapped scan also goes to the ``LoopCloser``: a
   closed loop sets the pose and may replace the grid (``loops.py``).

Pure: no IO, no clock; the scan's time comes with its points.
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass

import numpy as np

from pico.mapping.anchor import AxisSighting, HeadingAnchor
from pico.mapping.axes_prior import AxesPrior, AxesPriorParams
from pico.mapping.field import DistanceField, FieldMemo, distance_field
from pico.mapping.frame import MapFromOdom
from pico.mapping.fusion import HeadingFusionParams, doubted, fused_pose, grown
from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.mapping.grid_params import MatchingConfig, OccupancyConfig
from pico.mapping.loops import Closure, LoopCloser, LoopParams
from pico.mapping.matcher import Match, judged_at, match_points, opened_walls
from pico.mapping.odometry_bias import BiasParams, OdometryBias, body_increment, heading_information
from pico.mapping.open_beams import OpenBeamParams, along_shift, open_directions
from pico.mapping.opened import OpenedCells
from pico.mapping.schedule import MotionGate, SinceLast
from pico.perception.scan import CleanScan
from pico.types import FloatArray, Odometry, Pose2D, wrap_angle

_EYE2 = np.eye(2)  # made once: np.eye costs more than the 2 x 2 arithmetic it feeds, every scan
_TINY = _EYE2 * 1e-12  # m^2: keeps an exact seed's covariance invertible


@dataclass(frozen=True, slots=True)
class LocaliserParams:
    scan_matching: bool  # False: the heading anchor alone (no grid, no matching)
    track_xy: float  # m: half-width of the coarse translation window while tracking
    track_angle: float  # deg: half-width of the coarse heading window while tracking
    heading_sigma: float  # rad: the anchored heading's weight in the refinement
    axes: AxesPriorParams  # the scan's axes as the heading prior, where the walls share them
    match_every: int  # scans between matches at least: odometry carries the pose in between
    match_gate: MotionGate  # ... and the motion (or time) since the last match that makes the next due
    grid_every: int  # scans between grid updates at least (taken on matched scans only)
    grid_gate: MotionGate  # ... and the motion (or time) since the last update that makes the next due
    field_every: int  # scans between distance-field rebuilds (when the grid changed)
    lost_after: int  # poor matches in a row that make the estimate lost
    fusion_drift: float  # m/sqrt(m): odometry's position random walk, the prior each match is weighed against
    loops: LoopParams | None  # loop closure's, None when off
    bias: (
        BiasParams | None
    )  # odometry's yaw bias learned and the heading fused by information; None: taken whole
    write_at_match: bool  # an accepted match's scan enters the grid at the match's pose, not the fused one
    door_at_once: bool  # an opened door's cells go back to unseen when found, not a miss a poor match
    new_ground_at_seed: bool  # a poor match whose scan is new ground at the seed is no verdict (UNMAPPED)
    door_min_rays: int  # with door_at_once: the distinct rays that must cross a cell for it to be the door's
    open_beams: OpenBeamParams | None  # no-return beams pin a corridor's length at an opening; None: off
    # The match's heading fused with the seed's by information (x, y, a jointly, ``fusion.py``); None:
    # the heading taken whole. With ``bias`` on, the bias filter's heading wins.
    heading_fusion: HeadingFusionParams | None


@dataclass(frozen=True, slots=True, eq=False)
class ScanPoints:
    """What localisation needs of one cleaned scan: its time and its returns in the robot frame."""

    stamp: float  # s
    local: FloatArray  # (N, 2) m, the returns' end points
    ranges: FloatArray  # (N,) m
    # Every beam of the scan: whether it saw nothing, and its angle (rad); empty: not known
    no_return: BoolArray = dataclasses.field(default_factory=lambda: np.zeros(0, dtype=np.bool_))
    angles: FloatArray = dataclasses.field(default_factory=lambda: np.zeros(0))


def scan_points(scan: CleanScan) -> ScanPoints:
    v = scan.valid
    far = ~v & (scan.ranges >= scan.range_max)
    return ScanPoints(
        scan.timestamp, np.column_stack((scan.x[v], scan.y[v])), scan.ranges[v], far, scan.angles
    )


class Verdict(enum.Enum):
    ACCEPTED = "accepted"  # the whole pose taken
    PARTIAL = "partial"  # a corridor: heading and the constrained direction taken
    UNMAPPED = "unmapped"  # too little of the scan on the map: odometry carries the pose
    POOR = "poor"  # the scan does not fit where the estimate puts it
    NO_MAP = "no map"  # before the first field


class Localiser:
    """The map -> odom correction, kept by scan matching against the grid built along the way."""

    def __init__(
        self,
        p: LocaliserParams,
        occupancy: OccupancyConfig,
        matching: MatchingConfig,
        anchor: HeadingAnchor,
        grid: OccupancyGrid | None = None,
    ) -> None:
        self.p = p
        self.anchor = anchor
        self.grid = OccupancyGrid(occupancy) if grid is None else grid
        self._recover = matching
        # After a poor match the position is in doubt, not the heading: the anchor holds it
        # within the tracking window. The full heading window let a corridor's partial match
        # turn gen:7's estimate 2.6 degrees (the walls pin position across it, heading less).
        # unseen_face_out "tracking": the beams by unseen faces leave the share only while the
        # estimate is trusted (a thin wall first seen from its other side: unseen gen:61); after a
        # poor match they stay misfits, where they hid a wrong match's (gen:21, docs/mapping.md).
        tracking = matching.unseen_face_out == "tracking"
        self._search = dataclasses.replace(
            matching,
            search_angle=min(p.track_angle, matching.search_angle),
            unseen_face_out="ground" if tracking else matching.unseen_face_out,
        )
        self._track = dataclasses.replace(
            matching,
            search_xy=min(p.track_xy, matching.search_xy),
            search_angle=min(p.track_angle, matching.search_angle),
            unseen_face_out="share" if tracking else matching.unseen_face_out,
        )
        self.field: DistanceField | None = None
        self._memo = FieldMemo()  # what the last field's build kept: the next is made only near a change
        self.poor_streak = 0
        self.last: Match | None = None
        self.verdict = Verdict.NO_MAP
        self.counts = {v: 0 for v in Verdict}
        self._since_grid = p.grid_every  # the first scan builds the map
        self._since_field = 0
        self._since_match = p.match_every  # the first scan with a field is matched
        self._moved_match = SinceLast(p.match_gate)  # none yet: the first match is due
        self._moved_grid = SinceLast(p.grid_gate)  # none yet: the first scan builds the map
        # The position estimate's covariance (m^2, map frame): grows with odometry's travel,
        # shrinks with each fused match. The start pose is exact. With the heading fused, (x, y, a).
        self.covariance = np.zeros((3, 3) if p.heading_fusion is not None else (2, 2))
        self._odom: Odometry | None = None
        # An opened door's cells, being cleared: the beams through them are new ground; cleared at
        # once, through its whole span (``opened._span``).
        self.opened = OpenedCells(whole_door=p.door_at_once)
        # Loop closure rebuilds the grid from its keyframes, so it runs only on a map of this run's
        # own scans: a loaded map's walls are in no keyframe and would be lost.
        self.loops = (
            LoopCloser(p.loops, occupancy, matching) if p.loops is not None and grid is None else None
        )
        self.closure: Closure | None = None  # the last loop closed
        self.bias = OdometryBias(p.bias) if p.bias is not None else None
        self.axes_prior = AxesPrior(p.axes)
        # The open beams moved the estimate since the last accepted match: the grid takes no scan
        # until the next, or the walls written at the moved pose would move the mouth with it, and
        # the next match would push on (gen:28 ran 10-20 cm past the truth).
        self._pinned = False

    @property
    def correction(self) -> MapFromOdom:
        return self.anchor.correction

    @property
    def lost(self) -> bool:
        """Too many poor matches in a row: the estimate is odometry's and may be far off."""
        return self.poor_streak >= self.p.lost_after

    @property
    def confidence(self) -> float:
        """1 while matches fit, falling with each poor match in a row to 0 when lost."""
        return max(0.0, 1.0 - self.poor_streak / self.p.lost_after)

    def update(self, points: ScanPoints, axes: AxisSighting, odom: Odometry) -> Verdict:
        """Take one scan, with ``odom`` the odometry pose at its time; what its match said."""
        held = self.anchor.correction
        self.anchor.observe(axes, odom)
        owned = self.bias is not None or self.p.heading_fusion is not None
        if owned and self.verdict in (Verdict.ACCEPTED, Verdict.PARTIAL):
            # The filter owns the heading while matches are fused: the axes' pull per view (0.15-0.3
            # degrees of noise) would be taken for odometry's bias, or move a seed whose variance
            # only odometry's motion grows. Without matches (poor, unmapped, before the map) the
            # axes hold it as before (docs/mapping.md, "The odometry bias", "fuse26").
            self.anchor.correction = held
        if not self.p.scan_matching:
            return self.verdict  # NO_MAP: the heading is anchored, the position is odometry's
        self.axes_prior.observe(axes)  # only a match reads its gate: without matching, no median a scan
        last = self._odom
        self._travelled(odom)
        if self.bias is not None and last is not None:
            # Odometry's increment corrected by the learned bias: the seed and the poses between
            # matches turn with it, about where PICO is (docs/mapping.md, "The odometry bias").
            here = self.correction.apply(odom)
            turn = self.bias.turn(body_increment(last, odom))
            self.anchor.correction = self.correction.turned_about(here.x, here.y, turn)
        self._since_grid += 1
        self._since_field += 1
        self._since_match += 1
        if self.field is not None and not self._match_due(points.stamp):
            return self.verdict  # odometry carries the last match's correction until the next one
        self._since_match = 0
        self._moved_match.mark(points.stamp)
        seed = self.correction.apply(odom)
        pose = seed_pose = Pose2D(seed.x, seed.y, seed.a)
        field = self._field_now()
        verdict = Verdict.NO_MAP
        if field is not None and len(points.local):
            window = self._search if self.poor_streak else self._track
            # The beams through a door being cleared see ground the map has not: judged without them.
            local = points.local
            if len(self.opened):  # nearly never: without a door being cleared, no mask and no copy
                local = local[~self.opened.beams_through(self.grid, local, seed_pose)]
            prior = self.axes_prior.prior(pose.a, self.anchor.sighted, axes)
            # On an exact grid a post's or a corner's beams have no face to be judged by (mmloc14).
            m = match_points(field, local, pose, window, prior, faceless_out=self.axes_prior.exact)
            self.last = m
            was_lost = self.lost
            streak = self.poor_streak
            verdict = self._judge(m, seed_pose.a)
            if (
                verdict is Verdict.POOR
                and self.p.new_ground_at_seed
                and self._new_ground(field, local, seed_pose)
            ):
                # From where the estimate puts PICO the scan sees new ground (a corridor past a
                # door just opened): a poor match is the search sliding to a spurious fit among
                # the few walls it knows, 0.3-0.45 m off, while the seed fit those walls (degraded
                # gen:21: 2.3 s of such matches, the grid taking none of the new corridor). No
                # verdict, as where the match itself sees new ground: the grid takes the scan at
                # the estimate and the next matches have walls.
                self.poor_streak = streak
                verdict = Verdict.UNMAPPED
            if verdict is Verdict.ACCEPTED and was_lost:
                # The pose was in doubt: the match that ends it is taken whole. Only then: a
                # covariance inflated by every poor match let the exit corridor's partial matches
                # after a poor streak take their across shift whole (gen:2 2.9 -> 7.0 cm).
                self.covariance = (
                    doubted(self.p.track_xy, self.p.track_angle)
                    if self.p.heading_fusion is not None
                    else np.eye(2) * self.p.track_xy**2
                )
                if self.bias is not None:
                    self.bias.doubt_heading(math.radians(self.p.track_angle) ** 2)
            if verdict in (Verdict.ACCEPTED, Verdict.PARTIAL):
                if self.p.heading_fusion is not None:
                    pose, self.covariance = fused_pose(
                        pose,
                        self.covariance,
                        m,
                        pinned_only=verdict is Verdict.PARTIAL,
                        heading_scale=self._recover.robust_scale / self.p.heading_fusion.beam_sigma,
                        p=self.p.heading_fusion,
                    )
                else:
                    pose, self.covariance = fused(
                        pose, self.covariance, m, pinned_only=verdict is Verdict.PARTIAL
                    )
                if self.bias is not None:
                    pose = Pose2D(pose.x, pose.y, self._fused_heading(seed_pose.a, m))
                self.anchor.correction = correction_for(pose, odom)
            if verdict is Verdict.ACCEPTED:
                self._pinned = False
            elif verdict in (Verdict.PARTIAL, Verdict.UNMAPPED) and self.p.open_beams is not None:
                pose = self._pinned_by_openings(field, points, pose, m, odom)
            if verdict is Verdict.POOR and m.crossing_fraction > self._recover.max_crossing_fraction:
                # Rays run through mapped walls. If the other beams fit at the estimate (odometry
                # carried from the last good match, not the rejected match's pose), the walls are
                # gone (an opened door): only the cells those rays pass lose a miss; the rest of
                # the scan stays out of the map, as its pose is not vouched for.
                x, y, rays = opened_walls(field, points.local, seed_pose, self._recover)
                if self.p.door_at_once:
                    # Eight poor matches (0.8 s) take a wall from the clamp under the threshold, while
                    # odometry alone carries PICO through the door. Unseen, not free: the beams through
                    # them are left out (``OpenedCells``) until the grid's own rays free them. Only the
                    # cells many rays crossed: a door's, 6-300 each; a wall cell one ray crossed (a
                    # grazing beam's noise past the steepness test) takes its one miss, as before.
                    door = rays >= self.p.door_min_rays
                    self.grid.forget(x[door], y[door])
                    self.grid.pass_through(x[~door], y[~door])
                    x, y = x[door], y[door]
                else:
                    self.grid.pass_through(x, y)
                self.opened.add(x, y)
        self.verdict = verdict
        self.counts[verdict] += 1
        if (
            verdict is not Verdict.POOR
            and not self._pinned
            and self._grid_due(points.stamp)
            and len(points.local)
        ):
            # The fused pose keeps part of odometry's step (its drift with it); the accepted match's
            # pose is where the map itself puts the scan, so new walls join the old ones without it.
            at = pose
            if verdict is Verdict.ACCEPTED and self.p.write_at_match and self.last is not None:
                at = self.last.pose
            self.grid.integrate_points(points.local, points.ranges, at)
            self._since_grid = 0
            self._moved_grid.mark(points.stamp)
            if self.loops is not None:
                self._close_loops(points, pose, odom)
        return verdict

    def _pinned_by_openings(
        self, field: DistanceField, points: ScanPoints, pose: Pose2D, m: Match, odom: Odometry
    ) -> Pose2D:
        """The estimate moved along the corridor (the match's least-pinned direction) until the beams
        that saw nothing cross no mapped wall (``open_beams.py``); as it was without such beams."""
        p = self.p.open_beams
        assert p is not None
        rays = open_directions(points.no_return, points.angles, p)
        if len(rays) == 0:
            return pose
        values, vectors = np.linalg.eigh(m.information[:2, :2])
        # The least-pinned direction; with no information at all (too few beams refined), PICO's heading.
        ux, uy = (
            (float(vectors[0, 0]), float(vectors[1, 0]))
            if values[1] > 0.0
            else (math.cos(pose.a), math.sin(pose.a))
        )
        if abs(ux * math.cos(pose.a) + uy * math.sin(pose.a)) < p.min_alignment:
            # Turning into a corridor, or across one: the scan's mouth is no along pin for the
            # direction it leaves free (gen:29 pushed 7 cm off at 131 degrees to it, mid-turn).
            return pose
        # At most ``rate`` a match: an along error grows a centimetre or two a second, while a
        # mouth mapped roughly can say 5-7 cm once at the right pose (gen:3, gen:4).
        shift = float(np.clip(along_shift(field, rays, pose, (ux, uy), p), -p.rate, p.rate))
        if shift == 0.0:
            return pose
        moved = Pose2D(pose.x + shift * ux, pose.y + shift * uy, pose.a)
        self.anchor.correction = correction_for(moved, odom)
        self._pinned = True
        return moved

    def _new_ground(self, field: DistanceField, local: FloatArray, seed: Pose2D) -> bool:
        """Whether the scan at ``seed`` has too few beams on mapped cells for a verdict."""
        at_seed = judged_at(field, local, seed, self._recover)
        return at_seed.mapped_beams < self._recover.min_known_beams

    def _match_due(self, stamp: float) -> bool:
        """A match on this scan: ``match_every`` scans since the last, and PICO moved, turned or
        waited enough since; after a poor match, and while an opened door is being cleared, on
        the scan count alone: ``lost_after`` poor matches in a row take the same time standing
        or driving, and the door's cells read free in the 3 s tremaux's restart stands in it."""
        if self._since_match < self.p.match_every:
            return False
        return self.poor_streak > 0 or len(self.opened) > 0 or self._moved_match.due(stamp)

    def _grid_due(self, stamp: float) -> bool:
        """The grid takes this (matched) scan: ``grid_every`` scans since the last, and PICO
        moved, turned or waited enough since: standing, the same view adds only time. Until the
        first field, and while an opened door is being cleared, on the scan count alone: the map
        must get its walls to match against, and the door's misses to read free."""
        if self._since_grid < self.p.grid_every:
            return False
        return self.field is None or len(self.opened) > 0 or self._moved_grid.due(stamp)

    def _close_loops(self, points: ScanPoints, pose: Pose2D, odom: Odometry) -> None:
        """Hand the mapped scan to the loop closer; after a closure, the pose and the grid it corrected."""
        assert self.loops is not None
        closure = self.loops.observe(pose, points.local, self.p.heading_sigma)
        if closure is None:
            return
        self.closure = closure
        self.anchor.correction = correction_for(closure.pose, odom)
        if closure.moved > self.loops.p.rebuild_move:  # a rebuild stalls the loop (docs/mapping.md)
            self.grid = self.loops.rebuilt()  # the one map: the strategy, recorder and map file read it anew
            self.field = None
            self._memo = FieldMemo()

    def _fused_heading(self, predicted: float, m: Match) -> float:
        """The match's heading weighed against the bias-corrected prediction by their information."""
        assert self.bias is not None
        innovation = wrap_angle(m.pose.a - predicted)
        return wrap_angle(
            predicted + self.bias.fuse(innovation, heading_information(m.information)) * innovation
        )

    def _travelled(self, odom: Odometry) -> None:
        """Grow the covariance by odometry's random walk over the travel since the last scan;
        count the travel and turning towards the schedule."""
        last, self._odom = self._odom, odom
        if last is not None:
            travel = math.hypot(odom.x - last.x, odom.y - last.y)
            turn = wrap_angle(odom.a - last.a)
            if self.p.heading_fusion is not None:
                grown(self.covariance, travel, turn, self.p.fusion_drift, self.p.heading_fusion)
            else:
                self.covariance += _EYE2 * (self.p.fusion_drift**2 * travel)
            self._moved_match.move(travel, turn)
            self._moved_grid.move(travel, turn)

    def _field_now(self) -> DistanceField | None:
        """The field to match against, rebuilt on the schedule (at once while there is none)."""
        f = self.field
        due = self._since_field >= self.p.field_every or self.poor_streak > 0  # a cleared door shows at once
        stale = f is not None and f.version != self.grid.version and due
        if (f is None and self.grid.matchable().any()) or stale:
            self.field = distance_field(self.grid, self._recover, self._memo)
            self._since_field = 0
        return self.field

    def _judge(self, m: Match, seed_heading: float) -> Verdict:
        tracking = not self.poor_streak
        verdict = self._verdict(m)
        jump = abs(wrap_angle(m.pose.a - seed_heading))
        if (
            tracking
            and verdict in (Verdict.ACCEPTED, Verdict.PARTIAL)
            and jump > math.radians(self._recover.heading_jump)
        ):
            # While tracking, the seed's heading is the last match's, turned by odometry and the
            # anchor: a match steps 0.1 degrees from it (median), under 0.9 at most; one that steps
            # farther (clean gen:6, 1.85 degrees standing close to walls, the next match stepping
            # back) has jumped to another fit, and its heading would be taken whole (loc28).
            self.poor_streak += 1
            return Verdict.POOR
        return verdict

    def _verdict(self, m: Match) -> Verdict:
        cfg = self._recover
        if m.accepted:
            self.poor_streak = 0
            return Verdict.ACCEPTED
        if m.mapped_beams < cfg.min_known_beams:
            return Verdict.UNMAPPED
        poor_fit = (
            m.inlier_fraction < cfg.min_inlier_fraction or m.crossing_fraction > cfg.max_crossing_fraction
        )
        # A match that strayed out of the window is poor, unless it slid along a corridor (the
        # conditioning under ``stray_conditioning``), where only the well-pinned direction is taken
        # anyway; one that turned out of it is poor in a corridor too, whose heading would be taken
        # whole. A corridor's free slide has a conditioning of 0.001-0.01; matches slid 0.5-0.8 m
        # along into another fit after a door's poor streak had 0.07-0.09 (degraded gen:36 with
        # an anchor tried and removed (tilt30), clean gen:32: their heading and across shift taken, 4-9 cm off).
        if poor_fit or (m.strayed and m.conditioning >= cfg.stray_conditioning) or m.turned:
            self.poor_streak += 1
            return Verdict.POOR
        self.poor_streak = 0
        return Verdict.PARTIAL


def fused(seed: Pose2D, covariance: FloatArray, m: Match, *, pinned_only: bool) -> tuple[Pose2D, FloatArray]:
    """The match's heading, and its position weighed against the seed's by their information;
    the position's covariance after.

    The match's position information is its translation block with the heading marginalised
    out (the heading is the match's). Where the walls pin the position (hundreds of beams on
    two axes) the match wins; with the few beams left past the exit the seed (odometry since
    the last match, ``covariance`` its random walk) keeps more of its own. ``pinned_only`` (a
    corridor): only the best-pinned direction's information counts; along the corridor the
    match's position is the coarse step's guess, which its small information does not say
    (fused, it pulled gen:19 85 cm off at the exit). A covariance of 0 is an exact seed.
    """
    info = m.information
    match_info = info[:2, :2]
    if info[2, 2] > 0.0:
        match_info = match_info - np.outer(info[:2, 2], info[2, :2]) / info[2, 2]
    if pinned_only:
        values, vectors = np.linalg.eigh(match_info)
        match_info = values[1] * np.outer(vectors[:, 1], vectors[:, 1])  # across the corridor
    after = np.asarray(np.linalg.inv(np.linalg.inv(covariance + _TINY) + match_info), np.float64)
    shift = after @ match_info @ np.array([m.pose.x - seed.x, m.pose.y - seed.y])
    return Pose2D(seed.x + float(shift[0]), seed.y + float(shift[1]), m.pose.a), after


def correction_for(pose: Pose2D, odom: Odometry) -> MapFromOdom:
    """The map -> odom correction that puts ``odom`` at ``pose`` in the map."""
    a = wrap_angle(pose.a - odom.a)
    c, s = math.cos(a), math.sin(a)
    return MapFromOdom(pose.x - (c * odom.x - s * odom.y), pose.y - (s * odom.x + c * odom.y), a)
