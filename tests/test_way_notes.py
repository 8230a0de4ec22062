"""The doors and the outside seen, kept with the map file as additive YAML keys."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pico.config import default_config
from pico.errors import MapFileError
from pico.mapping.grid import OccupancyGrid
from pico.mapping.mapfile import load_map, save_map
from pico.strategy.way_out import DoorNote, Sighting
from pico.way_notes import WayNotes, load_notes, save_notes

CFG = default_config().occupancy
NOTES = WayNotes((DoorNote(1.0, 2.0, -1.5, 1.05, 1.4),), (Sighting(0.5, 0.5, 4.0, 0.25, 0.2),))


def saved(tmp_path: Path) -> Path:
    grid = OccupancyGrid(CFG)
    logodds = np.zeros((20, 30), dtype=np.float32)
    logodds[5, :] = CFG.logodds_max
    logodds[6:, :] = CFG.logodds_min
    grid.replace((-10, -4), logodds)
    path = tmp_path / "map.yaml"
    save_map(grid, path)
    return path


def test_the_notes_survive_the_map_file_which_still_loads_as_a_map(tmp_path: Path) -> None:
    path = saved(tmp_path)
    assert load_notes(path) == WayNotes()  # a map without notes
    save_notes(path, NOTES)
    assert load_notes(path) == NOTES
    assert load_map(path, CFG).shape == (20, 30)  # map readers ignore the extra keys


@pytest.mark.parametrize(
    ("line", "key"),
    [
        ("pico_doors: [1.0, 2.0, 3.0]", "pico_doors"),
        ("pico_exits: [1, 2, 3, 4, 1e999]", "pico_exits"),
        ("pico_exits: 3.0", "pico_exits"),
    ],
)
def test_a_bad_note_is_one_line_naming_the_file_and_the_key(tmp_path: Path, line: str, key: str) -> None:
    path = saved(tmp_path)
    with path.open("a", encoding="utf-8") as f:
        f.write(line + "\n")
    with pytest.raises(MapFileError) as err:
        load_notes(path)
    assert str(err.value).startswith(f"{path}: {key}: ") and "\n" not in str(err.value)
