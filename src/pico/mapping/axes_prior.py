"""The refinement's heading prior from the scan's own axes, held only where the maze's walls share them.

A micromouse maze's walls lie on an exact grid: one view's axes give the true heading to 0.05
degrees, while the map's heading, written at the matched headings, walks 1-2 degrees over a run
(docs/mapping.md, "The map's heading on micromouse mazes"). A generated maze's walls are jittered
per post: they are off the axes and off parallel by tenths of a degree, and a prior from the axes
there pulls the heading to axes the walls do not share (mmloc14 on gen:44: 5.3 degrees). What
tells the two apart is the walls themselves: their scatter about the axes, a wall, over a long
stretch of scans (the median of the last ``scatter_scans``: 0.09 degrees on japan11, 0.6 on
gen:44, whose least over 10 s was 0.17). The gate opens below ``exact_scatter`` and shuts above
``loose_scatter``; while it is shut the prior is the anchored heading at ``heading_sigma``, as
without this module, to the bit (docs/mapping.md, "mmloc14b").
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from pico.mapping.anchor import AxisSighting


@dataclass(frozen=True, slots=True)
class AxesPriorParams:
    heading_sigma: float  # rad: the anchored heading's spread, the prior whenever the gate is shut
    sigma_min: float  # rad: the least spread the scan's axes get as the prior
    spread_factor: float  # the axes' spread in units of the walls' scatter over root(this scan's walls)
    scatter_scans: int  # scans whose walls' scatter the gate takes the median of
    exact_scatter: float  # rad: the median a wall below which the gate opens (the walls share the axes)
    loose_scatter: float  # rad: the median above which it shuts again


class AxesPrior:
    """The walls' scatter about the axes over the last scans, and the heading prior it allows."""

    def __init__(self, p: AxesPriorParams) -> None:
        self.p = p
        self._scatters = np.zeros(p.scatter_scans)  # rad: the last scans' walls' scatter, a ring
        # The ring's values kept sorted as well (one out, one in per scan): the median is read off
        # its middle, the same value np.median gives, for a bisection instead of a partition.
        self._sorted = [0.0] * p.scatter_scans
        self.seen = 0  # scans with a scatter (two walls or more on the axes)
        self.scatter = math.inf  # rad: their median, once the ring is full
        self.exact = False  # whether the walls over the stretch share the maze's axes (an exact grid)

    def observe(self, axes: AxisSighting) -> None:
        """Take one scan's walls (a scan with fewer than two on the axes leaves the gate as it is)."""
        if not math.isfinite(axes.scatter):
            return
        slot = self.seen % self.p.scatter_scans
        del self._sorted[bisect.bisect_left(self._sorted, float(self._scatters[slot]))]
        bisect.insort(self._sorted, float(axes.scatter))
        self._scatters[slot] = axes.scatter
        self.seen += 1
        if self.seen < self.p.scatter_scans:
            return
        # The median, not the mean: a micromouse view's walls agree to their fit's noise, but one
        # view in ten catches a short or cut segment a degree off (japan11: RMS 0.2 degrees over
        # 5 s against a median of 0.09, a generated maze's least 0.18 against its 0.6).
        self.scatter = _median(self._sorted)
        if self.scatter < self.p.exact_scatter:
            self.exact = True
        elif self.scatter > self.p.loose_scatter:
            self.exact = False

    def prior(self, anchored: float, sighted: float | None, axes: AxisSighting) -> tuple[float, float]:
        """(heading, sigma) in rad for the refinement: the heading this scan's axes gave
        (``sighted``, None when the anchor did not use them) with a spread as small as the walls
        agree, where the walls share the axes; the anchored heading at ``heading_sigma`` elsewhere.
        """
        if not self.exact or sighted is None or axes.walls <= 0.0:
            return anchored, self.p.heading_sigma
        spread = self.p.spread_factor * self.scatter / math.sqrt(axes.walls)
        return sighted, min(self.p.heading_sigma, max(self.p.sigma_min, spread))


def _median(ordered: list[float]) -> float:
    """The median of sorted values, as ``np.median`` makes it: the middle one, or the two middle
    ones' sum halved (its mean of two)."""
    half = len(ordered) // 2
    if len(ordered) % 2:
        return ordered[half]
    return (ordered[half - 1] + ordered[half]) / 2.0
