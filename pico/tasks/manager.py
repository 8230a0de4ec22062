"""The task manager: the seed's state machine, one decision per control tick.

Each state has a handler that looks at the newest view of the scan, the
odometry and the actuation layer's feedback, and returns the intent for
this tick plus at most one event; ``states.TRANSITIONS`` says where an event
leads. Along a leg PICO tracks the gaps on both sides, asks the strategy once
per junction (when the junction is ``commit_distance`` ahead, so that it can
still stop there) and, for a turn, drives to the turn point, stops and
rotates on the spot with RotateBy. The strategy's state (the Pledge counter)
changes only when a rotation is complete.

The handlers never read a clock: ``now`` comes with each tick.
"""

from __future__ import annotations

import collections
import enum
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Generic, TypeVar

import numpy as np

from pico.intent import HALT, ActuationFeedback, Drive, Intent, RingBell, RotateBy
from pico.skills.clearance import free_travel, freest_direction
from pico.skills.stall import Motion, StallParams, motion_verdict
from pico.skills.view import CorridorView
from pico.skills.wall_follow import LEFT, RIGHT
from pico.strategy.base import Move, Strategy
from pico.tasks.junctions import (
    SIDES,
    Gap,
    Junction,
    JunctionParams,
    Leg,
    SideLook,
    covers,
    front_stop,
    gap_for_turn,
    next_junction,
    pass_by,
    spaces_at,
    track,
    turn_point,
)
from pico.tasks.motion import DriveParams, capped, drive
from pico.tasks.states import TURN_EVENTS, TURN_MOVES, Event, State, next_state
from pico.types import Odometry, Twist, wrap_angle

log = logging.getLogger("pico.tasks")

S = TypeVar("S")


@dataclass(frozen=True, slots=True)
class Sight:
    """What the task manager gets from one scan: the corridor view and whether a door is rung-able."""

    view: CorridorView
    door_in_reach: bool  # perception sees a door and PICO stands in its area


@dataclass(frozen=True, slots=True)
class ManagerParams:
    drive: DriveParams
    junctions: JunctionParams
    stall: StallParams
    commit_distance: float
    align_tolerance: float
    rotate_radius: float  # m, half PICO's diagonal: the circle it sweeps turning on the spot
    rotate_margin: float
    turn_travel: float  # m driven along the new axis while rotating; 0: stop, rotate, go (the seed)
    rotate_gain: float  # 1/s of the rotation on the move, closed on odometry each control tick
    rotate_tolerance: float  # rad, rad/s: as the actuator's RotateBy
    rotate_min_rate: float
    back_off_speed: float
    back_off_time: float
    door_wait: float
    door_open_distance: float
    door_width_min: float
    door_width_max: float
    door_revisit_radius: float
    finish_open_fraction: float
    finish_hold: float
    finish_run_out: float
    finish_clear: float
    nudge_angle: float


@dataclass(frozen=True, slots=True)
class Plan:
    """A decision taken at a junction, kept until PICO has carried it out."""

    move: Move
    junction: Junction


@dataclass(frozen=True, slots=True)
class Tick:
    now: float
    sight: Sight
    odom: Odometry
    feedback: ActuationFeedback

    @property
    def view(self) -> CorridorView:
        return self.sight.view


class Phase(enum.Enum):
    """Where a turn or a door wait stands."""

    CLEARING = "clearing"  # backing off until PICO can turn on the spot
    ACTING = "acting"  # the RotateBy or RingBell is in progress
    WAITING = "waiting"  # the bell has rung; waiting for the door


@dataclass(slots=True)
class Action:
    """Progress of the timed action of a turn or door state."""

    phase: Phase
    since: float
    token: int = -1
    angle: float = 0.0  # rad to rotate
    heading: float = 0.0  # unwrapped odometry heading when the rotation began
    origin: tuple[float, float] = (0.0, 0.0)  # odometry position when it began


@dataclass(slots=True)
class RunOut:
    """The finish's run-out: the heading kept (odometry frame) and the distance covered."""

    heading: float
    travelled: float
    last: tuple[float, float]


Step = tuple[Intent, Event | None]

# Ways PICO may run out of the maze: within its laser's view (+-114 degrees), every 15 degrees.
_RUN_OUT_DIRECTIONS = np.radians(np.arange(-105.0, 106.0, 15.0))


class TaskManager(Generic[S]):
    def __init__(self, strategy: Strategy[S], p: ManagerParams) -> None:
        self.strategy = strategy
        self.memory: S = strategy.initial()
        self.p = p
        self.state = State.START
        self.outcome_done = False
        self.transitions: list[tuple[float, State, Event, State]] = []
        self.turns = 0
        self._leg: Leg | None = None
        self._gaps: tuple[Gap, ...] = ()
        self._plan: Plan | None = None
        self._action: Action | None = None
        self._token = 0
        self._rung_at: list[tuple[float, float]] = []
        self._door_opened = False
        self._open_since: float | None = None
        self._run_out: RunOut | None = None
        self._nudge: Action | None = None
        self._nudge_wanted = False
        self._nudge_sign = 1.0
        self._odoms: collections.deque[Odometry] = collections.deque(maxlen=16)
        self._history: collections.deque[tuple[float, float, float, float]] = collections.deque()
        self._unwrapped = 0.0
        self._handlers: dict[State, Callable[[Tick], Step]] = {
            State.START: self._start,
            State.STRAIGHT_PREF: self._straight,
            State.STRAIGHT: self._straight,
            State.TURN_LEFT: self._turn,
            State.TURN_RIGHT: self._turn,
            State.TURN_180: self._turn,
            State.DOOR: self._door,
            State.FINISH: self._finish,
        }

    # -- the tick --------------------------------------------------------

    def tick(
        self, now: float, sight: Sight | None, odom: Odometry | None, feedback: ActuationFeedback
    ) -> Intent:
        if odom is not None:
            self._remember(odom)
        if sight is None or odom is None:
            return HALT
        t = Tick(now, sight, odom, feedback)
        if self.state is not State.FINISH and self._exited(t):
            self._fire(t, Event.EXITED)
        nudge = self._nudging(t)
        if nudge is not None:
            return nudge
        intent, event = self._handlers[self.state](t)
        if event is not None:
            self._fire(t, event)
        return intent

    def request_nudge(self) -> None:
        """The watchdog saw PICO stand still too long: turn a little on the spot soon."""
        self._nudge_wanted = True

    def _fire(self, t: Tick, event: Event) -> None:
        before = self.state
        self.state = next_state(before, event)
        self.transitions.append((t.now, before, event, self.state))
        log.debug("%.2f s: %s --%s--> %s", t.now, before.value, event.value, self.state.value)
        self._action = None
        self._history.clear()
        if self.state is State.FINISH:
            self._run_out_from(t)

    # -- odometry bookkeeping -------------------------------------------

    def _remember(self, odom: Odometry) -> None:
        if self._odoms and odom.timestamp <= self._odoms[-1].timestamp:
            return
        if self._odoms:
            self._unwrapped += wrap_angle(odom.a - self._odoms[-1].a)
        self._odoms.append(odom)
        self._history.append((odom.timestamp, odom.x, odom.y, self._unwrapped))
        # Keep the newest sample that is at least a window old, so a verdict sees a whole window.
        while len(self._history) > 1 and odom.timestamp - self._history[1][0] >= self.p.stall.window:
            self._history.popleft()

    def _s_at(self, leg: Leg, stamp: float) -> float:
        """Progress along the leg at an earlier time (the scan's), interpolated on odometry."""
        odoms = self._odoms
        if not odoms or stamp >= odoms[-1].timestamp:
            o = odoms[-1]
            return leg.s(o.x, o.y)
        for older, newer in zip(reversed(list(odoms)[:-1]), reversed(odoms), strict=False):
            if older.timestamp <= stamp:
                k = (stamp - older.timestamp) / max(newer.timestamp - older.timestamp, 1e-9)
                return leg.s(older.x + k * (newer.x - older.x), older.y + k * (newer.y - older.y))
        o = odoms[0]
        return leg.s(o.x, o.y)

    def _new_leg(self, t: Tick, axis: float) -> None:
        self._leg = Leg(t.odom.x, t.odom.y, axis, t.now)
        self._gaps = ()
        self._plan = None

    def _go(self) -> Event:
        return Event.GO_FOLLOW if self.strategy.follows_wall(self.memory) else Event.GO_PREF

    def _next_token(self) -> int:
        self._token += 1
        return self._token

    # -- START: align to the walls --------------------------------------

    def _start(self, t: Tick) -> Step:
        e = t.view.heading_error
        if self._action is None:
            if abs(e) <= self.p.align_tolerance:
                self._new_leg(t, t.odom.a - e)
                return HALT, self._go()
            self._action = Action(Phase.ACTING, t.now, self._next_token(), -e)
        if t.feedback.completed_token == self._action.token:
            self._new_leg(t, t.odom.a - t.view.heading_error)
            return HALT, self._go()
        return RotateBy(self._action.angle, self._action.token), None

    # -- STRAIGHT_PREF / STRAIGHT: drive along the leg -------------------

    def _straight(self, t: Tick) -> Step:
        leg, view = self._leg, t.view
        assert leg is not None
        if view.stamp < leg.started:
            return HALT, None  # this scan was taken before the leg began (mid-turn)
        s_now = leg.s(t.odom.x, t.odom.y)
        s_scan = self._s_at(leg, view.stamp)
        for side in SIDES:
            self._gaps = track(
                self._gaps, side, view.openings(side), s_scan=s_scan, s_now=s_now, p=self.p.junctions
            )
        s_front = s_scan + view.front
        if self._plan is None:
            self._plan = self._decide(t, s_now, s_front, lambda side, at: view.lane_roomy(side, at - s_scan))
        to_go = None
        if self._plan is not None:
            target = self._target(self._plan, s_front)
            to_go = target - s_now
            if abs(to_go) <= self.p.drive.stop_tolerance:
                return HALT, self._arrive(t, self._plan)
        follow = self.state is State.STRAIGHT
        return Drive(drive(view, follow, to_go, self.p.drive)), None

    def _decide(self, t: Tick, s_now: float, s_front: float, look: SideLook) -> Plan | None:
        """Ask the strategy at the next junction once it is near enough; None: drive on."""
        jp = self.p.junctions
        motion = self._motion()
        if motion is not Motion.MOVING:
            log.info("%.2f s: %s: handing over to the strategy here", t.now, motion.value)
            self._history.clear()
            spaces = replace(spaces_at(s_now, self._gaps, s_front, look, jp), front=False)
            here = Junction(s_now, spaces, front_stop=False)
            return Plan(self.strategy.choose(here.spaces, self.memory), here)
        junction = next_junction(self._gaps, s_now, s_front, look, jp)
        if s_now < junction.at - self.p.commit_distance:
            return None
        move = self.strategy.choose(junction.spaces, self.memory)
        log.debug(
            "%.2f s: junction at s=%.2f (now %.2f, front %.2f) %s -> %s; gaps %s",
            t.now,
            junction.at,
            s_now,
            s_front,
            junction.spaces,
            move.value,
            self._gaps,
        )
        if move is Move.STRAIGHT:
            self._gaps = pass_by(self._gaps, junction.at, jp)
            return None
        return Plan(move, junction)

    def _target(self, plan: Plan, s_front: float) -> float:
        """Where PICO stops for the plan, from the newest measurements of the gap or the wall ahead."""
        jp = self.p.junctions
        side = {Move.LEFT: LEFT, Move.RIGHT: RIGHT}.get(plan.move)
        if side is not None:
            gap = gap_for_turn(self._gaps, side, plan.junction.at, jp)
            if gap is not None:
                return turn_point(gap, jp)
        if plan.junction.front_stop and plan.move is not Move.STRAIGHT:
            return front_stop(s_front, self._gaps, jp)
        return plan.junction.at

    def _arrive(self, t: Tick, plan: Plan) -> Event:
        if self._may_be_door(t, plan):
            return Event.DEAD_END
        return TURN_EVENTS[plan.move]

    def _may_be_door(self, t: Tick, plan: Plan) -> bool:
        """A dead end worth ringing at: the door could be its end wall, and PICO has not rung here.

        Whatever the strategy means to do next (in a wide dead end it may turn
        left twice rather than back), a closed end with no gap beside PICO is
        where the door can be, so the bell comes first.
        """
        j = plan.junction
        if self._door_opened or not j.front_stop:
            return False
        if any(covers(g, j.at, self.p.junctions) for g in self._gaps):
            return False  # a junction, not a dead end
        here = (t.odom.x, t.odom.y)
        if any(math.dist(here, place) <= self.p.door_revisit_radius for place in self._rung_at):
            return False
        width = t.view.left + t.view.right
        fits = self.p.door_width_min <= width <= self.p.door_width_max
        return t.sight.door_in_reach or fits

    def _motion(self) -> Motion:
        if len(self._history) < 3:
            return Motion.MOVING
        h = np.array(self._history)
        return motion_verdict(h[:, 0], h[:, 1], h[:, 2], h[:, 3], self.p.stall)

    # -- TURN_LEFT / TURN_RIGHT / TURN_180: rotate on the spot ------------

    def _turn(self, t: Tick) -> Step:
        move = TURN_MOVES[self.state]
        if self._action is None:
            self._action = Action(Phase.CLEARING, t.now)
        a = self._action
        if a.phase is Phase.CLEARING:
            away = self._back_off(t)
            if away is not None and t.now - a.since < self.p.back_off_time:
                return Drive(away), None
            angle = move.quarter_turns * 0.5 * math.pi - t.view.heading_error
            self._action = a = Action(Phase.ACTING, t.now, self._next_token(), angle)
            a.heading, a.origin = self._unwrapped, (t.odom.x, t.odom.y)
        if self.p.turn_travel > 0.0:
            on_the_move = self._rotate_on_the_move(t, a)
            if on_the_move is not None:
                return Drive(on_the_move), None
        elif t.feedback.completed_token != a.token:
            return RotateBy(a.angle, a.token), None
        self.memory = self.strategy.after(self.memory, move)
        self.turns += 1
        assert self._leg is not None
        # The new leg starts where the turn began, so that a gap right past the corner,
        # which PICO may pass while it rotates, still counts as ahead of the leg's start.
        x0, y0 = a.origin
        self._leg = Leg(x0, y0, self._leg.axis + move.quarter_turns * 0.5 * math.pi, t.now)
        self._gaps, self._plan = (), None
        return HALT, self._go()

    def _rotate_on_the_move(self, t: Tick, a: Action) -> Twist | None:
        """The seed's second way to take a corner: rotate while driving on along the new axis.

        The rotation is closed on odometry like RotateBy's; meanwhile PICO moves
        ``turn_travel`` along the axis it turns to (the direction of what is left to
        rotate, in its own frame), slowed by the swept outline. None once done.
        """
        p = self.p
        remaining = a.angle - (self._unwrapped - a.heading)
        if abs(remaining) <= p.rotate_tolerance:
            return None
        rate = math.copysign(
            min(p.drive.max_turn_rate, max(p.rotate_min_rate, p.rotate_gain * abs(remaining))), remaining
        )
        travelled = math.dist(a.origin, (t.odom.x, t.odom.y))
        speed = 0.0
        if travelled < p.turn_travel:
            speed = min(p.drive.max_speed, p.turn_travel * p.drive.max_turn_rate / max(abs(a.angle), 1e-9))
        vx, vy = capped(t.view, speed * math.cos(remaining), speed * math.sin(remaining), p.drive)
        return Twist(vx, vy, rate)

    def _back_off(self, t: Tick) -> Twist | None:
        """A slow move away from the nearest return while it is inside the circle a turn sweeps."""
        view = t.view
        if view.nearest_range >= self.p.rotate_radius + self.p.rotate_margin or view.x.size == 0:
            return None
        i = int(np.argmin(np.hypot(view.x, view.y)))
        d = math.hypot(float(view.x[i]), float(view.y[i]))
        ux, uy = -float(view.x[i]) / d, -float(view.y[i]) / d
        vx, vy = capped(view, ux * self.p.back_off_speed, uy * self.p.back_off_speed, self.p.drive)
        return Twist(vx, vy, 0.0)

    # -- DOOR: ring, wait, go on or turn back -----------------------------

    def _door(self, t: Tick) -> Step:
        if self._action is None:
            self._action = Action(Phase.ACTING, t.now, self._next_token())
            self._rung_at.append((t.odom.x, t.odom.y))
        a = self._action
        if a.phase is Phase.ACTING:
            if t.feedback.completed_token != a.token:
                return RingBell(a.token), None
            self._action = a = Action(Phase.WAITING, t.now, a.token)
            log.info("%.2f s: rang the bell; waiting up to %.1f s", t.now, self.p.door_wait)
        if t.view.stamp > a.since and t.view.front >= self.p.door_open_distance:
            log.info("%.2f s: the door is open", t.now)
            self._door_opened = True
            self._plan = None
            return HALT, self._go()
        if t.now - a.since >= self.p.door_wait:
            return HALT, self._door_stays_shut(t)
        return HALT, None

    def _door_stays_shut(self, t: Tick) -> Event:
        """The end wall is a wall: the strategy decides here again, the way ahead closed."""
        leg = self._leg
        assert leg is not None
        s_now = leg.s(t.odom.x, t.odom.y)
        s_scan = self._s_at(leg, t.view.stamp)
        look: SideLook = lambda side, at: t.view.lane_roomy(side, at - s_scan)  # noqa: E731
        spaces = replace(
            spaces_at(s_now, self._gaps, s_scan + t.view.front, look, self.p.junctions), front=False
        )
        move = self.strategy.choose(spaces, self.memory)
        return TURN_EVENTS.get(move, Event.TURN_BACK)

    # -- FINISH: run out clear of the maze, then stop ---------------------

    def _exited(self, t: Tick) -> bool:
        if t.view.open_fraction < self.p.finish_open_fraction:
            self._open_since = None
            return False
        if self._open_since is None:
            self._open_since = t.now
        return t.now - self._open_since >= self.p.finish_hold

    def _run_out_from(self, t: Tick) -> None:
        self._run_out = RunOut(t.odom.a + self._freest(t), 0.0, (t.odom.x, t.odom.y))

    def _freest(self, t: Tick) -> float:
        """The most open way within PICO's view (rad, robot frame)."""
        d = self.p.drive
        return freest_direction(
            t.view.x,
            t.view.y,
            _RUN_OUT_DIRECTIONS,
            half_length=d.half_length + d.safety_margin,
            half_width=d.half_width + d.safety_margin,
            enough=self.p.finish_clear,
        )

    def _finish(self, t: Tick) -> Step:
        """Run out away from the maze (a maze's outline may reach well past its exit), then stop.

        PICO keeps one heading on odometry while the way ahead stays clear for
        ``finish_clear`` and takes the most open way again when it does not.
        """
        r = self._run_out
        assert r is not None
        here = (t.odom.x, t.odom.y)
        r.travelled += math.dist(r.last, here)
        r.last = here
        if self.outcome_done or r.travelled >= self.p.finish_run_out:
            self.outcome_done = True
            return HALT, None
        d = self.p.drive
        grown = {"half_length": d.half_length + d.safety_margin, "half_width": d.half_width + d.safety_margin}
        way = r.heading - t.odom.a
        if free_travel(t.view.x, t.view.y, math.cos(way), math.sin(way), **grown) < self.p.finish_clear:
            way = self._freest(t)
            r.heading = t.odom.a + way
        vx, vy = capped(t.view, d.max_speed * math.cos(way), d.max_speed * math.sin(way), d)
        if math.hypot(vx, vy) < d.approach_speed:
            self.outcome_done = True  # boxed in: nothing more to gain, stop where it is clear
            return HALT, None
        return Drive(Twist(vx, vy, 0.0)), None

    # -- the watchdog's nudge ---------------------------------------------

    def _nudging(self, t: Tick) -> Intent | None:
        """A small rotation on the spot, between the states' own actions (never during a rotation)."""
        rotating = (
            self._action is not None and self._action.phase is Phase.ACTING and self.state is not State.DOOR
        )
        if self._nudge is None and self._nudge_wanted and not rotating and self.state is not State.FINISH:
            self._nudge_wanted = False
            self._nudge_sign = -self._nudge_sign
            self._nudge = Action(
                Phase.ACTING, t.now, self._next_token(), self._nudge_sign * self.p.nudge_angle
            )
            log.info("%.2f s: standing still too long: turning %.2f rad", t.now, self._nudge.angle)
        if self._nudge is None:
            return None
        if t.feedback.completed_token == self._nudge.token:
            self._nudge = None
            return None
        return RotateBy(self._nudge.angle, self._nudge.token)
