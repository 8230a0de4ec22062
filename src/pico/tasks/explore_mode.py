"""What the explorer (``tasks.explore``) is doing this tick: one mode at a time, switched on its events."""

from __future__ import annotations

import enum


class Mode(enum.Enum):
    FOLLOW = "follow"  # along the plan to the goal
    PUSH = "push"  # from a frontier towards the unseen
    RING = "ring"  # at a door candidate: face, make room, ring, wait
    PASS = "pass"  # ring on the pass at a door candidate: stand, ask, drive on (ring = "passing")
    LOOK = "look"  # no goal left: back at a candidate rung on the pass, looking whether it opened
    FINISH = "finish"  # out: the run-out
    PLEDGE = "pledge"  # lost, or no goal: the 2017 task manager drives
