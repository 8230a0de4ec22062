"""The heading anchor's parameter object, built from the ``[mapping]`` table of the run's configuration."""

from __future__ import annotations

from pico.config import Config
from pico.mapping.anchor import AnchorParams


def anchor_params(cfg: Config) -> AnchorParams:
    m = cfg.mapping
    return AnchorParams(
        gain=m.heading_gain,
        gate=m.heading_gate,
        min_support=m.heading_min_support,
        learn_scans=m.axis_learn_scans,
    )
