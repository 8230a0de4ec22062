"""The shipped sensor profiles (sim/profiles/*.toml): they load, they say what they model, they rank."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from sim.config import SimRunConfig, load_sim_run_config

PROFILES = Path(__file__).resolve().parents[2] / "sim" / "profiles"
KEY_LINE = re.compile(r"^(?P<key>[a-z_]+)\s*=\s*(?P<value>[^#]+?)\s*(?:#\s*(?P<comment>.*))?$")


def profile(name: str) -> SimRunConfig:
    return load_sim_run_config([PROFILES / f"{name}.toml"])


@pytest.mark.parametrize("name", ["clean", "degraded", "mid", "harsh"])
def test_each_profile_loads_and_every_value_has_a_unit_and_a_reason(name: str) -> None:
    profile(name)
    path = PROFILES / f"{name}.toml"
    for n, line in enumerate(path.read_text().splitlines(), 1):
        m = KEY_LINE.match(line)
        if m:
            assert re.match(r"\[[^\]]+\]\s+\S.{10,}", m.group("comment") or ""), (
                f"{path.name}:{n}: '{m.group('key')}' needs '# [unit] reason'"
            )


def test_clean_is_the_shipped_model() -> None:
    assert profile("clean").sim == load_sim_run_config().sim


def test_degraded_is_the_reference_profile() -> None:
    laser, odom = profile("degraded").sim.laser, profile("degraded").sim.odometry
    assert (laser.dropout_probability, laser.outlier_probability) == (0.02, 0.01)
    assert (odom.wheel_factor_spread, odom.drift_per_metre, odom.drift_per_radian) == (0.01, 0.01, 0.01)


def test_harsh_is_at_least_as_hard_as_degraded_on_every_count() -> None:
    d, h = profile("degraded").sim, profile("harsh").sim
    assert h.laser.noise >= d.laser.noise
    assert h.laser.dropout_probability > d.laser.dropout_probability
    assert h.laser.outlier_probability > d.laser.outlier_probability
    assert h.odometry.wheel_factor_spread > d.odometry.wheel_factor_spread
    assert h.odometry.drift_per_metre > d.odometry.drift_per_metre
    assert h.odometry.drift_per_radian > d.odometry.drift_per_radian


def test_mid_lies_between_degraded_and_harsh_on_every_count() -> None:
    def counts(c: SimRunConfig) -> tuple[float, ...]:
        laser, odom = c.sim.laser, c.sim.odometry
        return (
            laser.noise,
            laser.dropout_probability,
            laser.outlier_probability,
            odom.wheel_factor_spread,
            odom.drift_per_metre,
            odom.drift_per_radian,
        )

    d, m, h = profile("degraded"), profile("mid"), profile("harsh")
    for lo, mid, hi in zip(counts(d), counts(m), counts(h), strict=True):
        assert lo <= mid <= hi
    # Only the rates: a miss and a dropout read as the degraded profile's (0), not harsh's inf and NaN.
    assert (m.sim.laser.miss, m.sim.laser.dropout_value) == (d.sim.laser.miss, d.sim.laser.dropout_value)
