"""What attempt 1 leaves attempt 2 besides the grid: the doors seen open and the outside seen.

The grid cannot hold either (a door is shut again in attempt 2; the outside
is never mapped: docs/strategy.md, "Restart"), so they go with the map file,
as two additive keys of its YAML, which map_server and nav2 ignore:

    pico_doors: [stand_x, stand_y, facing, x, y, ...]    five numbers a door (m, m, rad, m, m)
    pico_exits: [x, y, out_x, out_y, half, ...]          five numbers a sighting (m, m, m, m, rad)

in the map frame. A key is written only when it has entries (the map file's
YAML subset has no empty list). Read back, a key of the wrong shape or with
a number that is not finite is a MapFileError naming the file and the key;
the caller logs it and goes on without the notes, as with a bad map.
"""

from __future__ import annotations

import math
from dataclasses import astuple, dataclass
from pathlib import Path

from pico.errors import MapFileError
from pico.mapping.mapfile import parse_yaml_subset
from pico.strategy.way_out import DoorNote, Sighting

DOORS_KEY, EXITS_KEY = "pico_doors", "pico_exits"


@dataclass(frozen=True, slots=True)
class WayNotes:
    doors: tuple[DoorNote, ...] = ()
    seen: tuple[Sighting, ...] = ()

    @property
    def knows_a_way(self) -> bool:
        """Whether attempt 1 saw the outside (the way to it is the planner's, on the grid)."""
        return bool(self.seen)


def notes_yaml(notes: WayNotes) -> str:
    """The notes as the YAML lines to append to a map description ("" for none)."""
    lines = []
    for key, items in ((DOORS_KEY, notes.doors), (EXITS_KEY, notes.seen)):
        if items:
            numbers = [repr(float(v)) for item in items for v in astuple(item)]
            lines.append(f"{key}: [{', '.join(numbers)}]\n")
    return "".join(lines)


def save_notes(yaml_path: Path, notes: WayNotes) -> None:
    """Append the notes to the map description just saved at ``yaml_path``."""
    text = notes_yaml(notes)
    if text:
        with yaml_path.open("a", encoding="utf-8") as f:
            f.write(text)


def load_notes(yaml_path: Path) -> WayNotes:
    """The notes of the map description at ``yaml_path`` (none if it has no such keys)."""
    src = str(yaml_path)
    try:
        text = yaml_path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise MapFileError(f"cannot read map file ({exc})", source=src) from None
    table = parse_yaml_subset(text, src)
    doors = [DoorNote(*v) for v in _groups(table.get(DOORS_KEY), 5, src, DOORS_KEY)]
    seen = [Sighting(*v) for v in _groups(table.get(EXITS_KEY), 5, src, EXITS_KEY)]
    return WayNotes(tuple(doors), tuple(seen))


def _groups(value: object, size: int, src: str, key: str) -> list[list[float]]:
    if value is None:
        return []
    if not isinstance(value, list) or len(value) % size:
        raise MapFileError(f"expected a list of numbers, {size} per entry", source=src, where=key)
    if not all(math.isfinite(v) for v in value):
        raise MapFileError("not finite", source=src, where=key)
    return [value[i : i + size] for i in range(0, len(value), size)]
