"""Thin strips of unseen cells along walls: no way into the unknown (docs/strategy.md, "sliver39").

The grid takes a beam's hit in the wall's cell and clears the cells before it, so a cell between
a free one and a wall that the beams only grazed stays unseen: a strip one or two cells wide
along the teeth and the end wall of a bay seen at a slant. Counted as unseen, it made the bay an
end into the unknown, and PICO drove into every bay of a row of them (micromouse
Portugal-2024-Final). A way into the unknown that PICO could take is wider than PICO, so an
unseen cell beside a wall counts only inside an unseen square of ``side`` cells (a morphological
opening of the unseen cells, taken beside walls only).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pico.mapping.grid import BoolArray


def wall_strips(unseen: BoolArray, wall: BoolArray, side: int) -> BoolArray:
    """The cells of ``unseen`` within ``side - 1`` cells of a wall cell (either way, diagonals too)
    that lie in no unseen ``side`` x ``side`` square: the strips the beams grazed along walls.

    Only beside walls: between the rays fanned out far down a corridor the unseen cells are thin
    too, and taken out there they moved its frontier past its end's reach (the micromouse sample
    2.66 -> 4.43 x the oracle with every thin cell out)."""
    if side <= 1:
        return np.zeros_like(unseen)
    near = side - 1
    beside_wall = _window_sums(np.pad(wall, near, constant_values=False), 2 * near + 1) > 0
    out: BoolArray = unseen & beside_wall & ~thick(unseen, side)
    return out


def thick(mask: BoolArray, side: int) -> BoolArray:
    """The cells of ``mask`` inside a ``side`` x ``side`` square that lies wholly in ``mask``; past
    the grid's edge counts as in it (the unknown goes on). ``side`` 1 or less keeps every cell."""
    if side <= 1:
        return mask.copy()
    padded = np.pad(mask, side - 1, constant_values=True)
    whole = _window_sums(padded, side) == side * side  # by each square's first cell
    covered = _window_sums(whole, side) > 0  # a cell lies in some whole square: back on the grid
    out: BoolArray = mask & covered
    return out


def _window_sums(a: BoolArray, side: int) -> npt.NDArray[np.int32]:
    """The count of true cells in every ``side`` x ``side`` window of ``a``, by its first cell."""
    c = np.zeros((a.shape[0] + 1, a.shape[1] + 1), np.int32)
    c[1:, 1:] = a.cumsum(0, dtype=np.int32).cumsum(1, dtype=np.int32)
    sums: npt.NDArray[np.int32] = c[side:, side:] - c[:-side, side:] - c[side:, :-side] + c[:-side, :-side]
    return sums
