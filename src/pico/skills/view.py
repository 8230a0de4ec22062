"""One scan, read the way the task manager needs it: a pure function of the scan.

It ties the skills together around the heading error perception measured
(PICO's heading minus the nearest maze axis): the free distance ahead, the
walls beside PICO, the openings on either side (aligned frame), the seed's
repulsive force, how open the surroundings are (the finish test) and how
close the nearest return is to PICO's outline. It reads the scan as the
controller cleaned it once for perception and the skills alike
(``pico.perception.scan``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.perception.scan import CleanScan
from pico.skills.beams import footprint_extent
from pico.skills.lanes import (
    LaneParams,
    Opening,
    SideLanes,
    front_free,
    openings,
    refine_edges,
    side_distances,
    side_lanes,
)
from pico.skills.repulsion import Force, RepulsionParams, repulsion
from pico.skills.wall_follow import LEFT, RIGHT
from pico.types import FloatArray


@dataclass(frozen=True, slots=True)
class ViewParams:
    lanes: LaneParams
    repulsion: RepulsionParams
    side_band: float  # m; returns within this of PICO's centre along x are "beside" it
    erosion: int  # beams; a no-return run shorter than 2 * erosion + 1 beams does not open space
    open_range: float  # m; a beam reaching beyond this sees open space (finish test)


@dataclass(frozen=True, slots=True, eq=False)
class CorridorView:
    """What one scan says, in the aligned frame unless named otherwise."""

    stamp: float
    heading_error: float  # rad the aligned frame is turned from the robot frame
    front: float  # m of free front lane
    right: float  # m to the nearest return beside PICO on the right (inf: none)
    left: float
    right_openings: tuple[Opening, ...]
    left_openings: tuple[Opening, ...]
    repulsion: Force  # robot frame
    open_fraction: float  # share of beams seeing nothing within open_range
    void_fraction: float  # share of beams seeing nothing at all (no return within the laser's range)
    nearest_gap: float  # m from PICO's outline to the nearest return along its beam
    nearest_range: float  # m from PICO's centre to the nearest return (rotation clearance)
    x: FloatArray  # returns in the robot frame (no-return beams left out)
    y: FloatArray
    lanes: SideLanes  # which side lanes are open, per column

    def openings(self, side: int) -> tuple[Opening, ...]:
        return self.right_openings if side == RIGHT else self.left_openings

    def beside(self, side: int) -> float:
        return self.right if side == RIGHT else self.left

    def lane_open(self, side: int, x: float) -> bool | None:
        """Whether the side lane at ``x`` (aligned frame) is a gap; None outside the columns."""
        return self.lanes.open_at(0 if side == RIGHT else 1, x)

    def lane_roomy(self, side: int, x: float) -> bool | None:
        """Whether PICO could go that way from ``x`` (aligned frame); None outside the columns."""
        return self.lanes.roomy_at(0 if side == RIGHT else 1, x)


def corridor_view(scan: CleanScan, heading_error: float, p: ViewParams) -> CorridorView:
    """The view of ``scan`` in the frame turned by ``heading_error`` (rad, heading minus axis)."""
    beams = scan.beams
    far = scan.ranges  # no return reads range_max
    has_return = scan.valid
    x, y = scan.x[has_return], scan.y[has_return]
    e = heading_error
    c, s = math.cos(e), math.sin(e)
    ax, ay = c * x - s * y, s * x + c * y
    reach = _erode(far, p.erosion)
    lanes = side_lanes(reach, beams, e, p.lanes)
    found = {
        side: tuple(refine_edges(o, ax, ay, side, p.lanes) for o in openings(lanes, row, p.lanes))
        for row, side in enumerate((RIGHT, LEFT))
    }
    extent = footprint_extent(beams, p.repulsion.half_length, p.repulsion.half_width)
    returned = np.where(has_return, far, np.inf)
    right, left = side_distances(ax, ay, p.side_band)
    n = far.size
    return CorridorView(
        stamp=scan.timestamp,
        heading_error=e,
        front=front_free(ax, ay, p.lanes.lane_width, scan.range_max),
        right=right,
        left=left,
        right_openings=found[RIGHT],
        left_openings=found[LEFT],
        repulsion=repulsion(far, beams, p.repulsion),
        # a share as count / n: the same float np.mean gives, without its dispatch
        open_fraction=np.count_nonzero(~has_return | (far > p.open_range)) / n if n else 1.0,
        void_fraction=1.0 - x.size / n if n else 1.0,
        nearest_gap=float((returned - extent).min()) if n else math.inf,
        nearest_range=float(returned.min()) if n else math.inf,
        x=x,
        y=y,
        lanes=lanes,
    )


def _erode(far: FloatArray, half: int) -> FloatArray:
    """Each beam's reach as the shortest of its neighbourhood's: a lone dropout opens nothing."""
    n = far.size
    if half <= 0 or n < 2 * half + 1:
        return far
    out = far.copy()
    for k in range(1, half + 1):
        np.minimum(out[k:], far[:-k], out=out[k:])
        np.minimum(out[:-k], far[k:], out=out[:-k])
    return out
