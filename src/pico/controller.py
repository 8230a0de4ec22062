"""The contract between the runtime and the robot's brain (perception + strategy + tasks).

The runtime calls these from its fixed-rate stages and owns all timing; a
controller never reads a clock or touches IO. ``perceive`` is meant to be a
pure function of the scan; ``decide`` may keep state (the task manager).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Generic, Protocol, TypeVar, runtime_checkable

from pico.intent import ActuationFeedback, Intent
from pico.runtime.channel import Sample
from pico.types import LaserScan, Odometry

P = TypeVar("P")
P_contra = TypeVar("P_contra", contravariant=True)


class Outcome(enum.Enum):
    """How a mission ended, from the controller's point of view."""

    DONE = "done"  # the exit was reached
    FAILED = "failed"  # the controller gave up
    # The controller knows the way out: end this attempt, start the next (strategy.restart).
    RESTART = "restart"


@dataclass(frozen=True, slots=True)
class Inputs(Generic[P]):
    """Everything ``decide`` may look at in one control tick."""

    now: float
    percept: Sample[P] | None
    odometry: Sample[Odometry] | None
    feedback: ActuationFeedback


class Controller(Protocol[P]):
    def perceive(self, scan: LaserScan) -> P | None:
        """Features of one scan (pure); None when the scan cannot be read (as if none had come)."""
        ...

    def decide(self, inputs: Inputs[P]) -> Intent:
        """The intent for this control tick."""
        ...

    def on_standstill(self, now: float) -> None:
        """The watchdog saw no motion for too long: move (safely) soon."""
        ...

    @property
    def outcome(self) -> Outcome | None:
        """Set once the mission is over."""
        ...


@runtime_checkable
class Localising(Protocol):
    """A controller that keeps a map -> odom correction (optional: without it odometry is the pose)."""

    def to_map(self, odom: Odometry) -> Odometry:
        """``odom`` in the map frame, by the newest correction."""
        ...


@runtime_checkable
class Mapping(Protocol[P_contra]):
    """A controller with a stateful step per scan after perception (optional): localisation.

    The runtime calls it once per percept, in the perception stage, with the
    newest odometry, so no scan is skipped by the slower control stage.
    """

    def localise(self, percept: P_contra, odometry: Odometry | None) -> None: ...


@runtime_checkable
class Replanning(Protocol):
    """A controller the progress watchdog can ask for another plan (optional: without it only logged)."""

    def on_no_progress(self, now: float) -> None:
        """PICO has been moving for a while without covering new ground: carry on differently."""
        ...
