"""Loop closure: keyframes along the way, a scan matched against old ones, the pose graph, the grid rebuilt.

Pure numpy, no IO, no clock (docs/mapping.md, "Loop closure"). The localiser
hands every scan it maps (``observe``) with the pose it mapped it at:

- **Keyframes.** A keyframe is a pose and a few of the scans mapped near it,
  kept in its own frame (every other beam, float32). One is made only where
  none lies within ``keyframe_spacing`` and ``keyframe_angle``: driving round
  the same ground adds none, so memory grows with the area, not the time. A
  new node is linked to the node made last by the estimate's own travel
  since it (a sequential edge, weighed by the chain's drift per metre).
- **A loop.** As soon as a keyframe made more than ``loop_min_travel`` of
  travel ago (ground mapped long before) lies within ``loop_radius``, the
  scan is matched against a grid of those old keyframes alone, seeded at
  the estimate, with the full ``[matching]`` window and verdict, and held to
  ``loop_min_inliers`` and ``loop_min_conditioning`` beyond it. A match that
  passes makes a node where PICO is (no scans) and a loop edge from it to
  the nearest old keyframe.
- **The graph.** Levenberg-Marquardt over all nodes (``posegraph``); a loop
  edge whose chi^2 after stays over ``loop_max_chi2`` does not fit the chain
  (a wrong corridor, an old map off) and is dropped with its node, the poses
  kept as they were. One that fits moves the keyframes and gives the current
  pose; the caller takes it and, when some keyframe moved more than
  ``loop_rebuild_move``, rebuilds the grid from the keyframes' scans at
  their new poses (``rebuilt``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from pico.mapping.field import distance_field
from pico.mapping.grid import OccupancyGrid
from pico.mapping.grid_params import MatchingConfig, OccupancyConfig
from pico.mapping.matcher import match_points
from pico.mapping.posegraph import Edges, compose, optimise, relative, wrap
from pico.types import FloatArray, Pose2D


@dataclass(frozen=True, slots=True)
class LoopParams:
    keyframe_spacing: float  # m: a keyframe only where none is this near
    keyframe_angle: float  # rad: ... and turned less than this from it
    keyframe_scans: int  # scans kept per keyframe for the rebuild
    min_travel: float  # m: a keyframe made this much travel ago is old ground
    radius: float  # m: old keyframes this near make the loop's grid
    chain_drift: float  # m/sqrt(m): the estimate's position random walk between keyframes
    chain_heading_drift: float  # rad/sqrt(m): its heading random walk
    sigma_xy: float  # m: a loop match's position spread
    sigma_angle: float  # rad: its heading spread
    max_chi2: float  # a loop edge worse than this after the solve does not fit
    iterations: int  # Levenberg-Marquardt iterations at most
    rebuild_move: float  # m: a closure that moved no keyframe farther leaves the grid as it is
    min_inliers: float  # a loop match must fit at least this well (beyond [matching]'s verdict)
    min_conditioning: float  # ... and pin both directions at least this evenly


@dataclass(slots=True, eq=False)
class Keyframe:
    pose: FloatArray  # (3,) map frame, as the last solve put it
    travel: float  # m of travel when it was made
    scans: list[tuple[FloatArray, np.ndarray]] = field(
        default_factory=list
    )  # (pose in its frame, (M, 2) float32)
    loop: bool = False  # a loop's node: where PICO was when it closed; holds no scans, takes none


def _pose(p: Pose2D) -> FloatArray:
    return np.array([p.x, p.y, p.a])


def _pose2d(a: FloatArray) -> Pose2D:
    return Pose2D(float(a[0]), float(a[1]), float(a[2]))


@dataclass(frozen=True, slots=True)
class Closure:
    """A loop edge that fitted: the corrected current pose, the largest keyframe move, the solve's figures."""

    pose: Pose2D
    moved: float  # m: the farthest a keyframe moved
    keyframes: int
    loop_chi2: float


class LoopCloser:
    """Keyframes, their pose graph and its loop edges; the grid rebuilt from them after a closure."""

    def __init__(self, p: LoopParams, occupancy: OccupancyConfig, matching: MatchingConfig) -> None:
        self.p = p
        self._occupancy = occupancy
        self._matching = matching
        self.keyframes: list[Keyframe] = []
        self._edges: list[tuple[int, int, FloatArray, FloatArray, bool]] = []
        self.current = -1  # the keyframe PICO is at, or came from last: new scans are kept with it
        self.head = -1  # the node made last: the estimate hangs from it by the travel since
        self.travel = 0.0
        self._next_try = 0.0  # m of travel before the next loop match
        self._last: FloatArray | None = None
        self.closures = 0
        self.rejected = 0

    def observe(self, pose: Pose2D, local: FloatArray, heading_sigma: float) -> Closure | None:
        """Take a scan mapped at ``pose``; a closure when it closed a loop (the caller rebuilds the grid)."""
        x = _pose(pose)
        if self._last is not None:
            self.travel += math.hypot(x[0] - self._last[0], x[1] - self._last[1])
        self._last = x
        near = self._nearest(x)
        if near is None:
            self._new(x, local)
        else:
            self.current = near
            kf = self.keyframes[near]
            if len(kf.scans) < self.p.keyframe_scans:
                kf.scans.append((relative(kf.pose, x), local[::2].astype(np.float32)))
        if self.travel < self._next_try:
            return None
        old = self._old_near(x)
        if old.size == 0:
            return None
        # Tried as soon as old ground comes within loop_radius, before the live match has pulled
        # the estimate onto its walls (then the chain would carry the pull, and the loop see none).
        # A match that fails is tried again a keyframe on; one that gave an edge (or was refused)
        # not before half of min_travel, so loop nodes (a few floats each) stay few and bounded by
        # the distance driven.
        self._next_try = self.travel + self.p.keyframe_spacing
        closure = self._close(x, local, old, heading_sigma)
        return closure

    def rebuilt(self) -> OccupancyGrid:
        """A grid of every keyframe's scans at the keyframes' poses as the last solve put them."""
        grid = OccupancyGrid(self._occupancy)
        for kf in self.keyframes:
            self._integrate(grid, kf)
        return grid

    # --- keyframes ------------------------------------------------------------------------------------

    def _nearest(self, x: FloatArray) -> int | None:
        if not self.keyframes:
            return None
        poses = np.array([k.pose for k in self.keyframes])
        d = np.hypot(poses[:, 0] - x[0], poses[:, 1] - x[1])
        loop = np.array([k.loop for k in self.keyframes])
        ok = (
            (d < self.p.keyframe_spacing) & (np.abs(wrap(poses[:, 2] - x[2])) < self.p.keyframe_angle) & ~loop
        )
        if not ok.any():
            return None
        return int(np.flatnonzero(ok)[np.argmin(d[ok])])

    def _new(self, x: FloatArray, local: FloatArray) -> None:
        self._node(Keyframe(x.copy(), self.travel, [(np.zeros(3), local[::2].astype(np.float32))]))
        self.current = self.head

    def _node(self, kf: Keyframe) -> None:
        """Add a node, linked to the head by the estimate's travel since it (the chain's drift)."""
        k = len(self.keyframes)
        self.keyframes.append(kf)
        if self.head >= 0:
            prev = self.keyframes[self.head]
            d = kf.travel - prev.travel
            info = np.diag(
                [
                    1.0 / (self.p.chain_drift**2 * d + 1e-6),
                    1.0 / (self.p.chain_drift**2 * d + 1e-6),
                    1.0 / (self.p.chain_heading_drift**2 * d + 1e-8),
                ]
            )
            self._edges.append((self.head, k, relative(prev.pose, kf.pose), info, False))
        self.head = k

    def _integrate(self, grid: OccupancyGrid, kf: Keyframe) -> None:
        for rel, pts in kf.scans:
            local = pts.astype(np.float64)
            grid.integrate_points(local, np.hypot(local[:, 0], local[:, 1]), _pose2d(compose(kf.pose, rel)))

    # --- loops ----------------------------------------------------------------------------------------

    def _old_near(self, x: FloatArray) -> np.ndarray[tuple[int], np.dtype[np.intp]]:
        """The keyframes (with scans) within loop_radius made more than min_travel ago, nearest first."""
        poses = np.array([k.pose for k in self.keyframes])
        travels = np.array([k.travel for k in self.keyframes])
        scans = np.array([not k.loop for k in self.keyframes])
        d = np.hypot(poses[:, 0] - x[0], poses[:, 1] - x[1])
        old = np.flatnonzero((d < self.p.radius) & (self.travel - travels > self.p.min_travel) & scans)
        return old[np.argsort(d[old])]

    def _close(
        self,
        x: FloatArray,
        local: FloatArray,
        old: np.ndarray[tuple[int], np.dtype[np.intp]],
        heading_sigma: float,
    ) -> Closure | None:
        """Match the scan against the ``old`` keyframes alone; a loop edge to the nearest, solved, if it fits."""
        poses = np.array([k.pose for k in self.keyframes])
        near = int(old[0])
        grid = OccupancyGrid(self._occupancy)
        for k in old:
            self._integrate(grid, self.keyframes[k])
        if not grid.occupied().any():
            return None
        field_ = distance_field(grid, self._matching)
        m = match_points(field_, local, _pose2d(x), self._matching, (float(x[2]), heading_sigma))
        # Held to more than the live verdict: a loop match bends the whole chain and rebuilds the
        # map, so a loose one costs the rest of the run (gen:32: inliers 0.87, conditioning 0.14,
        # 4.7 -> 8.5 cm; docs/mapping.md).
        if (
            not m.accepted
            or m.inlier_fraction < self.p.min_inliers
            or m.conditioning < self.p.min_conditioning
        ):
            return None
        self._next_try = self.travel + 0.5 * self.p.min_travel
        # A node where PICO is, hung from the head by the travel since, and the loop edge: where
        # the old keyframe lies as seen from the matched pose.
        head, edges = self.head, len(self._edges)
        self._node(Keyframe(x.copy(), self.travel, loop=True))
        here = len(self.keyframes) - 1
        info = self._loop_information(m.information, float(x[2]))
        self._edges.append((here, near, relative(_pose(m.pose), poses[near]), info, True))
        start = np.vstack((poses, x))
        solved, c2 = optimise(
            start, self._graph(), iterations=self.p.iterations, kernel=math.sqrt(self.p.max_chi2)
        )
        if c2[-1] > self.p.max_chi2:
            # The chain cannot take it (a wrong corridor, an old map off): it must not bend the map.
            del self._edges[edges:]
            self.keyframes.pop()
            self.head = head
            self.rejected += 1
            return None
        for kf, pose in zip(self.keyframes, solved, strict=True):
            kf.pose = pose
        self.closures += 1
        moved = float(np.hypot(*(solved[:, :2] - start[:, :2]).T).max())
        return Closure(_pose2d(solved[here]), moved, len(self.keyframes), float(c2[-1]))

    def _loop_information(self, match_info: FloatArray, heading: float) -> FloatArray:
        """A loop edge's information, in the frame of the node where PICO is.

        The match's translation information (heading marginalised out), capped at 1 / sigma_xy^2
        in each direction (the matcher counts its beams as independent; the old map's own error
        is not in it), so a view that pins a corridor's length poorly pins the loop poorly along
        it; the heading at 1 / sigma_angle^2.
        """
        xy = match_info[:2, :2]
        if match_info[2, 2] > 0.0:
            xy = xy - np.outer(match_info[:2, 2], match_info[2, :2]) / match_info[2, 2]
        values, vectors = np.linalg.eigh(xy)
        values = np.clip(values, 0.0, 1.0 / self.p.sigma_xy**2)
        c, s = math.cos(heading), math.sin(heading)
        rot = np.array([[c, s], [-s, c]])  # map -> the node's frame
        v = rot @ vectors
        info = np.zeros((3, 3))
        info[:2, :2] = v @ np.diag(values) @ v.T
        info[2, 2] = 1.0 / self.p.sigma_angle**2
        return info

    def _graph(self) -> Edges:
        e = self._edges
        return Edges(
            np.array([a for a, _, _, _, _ in e], dtype=np.intp),
            np.array([b for _, b, _, _, _ in e], dtype=np.intp),
            np.array([z for _, _, z, _, _ in e]).reshape(-1, 3),
            np.array([w for _, _, _, w, _ in e]).reshape(-1, 3, 3),
            np.array([r for _, _, _, _, r in e], dtype=np.bool_),
        )
