"""Junctions along one straight leg: where the side openings are, and where PICO decides.

A *leg* is a straight stretch along one maze axis; progress along it, s, is
measured on odometry from where it began. The openings a scan shows (aligned
frame, relative to PICO) are tracked as *gaps* in s, so that PICO still
knows where a gap began once that corner is behind it and out of sight.

Each gap has a turn point: where PICO stands to turn into it. Turning right,
the side corridor's right-hand wall is the gap's near edge; turning left it
is the far edge; PICO stands half the gap's width from that wall, or
``turn_wall_distance`` if the gap is wider (so that after the turn PICO
keeps to the right-hand wall, as the wall follower wants). The front stop
is where PICO stands before the wall ahead: in the middle of the cross
corridor that ends there, or ``dead_end_distance`` before a dead end.

The next junction is the nearest of these points ahead; the spaces there are
whether a gap on either side fits PICO's lane at that point, and whether the
front lane goes on for at least ``front_open_distance``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, replace

from pico.skills.lanes import Opening
from pico.skills.wall_follow import LEFT, RIGHT
from pico.strategy.base import Spaces


@dataclass(frozen=True, slots=True)
class Leg:
    """A straight stretch: where it began (odometry frame) and the axis it runs along (rad)."""

    x0: float
    y0: float
    axis: float
    started: float  # loop time the leg began; older scans show the previous one

    def s(self, x: float, y: float) -> float:
        return (x - self.x0) * math.cos(self.axis) + (y - self.y0) * math.sin(self.axis)


@dataclass(frozen=True, slots=True)
class Gap:
    """An opening on one side, in s along the leg (m); ``far`` is inf until its end is seen."""

    side: int
    near: float
    far: float
    passed: bool = False  # the strategy chose straight on past it

    @property
    def width(self) -> float:
        return self.far - self.near


@dataclass(frozen=True, slots=True)
class JunctionParams:
    lane_width: float  # m; PICO's width plus its clearance both sides
    turn_wall_distance: float  # m from the right-hand wall PICO turns at, in a wide gap
    dead_end_distance: float  # m before a dead end's wall PICO stops
    front_open_distance: float  # m the front lane must go on beyond a junction to count as open
    tolerance: float  # m of slack when matching gaps, edges and points
    forget_behind: float  # m behind PICO past which a gap is forgotten


@dataclass(frozen=True, slots=True)
class Junction:
    at: float  # s where the spaces are judged and PICO would stop
    spaces: Spaces
    front_stop: bool  # the point is the stop before the wall ahead


def track(
    gaps: tuple[Gap, ...],
    side: int,
    seen: Sequence[Opening],
    *,
    s_scan: float,
    s_now: float,
    p: JunctionParams,
) -> tuple[Gap, ...]:
    """The gaps after merging one scan's openings on ``side``; gaps of the other side are kept.

    An opening that is mostly the same stretch as tracked gaps replaces
    them: its near edge is the newest measurement (it sharpens as PICO comes
    closer), its far edge the newest one seen. Two openings either side of a
    thin wall only touch (their edges meet within the noise), so they stay
    two gaps. An opening that begins behind the leg's start is the junction
    PICO has just turned out of (the seed drives on "clear of the corner"
    for the same reason), not a way to turn into. Gaps far behind PICO are
    forgotten.
    """
    own = [g for g in gaps if g.side == side]
    other = [g for g in gaps if g.side != side]
    for o in seen:
        near, far = s_scan + o.near, s_scan + o.far
        if near < p.tolerance:
            continue
        hits = [g for g in own if _same_stretch(g.near, g.far, near, far)]
        if hits:
            known_far = [g.far for g in hits if math.isfinite(g.far)]
            merged = Gap(
                side,
                near,
                far if math.isfinite(far) else max(known_far, default=math.inf),
                passed=any(g.passed for g in hits),
            )
            own = [g for g in own if g not in hits]
            own.append(merged)
        else:
            own.append(Gap(side, near, far))
    kept = [g for g in (*own, *other) if _end(g) >= s_now - p.forget_behind]
    return tuple(sorted(kept, key=lambda g: (g.near, g.side)))


_UNENDED = 2.0  # m an opening whose end is unseen is taken to span, for matching


def _same_stretch(a0: float, a1: float, b0: float, b1: float) -> bool:
    """True when two stretches overlap by at least half the shorter one."""
    a1, b1 = min(a1, a0 + _UNENDED), min(b1, b0 + _UNENDED)
    overlap = min(a1, b1) - max(a0, b0)
    return overlap > 0.0 and overlap >= 0.5 * min(a1 - a0, b1 - b0)


def _end(g: Gap) -> float:
    """Where a gap stops mattering: its far edge, or for one whose end was never seen its near edge."""
    return g.far if math.isfinite(g.far) else g.near


def turn_point(g: Gap, p: JunctionParams) -> float:
    """Where PICO stands to turn into ``g`` (its side decides which wall it measures from)."""
    d = min(0.5 * g.width, p.turn_wall_distance)
    if g.side == LEFT and math.isfinite(g.far):
        return g.far - d
    return g.near + d


def covers(g: Gap, at: float, p: JunctionParams) -> bool:
    """True when PICO's lane, turned into the gap at ``at``, fits between its edges."""
    half = 0.5 * p.lane_width
    return g.near + half - p.tolerance <= at <= g.far - half + p.tolerance


def front_stop(s_front: float, gaps: Iterable[Gap], p: JunctionParams) -> float:
    """Where PICO stops before the wall ahead at ``s_front``."""
    cross = [g for g in gaps if math.isfinite(g.far) and abs(g.far - s_front) <= 2.0 * p.tolerance]
    if not cross:
        return s_front - p.dead_end_distance
    return s_front - min(min(0.5 * g.width, p.turn_wall_distance) for g in cross)


SideLook = Callable[[int, float], bool | None]
"""Whether the scan shows the side lane open at an s (None: out of its view)."""


def spaces_at(at: float, gaps: Iterable[Gap], s_front: float, look: SideLook, p: JunctionParams) -> Spaces:
    """The spaces at ``at``: a side is open if a tracked gap fits PICO's lane there or the scan shows
    the lane open there (a side open since the leg began, an open area, makes no gap but is open)."""
    gaps = tuple(gaps)

    def side_open(side: int) -> bool:
        return any(g.side == side and covers(g, at, p) for g in gaps) or bool(look(side, at))

    return Spaces(left=side_open(LEFT), front=s_front - at >= p.front_open_distance, right=side_open(RIGHT))


def next_junction(
    gaps: tuple[Gap, ...], s_now: float, s_front: float, look: SideLook, p: JunctionParams
) -> Junction:
    """The nearest point ahead (or just passed) where the spaces may call for a turn."""
    stop = front_stop(s_front, gaps, p)
    points = [turn_point(g, p) for g in gaps if not g.passed]
    ahead = [t for t in points if s_now - p.tolerance <= t < stop]
    if not ahead:
        return Junction(stop, spaces_at(stop, gaps, s_front, look, p), front_stop=True)
    at = min(ahead)
    return Junction(at, spaces_at(at, gaps, s_front, look, p), front_stop=False)


def pass_by(gaps: tuple[Gap, ...], at: float, p: JunctionParams) -> tuple[Gap, ...]:
    """The gaps with every one PICO goes straight past at ``at`` marked as passed."""
    return tuple(
        replace(g, passed=True) if covers(g, at, p) or abs(turn_point(g, p) - at) <= p.tolerance else g
        for g in gaps
    )


def gap_for_turn(gaps: tuple[Gap, ...], side: int, at: float, p: JunctionParams) -> Gap | None:
    """The gap on ``side`` that a turn decided at ``at`` goes into (the one whose turn point is nearest)."""
    fitting = [g for g in gaps if g.side == side and covers(g, at, p)]
    if not fitting:
        return None
    return min(fitting, key=lambda g: abs(turn_point(g, p) - at))


SIDES = (RIGHT, LEFT)
