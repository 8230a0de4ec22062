"""The maze challenge's referee, and the report of one attempt.

An attempt fails on a collision (touching a wall or a closed door), on
standing still for ``standstill_limit`` seconds (the robot's true speed,
translational and rotational, below ``standstill_speed``), or when the time
budget runs out; it succeeds when the whole robot is past the finish:

- ``OUTSIDE_BBOX``: no part of the footprint inside the walls' bounding box
  grown by the finish margin (the footprint rectangle and the box are apart,
  which implies all four corners are outside it);
- ``LINE``: every corner on the left of the line a->b and projecting onto
  the segment between a and b.

Every command faster than ``max_speed`` or turning faster than
``max_turn_rate`` (beyond a relative ``limit_tolerance`` for float rounding)
counts as a rule violation: the simulator does not cap speed, the referee
records what the controller asked for. docs/report.md documents the report.
"""

from __future__ import annotations

import enum
import math
from dataclasses import asdict, dataclass

import numpy as np

from pico.maze import FinishKind, World
from pico.types import Pose2D, Twist
from sim.config import RefereeConfig
from sim.geometry import Boxes, boxes_overlap, footprint_corners


class Result(enum.Enum):
    EXITED = "exited"
    COLLISION = "collision"
    STANDSTILL = "standstill"
    TIMEOUT = "timeout"
    ERROR = "error"  # the run broke off: the controller failed, or the caller aborted it
    RESTARTED = "restarted"  # the controller called a restart (strategy.restart = "when_known")


class Finish:
    """Whether a footprint (half-extents hx, hy) is past a world's finish."""

    def __init__(self, world: World, hx: float, hy: float) -> None:
        self.kind = world.finish.kind
        self.hx, self.hy = hx, hy
        self.radius = math.hypot(hx, hy)
        if self.kind is FinishKind.OUTSIDE_BBOX:
            m = world.finish.margin
            x0, y0, x1, y1 = world.bbox()
            self._box = (x0 - m, y0 - m, x1 + m, y1 + m)
            corners = [[[x0 - m, y0 - m], [x1 + m, y0 - m], [x1 + m, y1 + m], [x0 - m, y1 + m]]]
            self._boxes = Boxes.from_corners(np.array(corners))
        else:
            self._a = np.array(world.finish.a, dtype=np.float64)
            self._d = np.array(world.finish.b, dtype=np.float64) - self._a
            self._length = float(np.hypot(*self._d))
            # The same values as Python floats for the per-step test: numpy scalars are slower.
            self._line = (*self._a.tolist(), *self._d.tolist())

    def passed(self, pose: Pose2D) -> bool:
        # Cheap rejections first: this runs on every physics step, and the
        # robot is nowhere near the finish for nearly all of them.
        r = self.radius
        if self.kind is FinishKind.OUTSIDE_BBOX:
            x0, y0, x1, y1 = self._box
            if x0 + r < pose.x < x1 - r and y0 + r < pose.y < y1 - r:
                return False
            return not bool(boxes_overlap(pose, self.hx, self.hy, self._boxes)[0])
        ax, ay, dx, dy = self._line
        if (dx * (pose.y - ay) - dy * (pose.x - ax)) / self._length <= 0.0:
            return False  # the centre is not on the left: a corner is not either
        rel = footprint_corners(pose, 2.0 * self.hx, 2.0 * self.hy) - self._a
        left = self._d[0] * rel[:, 1] - self._d[1] * rel[:, 0]  # cross(d, rel) > 0: on the left
        along = rel @ self._d / (self._length * self._length)
        return bool(np.all(left > 0.0) and np.all((along >= 0.0) & (along <= 1.0)))


class Referee:
    """Applies the rules to one attempt, step by step."""

    def __init__(
        self,
        world: World,
        cfg: RefereeConfig,
        footprint: tuple[float, float],
        start_time: float,
        time_budget: float,
    ) -> None:
        self.cfg = cfg
        self.finish = Finish(world, 0.5 * footprint[0], 0.5 * footprint[1])
        self.start_time = start_time
        self.deadline = start_time + time_budget
        self.result: Result | None = None
        self.end_time = start_time
        self.still_for = 0.0
        self.violations = 0
        self.max_speed = 0.0
        self.max_turn_rate = 0.0
        self.path_length = 0.0
        self.collision_point: tuple[float, float] | None = None

    @property
    def finished(self) -> bool:
        return self.result is not None

    def command(self, twist: Twist) -> None:
        """Record a command the controller sent (before any acceleration limit)."""
        speed, turn = twist.speed, abs(twist.va)
        self.max_speed = max(self.max_speed, speed)
        self.max_turn_rate = max(self.max_turn_rate, turn)
        slack = 1.0 + self.cfg.limit_tolerance
        if speed > self.cfg.max_speed * slack or turn > self.cfg.max_turn_rate * slack:
            self.violations += 1

    def collided(self, t: float, point: tuple[float, float] | None, distance: float) -> None:
        """The robot touched a wall at ``point`` after moving ``distance`` in its last step."""
        self.path_length += distance
        self.collision_point = point
        self._end(t, Result.COLLISION)

    def update(self, t: float, *, dt: float, pose: Pose2D, ground: Twist, distance: float) -> None:
        """After a step of ``dt`` that ended at time ``t``, the robot at ``pose`` having
        moved ``distance`` at the true twist ``ground``."""
        if self.finished:
            return
        self.path_length += distance
        if self.finish.passed(pose):
            self._end(t, Result.EXITED)
            return
        still = self.cfg.standstill_speed
        self.still_for = self.still_for + dt if ground.speed < still and abs(ground.va) < still else 0.0
        if self.still_for >= self.cfg.standstill_limit:
            self._end(t, Result.STANDSTILL)
        elif t >= self.deadline:
            self._end(t, Result.TIMEOUT)

    def abort(self, t: float) -> None:
        """End the attempt as an error (the controller failed or the run was stopped)."""
        if not self.finished:
            self._end(t, Result.ERROR)

    def restart(self, t: float) -> None:
        """End the attempt because the team called a restart."""
        if not self.finished:
            self._end(t, Result.RESTARTED)

    def _end(self, t: float, result: Result) -> None:
        self.result = result
        self.end_time = t


@dataclass(frozen=True, slots=True)
class AttemptReport:
    """The outcome of one attempt; docs/report.md documents every field."""

    world: str
    strategy: str
    seed: int
    attempt: int
    result: Result
    sim_time_s: float
    oracle_time_s: float | None
    path_length_m: float
    min_clearance_m: float
    max_speed_mps: float
    max_turn_rate_radps: float
    door_requests: int
    door_opened: bool
    wall_time_s: float
    violations: int
    collision_point: tuple[float, float] | None = None
    ended_because: str = ""  # why the attempt ended, in words (docs/report.md)
    mission_time_s: float = 0.0  # the budget used by this and the earlier attempts (s)
    # The controller's map-frame estimate against the truth, sampled over the whole attempt
    # (None for a controller without one); see docs/report.md.
    pose_error_max_m: float | None = None
    pose_error_median_m: float | None = None
    heading_error_max_deg: float | None = None

    def to_dict(self) -> dict[str, object]:
        """JSON-ready: the result as its name, non-finite numbers as null, the point as [x, y]."""
        return {key: _json_value(value) for key, value in asdict(self).items()}


def may_start_another(restart: str, previous: AttemptReport, *, attempts_left: int, time_left: float) -> bool:
    """Whether the rules and the team's ``strategy.restart`` policy give another attempt after ``previous``.

    The rules: attempts (two in the maze challenge) share one time budget, and there is no second
    attempt after a successful first. The policy: ``never`` makes one attempt; ``on_failure`` another
    after a failed one; ``when_known`` also honours the controller's restart call.
    """
    if attempts_left <= 0 or time_left <= 0.0 or previous.result is Result.EXITED or restart == "never":
        return False
    if previous.result is Result.RESTARTED:
        return restart == "when_known"
    return True


def _json_value(value: object) -> object:
    if isinstance(value, Result):
        return value.value
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, tuple):
        return list(value)
    return value


def format_report(report: AttemptReport) -> str:
    """The report as aligned "field: value" lines, units in the field names."""
    lines = []
    for key, value in report.to_dict().items():
        if isinstance(value, float):
            text = f"{value:.3f}"
        elif isinstance(value, list):
            text = "(" + ", ".join(f"{v:.3f}" for v in value) + ")"
        elif value is None:
            text = "-"
        else:
            text = str(value)
        lines.append(f"{key:<20} {text}")
    return "\n".join(lines)
