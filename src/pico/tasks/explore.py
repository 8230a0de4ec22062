"""The map-based task: explore by Trémaux's marks and the frontier heuristic, follow planned paths.

What ``--strategy tremaux`` runs in place of the 2017 task manager, one
decision per control tick, in the map frame:

- every ``rebuild_period`` (and whenever it has no path) it builds the
  junction graph from the localiser's grid, marks the door candidates near
  the doors perception saw, reads Trémaux's marks off the map
  (``strategy.passes``), takes the cheapest goal (``strategy.tremaux.goals``)
  and plans to it with clearance (``strategy.planner``);
- between rebuilds it follows the plan with the holonomic follower
  (``skills.follow``), safe against the live scan and the map's walls
  behind the laser's view (``behind``);
- a frontier reached counts as seen through: the laser shows on from there,
  and the next rebuild takes the frontier the map has moved to; but for one
  from which the scan shows the outside near (``exit_frontier_reach``): past
  an exit the laser maps nothing, so PICO drives on out through it (once);
- through a door it opened, it drives on ``door_push`` before it chooses again
  (the paths: ``tasks.door_push``);
- at a door candidate it faces the end wall, makes room, rings and waits
  for the door as the task manager does; once the door opens no other
  candidate is rung. With ``strategy.tremaux.ring = "passing"`` it rings on
  the way in, as soon as all of it is in reach of the end wall, and drives
  on at once, unless the way on would take the end wall out of view before
  the door could open: then, with ``watch_standing``, it stands facing the
  wall until the door would be open; the live scan watches the end wall
  (``tasks.pass_watch``) and a door seen open is driven back to and through; PICO goes back to
  look at a candidate its watch saw neither open nor shut before any other
  goal with ``look_overdue``, and with no goal left
  at those not yet seen open or shut; the other dead ends whose end wall
  lay within ``beside_reach`` of PICO as it rang (``tasks.door_beside``;
  off by default: a door-less maze's looks back at them cost an exit) are
  watched the same way (``beside_look``: also looked into at once when the
  way there is short; off);
- after a ring whose door would be open, the outside seen near on every scan
  for a moment tells the door open even though no watch saw it (it opened
  before the map held it shut: ``tasks.outside_seen``): found, and PICO
  drives out towards it;
- the finish is the task manager's (the exit watch, the run-out, the check
  for a big room);
- while the localiser says it is lost, Pledge drives (the 2017 task manager,
  fresh each time), and the map is trusted again ``lost_hold`` after the
  estimate is good.

A goal that cannot be planned to, on whose way the progress watchdog saw
no progress, or towards which PICO made no headway for ``stall_time``, is
left aside for ``blocked_time``; with no goal at all Pledge drives for
``blocked_time``. State, no IO, no clock: ``now`` comes with each tick.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable
from functools import partial
from typing import Any

from pico.intent import HALT, ActuationFeedback, Drive, Intent, RingBell
from pico.mapping.grid import OccupancyGrid
from pico.skills.follow import facing_away, follow, guarded, turn_checked
from pico.strategy.beyond import door_axis, outward, ring_wall
from pico.strategy.graph import JunctionGraph, NodeKind
from pico.strategy.passes import PassMarks
from pico.strategy.tremaux import Goal
from pico.strategy.way_out import Sighting
from pico.tasks.door_beside import BesideRings
from pico.tasks.door_notes import note_doors
from pico.tasks.door_push import (
    DOOR_CHORDS,
    back_and_through,
    path_length,
    push_time,
    straight_on,
    towards_outside,
)
from pico.tasks.door_ring import (
    PassRing,
    Ring,
    RingEvent,
    in_ring_reach,
    pass_ring_step,
    ring_step,
)
from pico.tasks.explore_mode import Mode
from pico.tasks.explore_params import ExploreParams
from pico.tasks.finish import ExitWatch, RunOut, is_out
from pico.tasks.goal_choice import GoalChoice
from pico.tasks.headway import HeadwayWatch
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.nudge import Nudge
from pico.tasks.outside_goal import OutsideGoal
from pico.tasks.outside_seen import OutsideWatch, in_mapped_room, inside_walls, nearest_outside
from pico.tasks.pass_watch import PassWatch, watch_holds
from pico.tasks.pledge_spell import Around, PledgeSpells
from pico.tasks.walls_behind import scan_and_walls_behind, scan_and_walls_behind_each
from pico.tasks.way_watch import DOOR_AHEAD, WayWatch
from pico.types import FloatArray, Odometry, Twist
from pico.way_notes import WayNotes

log = logging.getLogger("pico.tasks.explore")

# s from the first rebuild that a graph without a node means the map of the first scans is still
# coming: every world seen gives a node within 0.5 s. After it, or once a graph had a node, an empty
# graph is no goal (a skeleton of one loop: micromouse ``empty`` halted 1185 s waiting for the map).
_FIRST_MAP = 2.0
# share of full speed PICO averages over the door's wait after a ring, turning about out of a dead end
# first: clean gen:17 drove 2.05 m in the 4.75 s after one (0.86 of 0.5 m/s), lost the end wall round
# the corner there, and the door opened out of view at 5 s
_WATCH_SPEED = 0.8


class Explorer:
    """The tremaux controller's task: explore on the map, fall back on Pledge when lost."""

    def __init__(
        self,
        p: ExploreParams,
        grid: Callable[[], OccupancyGrid],
        lost: Callable[[], bool],
        fallback: Callable[[], TaskManager[Any]],
        watch: WayWatch | None = None,
    ) -> None:
        self.p = p
        self.watch = watch  # strategy.restart = "when_known" and a later attempt to restart into
        self.restart_wanted = False
        self._linger_until = -math.inf  # when_known: PICO stands in the door just opened until then
        self._grid = grid
        self._lost = lost
        self._spells = PledgeSpells(fallback, p.sweep)
        self.outside_goal = OutsideGoal(p.way_out, p.planner)  # the outside seen, driven out to
        self.mode = Mode.FOLLOW
        self.outcome_done = False
        self.passes = PassMarks(p.resolution, p.explore.mark_radius)
        self.doors: list[tuple[float, float]] = []  # door end walls perception recognised (map frame)
        self.rung_at: list[tuple[float, float]] = []
        self.door_found = False
        self.rebuilds = 0
        self.graph: JunctionGraph | None = None
        self.goal: Goal | None = None
        self.goal_at: tuple[float, float] | None = None
        self.path: FloatArray | None = None
        self._next_build = -math.inf
        self.choice = GoalChoice(p)  # the goals left aside, the frontiers seen through
        self._push_until = -math.inf
        self._push: FloatArray | None = None
        self._ring: Ring | None = None
        self._passing = p.tremaux.ring == "passing"
        self._goal_wall: tuple[float, float] | None = None  # a ring goal's end wall (ring on the pass)
        self._pass: PassRing | None = None  # the ring on the pass being made
        # Rung on the pass, not yet seen open or shut: the live scan watches each; with no other goal
        # left PICO goes back to look (``tasks.pass_watch``).
        self.rung_on_pass = PassWatch(p)
        # Rung on the pass this tick: the rebuild that chooses the way on decides whether PICO stands
        # to watch it (``watch_standing``).
        self._just_rung: PassRing | None = None
        # The door seen open on the pass and gone through: when, and the other rings forgotten then.
        self._seen_door: tuple[float, list[PassRing]] | None = None
        self._beside = BesideRings(
            p.explore.beside_reach, p.door.revisit_radius
        )  # and what they may have opened
        # The outside seen near after a ring: the door opened unseen (``tasks.outside_seen``).
        self._outside = OutsideWatch(p.way_out, p.explore.outside_reach, p.explore.outside_hold)
        self._door_open_from: float | None = None  # the first ring's request plus the door's wait
        self._after_door = False  # pushing through a door opened on the pass: then out (_beyond_door)
        self._token = 0
        self._exit = ExitWatch(p.finish)
        self._run_out: RunOut | None = None
        self._trust_after = -math.inf
        self._no_goal_at = -math.inf  # when a rebuild last found no goal and Pledge took over
        self._first_build = math.inf  # when the first rebuild was made
        self._had_nodes = False  # some rebuild's graph had a node: an empty one since is no goal
        self._look_on_until = -math.inf  # standing at a reached frontier, choosing again after this
        self._looked_on = False  # the last rebuild without a goal already stood for a second look
        self._was_lost = False
        self._nudge = Nudge(p.nudge_angle)
        self._headway = HeadwayWatch(p.explore)

    # -- the task manager's interface, as the brain drives it -------------------------------------------

    def tick(
        self, now: float, sight: Sight | None, odom: Odometry | None, feedback: ActuationFeedback
    ) -> Intent:
        if sight is None or odom is None:
            return HALT
        self.passes.visit(odom.x, odom.y)
        note_doors(self.doors, sight.doors, odom)
        if self.watch is not None and self._way_known(now, sight, odom):
            return HALT
        if now < self._linger_until:
            return HALT  # looking through the door just opened: the localiser clears it, maps behind
        if self.mode is Mode.FINISH:
            return self._finish(now, sight, odom)
        if self._lost():
            if not self._was_lost:
                log.warning("%.2f s: the localiser is lost: Pledge drives until the estimate is good", now)
                self._was_lost = True
            self._trust_after = now + self.p.explore.lost_hold
            return self._pledge(now, sight, odom, feedback)
        if self._was_lost:
            log.info(
                "%.2f s: the estimate is good again; the map is trusted from %.1f s", now, self._trust_after
            )
            self._was_lost = False
        if now < self._trust_after or not self._spells.may_stop():
            return self._pledge(now, sight, odom, feedback)
        if self._spells.driving:  # its spell ran out between two of its ticks
            self._spells.end()
            self.mode, self.path, self._next_build = Mode.FOLLOW, None, -math.inf
        if self.p.explore.outside_goal:
            self.outside_goal.see(self._grid(), sight.voids, odom)
        in_room = partial(in_mapped_room, self._grid(), sight.voids, odom, self.p.way_out)
        if self._exit.update(now, sight.view, in_room):
            log.info("%.2f s: out of the maze: running out", now)
            self.mode = Mode.FINISH
            self._run_out = RunOut.begin(sight.view, odom, self.p.finish, self.p.drive)
            return self._finish(now, sight, odom)
        nudge = self._nudging(feedback)
        if nudge is not None:
            return nudge
        if self.mode is Mode.RING and self._ring is not None:
            return self._ringing(now, sight, odom, feedback)
        if self.mode is Mode.PASS and self._pass is not None:
            pass_intent = self._ring_on_pass(now, odom, feedback)
            if pass_intent is not None:
                return pass_intent
        if self.rung_on_pass.unconfirmed and self._door_opened(now, sight, odom):
            return HALT
        if self._door_open_from is not None and self._outside_seen(now, sight, odom):
            return HALT
        if self.mode is Mode.LOOK and self.rung_on_pass.look is not None:
            return self._looking(now, sight, odom)
        if self.wants_rebuild(now):
            self._rebuild(now, odom, sight.voids)
        if self.mode is Mode.PLEDGE:
            return self._pledge(now, sight, odom, feedback)
        self._check_stall(now, odom)
        return self._drive(now, sight, odom)

    def wants_rebuild(self, now: float) -> bool:
        """Whether to choose the goal and plan afresh now: every ``rebuild_period``, or without a path;
        never during a push. A push runs to its end: the frontier it starts from counts as seen through
        at once, so a rebuild meanwhile took another goal on the next tick and no push lasted 0.1 s."""
        if self.mode is Mode.PUSH and self._push is not None:
            return False
        if now < self._look_on_until:  # standing at the frontier it reached, for the map to catch up
            return False
        return now >= self._next_build or self.path is None

    def request_nudge(self) -> None:
        self._nudge.request()

    def request_replan(self, until: float) -> None:
        """No progress on the way to the goal: leave it aside and choose again at the next tick."""
        self._spells.request_replan(until)
        if self.goal_at is not None:
            log.info("no progress towards (%.2f, %.2f): left aside", *self.goal_at)
            self._block(self.goal_at, until)
        self._next_build = -math.inf

    def _way_known(self, now: float, sight: Sight, odom: Odometry) -> bool:
        """when_known: the attempt ends with a restart once the grid holds a way to the outside seen
        (``tasks.way_watch``); nothing is seen while lost, when the map frame is in doubt, nor while
        PICO stands in a door just opened, mapping what lies behind it (the way is judged after)."""
        assert self.watch is not None
        if not self.restart_wanted and not self._lost() and now >= self._linger_until:
            grid = self._grid()
            self.watch.see(grid, sight.voids, odom)
            way = self.watch.known(grid)
            if way is not None:
                log.info(
                    "%.2f s: a way out is known (%.1f m, %d doors): calling a restart",
                    now,
                    way.length,
                    len(way.doors),
                )
                self.restart_wanted = True
        return self.restart_wanted

    @property
    def way_notes(self) -> WayNotes | None:
        """What the next attempt needs besides the grid: the doors seen open, the outside seen."""
        return None if self.watch is None else self.watch.notes()

    # -- goals and plans ----------------------------------------------------------------------------------

    def _rebuild(self, now: float, odom: Odometry, voids: FloatArray) -> None:
        self._next_build = now + self.p.explore.rebuild_period
        self._opened_maybe(now)
        fresh, self._just_rung = self._just_rung, None
        beside = self.rung_on_pass.beside_due() if self.p.explore.beside_look > 0.0 else []
        if beside and self._look_back(now, odom, beside, longest=self.p.explore.beside_look):
            return  # the door a ring may have opened beside its candidate, out of view: 75-170 s on
        overdue = self.rung_on_pass.overdue(now) if self.p.explore.look_overdue else []
        if overdue and self._look_back(now, odom, overdue):
            return  # before any other goal: exploring on, the door opened behind PICO for 60-75 s
        c = self.choice.choose(
            now,
            self._grid(),
            odom,
            doors=self.doors,
            passes=self.passes,
            rung_at=self.rung_at,
            door_found=self.door_found,
            current=self.goal_at,
            outside=self._outside_near(voids, odom),
        )
        self.graph, self.rebuilds = c.graph, self.rebuilds + 1
        self._first_build = min(self._first_build, now)
        if c.graph.nodes:
            self._had_nodes = True
        elif not self._had_nodes and now - self._first_build < _FIRST_MAP:
            # The first scans not yet in the map: try again at the next tick, not after a spell of
            # Pledge (the start of every run went to Pledge for blocked_time).
            self._next_build = now
            self.path = None
            return
        if c.out is not None:
            self._out_from_frontier(now, odom, c.out)
            return
        if c.goal is not None:
            self._looked_on = False
            self.goal, self.goal_at, self.path = c.goal, c.at, c.path
            self.mode, self._push, self.rung_on_pass.look = Mode.FOLLOW, None, None
            self._goal_wall = self._wall_of(c.graph, c.goal.node) if c.goal.ring and self._passing else None
            if fresh is not None and c.path is not None:
                self._stand_to_watch(now, odom, fresh, c.path)
            return
        self._doubt_door(now, c.graph)
        if self._look_on(now, c.reached_frontier) or self._look_back(now, odom) or self._ring_again(now):
            return
        if self.p.explore.outside_goal and self._out_by_known_way(now, odom):
            return  # the map holds no goal, but the laser saw the outside: before Pledge's spells
        self._no_goal(now, c.why)

    def _doubt_door(self, now: float, graph: JunctionGraph) -> None:
        """With ``doubt_seen_door``: a door seen open on the pass and gone through at least a spell of
        Pledge ago, and now no goal and no frontier at all, opened no new ground: it was no door (clean
        gen:48: a dead end whose end wall the map lost once seen closer read open 0.1 s after its ring,
        while the door a ring had opened 9 s before stayed out of view; 300 s of Pledge's spells). The
        door counts not found again and the rings forgotten then are watched and looked back at."""
        s = self._seen_door
        if s is None or not self.door_found or now - s[0] < self.p.explore.blocked_time:
            return
        if any(n.kind is NodeKind.FRONTIER for n in graph.nodes):
            return
        log.info(
            "%.2f s: the door seen open at %.1f s opened no new ground: looking for the door again", now, s[0]
        )
        self.door_found, self._seen_door = False, None
        for r in s[1]:
            self.rung_on_pass.rung(r, beside=r.beside)

    def _out_by_known_way(self, now: float, odom: Odometry) -> bool:
        """Out through the outside seen (``outside_goal``), along the way planned to it, if the map
        holds one: then on as through a door (``_beyond_door``); the exit watch ends the run."""
        way = self.outside_goal.way(self._grid(), odom)
        if way is None:
            return False
        log.info("%.2f s: the outside seen, %.1f m off by a known way: out", now, way.length)
        self._after_door = True
        # Corners and turning first slow PICO below full speed: half as long again as the way at it.
        self._start_push(way.waypoints, now, 1.5 * way.length)
        return True

    def _outside_near(self, voids: FloatArray, odom: Odometry) -> Sighting | None:
        """The live scan's (``voids``: ``way_out.void_runs``) nearest sighting of the outside within ``exit_frontier_reach`` (0: off)."""
        reach = self.p.explore.exit_frontier_reach
        if reach <= 0.0:
            return None
        return nearest_outside(self._grid(), voids, odom, self.p.way_out, reach)

    def _out_from_frontier(self, now: float, odom: Odometry, s: Sighting) -> None:
        """At a frontier from which the outside was seen: straight out towards it, then as through a
        door (``_beyond_door``: on towards the widest run without a return); the exit watch ends it."""
        self._looked_on = False
        self._push_out(now, odom, s, "at a frontier")

    def _look_on(self, now: float, reached_frontier: bool) -> bool:
        """The rebuild found no goal just as it counted a frontier PICO stands at seen through: what
        the laser sees on from there (a dead end beside it, a corridor on) reaches the map within a
        grid update or two, so PICO stands ``look_on_time`` and chooses again, once (until a goal is
        found), before handing Pledge a spell of ``blocked_time`` (degraded legacy maze: a spell at
        43 s, the dead end there a goal a scan on)."""
        wait = self.p.explore.look_on_time
        if not reached_frontier or self._looked_on or wait <= 0.0 or self.mode is Mode.PLEDGE:
            return False
        log.debug("%.2f s: at the frontier it drove to: looking on for %.1f s", now, wait)
        self._looked_on = True
        self._look_on_until = now + wait
        self.path, self._push = None, None
        return True

    def _ring_again(self, now: float) -> bool:
        """No goal left and the door not found, after rings on the pass: a ring on the pass measures
        its reach to the end wall its ray out of the dead end meets, which is not always the door,
        and a request made farther than 1.3 m from the door opens nothing (gen:40, gen:2: the door's
        candidate seen shut, then 120-260 s of Pledge's spells). Once a run, the rings are forgotten
        and every candidate is rung again standing at it, with the wait; but only after a spell of
        Pledge found nothing either: the way out is often near by then (the default world: Pledge's
        first spell out in 3.5 s, the round of rings instead 100 s)."""
        e = self.p.explore
        after_a_spell = now - self._no_goal_at <= 2.0 * e.blocked_time  # spells run 20-23 s apart
        if not e.ring_again or self.door_found or not self._passing or not self.rung_at or not after_a_spell:
            return False
        log.info(
            "%.2f s: no goal left and no door found: ringing every candidate again, waiting at each", now
        )
        self._passing = False
        self.rung_at.clear()
        self._next_build = now
        return True

    def _no_goal(self, now: float, why: str) -> None:
        self._no_goal_at = now
        if self.mode is not Mode.PLEDGE:
            # Long enough for Pledge to get somewhere new (a spell of seconds restarted it every rebuild).
            log.info("%.2f s: %s: Pledge drives for %.0f s", now, why, self.p.explore.blocked_time)
            self._trust_after = now + self.p.explore.blocked_time
        self.mode, self.path, self.goal, self.goal_at, self._push = Mode.PLEDGE, None, None, None, None

    def _block(self, at: tuple[float, float], until: float) -> None:
        self.choice.leave_aside(at, until)
        self.path, self.goal, self.goal_at = None, None, None

    # -- driving ---------------------------------------------------------------------------------------------

    def _check_stall(self, now: float, odom: Odometry) -> None:
        """Following or pushing, no headway for ``stall_time`` leaves the goal aside and plans afresh
        (``tasks.headway``)."""
        if not self._headway.stalled(now, odom):
            return
        if self.goal_at is not None:
            self._block(self.goal_at, now + self.p.explore.blocked_time)
        self._push, self._next_build = None, -math.inf

    def _drive(self, now: float, sight: Sight, odom: Odometry) -> Intent:
        path = self._push if self.mode is Mode.PUSH else self.path
        if path is None:
            return HALT
        if self.mode is Mode.FOLLOW and self._goal_wall is not None and self._in_reach(odom, self._goal_wall):
            return self._start_pass(now, odom)
        (x, y), turning = self._follower_returns(sight, odom)
        twist = follow(
            path,
            (odom.x, odom.y, odom.a),
            x,
            y,
            push=sight.view.repulsion,
            p=self.p.follow,
            face=self._face(now, odom),
            turn_points=turning,
            mapped=self.mode is Mode.FOLLOW,
        )
        if (
            self.mode is Mode.PUSH
            and twist is not None
            and _blocked(twist)
            and not facing_away(path, (odom.x, odom.y, odom.a), self.p.follow)
        ):
            # The unseen was a wall after all: seen as far as it goes. Not while PICO must still turn
            # to face the push, its turn held by a wall near its outline: degraded gen:30 (boundary
            # "open") took a push back to a door 3.7 m off, held mid-turn, for the door passed, and
            # drove on into the maze from the near side of it.
            twist = None
        if twist is not None and (self.mode is not Mode.PUSH or now < self._push_until):
            return Drive(twist)
        if self.mode is Mode.PUSH:
            self._push = None
            self._next_build = -math.inf
            if self._after_door:
                self._beyond_door(now, sight, odom)
            return HALT
        return self._arrived(now, sight, odom)

    def _arrived(self, now: float, sight: Sight, odom: Odometry) -> Intent:
        g, graph = self.goal, self.graph
        self.path = None
        self._next_build = -math.inf
        if self.rung_on_pass.look is not None and g is None:
            self._begin_look(now)
            return HALT
        if g is None or graph is None or g.node >= len(graph.nodes):
            return HALT
        if graph.nodes[g.node].kind is NodeKind.FRONTIER:
            # Seen as far as it goes from here: the laser shows on. A push of a metre on into the
            # unseen, straight and off the map, was measured slower (gen:1-10: 7.48 x oracle against
            # 6.43) and came to 0.074 m of a wall.
            node = graph.nodes[g.node]
            self.choice.reached((node.x, node.y), self._outside_near(sight.voids, odom))
            return HALT
        if g.ring and not self.door_found and self._passing:
            self._goal_wall = self._goal_wall or self._wall_of(graph, g.node)
            return self._start_pass(now, odom)
        if g.ring and not self.door_found:
            ux, uy = outward(graph, g.node)
            self._ring = Ring(math.atan2(uy, ux), now)
            self.mode = Mode.RING
            log.info("%.2f s: at a door candidate (%.2f, %.2f): ringing", now, odom.x, odom.y)
        return HALT

    def _ringing(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        r = self._ring
        assert r is not None

        def rings_here(r: Ring) -> int:
            self._token += 1
            self.rung_at.append((odom.x, odom.y))
            self._rang(now)
            if self.watch is not None:
                self.watch.rang(self._grid(), (odom.x, odom.y), r.facing, sight.view.front)
            return self._token

        intent, event = ring_step(r, now, sight.view, odom, feedback, p=self.p, rings_here=rings_here)
        if event is RingEvent.OPENED:
            self.door_found = True
            self._ring = None
            through_from = now
            if self.watch is not None:
                # The map shows what lies behind the door only once the localiser has cleared it:
                # stand and look through it a moment (the way out may be known from here), then on.
                self.watch.opened()
                self._linger_until = through_from = now + self.watch.cfg.linger
            self._through(through_from, odom, r.facing)
        elif event is RingEvent.GAVE_UP:
            self._ring, self.mode, self._next_build = None, Mode.FOLLOW, -math.inf
        return intent

    # -- the ring on the pass (ring = "passing") -------------------------------------------------------

    def _wall_of(self, graph: JunctionGraph, node: int) -> tuple[float, float]:
        return ring_wall(self._grid(), graph, node)

    def _in_reach(self, odom: Odometry, wall: tuple[float, float]) -> bool:
        dp = self.p.drive
        return in_ring_reach(odom, wall, self.p.explore.ring_reach, dp.half_length, dp.half_width)

    def _start_pass(self, now: float, odom: Odometry) -> Intent:
        """In reach of the candidate's end wall: stand and ring, then on (``_ring_on_pass``)."""
        assert self._goal_wall is not None and self.goal_at is not None
        wall, node = self._goal_wall, self.goal_at
        self._token += 1
        facing = math.atan2(wall[1] - node[1], wall[0] - node[0])
        self._pass = PassRing(node, wall, facing, self._token, now)
        self.mode, self.path, self._goal_wall = Mode.PASS, None, None
        log.info(
            "%.2f s: in reach of a door candidate's end wall (%.2f, %.2f): ringing on the pass", now, *wall
        )
        return RingBell(self._token)

    def _ring_on_pass(self, now: float, odom: Odometry, feedback: ActuationFeedback) -> Intent | None:
        """The request until the base has made it; then the candidate counts rung, the laser watches
        its end wall, and the goal is chosen afresh at once (None: drive on this tick)."""
        r = self._pass
        assert r is not None
        intent = pass_ring_step(r, now, feedback)
        if intent is not None:
            return intent
        self.rung_at.append(r.node)
        self._rang(r.since)
        self.rung_on_pass.rung(r)
        self._just_rung = r if self.p.explore.watch_standing else None
        self._beside.rang(r.since, odom, self.p.drive.half_length, self.p.drive.half_width)
        self._opened_maybe(now)
        self._pass, self.mode, self.path, self.goal, self.goal_at = None, Mode.FOLLOW, None, None, None
        self._next_build = -math.inf
        return None

    def _opened_maybe(self, now: float) -> None:
        """The dead ends on the graph a ring made may have opened (``tasks.door_beside``): watched."""
        if self.graph is None or self.door_found:
            return
        for r in self._beside.opened_maybe(self.graph, self._grid(), self.rung_at):
            log.info(
                "%.2f s: the ring at %.1f s may have opened the dead end at (%.2f, %.2f) too",
                now,
                r.since,
                *r.node,
            )
            self.rung_on_pass.rung(r, beside=True)

    def _rang(self, asked: float) -> None:
        if self._door_open_from is None:
            self._door_open_from = asked + self.p.door.wait

    def _outside_seen(self, now: float, sight: Sight, odom: Odometry) -> bool:
        """The outside seen near since a ring's door would be open (``tasks.outside_seen``): the door
        is open though no watch saw it (gen:10, 40, 49: PICO stood past it, in the exit's cell the graph
        showed a dead end). It counts found, and PICO drives out towards the outside seen."""
        if self.door_found or self.mode in (Mode.PUSH, Mode.FINISH):
            return False
        s = self._outside.see(now, self._grid(), sight.voids, odom, self._door_open_from)
        if s is None:
            return False
        self.door_found = True
        self.rung_on_pass.forget()
        self._push_out(now, odom, s, "after a ring: the door is open;")
        return True

    def _push_out(self, now: float, odom: Odometry, s: Sighting, why: str) -> None:
        """Straight out towards the outside seen (``s``), then on as through a door (``_beyond_door``)."""
        out = math.dist((s.x, s.y), (s.out_x, s.out_y))
        log.info("%.2f s: %s the outside seen %.2f m off: out", now, why, out - self.p.way_out.out_distance)
        path = straight_on(odom, math.atan2(s.out_y - s.y, s.out_x - s.x), out)
        self._after_door = True
        self._start_push(path, now, path_length(path))

    def _face(self, now: float, odom: Odometry) -> float | None:
        """For ``door_watch`` after a ring on the pass: the heading that keeps the laser on its end wall
        while PICO drives on (the door opens 5 s after the request)."""
        return None if self.door_found else self.rung_on_pass.face(now, odom)

    def _door_opened(self, now: float, sight: Sight, odom: Odometry) -> bool:
        """Whether the live scan sees through a candidate rung on the pass: then the door is found, and
        the way goes back to it and through."""
        r = self.rung_on_pass.seen_open(now, sight, odom)
        if r is None:
            return False
        self._go_through(now, odom, r)
        return True

    def _go_through(self, now: float, odom: Odometry, r: PassRing) -> None:
        """The door rung on the pass is open: back to it (planned), and ``door_push`` on through it."""
        log.info("%.2f s: the door rung %.1f s ago is open: back to it and through", now, now - r.since)
        self.door_found = True
        if self.p.explore.doubt_seen_door:
            self._seen_door = (now, [u for u in self.rung_on_pass.unconfirmed if u is not r])
        self.rung_on_pass.forget()
        start = now
        if self.watch is not None:
            self.watch.rang(self._grid(), r.node, r.facing, DOOR_AHEAD)
            self.watch.opened()
            self._linger_until = start = now + self.watch.cfg.linger
        way = self.choice.way_to(self._grid(), odom, r.node)
        axis = door_axis(self._grid(), r.wall, r.facing, DOOR_CHORDS)
        path = back_and_through(way, odom, r, self.p.explore.door_push, axis)
        self._after_door = True
        self._start_push(path, start, path_length(path))

    def _beyond_door(self, now: float, sight: Sight, odom: Odometry) -> None:
        """Through a door opened on the pass: towards the widest run of beams without a return (the
        outside seen), else Pledge for ``blocked_time``. Behind the door the map stays empty until the
        localiser has cleared it (docs/mapping.md): gen:1 reached a frontier there, saw nothing more
        and drove back into the maze for 70 s; Pledge, at the far wall of the cell, turned back."""
        self._after_door = False
        out = towards_outside(sight.voids, odom)
        if out is not None:
            self._push, reach, mid = out
            log.info(
                "%.2f s: through the door: towards the outside seen %.0f deg off", now, math.degrees(mid)
            )
            self.mode = Mode.PUSH
            self._push_until = push_time(now, reach, self.p.follow.max_speed)
            return
        self._trust_after = now + self.p.explore.blocked_time
        log.info("%.2f s: through the door: Pledge drives for %.0f s", now, self.p.explore.blocked_time)

    def _look_back(
        self, now: float, odom: Odometry, among: list[PassRing] | None = None, longest: float = math.inf
    ) -> bool:
        """No goal left, or ``among`` the candidates whose watch ran out without a verdict (or the dead
        ends beside a ring, with a way at most ``longest``): drive back to the one that can be told
        soonest (facing its end wall) to see whether it opened. Each is rung once; this only looks."""
        before = self.rung_on_pass.look
        r = self.rung_on_pass.soonest(now, odom, among)
        if r is None:
            return False
        if math.dist(r.node, (odom.x, odom.y)) <= self.p.explore.arrive_radius:
            self._begin_look(now)
            return True
        way = self.choice.way_to(self._grid(), odom, r.node)
        if longest < math.inf and (way is None or path_length(way) > longest):  # out of view from here
            self.rung_on_pass.skip_beside()
            self.rung_on_pass.look = before
            return False
        if way is None:
            self._begin_look(now)  # look from here, then give it up
            return True
        if r is not before:  # the way is planned afresh at each rebuild; said once
            why = "no goal left" if among is None else "not seen open or shut"
            log.info("%.2f s: %s: back to look at the candidate rung at %.1f s", now, why, r.since)
        self.mode, self.path, self.goal, self.goal_at = Mode.FOLLOW, way, None, r.node
        if among is not None:
            self._goal_wall = None  # no ring on the way: the goal given up may have been a candidate
        return True

    def _begin_look(self, now: float) -> None:
        self.mode, self.path = Mode.LOOK, None
        self.rung_on_pass.begin_look(now)

    def _stand_to_watch(self, now: float, odom: Odometry, r: PassRing, path: FloatArray) -> None:
        """With ``watch_standing``, just after the ring on the pass at ``r``: when PICO, driving the way
        on (``path``) for the door's wait, would no longer see the end wall (``pass_watch.watch_holds``:
        round a corner, or off its front), stand facing it until the door would be open (a look, as
        the look back makes one). In a dead end the way on is back out: the
        watch gave no verdict, and the look back drove the leg again (micromouse uk2017f: 14.6 s from
        the ring to the verdict, then the leg once more). Where the watch holds, PICO drives on."""
        if self.door_found or r not in self.rung_on_pass.unconfirmed:
            return
        reach = _WATCH_SPEED * self.p.follow.max_speed * self.p.door.wait
        if watch_holds(path, self._grid(), r, (0.75 * reach, reach)):
            return
        log.info("%.2f s: the way on takes the candidate just rung out of view: standing to watch it", now)
        self.rung_on_pass.look = r
        self._begin_look(now)

    def _looking(self, now: float, sight: Sight, odom: Odometry) -> Intent:
        """Turn to the end wall and stand until the door would have opened, then choose the goal again.
        The turn is checked among the returns as the follower's is (a look stands within a metre of
        the dead end's walls)."""
        twist = self.rung_on_pass.looking(now, odom)
        if twist is None:
            self.mode, self.path, self._next_build = Mode.FOLLOW, None, -math.inf
            return HALT
        (x, y), turning = self._follower_returns(sight, odom)
        factor, ex, ey = turn_checked(*((x, y) if turning is None else turning), self.p.follow, twist.va)
        return Drive(Twist(ex, ey, twist.va * factor))

    def _through(self, now: float, odom: Odometry, heading: float) -> None:
        """On through the door just opened, ``door_push`` straight on. The map still holds the door's
        cells for a few scans, so a rebuild at once found no way on (gen:4 handed to Pledge, which
        drove away from the open door and timed out)."""
        d = self.p.explore.door_push
        self._start_push(straight_on(odom, heading, d), now, d)

    def _start_push(self, path: FloatArray, start: float, length: float) -> None:
        """Drive ``path`` (m, map frame) as a push: no goal and no plan, for as long as ``length`` m
        takes at full speed from ``start``."""
        self._push = path
        self.mode, self.path, self.goal, self.goal_at = Mode.PUSH, None, None, None
        self._push_until = push_time(start, length, self.p.follow.max_speed)

    def _follower_returns(
        self, sight: Sight, odom: Odometry
    ) -> tuple[tuple[FloatArray, FloatArray], tuple[FloatArray, FloatArray] | None]:
        """The returns the follower's translation keeps clear of, and those of its turning room
        when they differ (None: the same). With ``memory_ends`` "turning" a wall's end behind PICO
        counts where it may lie (as "unseen") for the turn alone: the dips under 0.1 m were all a
        turn while sliding sideways past one (japan11, degraded gen:25), and counted for the
        translation too they moved every route (clear30)."""
        e = self.p.explore
        if e.memory_ends != "turning":
            return self._returns(sight, odom), None
        view = sight.view
        moves, turns = scan_and_walls_behind_each(
            self._grid(),
            view.x,
            view.y,
            odom,
            e.memory_reach,
            each=("off", "unseen"),
            end_reach=e.memory_end_reach,
            body=self._body,
        )
        return moves, turns

    def _returns(self, sight: Sight, odom: Odometry) -> tuple[FloatArray, FloatArray]:
        """The returns the follower and the run-out's guard keep clear of: the live scan's, and the
        map's walls behind the laser's view within ``memory_reach``."""
        view = sight.view
        e = self.p.explore
        ends = "off" if e.memory_ends == "turning" else e.memory_ends
        return scan_and_walls_behind(
            self._grid(),
            view.x,
            view.y,
            odom,
            e.memory_reach,
            ends=ends,
            end_reach=e.memory_end_reach,
            body=self._body,
        )

    @property
    def _body(self) -> tuple[float, float]:
        """PICO's outline (half length, half width, m) less a grid cell: the map's walls inside it
        are stale (``walls_behind.behind``); the cell is the map's own rounding at a wall PICO passes."""
        f, cell = self.p.follow, self._grid().resolution
        return (max(f.half_length - cell, 0.0), max(f.half_width - cell, 0.0))

    def _finish(self, now: float, sight: Sight, odom: Odometry) -> Intent:
        assert self._run_out is not None
        if self.outcome_done:
            return HALT
        twist = self._run_out.step(sight.view, odom, self.p.finish, self.p.drive)
        if twist is not None:
            # The run-out keeps the task manager's 6 cm; past the exit's wall end at an angle that was
            # 0.084 m (gen:9). The follower's guard keeps its margin, the walls behind included.
            x, y = self._returns(sight, odom)
            vx, vy = guarded(x, y, twist.vx, twist.vy, self.p.follow)
            return Drive(Twist(vx, vy, twist.va))
        if is_out(sight.view, self.p.finish) and not inside_walls(self._grid(), odom):
            self.outcome_done = True
            return HALT
        # Out, PICO stands outside the maze's box and so outside the box of the walls it mapped: a room
        # wider than the laser reaches (micromouse ``empty``, 16 m) reads empty enough near its corners.
        if is_out(sight.view, self.p.finish):
            log.info(
                "%.2f s: nothing in reach after the run-out, but inside the walls mapped: a big room", now
            )
        else:
            log.info("%.2f s: walls all around after the run-out: a big room, not the outside", now)
        self._exit.strict = True
        self.mode, self.path, self._next_build = Mode.FOLLOW, None, -math.inf
        return HALT

    def _pledge(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        moves, turns = self._follower_returns(sight, odom)
        intent = self._spells.tick(now, sight, odom, feedback, Around(moves, turns or moves))
        f = self._spells.manager
        assert f is not None
        self.outcome_done = self.outcome_done or f.outcome_done
        if f.door_opened and not self.door_found and self.watch is not None:
            # Pledge's own ring opened the door: it stands where it rang, facing the door.
            self.watch.rang(self._grid(), (odom.x, odom.y), odom.a, DOOR_AHEAD)
            self.watch.opened()
        if f.door_opened and not self.door_found and not self._lost():
            # Pledge's own ring opened the door, PICO facing it: on through it at once, as after the
            # explorer's ring. Left to its spell, Pledge turned away at the next junction and the map
            # kept the door's cells shut: 140-200 s of spells followed (gen:26, gen:47).
            log.info("%.2f s: Pledge's ring opened the door: through it", now)
            self.door_found = True
            self._spells.end()
            self._trust_after = -math.inf
            self._through(now, odom, odom.a)
            # Then as through a door opened on the pass (``_beyond_door``): the map behind it is empty
            # until the localiser clears it, and the frontier there, reached at once, sent gen:43 back
            # into the maze (237 s -> out of time at 420 s).
            self._after_door = True
            return HALT
        self.door_found = self.door_found or f.door_opened
        if not self._lost() and now >= self._trust_after and self._spells.may_stop():
            self._spells.end()
            self.mode, self.path, self._next_build = Mode.FOLLOW, None, -math.inf
        return intent

    def _nudging(self, feedback: ActuationFeedback) -> Intent | None:
        return self._nudge.step(feedback, self._next_token)

    def _next_token(self) -> int:
        self._token += 1
        return self._token

    @property
    def pledging(self) -> bool:
        """Whether Pledge's task manager drives now."""
        return self._spells.driving


def _blocked(twist: Twist) -> bool:
    """The follower neither moves nor turns: the live scan closes the way."""
    return math.hypot(twist.vx, twist.vy) < 0.02 and abs(twist.va) < 0.05
