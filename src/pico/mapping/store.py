"""Where a run keeps its map between attempts and across a restart of the process: ``--map FILE.yaml``.

At a controller's start the file is loaded if it exists; when an attempt
ends the map is saved there (map_server format, ``mapfile.py``). A file
that is corrupt, truncated or made for another grid is logged at WARNING
with its one line (which names the file and what is wrong) and the run goes
on with an empty map; so does a map that cannot be written.
"""

from __future__ import annotations

import logging
from pathlib import Path

from pico.errors import MapFileError
from pico.mapping.grid import OccupancyGrid
from pico.mapping.grid_params import OccupancyConfig
from pico.mapping.mapfile import load_map, save_map

log = logging.getLogger("pico.mapping")


class MapStore:
    def __init__(self, path: Path, cfg: OccupancyConfig) -> None:
        self.path = path
        self.cfg = cfg

    def load(self) -> OccupancyGrid | None:
        """The saved map, or None (no file yet, or one that cannot be used: logged)."""
        if not self.path.exists():
            log.info("no saved map at %s yet: starting with an empty one", self.path)
            return None
        try:
            grid = load_map(self.path, self.cfg)
        except MapFileError as e:
            log.warning("%s; going on without a map", e)
            return None
        log.info("loaded the map %s (%d x %d cells)", self.path, grid.shape[1], grid.shape[0])
        return grid

    def save(self, grid: OccupancyGrid) -> None:
        if grid.shape[0] == 0:
            return  # nothing seen: keep whatever map is there
        try:
            save_map(grid, self.path)
        except OSError as e:
            log.warning("%s: cannot save the map: %s", self.path, e.strerror or e)
            return
        log.info("saved the map to %s", self.path)
