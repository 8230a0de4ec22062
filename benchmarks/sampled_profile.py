"""Where a whole ``./pico`` run spends its CPU, by sampling: inclusive and self shares per function.

A profiling timer (``ITIMER_PROF``, every ``PICO_SAMPLE_MS`` ms of CPU, 2 by default) records the
Python stack; unlike cProfile it adds no cost per call, so numpy-heavy code and pure-Python
code keep their true proportions. A sample taken inside a C call is charged to the next Python
frame entered, so trust the inclusive shares (the callers) more than the self ones.

Run: .venv/bin/python benchmarks/sampled_profile.py --sim sim/worlds/default.toml \
         --strategy tremaux --set mapping.scan_matching=true -q
(any ``./pico`` arguments); the table goes to stderr.
"""

from __future__ import annotations

import collections
import os
import runpy
import signal
import sys
from types import FrameType

INCLUSIVE: collections.Counter[str] = collections.Counter()
SELF: collections.Counter[str] = collections.Counter()


def _sample(signum: int, frame: FrameType | None) -> None:
    seen: set[str] = set()
    first = True
    while frame is not None:
        key = f"{os.path.basename(frame.f_code.co_filename)}:{frame.f_code.co_name}"
        if first:
            SELF[key] += 1
            first = False
        if key not in seen:
            INCLUSIVE[key] += 1
            seen.add(key)
        frame = frame.f_back


def main() -> None:
    period = float(os.environ.get("PICO_SAMPLE_MS", "2")) / 1e3
    signal.signal(signal.SIGPROF, _sample)
    signal.setitimer(signal.ITIMER_PROF, period, period)
    sys.argv = ["pico", *sys.argv[1:]]
    try:
        runpy.run_module("pico", run_name="__main__")
    except SystemExit:
        pass
    finally:
        signal.setitimer(signal.ITIMER_PROF, 0.0, 0.0)
    total = max(1, sum(SELF.values()))
    print(f"{total} samples of {period * 1e3:g} ms CPU", file=sys.stderr)
    for title, counts, rows in (("inclusive", INCLUSIVE, 60), ("self", SELF, 25)):
        print(f"--- {title}", file=sys.stderr)
        for key, n in counts.most_common(rows):
            print(f"{100 * n / total:5.1f}% {key}", file=sys.stderr)


if __name__ == "__main__":
    main()
