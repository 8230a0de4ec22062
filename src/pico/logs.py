"""Logging set-up: named loggers, one line per record, stamped with loop time.

In a simulated run the wall clock says nothing about what happened when, so
each record carries the running loop's time (virtual or real) as ``t=...``.
"""

from __future__ import annotations

import asyncio
import logging
import sys


class LoopTimeFilter(logging.Filter):
    """Adds ``looptime``: the running loop's clock, or '-' outside a loop."""

    def filter(self, record: logging.LogRecord) -> bool:
        try:
            record.looptime = f"{asyncio.get_running_loop().time():8.2f}"
        except RuntimeError:
            record.looptime = "       -"
        return True


def setup_logging(verbosity: int) -> None:
    """verbosity: -1 quiet (warnings), 0 normal (info), 1+ debug."""
    level = logging.WARNING if verbosity < 0 else logging.INFO if verbosity == 0 else logging.DEBUG
    handler = logging.StreamHandler(sys.stderr)
    handler.addFilter(LoopTimeFilter())
    handler.setFormatter(logging.Formatter("t=%(looptime)s %(levelname)-7s %(name)s: %(message)s"))
    root = logging.getLogger()
    root.handlers[:] = [handler]
    root.setLevel(level)
