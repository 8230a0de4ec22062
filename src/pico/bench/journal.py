"""``pico bench --journal FILE``: every finished job on disk as it ends, so a long sweep can stop and go on.

A sweep over the whole micromouse corpus takes hours; a lost machine, a
Ctrl-C or the end of a working session must not lose what has been run.
The journal is JSON Lines, one line per finished job: the job's identity
(``key``) and its report rows. Each line is written whole and flushed, so
at most the line being written when the process died can be incomplete;
that torn last line is dropped on the next start (with a warning), any
other bad line is the user's to look at (exit 2, naming the line).

Each line also says which machine made it (``machine``: the CPU, numpy,
the BLAS kernel; ``pico.bench.machine``). A run replays to the bit on the
same kind of machine only, so rows taken from a journal made elsewhere, or
by a pico that did not yet write the field, are counted for the user to see.

Rows of a run that crashed (result ``error``) are kept in the file but not
counted as done: a crash may be the machine's (a worker killed), so the
next start runs that job again.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

from pico.bench.jobs import ERROR
from pico.bench.machine import describe
from pico.errors import UserError

log = logging.getLogger("pico.bench.journal")
UNRECORDED = "unrecorded"  # made_elsewhere's name for lines that do not say which machine made them


class Journal:
    """The finished jobs of ``path``; ``record`` appends one, ``done`` looks one up."""

    def __init__(self, path: Path, here: dict[str, str]) -> None:
        self.path = path
        self.here = here
        self._done: dict[str, list[dict[str, Any]]] = {}
        self._made_on: dict[str, dict[str, str] | None] = {}  # the machine of each done job, if known
        good_bytes = self._load()
        try:
            with path.open("ab") as f:  # creates the file; cuts off a torn last line
                f.truncate(good_bytes)
        except OSError as exc:
            raise UserError(f"cannot write the journal: {exc.strerror}", source=str(path)) from exc

    def done(self, key: str) -> list[dict[str, Any]] | None:
        """The rows of the job ``key`` if a run of it finished (a crashed run does not count)."""
        return self._done.get(key)

    def made_elsewhere(self, keys: list[str]) -> dict[str, int]:
        """Of the done jobs among ``keys``, how many each other machine made, by its description.

        The jobs whose line names no machine count under ``UNRECORDED``.
        """
        counts: dict[str, int] = {}
        for key in keys:
            if key not in self._done:
                continue
            made_on = self._made_on.get(key)
            if made_on == self.here:
                continue
            name = describe(made_on) if made_on is not None else UNRECORDED
            counts[name] = counts.get(name, 0) + 1
        return counts

    def __len__(self) -> int:
        return len(self._done)

    def record(self, key: str, rows: list[dict[str, Any]]) -> None:
        """Append one finished job; it is on disk (flushed to the OS) when this returns."""
        line = json.dumps({"key": key, "rows": rows, "machine": self.here}, separators=(",", ":")) + "\n"
        with self.path.open("a", encoding="utf-8") as f:
            f.write(line)
        if not any(r.get("result") == ERROR for r in rows):
            self._done[key] = rows
            self._made_on[key] = self.here

    def _load(self) -> int:
        """Read the finished jobs; return how many bytes of the file are whole lines."""
        try:
            data = self.path.read_bytes()
        except FileNotFoundError:
            return 0
        except OSError as exc:
            raise UserError(f"cannot read the journal: {exc.strerror}", source=str(self.path)) from exc
        *whole, torn = data.split(b"\n")  # torn: what follows the last newline
        good = 0
        for number, raw in enumerate(whole, start=1):
            good += len(raw) + 1
            if not raw.strip():
                continue
            entry = _parse(raw)
            if entry is None:
                raise UserError(
                    "not a journal entry (expected a JSON object with 'key' and 'rows')",
                    source=str(self.path),
                    where=f"line {number}",
                )
            key, rows, made_on = entry
            if not any(r.get("result") == ERROR for r in rows):
                self._done[key] = rows
                self._made_on[key] = made_on
        if torn.strip():  # no newline after it: the write was cut off when the process died
            log.warning(
                "%s: dropping the incomplete last line %d; that job runs again", self.path, len(whole) + 1
            )
        return good


def _parse(raw: bytes) -> tuple[str, list[dict[str, Any]], dict[str, str] | None] | None:
    try:
        entry = json.loads(raw)
    except (UnicodeDecodeError, json.JSONDecodeError):
        return None
    if not isinstance(entry, dict):
        return None
    key, rows = entry.get("key"), entry.get("rows")
    if not isinstance(key, str) or not isinstance(rows, list) or not all(isinstance(r, dict) for r in rows):
        return None
    made_on = entry.get("machine")
    if not isinstance(made_on, dict) or not all(isinstance(v, str) for v in made_on.values()):
        made_on = None  # journals from before the field, or one edited by hand: the machine is unknown
    return key, rows, made_on
