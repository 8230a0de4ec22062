"""``pico render RUN.mcap -o run.png``, ``pico render MAP.yaml -o map.png`` and ``pico world FILE... --render world.png``."""

from __future__ import annotations

import argparse
import logging
from pathlib import Path
from typing import TYPE_CHECKING

from pico.config import Config
from pico.errors import UserError
from pico.maze import World
from pico.telemetry.readback import read_run
from pico.telemetry.render import RenderOptions, render, render_grid, save_png, world_only
from pico.types import FloatArray

if TYPE_CHECKING:
    # Drawing a recording or a world adds the oracle's path: simulation tooling, never on the robot path.
    from sim.config import SimRunConfig

log = logging.getLogger("pico.telemetry")


def options(cfg: Config) -> RenderOptions:
    tc = cfg.telemetry
    return RenderOptions(scale=tc.render_scale, margin=tc.render_margin, max_size=tc.render_max_px)


def reference_path(world: World, cfg: Config) -> FloatArray | None:
    """The oracle's shortest way out, drawn faintly for comparison (None when there is none).

    Only a recording with a world (a simulated run) asks, so only then is ``sim`` imported.
    """
    from sim.config import SimRunConfig
    from sim.oracle import shortest_path

    if not isinstance(cfg, SimRunConfig):
        return None
    path = shortest_path(world, cfg.sim.oracle)
    return None if path is None else path.polyline


def render_recording(recording: Path, png: Path, cfg: Config) -> None:
    trace = read_run(recording)
    reference = reference_path(trace.world, cfg) if trace.world is not None else None
    save_png(render(trace, options(cfg), reference), png)


MAP_SUFFIXES = (".yaml", ".yml")  # a saved map's description; anything else is a recording


def render_map(map_yaml: Path, png: Path, cfg: Config) -> None:
    from pico.mapping.mapfile import load_map, trinary

    grid = load_map(map_yaml, cfg.occupancy)
    save_png(render_grid(trinary(grid), grid.resolution, options(cfg)), png)


def render_command(args: argparse.Namespace) -> int:
    """``pico render``: exit 0 when the picture was written, 2 for a bad recording or path."""
    from sim.config import load_sim_run_config

    cfg = load_sim_run_config(args.config, args.set)
    out = args.output if args.output is not None else args.recording.with_suffix(".png")
    if args.recording.suffix in MAP_SUFFIXES:
        render_map(args.recording, out, cfg)
        print(out)
        return 0
    if not args.recording.is_file():
        raise UserError("no such recording", source=str(args.recording))
    render_recording(args.recording, out, cfg)
    print(out)
    return 0


def world_png_paths(files: list[Path], png: Path) -> list[Path]:
    """One picture per world: the given name for one world, NAME-<world file stem>.png for several."""
    if len(files) == 1:
        return [png]
    return [png.with_name(f"{png.stem}-{f.stem}{png.suffix or '.png'}") for f in files]


def render_worlds(files: list[Path], png: Path, cfg: SimRunConfig) -> list[Path]:
    """Draw every world that loads (those that do not were reported by ``pico world`` itself)."""
    from pico.errors import WorldError
    from sim.formats import load_world

    written = []
    for path, out in zip(files, world_png_paths(files, png), strict=True):
        try:
            world = load_world(path, cfg.sim)
        except WorldError:
            continue
        save_png(render(world_only(world), options(cfg), reference_path(world, cfg)), out)
        written.append(out)
        log.info("picture of %s written to %s", path, out)
    return written
