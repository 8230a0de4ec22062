"""The distance field's build, an older revision's code against this checkout's, in one whole run.

Every field the localiser asks for is built twice in the same process: by the field's module
as it was at REV (``field.py``; ``matcher.py`` before the field had a module of its own), with
its own memo so it carries its own history, and by this checkout's, alternating which goes
first so neither gets the warmer cache. Both are timed on the thread's
CPU clock, and every array of the two fields is compared: a speed-up that claims the same bits
is checked on every build of the run. The run goes on with this checkout's field.

Run: .venv/bin/python benchmarks/field_ab.py REV --sim WORLD [./pico --sim arguments] \
         --set mapping.scan_matching=true
REV's module must still import against this checkout's grid (true since 154df22).
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import contextlib
import importlib.util
import runpy
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import ModuleType
from typing import Any

import numpy as np

from pico.mapping import field, localiser

ROOT = Path(__file__).resolve().parents[1]
ARRAYS = ("distance", "nearest", "faces", "face_seen", "normals", "lined", "any_seen", "score", "known")


def array(field: Any, name: str) -> Any:
    """A field's array by name; "nearest", the nearest wall's row per cell, made from the cell
    and the rows where the field keeps those (since rtf24q: ``nearest_cell``, ``wall_row``)."""
    if name == "nearest" and not hasattr(field, "nearest"):
        return field.nearest_wall(np.arange(field.distance.size)).reshape(field.distance.shape)
    return getattr(field, name)


def field_at(rev: str) -> ModuleType:
    """The module that built the distance field at ``rev``, loaded as a module of its own:
    ``pico/mapping/field.py``, or ``matcher.py`` where the field had no module of its own yet."""
    for name in ("field", "matcher"):
        shown = subprocess.run(
            ["git", "show", f"{rev}:src/pico/mapping/{name}.py"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=False,  # the first name that rev has is the one
        )
        if shown.returncode == 0:
            break
    shown.check_returncode()
    path = Path(tempfile.mkdtemp()) / "field_then.py"
    path.write_text(shown.stdout)
    spec = importlib.util.spec_from_file_location("field_then", path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["field_then"] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def main() -> None:
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rev = sys.argv[1]
    then = field_at(rev)
    # The memo the revision's field takes: a FieldMemo since the transform was kept, a NormalsMemo before.
    then_memo = then.FieldMemo() if hasattr(then, "FieldMemo") else then.NormalsMemo()
    spent = {"then": 0.0, "now": 0.0}
    builds, differing = 0, 0
    build_now = field.distance_field

    def both(grid: Any, cfg: Any, memo: Any = None) -> field.DistanceField:
        nonlocal builds, differing
        builds += 1
        made: dict[str, Any] = {}
        for who in ("then", "now") if builds % 2 else ("now", "then"):
            start = time.thread_time()
            made[who] = (
                then.distance_field(grid, cfg, then_memo) if who == "then" else build_now(grid, cfg, memo)
            )
            spent[who] += time.thread_time() - start
        differing += not all(np.array_equal(array(made["then"], a), array(made["now"], a)) for a in ARRAYS)
        built: field.DistanceField = made["now"]
        return built

    vars(localiser)["distance_field"] = both  # the name the localiser calls it by
    sys.argv = ["pico", *sys.argv[2:]]
    with contextlib.suppress(SystemExit):
        runpy.run_module("pico", run_name="__main__")
    n = max(builds, 1)
    print(
        f"builds {builds}, differing {differing}; per build {1e3 * spent['then'] / n:.2f} ms at {rev},"
        f" {1e3 * spent['now'] / n:.2f} ms now; the run's total {spent['then']:.2f} s at {rev},"
        f" {spent['now']:.2f} s now (thread CPU, load {os.getloadavg()[0]:.1f})",
        file=sys.stderr,
    )


if __name__ == "__main__":
    main()
