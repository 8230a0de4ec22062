"""Maze-solving strategies behind one interface: Pledge (the seed's choice) and random mouse."""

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
STRATEGIES = tuple(_MAKERS)


def check_strategy(name: str) -> str:
    """``name`` if a strategy has it; else the user's error, before anything runs."""
    if name not in STRATEGIES:
        raise UserError(f"unknown strategy {name!r} (known: {', '.join(STRATEGIES)})")
    return name


def make_strategy(name: str, rng: np.random.Generator) -> Strategy[Any]:
    """The strategy called ``name``; ``rng`` is the run's generator (used by random mouse)."""
    return _MAKERS[check_strategy(name)](rng)


__all__ = [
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
