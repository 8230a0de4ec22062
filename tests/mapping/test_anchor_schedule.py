"""With scan matching the heading anchor takes only the matched scans, so the others need no walls
fitted; its gain is scaled so that it keeps its time constant. Without matching every scan counts."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

import pico.brain
from pico.brain import make_controller
from pico.config import Config, default_config
from pico.mapping.anchor import AxisSighting, HeadingAnchor
from pico.mapping.params import anchor_params
from pico.perception.params import PerceptionConfig
from pico.perception.pipeline import Lines, perceive_lines
from pico.perception.scan import CleanScan
from pico.types import Odometry
from tests.synthetic import ascii_walls, in_cell, scan_from

MAZE = """
+--+--+--+
|        |
+--+  +--+
   |  |
   +  +
"""


def matching(on: bool) -> Config:
    cfg = default_config()
    return replace(cfg, mapping=replace(cfg.mapping, scan_matching=on))


def fitted_and_anchored(cfg: Config, scans: int, monkeypatch: pytest.MonkeyPatch) -> tuple[int, int, int]:
    """Scans fitted (walls), fed to the anchor and matched, of ``scans`` perceived and localised."""
    brain = make_controller(cfg, "pledge", np.random.default_rng(0))
    fits: list[Lines] = []
    observed: list[AxisSighting] = []

    def fit(scan: CleanScan, params: PerceptionConfig) -> Lines:
        fits.append(perceive_lines(scan, params))
        return fits[-1]

    anchor = brain.localiser.anchor
    real_observe = anchor.observe

    def observe(sighting: AxisSighting, odom: Odometry) -> bool:
        observed.append(sighting)
        return real_observe(sighting, odom)

    monkeypatch.setattr(pico.brain, "perceive_lines", fit)
    monkeypatch.setattr(anchor, "observe", observe)
    walls = ascii_walls(MAZE)
    pose = in_cell(1, 0, 90.0, dx=0.1)
    for k in range(scans):
        stamp = 0.1 + k / 30.0
        sight = brain.perceive(scan_from(walls, pose, stamp=stamp))
        assert sight is not None
        brain.localise(sight, Odometry(pose.x, pose.y, pose.a, stamp))
    matched = sum(brain.localiser.counts.values())
    return len(fits), len(observed), matched


def test_with_matching_only_the_matched_scans_are_fitted_for_the_anchor(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    scans = 25
    fits, observed, matched = fitted_and_anchored(matching(True), scans, monkeypatch)
    every = default_config().mapping.match_every
    assert every > 1
    # Matched: every scan while the map has no wall yet (here the first 7), then every
    # match_every-th. No tick reads these sights, so the matched ones are all that is fitted.
    assert fits == observed == matched == 7 + (scans - 7) // every


def test_without_matching_every_scan_is_fitted_and_anchored(monkeypatch: pytest.MonkeyPatch) -> None:
    fits, observed, _ = fitted_and_anchored(matching(False), 7, monkeypatch)
    assert fits == observed == 7


def test_the_anchor_fed_every_kth_scan_pulls_as_far_as_it_did_on_every_scan() -> None:
    """The anchor's time constant in seconds is what it was when it took every scan (config.toml's
    ``heading_gain``, per scan): a heading offset decays alike, to rounding."""
    on = matching(True)
    every = on.mapping.match_every
    per_scan = replace(anchor_params(on), gain=on.mapping.heading_gain, learn_scans=1)
    scaled = replace(anchor_params(on), learn_scans=1)
    assert scaled.gain > per_scan.gain
    assert anchor_params(matching(False)).gain == on.mapping.heading_gain  # no matching: as configured
    old, new = HeadingAnchor(per_scan), HeadingAnchor(scaled)
    odom = Odometry(1.0, 2.0, 0.3, 0.0)
    for a in (old, new):  # the axes learned from one aligned scan, then odometry turns off by 3 deg
        a.observe(AxisSighting(-0.3, 5.0, 0.0), odom)
    off = Odometry(1.0, 2.0, 0.3 + math.radians(3.0), 0.0)
    seen = AxisSighting(-0.3, 5.0, 0.0)
    for k in range(1, 4 * every + 1):
        old.observe(seen, off)
        if k % every == 0:
            new.observe(seen, off)
            assert new.correction.a == pytest.approx(old.correction.a, abs=1e-12)
    kept = (1.0 - on.mapping.heading_gain) ** (4 * every)
    assert old.correction.a == pytest.approx(-math.radians(3.0) * (1.0 - kept), abs=1e-12)
