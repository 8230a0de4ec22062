"""Perception against ground truth: corners, doors, door-area claims and time per scan.

    .venv/bin/python benchmarks/perception.py [--json] [--poses N] [--worlds K] [--seed S]

Robot poses are sampled in seeded EMC-style generated worlds and in the EMC
legacy maze (when ../shared holds it): most uniformly over the free space,
some in front of dead ends and doors so that door recall has samples. For
each pose the simulator's laser gives a scan (clean: the EMC model; and
degraded: with dropouts and outliers), perception runs on it with both node
detectors, and the result is scored against the world's geometry
(``perception_truth``):

- corner precision: CORNER nodes within 3 m that lie within 10 cm of a
  visible corner of the walls; corner recall: of the corners within 3 m
  whose two faces PICO sees over at least 0.2 m, those with a CORNER node
  within 10 cm;
- door precision: detected doors that are a door-shaped dead end (end wall
  and side walls within the rules; borderline ones count neither way);
  door recall: of the world's doors that PICO faces within 2 m (in front of
  it, within 45 degrees of its heading, both corners and 0.3 m of both side
  walls in sight), those detected; dead-end recall: the same over every
  door-shaped dead end;
- false door-area claims: ``robot_in_area`` said while some part of PICO is
  farther than 1.3 m from the door (or the claimed door is no dead end);
- time: the whole ``perceive`` per 1000-beam scan, median and 99th percentile.

One seeded generator drives poses and laser noise, so a run replays exactly.
"""

from __future__ import annotations

import os

# One core, as the controller gets it: pin the BLAS threads before numpy loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import dataclasses
import json
import math
import platform
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # run as a script from anywhere

import numpy as np

from benchmarks.perception_truth import (
    BoolArray,
    Corners,
    DeadEnd,
    Geometry,
    find_corners,
    find_dead_ends,
    segment_distance,
)
from pico.errors import UserError
from pico.maze import World
from pico.perception.nodes import NodeType
from pico.perception.pipeline import Percept, perceive
from pico.types import FloatArray, Pose2D, wrap_angle
from sim.config import LaserConfig, SimRunConfig, load_sim_run_config
from sim.formats import load_world
from sim.generate import generate
from sim.geometry import point_segment_distance
from sim.lidar import Laser, RayCaster
from sim.spatial import RectangleSet

ROOT = Path(__file__).resolve().parents[1]
LEGACY_MAZE = ROOT / ".." / "shared" / "data" / "emc" / "emc_simulator" / "data" / "heightmap_maze_legacy.pgm"

MATCH = 0.10  # [m] a node within this of a true corner found it
EVAL_RANGE = 3.0  # [m] corners are scored within this of the laser
ALLOWED_RANGE = 3.5  # [m] true corners a node may match (a node at 2.95 m may belong to one at 3.05 m)
FACE_SEEN = 0.2  # [m] a corner is required when both its faces are seen this far from it
GRAZING = math.cos(math.radians(75.0))  # faces seen more edge-on than this do not count as seen
DOOR_MATCH = 0.15  # [m] a detected end wall's ends lie this close to the true corners
FACING_RANGE = 2.0  # [m] the recall target: doors PICO faces within this
FACING_ANGLE = math.radians(45.0)
SIDE_SEEN = 0.3  # [m] of each side wall in sight for a door to count as faced
CLEARANCE = 0.25  # [m] sampled poses keep this from every wall (PICO's half-diagonal is 0.22 m)
DOOR_POSE_FRACTION = 0.3  # share of poses sampled in front of dead ends and doors
FOV_MARGIN = 0.05  # [rad] what must be seen must lie this far inside the scan's edges
DROPOUT, OUTLIER = 0.02, 0.01  # the degraded laser: chance per beam of a dropout and of a wild reading
METHODS: tuple[Literal["segments", "beams"], ...] = ("segments", "beams")


@dataclass(eq=False)
class Scene:
    world: World
    geom: Geometry
    corners: Corners
    dead_ends: list[DeadEnd]
    rects: RectangleSet

    @classmethod
    def of(cls, world: World) -> Scene:
        geom = Geometry.of(world)
        corners = find_corners(geom)
        return cls(world, geom, corners, find_dead_ends(geom, corners, world), RectangleSet(geom.rects))

    def clearance(self, p: FloatArray) -> float:
        e = self.geom.edges
        return float(point_segment_distance(p[None], e[:, 0:2], e[:, 2:4]).min())


# --- poses ------------------------------------------------------------------------------------------


def sample_poses(scene: Scene, rng: np.random.Generator, count: int) -> list[Pose2D]:
    shaped = [d for d in scene.dead_ends if d.door_shaped]
    doors = [d for d in shaped if d.door is not None]
    poses: list[Pose2D] = []
    x0, y0, x1, y1 = scene.world.bbox()
    while len(poses) < count:
        if shaped and rng.random() < DOOR_POSE_FRACTION:
            pool = doors if doors and rng.random() < 0.5 else shaped
            pose = _in_front_of(pool[int(rng.integers(len(pool)))], rng)
        else:
            p = rng.uniform((x0, y0), (x1, y1))
            pose = Pose2D(float(p[0]), float(p[1]), float(rng.uniform(-math.pi, math.pi)))
        p = np.array([pose.x, pose.y])
        if not scene.geom.occupied(p)[0] and scene.clearance(p) >= CLEARANCE:
            poses.append(pose)
    return poses


def _in_front_of(d: DeadEnd, rng: np.random.Generator) -> Pose2D:
    u = (d.b - d.a) / d.width
    along = rng.uniform(0.35, FACING_RANGE)
    lateral = rng.uniform(-1.0, 1.0) * max(0.5 * d.width - CLEARANCE, 0.0)
    p = d.centre + along * d.inward + lateral * u
    look = d.centre - p
    heading = math.atan2(look[1], look[0]) + rng.uniform(-1.0, 1.0) * math.radians(30.0)
    return Pose2D(float(p[0]), float(p[1]), wrap_angle(heading))


# --- ground truth per pose ----------------------------------------------------------------------------


def _in_view(pose: Pose2D, pts: FloatArray, laser: LaserConfig, margin: float) -> BoolArray:
    rel = pts - (pose.x, pose.y)
    bearing = np.arctan2(rel[:, 1], rel[:, 0]) - pose.a
    bearing = (bearing + math.pi) % (2.0 * math.pi) - math.pi
    lo, hi = laser.angle_min + margin, laser.angle_max - margin
    inside: BoolArray = (
        (bearing >= lo) & (bearing <= hi) & (np.hypot(rel[:, 0], rel[:, 1]) <= laser.range_max)
    )
    return inside


def _seen(
    scene: Scene, pose: Pose2D, pts: FloatArray, laser: LaserConfig, margin: float = FOV_MARGIN
) -> BoolArray:
    origin = np.array([pose.x, pose.y])
    seen: BoolArray = _in_view(pose, pts, laser, margin) & scene.geom.visible(origin, pts, laser.range_max)
    return seen


@dataclass(frozen=True, eq=False)
class CornerTruth:
    required: FloatArray  # (R, 2) corners a detector must find
    allowed: FloatArray  # (A, 2) corners a node may be at


def corner_truth(scene: Scene, pose: Pose2D, laser: LaserConfig) -> CornerTruth:
    c = scene.corners
    p = np.array([pose.x, pose.y])
    dist = np.hypot(*(c.xy - p).T)
    near = np.flatnonzero(dist <= ALLOWED_RANGE)
    vertex = c.xy[near] + 0.01 * c.outward[near]
    allowed = near[_seen(scene, pose, vertex, laser, margin=0.0)]
    cand = allowed[(dist[allowed] <= EVAL_RANGE) & (c.length[allowed] >= FACE_SEEN).all(axis=1)]
    required = [i for i in cand if _faces_seen(scene, pose, i, laser)]
    return CornerTruth(c.xy[required].reshape(-1, 2), c.xy[allowed].reshape(-1, 2))


def _faces_seen(scene: Scene, pose: Pose2D, i: int, laser: LaserConfig) -> bool:
    c, p = scene.corners, np.array([pose.x, pose.y])
    steps = np.linspace(0.05, FACE_SEEN, 4)
    for f in (0, 1):
        pts = c.xy[i] + steps[:, None] * c.face[i, f] + 0.01 * c.normal[i, f]
        ray = p - pts
        facing = (ray @ c.normal[i, f]) / np.hypot(*ray.T)
        if (facing < GRAZING).any() or not _seen(scene, pose, pts, laser).all():
            return False
    return True


def faced(scene: Scene, pose: Pose2D, d: DeadEnd, laser: LaserConfig) -> bool:
    """Does PICO face this dead end's end wall within 2 m, seeing its corners and side walls?"""
    p = np.array([pose.x, pose.y])
    rel = p - d.centre
    if float(np.hypot(*rel)) > FACING_RANGE:
        return False
    u = (d.b - d.a) / d.width
    if rel @ d.inward < 0.3 or abs(rel @ u) > 0.5 * d.width:
        return False
    bearing = wrap_angle(math.atan2(-rel[1], -rel[0]) - pose.a)
    if abs(bearing) > FACING_ANGLE:
        return False
    s = np.linspace(0.1, min(SIDE_SEEN, d.depth), 3)[:, None]
    pts = np.concatenate(
        [
            (d.a + 0.01 * (u + d.side_a))[None],
            (d.b + 0.01 * (d.side_b - u))[None],
            d.a + s * d.side_a + 0.01 * u,
            d.b + s * d.side_b - 0.01 * u,
        ]
    )
    return bool(_seen(scene, pose, pts, laser).all())


def in_door_area(pose: Pose2D, d: DeadEnd, cfg: SimRunConfig) -> bool:
    hx, hy = 0.5 * cfg.sim.robot.footprint_x, 0.5 * cfg.sim.robot.footprint_y
    corners = np.array([_to_world(pose, x, y) for x, y in ((hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy))])
    return bool(segment_distance(corners, d.bell_segment).max() <= cfg.sim.door.bell_radius)


def _to_world(pose: Pose2D, x: float, y: float) -> tuple[float, float]:
    c, s = math.cos(pose.a), math.sin(pose.a)
    return (pose.x + c * x - s * y, pose.y + s * x + c * y)


# --- scoring -----------------------------------------------------------------------------------------


@dataclass
class Tally:
    corner_found: int = 0  # CORNER nodes near a true corner
    corner_nodes: int = 0
    required_hit: int = 0
    required: int = 0
    door_true: int = 0
    door_false: int = 0
    door_faced: int = 0  # world doors faced within 2 m
    door_faced_hit: int = 0
    dead_end_faced: int = 0
    dead_end_faced_hit: int = 0
    area_claims: int = 0
    area_false: int = 0
    area_missed: int = 0  # a recognised door whose area PICO is in, without the claim
    corner_errors: list[float] = field(default_factory=list)  # of required corners found, m
    times: list[float] = field(default_factory=list)

    def row(self) -> dict[str, float | int]:
        t = np.array(self.times) * 1e3
        return {
            "corner_precision": _ratio(self.corner_found, self.corner_nodes),
            "corner_recall": _ratio(self.required_hit, self.required),
            "door_precision": _ratio(self.door_true, self.door_true + self.door_false),
            "door_recall": _ratio(self.door_faced_hit, self.door_faced),
            "dead_end_recall": _ratio(self.dead_end_faced_hit, self.dead_end_faced),
            "false_area_claims": self.area_false,
            "area_claims": self.area_claims,
            "area_claim_recall": _ratio(
                self.area_claims - self.area_false, self.area_claims - self.area_false + self.area_missed
            ),
            "corner_nodes": self.corner_nodes,
            "required_corners": self.required,
            "doors_detected": self.door_true + self.door_false,
            "doors_faced": self.door_faced,
            "dead_ends_faced": self.dead_end_faced,
            "corner_error_median_mm": float(np.median(self.corner_errors)) * 1e3
            if self.corner_errors
            else math.nan,
            "corner_error_p95_mm": float(np.percentile(self.corner_errors, 95)) * 1e3
            if self.corner_errors
            else math.nan,
            "median_ms": float(np.median(t)) if t.size else math.nan,
            "p99_ms": float(np.percentile(t, 99)) if t.size else math.nan,
        }


def _ratio(a: int, b: int) -> float:
    return a / b if b else math.nan


def score(
    tally: Tally,
    scene: Scene,
    pose: Pose2D,
    result: Percept,
    *,
    truth: CornerTruth,
    faced_ends: list[int],
    cfg: SimRunConfig,
) -> None:
    corners = [n for n in result.nodes if n.type is NodeType.CORNER]
    world_xy = np.array([_to_world(pose, n.location.x, n.location.y) for n in corners]).reshape(-1, 2)
    ranges = np.array([n.location.r for n in corners])
    scored = world_xy[ranges <= EVAL_RANGE] if corners else world_xy
    tally.corner_nodes += len(scored)
    if len(scored) and len(truth.allowed):
        tally.corner_found += int((_pairwise(scored, truth.allowed).min(axis=1) <= MATCH).sum())
    tally.required += len(truth.required)
    if len(truth.required) and len(world_xy):
        nearest = _pairwise(truth.required, world_xy).min(axis=1)
        tally.required_hit += int((nearest <= MATCH).sum())
        tally.corner_errors.extend(nearest[nearest <= MATCH].tolist())

    matched: set[int] = set()
    for door in result.doors:
        ends = np.array([_to_world(pose, *door.end_wall[0:2]), _to_world(pose, *door.end_wall[2:4])])
        k = _match_dead_end(scene, ends)
        if k is not None:
            matched.add(k)
        d = scene.dead_ends[k] if k is not None else None
        if d is None or not (d.door_shaped or d.borderline):
            tally.door_false += 1
        elif d.door_shaped:
            tally.door_true += 1
        truly_in = d is not None and in_door_area(pose, d, cfg)
        if door.robot_in_area:
            tally.area_claims += 1
            tally.area_false += not truly_in
        elif truly_in:
            tally.area_missed += 1
    for k in faced_ends:
        hit = k in matched
        tally.dead_end_faced += 1
        tally.dead_end_faced_hit += hit
        if scene.dead_ends[k].door is not None:
            tally.door_faced += 1
            tally.door_faced_hit += hit


def _match_dead_end(scene: Scene, ends: FloatArray) -> int | None:
    best, best_err = None, DOOR_MATCH
    for k, d in enumerate(scene.dead_ends):
        err = min(
            max(np.hypot(*(ends[0] - d.a)), np.hypot(*(ends[1] - d.b))),
            max(np.hypot(*(ends[0] - d.b)), np.hypot(*(ends[1] - d.a))),
        )
        if err <= best_err:
            best, best_err = k, float(err)
    return best


def _pairwise(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.hypot(a[:, None, 0] - b[None, :, 0], a[:, None, 1] - b[None, :, 1])


# --- driver ------------------------------------------------------------------------------------------


def worlds(cfg: SimRunConfig, count: int, seed: int) -> list[World]:
    out = [generate(seed + k, cfg.sim.generator) for k in range(count)]
    if LEGACY_MAZE.is_file():
        out.append(load_world(LEGACY_MAZE, cfg.sim))
    return out


def run(poses_total: int, world_count: int, seed: int, overrides: list[str]) -> dict[str, object]:
    cfg = load_sim_run_config(overrides=overrides)
    rng = np.random.default_rng(seed)
    degraded = dataclasses.replace(cfg.sim.laser, dropout_probability=DROPOUT, outlier_probability=OUTLIER)
    conditions = {"clean": cfg.sim.laser, "degraded": degraded}
    tallies = {(m, c): Tally() for m in METHODS for c in conditions}
    params = {m: dataclasses.replace(cfg.perception, node_method=m) for m in METHODS}
    scenes = [Scene.of(w) for w in worlds(cfg, world_count, seed)]
    per_scene = -(-poses_total // len(scenes))
    used = 0
    for scene in scenes:
        lasers = {c: Laser(RayCaster(scene.rects), lc, rng) for c, lc in conditions.items()}
        for pose in sample_poses(scene, rng, per_scene):
            used += 1
            truth = corner_truth(scene, pose, cfg.sim.laser)
            faced_ends = [
                k
                for k, d in enumerate(scene.dead_ends)
                if d.door_shaped and faced(scene, pose, d, cfg.sim.laser)
            ]
            for cond, laser in lasers.items():
                scan = laser.scan(pose, 0.0)
                for method in METHODS:
                    start = time.perf_counter()
                    result = perceive(scan, params[method])
                    elapsed = time.perf_counter() - start
                    tally = tallies[(method, cond)]
                    tally.times.append(elapsed)
                    score(tally, scene, pose, result, truth=truth, faced_ends=faced_ends, cfg=cfg)
    rows = [{"method": m, "laser": c, **t.row()} for (m, c), t in tallies.items()]
    headline = tallies[("segments", "clean")].row()
    return {
        **headline,
        "poses": used,
        "worlds": [s.world.name for s in scenes],
        "beams": cfg.sim.laser.beams,
        "seed": seed,
        "overrides": overrides,
        "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
        "rows": rows,
    }


def table(report: dict[str, object]) -> str:
    rows = report["rows"]
    assert isinstance(rows, list)
    head = (
        f"{'method':<9} {'laser':<9} {'corner P':>8} {'corner R':>8} {'door P':>7} {'door R':>7} "
        f"{'dead-end R':>10} {'false area':>10} {'median ms':>9} {'p99 ms':>7}"
    )
    lines = [
        f"perception benchmark: {report['poses']} poses in {len(report['worlds'])} worlds "  # type: ignore[arg-type]
        f"({', '.join(report['worlds'])}), {report['beams']}-beam scans, seed {report['seed']}",  # type: ignore[arg-type]
        head,
    ]
    for r in rows:
        lines.append(
            f"{r['method']:<9} {r['laser']:<9} {r['corner_precision']:>8.3f} {r['corner_recall']:>8.3f} "
            f"{r['door_precision']:>7.3f} {r['door_recall']:>7.3f} {r['dead_end_recall']:>10.3f} "
            f"{str(r['false_area_claims']) + '/' + str(r['area_claims']):>10} "
            f"{r['median_ms']:>9.3f} {r['p99_ms']:>7.3f}"
        )
    r0 = rows[0]
    lines.append(
        f"(segments, clean: corners found within {r0['corner_error_median_mm']:.0f} mm median, "
        f"{r0['corner_error_p95_mm']:.0f} mm p95; {r0['corner_nodes']} corner nodes, {r0['required_corners']} required corners, "
        f"{r0['doors_detected']} doors detected, {r0['doors_faced']} door and {r0['dead_ends_faced']} dead-end "
        "views faced within 2 m)"
    )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0] if __doc__ else None)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    ap.add_argument("--poses", type=int, default=1000, help="robot poses in all (default 1000)")
    ap.add_argument(
        "--worlds", type=int, default=8, help="generated worlds besides the legacy maze (default 8)"
    )
    ap.add_argument("--seed", type=int, default=1, help="seed of worlds, poses and laser noise (default 1)")
    ap.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="config override, e.g. perception.filter_window=5",
    )
    args = ap.parse_args(argv)
    try:
        report = run(args.poses, max(args.worlds, 0 if LEGACY_MAZE.is_file() else 1), args.seed, args.set)
    except UserError as exc:
        print(f"perception benchmark: {exc}", file=sys.stderr)
        return 2
    print(json.dumps(report, indent=2) if args.json else table(report))
    return 0


if __name__ == "__main__":
    sys.exit(main())
