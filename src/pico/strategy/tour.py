"""The goals' costs with the way on to the others: a cheap tour estimate, so the far branch waits.

``strategy.tremaux.tour_weight``. The nearest goal may lie one way from PICO while every other lies
the other way: taken first, the whole way back to the others is driven again. Each goal's cost here
gains ``tour_weight`` times the nearest-neighbour tour from it over the other goals (the graph's
ways between them, Trémaux's closed dead ends never a way through), so of two goals about as near
the one the rest lies beyond comes later, and a branch PICO is in is finished before it crosses
to another (what Pledge's wall does by itself). The tour overestimates what is driven (the exit
ends the run before every goal is seen), so a weight under 1 blends it with the nearest order.

Pure functions of the graph, the marks and the goals.
"""

from __future__ import annotations

import math
from dataclasses import replace

from pico.strategy.graph import JunctionGraph
from pico.strategy.tremaux import Goal, Marks, reachable


def toured(graph: JunctionGraph, marks: Marks, found: list[Goal], weight: float) -> list[Goal]:
    """``found`` with each cost ``weight`` x its onward tour dearer, cheapest first (ties by node)."""
    if weight <= 0.0 or len(found) < 2:
        return found
    nodes = sorted({g.node for g in found})
    ways = {n: reachable(graph, marks, {n: 0.0}, math.inf) for n in nodes}
    out = [replace(g, cost=g.cost + weight * onward(ways, g.node, nodes)) for g in found]
    return sorted(out, key=lambda g: (g.cost, g.node))


def onward(ways: dict[int, dict[int, float]], start: int, nodes: list[int]) -> float:
    """The nearest-neighbour tour's length (m) from ``start`` over the other ``nodes`` it reaches:
    each step to the nearest node not toured yet, from the last one (ties by node)."""
    left, here, length = [n for n in nodes if n != start], start, 0.0
    while left:
        d, n = min((ways[here].get(m, math.inf), m) for m in left)
        if math.isinf(d):
            break  # none left is reachable from here (the graph may be in pieces)
        length += d
        left.remove(n)
        here = n
    return length
