"""The heading anchor's and the localiser's parameter objects, built from the ``[mapping]`` table of the run's configuration."""

from __future__ import annotations

import math

from pico.config import Config
from pico.mapping.anchor import AnchorParams
from pico.mapping.axes_prior import AxesPriorParams
from pico.mapping.fusion import HeadingFusionParams
from pico.mapping.localiser import LocaliserParams
from pico.mapping.loops import LoopParams
from pico.mapping.odometry_bias import BiasParams
from pico.mapping.open_beams import OpenBeamParams
from pico.mapping.schedule import MotionGate


def anchor_params(cfg: Config) -> AnchorParams:
    m = cfg.mapping
    return AnchorParams(
        gain=m.heading_gain,
        gate=m.heading_gate,
        min_support=m.heading_min_support,
        learn_scans=m.axis_learn_scans,
    )


def localiser_params(cfg: Config) -> LocaliserParams:
    m = cfg.mapping
    return LocaliserParams(
        scan_matching=m.scan_matching,
        track_xy=m.track_search_xy,
        track_angle=m.track_search_angle,
        heading_sigma=m.match_heading_sigma,
        axes=AxesPriorParams(
            heading_sigma=m.match_heading_sigma,
            sigma_min=m.axes_sigma_min,
            spread_factor=m.axes_spread_factor,
            scatter_scans=m.axes_scatter_scans,
            exact_scatter=math.radians(m.axes_exact_scatter),
            loose_scatter=math.radians(m.axes_loose_scatter),
        ),
        match_every=m.match_every,
        match_gate=MotionGate(m.match_travel, math.radians(m.match_turn), m.match_period),
        grid_every=m.grid_every,
        grid_gate=MotionGate(m.grid_travel, math.radians(m.grid_turn), m.grid_period),
        field_every=m.field_every,
        lost_after=m.lost_after,
        fusion_drift=m.fusion_drift,
        loops=loop_params(cfg) if m.loop_closure else None,
        bias=bias_params(cfg) if m.odometry_bias else None,
        write_at_match=m.write_at_match,
        door_at_once=m.door_cleared_at_once,
        new_ground_at_seed=m.new_ground_at_seed,
        door_min_rays=m.door_cleared_min_rays,
        open_beams=open_beam_params(cfg) if m.open_beam_pin else None,
        heading_fusion=heading_fusion_params(cfg) if m.fuse_heading else None,
    )


def heading_fusion_params(cfg: Config) -> HeadingFusionParams:
    m = cfg.mapping
    return HeadingFusionParams(
        turn_drift=m.odometry_heading_drift,
        travel_drift=m.fusion_heading_drift,
        beam_sigma=m.fusion_beam_sigma,
        floor=math.radians(m.fusion_heading_floor),
        gate=m.fusion_heading_gate,
    )


def open_beam_params(cfg: Config) -> OpenBeamParams:
    m = cfg.mapping
    return OpenBeamParams(
        run=m.open_beam_run,
        reach=m.open_beam_reach,
        edge=m.open_beam_edge,
        max_shift=m.open_beam_shift,
        step=m.open_beam_step,
        min_beams=m.open_beam_min,
        min_alignment=math.cos(math.radians(m.open_beam_heading)),
        rate=m.open_beam_rate,
    )


def bias_params(cfg: Config) -> BiasParams:
    m = cfg.mapping
    return BiasParams(
        heading_drift=m.odometry_heading_drift,
        bias_walk=m.odometry_bias_walk,
        bias_sigma=m.odometry_bias_sigma,
        fuse_heading=m.odometry_bias_fuse_heading,
    )


def loop_params(cfg: Config) -> LoopParams:
    m = cfg.mapping
    return LoopParams(
        keyframe_spacing=m.keyframe_spacing,
        keyframe_angle=math.radians(m.keyframe_angle),
        keyframe_scans=m.keyframe_scans,
        min_travel=m.loop_min_travel,
        radius=m.loop_radius,
        chain_drift=m.chain_drift,
        chain_heading_drift=m.chain_heading_drift,
        sigma_xy=m.loop_sigma_xy,
        sigma_angle=math.radians(m.loop_sigma_angle),
        max_chi2=m.loop_max_chi2,
        iterations=m.loop_iterations,
        rebuild_move=m.loop_rebuild_move,
        min_inliers=m.loop_min_inliers,
        min_conditioning=m.loop_min_conditioning,
    )
