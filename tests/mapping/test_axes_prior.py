"""The heading prior from the scan's axes: held where the walls share the axes over a stretch, shut elsewhere."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico.brain import axes_seen
from pico.mapping.anchor import AxisSighting
from pico.mapping.axes_prior import AxesPrior, AxesPriorParams
from pico.mapping.params import localiser_params
from pico.perception.pipeline import perceive
from pico.types import Pose2D
from sim.config import load_sim_run_config
from tests.perception.scenes import Wall
from tests.synthetic import ascii_walls, scan_from

CFG = load_sim_run_config(overrides=["mapping.scan_matching=true"])
SHIPPED = localiser_params(CFG).axes
ANCHORED, SIGHTED = 0.30, 0.31  # rad: the anchored heading, and the one this scan's axes gave


def view(scatter_deg: float, walls: float = 6.0) -> AxisSighting:
    return AxisSighting(0.0, 5.0, 0.0, math.radians(scatter_deg), walls)


def fed(scatters_deg: list[float], p: AxesPriorParams = SHIPPED) -> AxesPrior:
    prior = AxesPrior(p)
    for s in scatters_deg:
        prior.observe(view(s))
    return prior


def test_exact_walls_over_a_stretch_make_the_scan_s_axes_the_prior_and_firm() -> None:
    # A micromouse view: walls on the grid to their fit's noise (0.03-0.1 degrees a wall).
    prior = fed([0.05, 0.08, 0.03] * SHIPPED.scatter_scans)
    assert prior.exact
    heading, sigma = prior.prior(ANCHORED, SIGHTED, view(0.05))
    assert heading == SIGHTED
    assert SHIPPED.sigma_min <= sigma < math.radians(0.3) < SHIPPED.heading_sigma
    # The anchor did not use this scan's axes: the anchored heading, as without the prior.
    assert prior.prior(ANCHORED, None, view(0.05)) == (ANCHORED, SHIPPED.heading_sigma)


@pytest.mark.parametrize("scatter_deg", [0.5, 0.75, 1.0])
def test_walls_off_the_axes_by_half_a_degree_or_more_leave_the_prior_as_it_was(scatter_deg: float) -> None:
    # A generated maze's jittered walls (0.5-0.7 degrees a wall, median): the gate stays shut and
    # the refinement gets the anchored heading at match_heading_sigma, the same bits as before.
    prior = fed([scatter_deg] * 10 * SHIPPED.scatter_scans)
    assert not prior.exact
    assert prior.prior(ANCHORED, SIGHTED, view(0.05)) == (ANCHORED, SHIPPED.heading_sigma)


def test_views_agreeing_by_chance_do_not_open_the_gate_and_a_jittered_stretch_shuts_it() -> None:
    # gen:4 at 50 s: three walls within 0.05 degrees while the axes were 0.6 off. Over the stretch,
    # a third of the views agreeing (and the rest off by a degree, as the median ignores) do not.
    n = SHIPPED.scatter_scans
    assert not fed([0.6] * n + [0.03] * (n // 3)).exact
    assert not fed([0.03] * (n - 1)).exact  # too few scans seen to say
    assert fed([0.03] * n).exact
    assert fed([0.03, 0.05, 1.5] * n).exact  # a view in three with a cut segment a degree off
    assert fed([0.03] * n + [0.2] * n).exact  # an open room's looser walls: not enough to shut it
    assert not fed([0.03] * n + [0.6] * (n // 2 + 1)).exact  # the walls turned jittered: shut again


# A micromouse-like maze's corner, 1 m cells (PICO's scale), seen from cells around its middle.
ROOMS = """
+--+--+--+--+
|     |     |
+  +  +--+  +
|  |        |
+  +--+  +--+
|     |     |
+--+--+--+--+
"""


def _turned(walls: list[Wall], rng: np.random.Generator) -> list[Wall]:
    """Each wall turned about its middle by 0.5-1 degree, either way: walls that do not share axes."""
    out: list[Wall] = []
    for x0, y0, x1, y1 in walls:
        t = math.radians(rng.uniform(0.5, 1.0)) * rng.choice([-1.0, 1.0])
        mx, my, hx, hy = (x0 + x1) / 2, (y0 + y1) / 2, (x1 - x0) / 2, (y1 - y0) / 2
        c, s = math.cos(t), math.sin(t)
        out.append((mx - c * hx + s * hy, my - s * hx - c * hy, mx + c * hx - s * hy, my + s * hx + c * hy))
    return out


@pytest.mark.parametrize("jittered", [False, True], ids=["exact-grid", "walls-0.5-1-deg-off"])
def test_the_gate_opens_on_an_exact_grid_s_views_and_not_where_the_walls_are_off_the_axes(
    jittered: bool,
) -> None:
    # Perception's own segments: the scatter the gate sees is the one the controller computes.
    cfg = CFG
    rng = np.random.default_rng(7)
    walls = ascii_walls(ROOMS)
    if jittered:
        walls = _turned(walls, rng)
    p = dataclasses.replace(SHIPPED, scatter_scans=30)  # 1 s of views, not 10: the test stays quick
    prior = AxesPrior(p)
    poses = [Pose2D(x + 0.5, -y - 0.5, rng.uniform(-0.3, 0.3)) for x in range(4) for y in range(3)]
    for k in range(p.scatter_scans):
        scan = scan_from(walls, poses[k % len(poses)], noise=0.002, stamp=0.033 * k)
        prior.observe(axes_seen(perceive(scan, cfg.perception), cfg))
    assert prior.seen == p.scatter_scans
    assert prior.exact is not jittered, math.degrees(prior.scatter)


@pytest.mark.parametrize("scans", [7, 8])
def test_the_gate_s_median_is_numpy_s_median_of_the_last_views_to_the_bit(scans: int) -> None:
    # The ring is kept sorted beside (one value out, one in per view); the median read off its
    # middle must be np.median's of the same views, odd and even counts, repeats included.
    rng = np.random.default_rng(3)
    p = dataclasses.replace(SHIPPED, scatter_scans=scans)
    prior = AxesPrior(p)
    fed: list[float] = []
    for s in [*np.round(rng.uniform(0.0, 0.02, 60), 3).tolist(), math.nan, math.inf]:
        prior.observe(AxisSighting(0.0, 5.0, 0.0, s, 6.0))
        if math.isfinite(s):
            fed.append(s)
        if len(fed) >= scans:
            assert prior.scatter == float(np.median(fed[-scans:]))
