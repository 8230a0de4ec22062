"""Maze-solving strategies behind one interface: Pledge (the seed's choice) and random mouse."""

from __future__ import annotations

from typing import Any

import numpy as np

from pico.errors import UserError
from pico.strategy.base import Move, OpenSides, Spaces, Strategy, open_moves
from pico.strategy.pledge import Pledge, PledgeState
from pico.strategy.random_mouse import RandomMouse, RandomMouseState

STRATEGIES = ("pledge", "random")


def make_strategy(name: str, rng: np.random.Generator) -> Strategy[Any]:
    """The strategy called ``name``; ``rng`` is the run's generator (used by random mouse)."""
    if name == "pledge":
        return Pledge()
    if name == "random":
        return RandomMouse(rng)
    raise UserError(f"unknown strategy {name!r} (known: {', '.join(STRATEGIES)})")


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
    "make_strategy",
    "open_moves",
]
