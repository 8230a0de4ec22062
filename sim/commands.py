"""``pico world FILE...``: load, check and describe worlds.

Every file is loaded and validated (a start clear of the walls, a way out);
the descriptions go to stdout as text or one JSON list, the problems to
stderr. Exit 0 when every world is usable, 2 when any is not.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from pico.errors import WorldError
from sim.config import load_sim_run_config
from sim.describe import describe_world, format_description
from sim.formats import load_world, validate_world


def world_command(args: argparse.Namespace) -> int:
    cfg = load_sim_run_config(args.config, args.set)
    descriptions: list[dict[str, Any]] = []
    failed = False
    for path in args.files:
        description: dict[str, Any] = {"source": str(path)}
        try:
            world = load_world(path, cfg.sim)
            description = describe_world(world, cfg.sim)
            validate_world(world, cfg.sim)
            description["valid"] = True
        except WorldError as exc:
            failed = True
            print(f"pico: error: {exc}", file=sys.stderr)
            description.update(valid=False, error=str(exc))
        descriptions.append(description)
        if not args.json and "name" in description:
            print(format_description(description))
    if args.json:
        print(json.dumps(descriptions, indent=1))
    return 2 if failed else 0
