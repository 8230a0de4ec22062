"""serve-sim's pieces: the SCIP geometry made from [sim.laser], readings in mm, and its command-line errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.cli import main
from pico.robotio import scip
from sim.config import default_sim_run_config
from sim.serve import ranges_mm, scip_geometry


def test_the_scip_geometry_casts_the_beams_on_whole_sensor_steps() -> None:
    laser = default_sim_run_config().sim.laser
    device, cast = scip_geometry(laser)
    params = scip.SensorParams(
        device.dmin, device.dmax, device.ares, device.amin, device.amax, device.afrt, 0
    )
    assert params.amax - params.amin + 1 == cast.beams == laser.beams
    # pico reads the angles back from PP: they must be exactly the angles the simulator cast.
    assert math.isclose(params.step_angle(params.amin), cast.angle_min, abs_tol=1e-12)
    assert math.isclose(params.step_angle(params.amax), cast.angle_max, abs_tol=1e-12)
    assert abs(cast.angle_min - laser.angle_min) < 0.005 and abs(cast.angle_max - laser.angle_max) < 0.005
    assert (params.dmin, params.dmax) == (round(laser.range_min * 1000), round(laser.range_max * 1000))


def test_no_return_becomes_a_hokuyo_error_code_and_ranges_become_millimetres() -> None:
    laser = default_sim_run_config().sim.laser
    mm = ranges_mm(np.array([0.0, math.inf, math.nan, 1.2344, laser.range_max + 1.0, 0.5]), laser)
    assert mm.tolist() == [0, 0, 0, 1234, 0, 500]


@pytest.mark.parametrize(
    ("argv", "expect"),
    [
        (["--fault", "laser-melt@3"], "--fault laser-melt@3: expected DEVICE-KIND@T[:D]"),
        (["--fault", "base-unplug@3"], "--fault base-unplug@3: unplug needs a duration"),
        (["--laser", "udp:9"], "--laser udp:9: expected pty, pty:LINK or tcp:PORT"),
    ],
)
def test_bad_serve_sim_options_are_one_line_and_exit_2(
    capsys: pytest.CaptureFixture[str], argv: list[str], expect: str
) -> None:
    assert main(["serve-sim", "tiny_corridor", *argv]) == 2
    err = capsys.readouterr().err
    assert expect in err and len(err.strip().splitlines()) == 1, err
