"""Random mouse, the seed's third option: a random open way at every junction.

Among the open forward moves each is equally likely; back only at a dead
end. The generator is the run's one seeded generator, so a run replays.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from pico.strategy.base import Move, OpenSides, open_moves


@dataclass(frozen=True, slots=True)
class RandomMouseState:
    choices: int = 0  # junctions decided so far


class RandomMouse:
    name = "random"

    def __init__(self, rng: np.random.Generator) -> None:
        self._rng = rng

    def initial(self) -> RandomMouseState:
        return RandomMouseState()

    def choose(self, spaces: OpenSides, state: RandomMouseState) -> Move:
        moves = open_moves(spaces)
        if not moves:
            return Move.BACK
        return moves[int(self._rng.integers(len(moves)))]

    def after(self, state: RandomMouseState, move: Move) -> RandomMouseState:
        return RandomMouseState(state.choices + 1)

    def follows_wall(self, state: RandomMouseState) -> bool:
        return False
