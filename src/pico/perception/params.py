"""The perception parameters, loaded from the ``[perception]`` table of config.toml.

Values live in config.toml only (with unit and reason beside each); this class
names and types them and bounds what is physically sensible.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from pico.config_loader import bounded, shared
from pico.footprint import Footprint


@dataclass(frozen=True, slots=True)
class PerceptionConfig:
    node_method: Literal["segments", "beams"]  # no bounded() default: kept first for mypy
    mend_past_dropouts: bool  # likewise
    # scan preprocessing
    filter_window: int = bounded(1, 31)
    range_step: float = bounded(0.0, 10.0)
    max_dropout_gap: int = bounded(0, 50)
    clutter_points: int = bounded(0, 50)
    # line segments
    jump_distance: float = bounded(0.01, 10.0)
    split_tolerance: float = bounded(0.001, 1.0)
    merge_angle: float = bounded(0.0, 45.0)
    segment_min_points: int = bounded(2, 1000)
    segment_min_length: float = bounded(0.0, 10.0)
    join_max_gap: float = bounded(0.0, 10.0)
    snap_tolerance: float = bounded(0.0, 45.0)
    # nodes
    corner_angle_tolerance: float = bounded(0.0, 45.0)
    corner_max_offset: float = bounded(0.0, 10.0)
    right_angle_distance: float = bounded(0.01, 10.0)
    right_angle_tolerance: float = bounded(0.0, 45.0)
    node_overlap_radius: float = bounded(0.0, 10.0)
    edge_resolution: float = bounded(0.0, 10.0)
    # the robot as the whole controller knows it: [robot], not a copy here
    footprint: Footprint = shared("robot")  # noqa: RUF009  # a loader marker, never a default
    # doors
    door_side_min: float = bounded(0.0, 10.0)
    door_end_min: float = bounded(0.0, 10.0)
    door_end_max: float = bounded(0.0, 10.0)
    door_length_margin: float = bounded(0.0, 1.0)
    door_line_tolerance: float = bounded(0.0, 1.0)
    door_line_coverage: float = bounded(0.0, 1.0)
    door_bell_radius: float = bounded(0.0, 10.0)
    door_area_margin: float = bounded(0.0, 10.0)
    door_stand_distance: float = bounded(0.0, 10.0)
    # space beams
    space_beam_width: float = bounded(0.1, 180.0)
    space_side_threshold: float = bounded(0.0, 100.0)
    space_front_threshold: float = bounded(0.0, 100.0)
    # scans the controller cannot read
    reject_log_every: int = bounded(1, 1_000_000)
