"""Command line: ``pico [run options]``, ``pico world ...``, ``pico bench ...``.

Exit codes: 0 the job was done, 1 the mission failed (or was stopped), 2 bad
input or usage. A user's mistake is one line on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Callable, Sequence
from pathlib import Path

from pico import __version__
from pico.errors import UserError
from pico.logs import setup_logging

log = logging.getLogger("pico.cli")

EXIT_OK, EXIT_FAILED, EXIT_USAGE = 0, 1, 2

DEFAULT_WORLD = "default"  # sim/worlds/default.toml


class _Parser(argparse.ArgumentParser):
    """argparse, but usage errors go through the same one-line path (exit 2)."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.print_usage(sys.stderr)
        raise UserError(message)


def _count(text: str) -> int:
    """A whole number of at least 1 (attempts, seeds, workers): argparse names the option on error."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, found {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, found {value}")
    return value


def _seconds(text: str) -> float:
    """A time budget in seconds: finite and above zero."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number of seconds, found {text!r}") from None
    if not 0.0 < value < float("inf"):
        raise argparse.ArgumentTypeError(f"must be a finite number of seconds above 0, found {text!r}")
    return value


def _common(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--config",
        type=Path,
        action="append",
        default=[],
        metavar="FILE",
        help="a config file over the shipped one",
    )
    parser.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override one config value, e.g. --set runtime.control_hz=25 (repeatable)",
    )
    parser.add_argument("-v", "--verbose", action="count", default=0, help="more log output (-vv for debug)")
    parser.add_argument("-q", "--quiet", action="store_true", help="warnings and errors only")


def build_run_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="pico",
        description="Drive PICO out of an unknown maze: on the robot (the default: the devices of "
        "[robot] in config.toml), or in the built-in simulator (--sim).",
        epilog=(
            "subcommands: 'pico world FILE...' describes and checks worlds; "
            "'pico bench WORLD...' runs many simulated attempts; 'pico serve-sim WORLD' serves the simulator as the robot's devices; 'pico render RUN.mcap' draws a recording, 'pico render MAP.yaml' a saved map. Exit codes: 0 done, 1 mission failed, 2 bad input."
        ),
    )
    parser.add_argument("--version", action="version", version=f"pico {__version__}")
    parser.add_argument(
        "--sim",
        nargs="?",
        const=DEFAULT_WORLD,
        metavar="WORLD",
        help="run in the simulator on WORLD (a .toml, .pgm/.png heightmap, micromouse .txt, a shipped world's "
        "name, or gen:SEED); the default world if omitted",
    )
    parser.add_argument("--strategy", default=None, help="maze strategy (default: from config)")
    parser.add_argument(
        "--seed", type=int, default=0, help="seed of the run's one random generator (default 0)"
    )
    parser.add_argument(
        "--attempts", type=_count, default=None, help="attempts in the time budget (default: config)"
    )
    parser.add_argument(
        "--time-budget", type=_seconds, default=None, metavar="S", help="seconds for all attempts"
    )
    parser.add_argument("--realtime", action="store_true", help="pace the simulation to the wall clock")
    parser.add_argument("--json", action="store_true", help="print the attempt reports as JSON")
    parser.add_argument(
        "--record", type=Path, default=None, metavar="FILE.mcap", help="record the run for Foxglove (MCAP)"
    )
    parser.add_argument(
        "--live",
        action="store_true",
        help="serve the run live to Foxglove on ws://127.0.0.1 (telemetry.live_port)",
    )
    parser.add_argument(
        "--render",
        type=Path,
        default=None,
        metavar="PNG",
        help="draw the simulated run into a PNG when it ends",
    )
    parser.add_argument(
        "--map",
        type=Path,
        default=None,
        metavar="FILE.yaml",
        help="load the map from FILE at the start if it exists, save it there when an attempt ends (map_server format)",
    )
    parser.add_argument(
        "--laser", metavar="URL", help="the laser's device path or pyserial URL (default: robot.laser)"
    )
    parser.add_argument(
        "--base", metavar="URL", help="the base's device path or pyserial URL (default: robot.base)"
    )
    _common(parser)
    return parser


def build_world_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="pico world", description="Load, check and describe world files.")
    parser.add_argument("files", nargs="+", type=Path, metavar="FILE")
    parser.add_argument("--json", action="store_true", help="print the descriptions as a JSON list")
    parser.add_argument(
        "--render", type=Path, default=None, metavar="PNG", help="draw each world (several: PNG-<file>.png)"
    )
    _common(parser)
    return parser


def build_render_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="pico render",
        description="Draw a recorded run (an MCAP file from --record) or a saved map (its YAML).",
    )
    parser.add_argument("recording", type=Path, metavar="RUN.mcap|MAP.yaml")
    parser.add_argument(
        "-o", "--output", type=Path, default=None, metavar="PNG", help="the picture (default: RUN.png)"
    )
    _common(parser)
    return parser


def build_bench_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="pico bench", description="Run every (world, strategy, seed) as a simulated attempt."
    )
    parser.add_argument(
        "worlds",
        nargs="+",
        metavar="WORLD",
        help="world files, directories, globs, or gen:FIRST-LAST (generated)",
    )
    parser.add_argument(
        "--unique", action="store_true", help="skip worlds whose walls repeat an earlier one's"
    )
    parser.add_argument("--strategy", default="pledge", help="comma-separated strategies (default pledge)")
    parser.add_argument(
        "--seeds", type=_count, default=1, metavar="N", help="seeds 0..N-1 per world and strategy"
    )
    parser.add_argument(
        "--workers", type=_count, default=None, metavar="N", help="processes (default: all cores)"
    )
    parser.add_argument("--time-budget", type=_seconds, default=None, metavar="S", help="seconds per run")
    parser.add_argument(
        "--attempts",
        type=_count,
        default=1,
        metavar="N",
        help="attempts per run in its budget (default 1); with more, the table has a line per attempt and one for all",
    )
    parser.add_argument(
        "--json", type=Path, default=None, metavar="FILE", help="write every report as a JSON list"
    )
    parser.add_argument(
        "--journal",
        type=Path,
        default=None,
        metavar="FILE",
        help="append each finished run to FILE (JSON Lines) and skip the runs already in it: a long bench can stop and go on",
    )
    _common(parser)
    return parser


def build_serve_sim_parser() -> argparse.ArgumentParser:
    parser = _Parser(
        prog="pico serve-sim",
        description="Serve the simulated PICO in real time as its two devices (SCIP 2.0 laser, base "
        "protocol), for ./pico --laser URL --base URL. The referee judges; the report is printed at the end.",
        epilog="ENDPOINT: pty (prints /dev/pts/N), pty:LINK (also a symlink LINK to it), tcp:PORT on "
        "127.0.0.1 (tcp:0 a free port; prints socket://127.0.0.1:P). FAULT: DEVICE-KIND@T[:D], DEVICE "
        "laser|base, KIND garbage|silent|unplug, T and D in seconds of the attempt (e.g. "
        "laser-garbage@20, base-unplug@30:2). Exit codes: 0 PICO got out, 1 not, 2 bad input.",
    )
    parser.add_argument("world", nargs="?", default=DEFAULT_WORLD, metavar="WORLD", help="as for --sim")
    parser.add_argument("--laser", default="pty", metavar="ENDPOINT", help="the laser's end (default pty)")
    parser.add_argument("--base", default="pty", metavar="ENDPOINT", help="the base's end (default pty)")
    parser.add_argument(
        "--fault", action="append", default=[], metavar="FAULT", help="inject a link fault (repeatable)"
    )
    parser.add_argument("--seed", type=int, default=0, help="the simulator's seed (default 0)")
    parser.add_argument(
        "--time-budget", type=_seconds, default=None, metavar="S", help="the attempt's seconds"
    )
    parser.add_argument(
        "--linger",
        type=float,
        default=30.0,
        metavar="S",
        help="after the verdict, serve at most this long while pico runs out (default 30)",
    )
    _common(parser)
    return parser


def _verbosity(args: argparse.Namespace) -> int:
    return -1 if args.quiet else int(args.verbose)


def cmd_run(args: argparse.Namespace) -> int:
    if args.sim is not None:
        from sim.config import load_sim_run_config
        from sim.session import run_cli_session

        return run_cli_session(args, load_sim_run_config(args.config, args.set))
    from pico.config import load_config
    from pico.robot_session import run_robot_session

    return run_robot_session(args, load_config(args.config, args.set))


def cmd_world(args: argparse.Namespace) -> int:
    from sim.commands import world_command

    code = world_command(args)
    if args.render is not None:
        from pico.telemetry.commands import render_worlds
        from sim.config import load_sim_run_config

        render_worlds(args.files, args.render, load_sim_run_config(args.config, args.set))
    return code


def cmd_render(args: argparse.Namespace) -> int:
    from pico.telemetry.commands import render_command

    return render_command(args)


def cmd_serve_sim(args: argparse.Namespace) -> int:
    from sim.serve import serve_sim_command

    return serve_sim_command(args)


def cmd_bench(args: argparse.Namespace) -> int:
    from pico.bench.command import bench_command

    return bench_command(args)


SUBCOMMANDS: dict[str, tuple[Callable[[], argparse.ArgumentParser], Callable[[argparse.Namespace], int]]] = {
    "world": (build_world_parser, cmd_world),
    "bench": (build_bench_parser, cmd_bench),
    "render": (build_render_parser, cmd_render),
    "serve-sim": (build_serve_sim_parser, cmd_serve_sim),
}


def main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    try:
        if argv and argv[0] in SUBCOMMANDS:
            make_parser, command = SUBCOMMANDS[argv[0]]
            args = make_parser().parse_args(argv[1:])
        else:
            command = cmd_run
            args = build_run_parser().parse_args(argv)
        setup_logging(_verbosity(args))
        return command(args)
    except UserError as exc:
        print(f"pico: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        print("pico: interrupted", file=sys.stderr)
        return EXIT_FAILED
