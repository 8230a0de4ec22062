"""The log of scans the controller rejected, rate-limited by count.

A laser whose header is broken stays broken: at 30 Hz one line per scan would
bury everything else. The first rejection is logged with its reason, then one
line per ``every`` rejections (with the newest reason), and the first usable
scan after a logged rejection says so once. The limit counts scans rather
than seconds because the controller has no clock and a broken scan's own
timestamp cannot be trusted.
"""

from __future__ import annotations

import logging

log = logging.getLogger("pico.perception")


class RejectLog:
    def __init__(self, every: int) -> None:
        self._every = every
        self._count = 0  # rejected scans in this run
        self._since_usable = 0  # rejected since the last usable scan
        self._owed_recovery = False  # a rejection was logged and no recovery line since

    @property
    def count(self) -> int:
        return self._count

    def rejected(self, reason: str) -> None:
        self._count += 1
        self._since_usable += 1
        if self._count == 1 or self._count % self._every == 0:
            log.warning("scan rejected (%d so far): %s", self._count, reason)
            self._owed_recovery = True

    def accepted(self) -> None:
        if self._owed_recovery:
            log.info("scans usable again after %d rejected", self._since_usable)
            self._owed_recovery = False
        self._since_usable = 0
