"""Doors and the bell: the maze challenge's open-door rule.

A request opens a door only if the robot stands still (its commanded and its
actual speed, translational and rotational, below ``still_speed``) and every
corner of its footprint, hence all of it, is within ``bell_radius`` of the
door (the distance from a point to the door's centre line). Every request is
logged, granted or not, with the reason.

Model of the opening (a choice: the rules promise only "fully open within
5 s"): a door stays closed, blocking the laser and the robot, until
``open_time`` after the request granted, then is gone at once. This is the
strictest reading of the rule, so a controller that passes here also passes
a door that opens sooner; the EMC simulator's door instead slid sideways at
0.3 m/s, which a controller must not rely on either.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from pico.maze import Door
from pico.types import FloatArray, Pose2D, Twist
from sim.config import DoorConfig
from sim.geometry import point_segment_distance
from sim.spatial import RectangleSet


class DoorState(enum.Enum):
    CLOSED = "closed"
    OPENING = "opening"  # granted, still blocking until its opening time
    OPEN = "open"


class Verdict(enum.Enum):
    """Why a request was granted or refused (the value is what the log shows)."""

    GRANTED = "granted"
    MOVING = "moving"  # commanded or actual speed at or above still_speed
    TOO_FAR = "too_far"  # no closed door has the whole footprint within bell_radius
    NO_CLOSED_DOOR = "no_closed_door"  # the world has no door still closed


@dataclass(frozen=True, slots=True)
class DoorRequest:
    """One ring of the bell."""

    time: float  # simulation time (s)
    pose: Pose2D  # the robot's true pose
    reason: Verdict
    doors: tuple[int, ...]  # the doors it opens (indices into World.doors); empty if refused

    @property
    def valid(self) -> bool:
        return self.reason is Verdict.GRANTED

    def to_dict(self) -> dict[str, object]:
        return {
            "time": self.time,
            "pose": [self.pose.x, self.pose.y, self.pose.a],
            "valid": self.valid,
            "reason": self.reason.value,
            "doors": list(self.doors),
        }


class Doors:
    """The state of every door of a world; door ``i`` is rectangle ``first_rect + i`` of ``rects``."""

    def __init__(
        self, doors: tuple[Door, ...], cfg: DoorConfig, rects: RectangleSet, first_rect: int
    ) -> None:
        self.doors = doors
        self.cfg = cfg
        self.rects = rects
        self.first_rect = first_rect
        self.states = [DoorState.CLOSED] * len(doors)
        self.open_at = [0.0] * len(doors)
        self.log: list[DoorRequest] = []
        self._a = np.array([[d.x0, d.y0] for d in doors], dtype=np.float64).reshape(-1, 2)
        self._b = np.array([[d.x1, d.y1] for d in doors], dtype=np.float64).reshape(-1, 2)

    @property
    def opened(self) -> bool:
        """Whether a request was granted (the door then opens ``open_time`` later)."""
        return any(r.valid for r in self.log)

    def request(
        self, t: float, pose: Pose2D, corners: FloatArray, commanded: Twist, actual: Twist
    ) -> DoorRequest:
        """Ring the bell at time ``t`` with the footprint at ``corners`` (4, 2)."""
        closed = [i for i, s in enumerate(self.states) if s is DoorState.CLOSED]
        still = self.cfg.still_speed
        moving = any(v.speed >= still or abs(v.va) >= still for v in (commanded, actual))
        granted: tuple[int, ...] = ()
        if not closed:
            reason = Verdict.NO_CLOSED_DOOR
        elif moving:
            reason = Verdict.MOVING
        else:
            farthest = point_segment_distance(corners, self._a[closed], self._b[closed]).max(axis=0)
            granted = tuple(i for i, d in zip(closed, farthest, strict=True) if d <= self.cfg.bell_radius)
            reason = Verdict.GRANTED if granted else Verdict.TOO_FAR
        for i in granted:
            self.states[i] = DoorState.OPENING
            self.open_at[i] = t + self.cfg.open_time
        entry = DoorRequest(t, pose, reason, granted)
        self.log.append(entry)
        self.update(t)
        return entry

    def update(self, t: float) -> None:
        """Open every door whose opening time has come: it stops blocking."""
        for i, state in enumerate(self.states):
            if state is DoorState.OPENING and t >= self.open_at[i]:
                self.states[i] = DoorState.OPEN
                self.rects.set_enabled(self.first_rect + i, False)
