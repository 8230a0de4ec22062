"""Maze-solving strategies: Pledge (the seed's choice) and random mouse behind one interface for the
task manager's junctions; ``tremaux`` explores on the map instead (``pico.tasks.explore``)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from pico.errors import UserError
from pico.strategy.base import Move, OpenSides, Spaces, Strategy, open_moves
from pico.strategy.pledge import Pledge, PledgeState
from pico.strategy.random_mouse import RandomMouse, RandomMouseState

# Each strategy by name, built from the run's one generator (only random mouse draws from it).
_MAKERS: dict[str, Callable[[np.random.Generator], Strategy[Any]]] = {
    "pledge": lambda rng: Pledge(),
    "random": RandomMouse,
}
MAP_STRATEGY = "tremaux"  # not a junction choice: the brain runs the explorer for it
STRATEGIES = (*_MAKERS, MAP_STRATEGY)


def check_strategy(name: str) -> str:
    """``name`` if a strategy has it; else the user's error, before anything runs."""
    if name not in STRATEGIES:
        raise UserError(f"unknown strategy {name!r} (known: {', '.join(STRATEGIES)})")
    return name


def make_strategy(name: str, rng: np.random.Generator) -> Strategy[Any]:
    """The junction strategy called ``name``; ``rng`` is the run's generator (used by random mouse)."""
    if check_strategy(name) not in _MAKERS:
        raise UserError(f"strategy {name!r} is no junction choice for the task manager")
    return _MAKERS[name](rng)


__all__ = [
    "MAP_STRATEGY",
    "STRATEGIES",
    "Move",
    "OpenSides",
    "Pledge",
    "PledgeState",
    "RandomMouse",
    "RandomMouseState",
    "Spaces",
    "Strategy",
    "check_strategy",
    "make_strategy",
    "open_moves",
]
