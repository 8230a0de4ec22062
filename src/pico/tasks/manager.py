"""The task manager: the seed's state machine, one decision per control tick.

Each state has a handler that looks at the newest view of the scan, the
odometry and the actuation layer's feedback, and returns the intent for this
tick plus at most one event; ``states.TRANSITIONS`` says where an event leads.
Along a leg PICO tracks the gaps on both sides and asks the strategy once per
junction, when it is ``commit_distance`` ahead (room to brake, and a sharp
view of the gap). For a turn it brakes to the turn point and rotates, on the
spot with RotateBy (the seed) or while driving on into the new corridor. The
strategy's state (the Pledge counter) changes only once a rotation is
complete. At a closed end that may be the door it rings first.

The handlers never read a clock: ``now`` comes with each tick.
"""

from __future__ import annotations

import enum
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Generic, TypeVar

from pico.intent import HALT, ActuationFeedback, Drive, Intent, RingBell, RotateBy
from pico.mapping.anchor import AxisSighting
from pico.mapping.localiser import ScanPoints
from pico.skills.stall import Motion, StallParams, motion_verdict
from pico.skills.view import CorridorView
from pico.skills.wall_follow import LEFT, RIGHT
from pico.strategy.base import Move, Strategy
from pico.tasks.clearing import ClearParams, Outline, clearing_move, clearing_push
from pico.tasks.finish import ExitWatch, FinishParams, RunOut, is_out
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
from pico.tasks.motion import DriveParams, drive
from pico.tasks.odometry import OdometryTrack
from pico.tasks.states import TURN_EVENTS, TURN_MOVES, Event, State, next_state
from pico.tasks.turning import TurnParams, on_the_move
from pico.types import FloatArray, Odometry, wrap_angle

log = logging.getLogger("pico.tasks")

S = TypeVar("S")

QUARTER = 0.5 * math.pi
# rad: the walls' axis PICO aligns to is the leg's or a quarter turn off it (odometry's drift along a
# leg is degrees), so half of a quarter turn tells the two apart; not a tunable.
LEG_AXIS_TOLERANCE = 0.5 * QUARTER


@dataclass(frozen=True, slots=True)
class Scene:
    """The part of a sight that only the tasks read."""

    view: CorridorView
    door_in_reach: bool  # perception sees a door and PICO stands in its area
    doors: FloatArray  # (N, 2) m: the end walls' midpoints of the doors perception recognised, robot frame
    # (K, 4): runs of beams without a return: middle angle, half width (rad), opening, its distance (m)
    voids: FloatArray


class Sight:
    """What the task manager gets from one scan: the corridor view and whether a door is rung-able;
    the maze's axes and the returns, for localisation.

    The perception stage makes a sight for every scan (30 Hz) and localisation reads its axes
    and returns at once; the control stage reads the newest sight at 20 Hz, so a third of the
    sights reach no tick. Their corridor views, door checks and void runs were made for nobody:
    now the brain hands the sight a recipe (``scene``), run on the first reading, once, on the
    same immutable scan and percept (the same values, made later or not at all).
    """

    __slots__ = ("_axes", "_points", "_recipe", "_scene")

    def __init__(self, axes: AxisSighting, points: ScanPoints, scene: Callable[[], Scene]) -> None:
        self._axes = axes
        self._points = points
        self._recipe: Callable[[], Scene] | None = scene
        self._scene: Scene | None = None

    @property
    def axes(self) -> AxisSighting:
        return self._axes

    @property
    def points(self) -> ScanPoints:
        return self._points

    @property
    def scene(self) -> Scene:
        if self._scene is None:
            assert self._recipe is not None
            self._scene, self._recipe = self._recipe(), None  # the scan and percept go with the recipe
        return self._scene

    @property
    def view(self) -> CorridorView:
        return self.scene.view

    @property
    def door_in_reach(self) -> bool:
        return self.scene.door_in_reach

    @property
    def doors(self) -> FloatArray:
        return self.scene.doors

    @property
    def voids(self) -> FloatArray:
        return self.scene.voids


@dataclass(frozen=True, slots=True)
class DoorParams:
    wait: float  # s after ringing before the end counts as a wall
    open_distance: float  # m of free front lane that means the door has opened
    open_hold: float  # s the front must stay that free, on every scan, before the door counts open
    width_min: float  # m: a closed end this wide (beside PICO) could be the door
    width_max: float
    revisit_radius: float  # m: no second ring this close to where PICO rang
    margin: float  # m PICO's outline is moved off the walls before it rings and stands there


@dataclass(frozen=True, slots=True)
class ManagerParams:
    drive: DriveParams
    junctions: JunctionParams
    stall: StallParams
    turn: TurnParams
    door: DoorParams
    clear: ClearParams
    finish: FinishParams
    commit_distance: float  # m before a junction the strategy decides
    max_reverse: float  # m PICO backs up at most to a stop point it has passed
    align_tolerance: float  # rad: at the start, rotate to the walls if further off
    nudge_angle: float  # rad turned when the watchdog calls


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
    """Where a state's timed action stands."""

    CLEARING = "clearing"  # moving off the walls until PICO can turn on the spot or stand at the door
    ACTING = "acting"  # the rotation or the ring is in progress
    WAITING = "waiting"  # the bell has rung; waiting for the door


@dataclass(slots=True)
class Action:
    """Progress of a rotation or a ring."""

    phase: Phase
    since: float
    token: int = -1
    angle: float = 0.0  # rad to rotate
    heading: float = 0.0  # unwrapped odometry heading when the rotation began
    origin: tuple[float, float] = (0.0, 0.0)  # odometry position when it began
    on_the_spot: bool = True  # a rotation with RotateBy, not while driving on
    shut_seen: bool = False  # a ring's wait: a scan since the bell showed the end closed
    open_since: float = math.inf  # a ring's wait: the stamp of the first scan of this run of open ones


Step = tuple[Intent, Event | None]


class TaskManager(Generic[S]):
    def __init__(self, strategy: Strategy[S], p: ManagerParams) -> None:
        self.strategy = strategy
        self.memory: S = strategy.initial()
        self.p = p
        self.state = State.START
        self.outcome_done = False
        self.transitions: list[tuple[float, State, Event, State]] = []
        self.turns = 0
        self._odometry = OdometryTrack(p.stall.window)
        self._leg: Leg | None = None
        self._gaps: tuple[Gap, ...] = ()
        self._plan: Plan | None = None
        self._action: Action | None = None
        self._token = 0
        self._rung_at: list[tuple[float, float]] = []
        self._door_opened = False
        self._exit = ExitWatch(p.finish)
        self._run_out: RunOut | None = None
        self._nudge: Action | None = None
        self._nudge_wanted = False
        self._nudge_sign = 1.0
        self._spot_turns_until = -math.inf
        self._align_on_move = False  # align_on_the_move: START begins its leg without rotating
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
            self._odometry.add(odom)
        if sight is None or odom is None:
            return HALT
        t = Tick(now, sight, odom, feedback)
        if self.state is not State.FINISH and self._exit.update(now, sight.view):
            self._fire(t, Event.EXITED)
        nudge = self._nudging(t)
        if nudge is not None:
            return nudge
        intent, event = self._handlers[self.state](t)
        if event is not None:
            self._fire(t, event)
        return intent

    @property
    def plan(self) -> Plan | None:
        """The junction decision being carried out, if any."""
        return self._plan

    @property
    def gaps(self) -> tuple[Gap, ...]:
        """The gaps tracked along the current leg."""
        return self._gaps

    @property
    def leg(self) -> Leg | None:
        return self._leg

    @property
    def door_opened(self) -> bool:
        """Whether a door opened after PICO rang (then no other end is rung)."""
        return self._door_opened

    def request_nudge(self) -> None:
        """The watchdog saw PICO stand still too long: turn a little on the spot soon."""
        self._nudge_wanted = True

    @property
    def acting(self) -> bool:
        """Whether an action of the state (a rotation, a clearing, a ring) is under way."""
        return self._action is not None

    def align_on_the_move(self) -> None:
        """At START, begin the leg along the walls' axis at once rather than rotate onto it on the
        spot: the leg's drive turns PICO, in twists a caller may slow (a spell's guard)."""
        self._align_on_move = True

    def request_replan(self, until: float) -> None:
        """The watchdog saw PICO move without progress: decide afresh, and turn on the spot until ``until``.

        Turning while driving carries PICO ``turn_travel`` into the new corridor
        before it looks again; in a pocket shorter than that it ends up in the
        mouth, off centre, its front lane grazing the side walls, and takes the
        way out for a dead end. On the spot it turns where it could see.
        """
        self._spot_turns_until = until
        self._plan = None
        log.info("no progress: deciding afresh, turning on the spot until %.1f s", until)

    def _fire(self, t: Tick, event: Event) -> None:
        before = self.state
        self.state = next_state(before, event)
        self.transitions.append((t.now, before, event, self.state))
        log.debug("%.2f s: %s --%s--> %s", t.now, before.value, event.value, self.state.value)
        self._action = None
        self._odometry.restart_window()
        if self.state is State.FINISH:
            self._run_out = RunOut.begin(t.view, t.odom, self.p.finish, self.p.drive)

    def _go(self) -> Event:
        return Event.GO_FOLLOW if self.strategy.follows_wall(self.memory) else Event.GO_PREF

    def _next_token(self) -> int:
        self._token += 1
        return self._token

    def _begin_leg(self, x: float, y: float, axis: float, now: float) -> None:
        self._leg = Leg(x, y, axis, now)
        self._gaps, self._plan = (), None

    def _progress(self, t: Tick) -> tuple[Leg, float, float, SideLook]:
        """The leg, s now and at the scan's time, and what the scan shows beside a point s."""
        leg = self._leg
        assert leg is not None
        s_scan = leg.s(*self._odometry.position_at(t.view.stamp))
        view = t.view
        return leg, leg.s(t.odom.x, t.odom.y), s_scan, lambda side, at: view.lane_roomy(side, at - s_scan)

    # -- START: align to the walls --------------------------------------

    def _start(self, t: Tick) -> Step:
        e = t.view.heading_error
        if self._action is None:
            if abs(e) <= self.p.align_tolerance or self._align_on_move:
                self._align_on_move = False
                self._begin_leg(t.odom.x, t.odom.y, t.odom.a - e, t.now)
                return HALT, self._go()
            self._action = Action(Phase.ACTING, t.now, self._next_token(), -e)
        if t.feedback.completed_token == self._action.token:
            self._begin_leg(t.odom.x, t.odom.y, t.odom.a - e, t.now)
            return HALT, self._go()
        return RotateBy(self._action.angle, self._action.token), None

    # -- STRAIGHT_PREF / STRAIGHT: drive along the leg -------------------

    def _straight(self, t: Tick) -> Step:
        self._keep_leg_on_axis(t)
        leg, s_now, s_scan, look = self._progress(t)
        view = t.view
        if view.stamp < leg.started:
            return HALT, None  # this scan was taken before the leg began (mid-turn)
        for side in SIDES:
            self._gaps = track(
                self._gaps, side, view.openings(side), s_scan=s_scan, s_now=s_now, p=self.p.junctions
            )
        s_front = s_scan + view.front
        stuck = motion_verdict(*self._odometry.window(), self.p.stall) is not Motion.MOVING
        if stuck:
            log.info("%.2f s: stalled or oscillating at s=%.2f", t.now, s_now)
            self._odometry.restart_window()
            if self._plan is not None:
                return HALT, self._arrive(t, self._plan)  # it gets no nearer: carry the plan out here
        if self._plan is None:
            self._plan = (
                self._stalled(s_now, s_front, look) if stuck else self._decide(t, s_now, s_front, look)
            )
        to_go = None
        if self._plan is not None:
            to_go = self._target(self._plan, s_front) - s_now
            # A point passed by more than max_reverse counts as reached: PICO
            # cannot see behind itself, so it does not back up far to get there.
            if abs(to_go) <= self.p.drive.stop_tolerance or to_go < -self.p.max_reverse:
                return HALT, self._arrive(t, self._plan)
        return Drive(drive(view, self.state is State.STRAIGHT, to_go, self.p.drive)), None

    def _keep_leg_on_axis(self, t: Tick) -> None:
        """Begin the leg afresh here when PICO has come to drive along the other axis of the walls.

        The drive keeps PICO parallel to the nearest axis of the scan's walls, but the leg's axis was
        fixed when it began. Begun at a slant (a spell's START, which aligns on the move), a heading
        error near 45 degrees can flip sign on the next scan, and the drive then turns PICO onto the
        axis square to the leg's: its distance along the leg stands still while it drives, so no stop
        point ever nears and it drove at a wall ahead at 0.5 m/s (micromouse uk1990f, 0.061 m:
        docs/strategy.md, "axis35"). The gaps and the plan were measured along the old axis, so they
        go with it.
        """
        leg = self._leg
        assert leg is not None
        axis = t.odom.a - t.view.heading_error
        if abs(wrap_angle(axis - leg.axis)) <= LEG_AXIS_TOLERANCE:
            return
        log.info(
            "%.2f s: driving along the other axis (%.2f rad, the leg's %.2f): a new leg here",
            t.now,
            axis,
            leg.axis,
        )
        # From the scan's stamp, so that this scan counts for the new leg.
        self._begin_leg(t.odom.x, t.odom.y, axis, min(t.now, t.view.stamp))

    def _stalled(self, s_now: float, s_front: float, look: SideLook) -> Plan:
        """A potential-field trap (or wheels going nowhere): here is a junction, the way ahead closed."""
        spaces = replace(spaces_at(s_now, self._gaps, s_front, look, self.p.junctions), front=False)
        here = Junction(s_now, spaces, front_stop=False)
        return Plan(self.strategy.choose(here.spaces, self.memory), here)

    def _decide(self, t: Tick, s_now: float, s_front: float, look: SideLook) -> Plan | None:
        """Ask the strategy at the next junction once it is near enough; None: drive on."""
        jp = self.p.junctions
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
        if plan.junction.front_stop:
            return front_stop(s_front, self._gaps, jp)
        return plan.junction.at

    def _arrive(self, t: Tick, plan: Plan) -> Event:
        if self._may_be_door(t, plan):
            return Event.DEAD_END
        return TURN_EVENTS.get(plan.move, Event.TURN_BACK)

    def _may_be_door(self, t: Tick, plan: Plan) -> bool:
        """A dead end worth ringing at: the door could be its end wall, and PICO has not rung here.

        Whatever the strategy means to do next (in a wide dead end it may turn
        left twice rather than back), a closed end with no gap beside PICO is
        where the door can be, so the bell comes first.
        """
        j, d = plan.junction, self.p.door
        if self._door_opened or not j.front_stop:
            return False
        if any(covers(g, j.at, self.p.junctions) for g in self._gaps):
            return False  # a junction, not a dead end
        here = (t.odom.x, t.odom.y)
        if any(math.dist(here, place) <= d.revisit_radius for place in self._rung_at):
            return False
        fits = d.width_min <= t.view.left + t.view.right <= d.width_max
        return t.sight.door_in_reach or fits

    # -- TURN_LEFT / TURN_RIGHT / TURN_180 -----------------------------------

    def _turn(self, t: Tick) -> Step:
        move, p = TURN_MOVES[self.state], self.p.turn
        if self._action is None:
            self._action = Action(Phase.CLEARING, t.now)
        a = self._action
        sweep = Outline(0.0, 0.0, p.sweep_radius)
        if a.phase is Phase.CLEARING:
            away = clearing_move(t.view, sweep, p.margin, self.p.clear, self.p.drive)
            if away is not None and t.now - a.since < self.p.clear.time:
                return Drive(away), None
            angle = move.quarter_turns * QUARTER - t.view.heading_error
            spot = p.travel == 0.0 or t.now < self._spot_turns_until
            self._action = a = Action(
                Phase.ACTING,
                t.now,
                self._next_token(),
                angle,
                self._odometry.heading,
                (t.odom.x, t.odom.y),
                on_the_spot=spot,
            )
        if not a.on_the_spot:
            remaining = a.angle - (self._odometry.heading - a.heading)
            travelled = math.dist(a.origin, (t.odom.x, t.odom.y))
            push = clearing_push(t.view, sweep, p.margin, self.p.clear) or (0.0, 0.0)
            twist = on_the_move(
                t.view,
                angle=a.angle,
                remaining=remaining,
                travelled=travelled,
                p=p,
                d=self.p.drive,
                off_walls=push,
            )
            if twist is not None:
                return Drive(twist), None
        elif t.feedback.completed_token != a.token:
            return RotateBy(a.angle, a.token), None
        self.memory = self.strategy.after(self.memory, move)
        self.turns += 1
        assert self._leg is not None
        # The new leg starts where the turn began, so that a gap right past the corner,
        # which PICO may pass while it rotates, still counts as ahead of the leg's start.
        self._begin_leg(*a.origin, self._leg.axis + move.quarter_turns * QUARTER, t.now)
        return HALT, self._go()

    # -- DOOR: ring, wait, go on or decide again ---------------------------

    def _door(self, t: Tick) -> Step:
        d, dp = self.p.door, self.p.drive
        if self._action is None:
            self._action = Action(Phase.CLEARING, t.now)
        a = self._action
        if a.phase is Phase.CLEARING:
            # PICO stands here for the whole wait, and may turn on the spot next.
            footprint = Outline(dp.half_length, dp.half_width, 0.0)
            away = clearing_move(t.view, footprint, d.margin, self.p.clear, dp)
            if away is not None and t.now - a.since < self.p.clear.time:
                return Drive(away), None
            self._action = a = Action(Phase.ACTING, t.now, self._next_token())
            self._rung_at.append((t.odom.x, t.odom.y))
        if a.phase is Phase.ACTING:
            if t.feedback.completed_token != a.token:
                return RingBell(a.token), None
            self._action = a = Action(Phase.WAITING, t.now, a.token)
            log.info("%.2f s: rang the bell; waiting up to %.1f s", t.now, d.wait)
        if t.view.stamp > a.since:
            if t.view.front < d.open_distance:
                a.shut_seen, a.open_since = True, math.inf
            elif a.shut_seen and t.view.stamp - min(a.open_since, t.view.stamp) < d.open_hold:
                a.open_since = min(a.open_since, t.view.stamp)  # open: if it stays so
            elif a.shut_seen:
                log.info("%.2f s: the door is open", t.now)
                self._door_opened = True
                self._plan = None
                return HALT, self._go()
            else:
                # Open on the first scan since the bell: no door opens that fast (the rules: after
                # the request), so the scan that closed this end misread it. On the harsh profile
                # three wild readings in the front lane made an open corridor a dead end, and taken
                # for the door opened it stopped every later ring (harsh27: 7 of 9 Pledge timeouts).
                log.info("%.2f s: the end is open at once: no dead end here, driving on", t.now)
                self._rung_at.pop()
                self._plan = None
                return HALT, self._go()
        if t.now - a.since >= d.wait and a.open_since == math.inf:  # an open front holding: see it out
            return HALT, self._door_stays_shut(t)
        return HALT, None

    def _door_stays_shut(self, t: Tick) -> Event:
        """The end wall is a wall: the strategy decides here again, the way ahead closed."""
        _, s_now, s_scan, look = self._progress(t)
        spaces = spaces_at(s_now, self._gaps, s_scan + t.view.front, look, self.p.junctions)
        move = self.strategy.choose(replace(spaces, front=False), self.memory)
        return TURN_EVENTS.get(move, Event.TURN_BACK)

    # -- FINISH: run out clear of the maze, make sure, then stop ------------

    def _finish(self, t: Tick) -> Step:
        assert self._run_out is not None
        if self.outcome_done:
            return HALT, None
        twist = self._run_out.step(t.view, t.odom, self.p.finish, self.p.drive)
        if twist is not None:
            return Drive(twist), None
        if is_out(t.view, self.p.finish):
            self.outcome_done = True
            return HALT, None
        # Open for metres around, yet walls on nearly every beam: a room inside
        # the maze bigger than open_range. Explore on; the watch trusts only an
        # empty view from now on.
        log.info("%.2f s: walls all around after the run-out: a big room, not the outside", t.now)
        self._exit.strict = True
        return HALT, Event.NOT_OUT

    # -- the watchdog's nudge ---------------------------------------------

    def _nudging(self, t: Tick) -> Intent | None:
        """A small rotation on the spot, between the states' own actions (never during a rotation)."""
        rotating = (
            self._action is not None and self._action.phase is Phase.ACTING and self.state is not State.DOOR
        )
        if self._nudge is None and self._nudge_wanted and not rotating and self.state is not State.FINISH:
            self._nudge_wanted = False
            self._nudge_sign = -self._nudge_sign
            angle = self._nudge_sign * self.p.nudge_angle
            self._nudge = Action(Phase.ACTING, t.now, self._next_token(), angle)
            log.info("%.2f s: standing still too long: turning %.2f rad", t.now, angle)
        if self._nudge is None:
            return None
        if t.feedback.completed_token == self._nudge.token:
            self._nudge = None
            return None
        return RotateBy(self._nudge.angle, self._nudge.token)
