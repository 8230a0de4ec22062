"""World files: one entry point that picks the format, and one check that a world is usable.

Formats: EMC heightmaps (``.pgm``, ``.png``), pico TOML worlds (``.toml``) and
micromouse text mazes (``.txt``, ``.maz``). A file with another name is
recognised by its first bytes.
"""

from __future__ import annotations

from pathlib import Path

from pico.errors import WorldError
from pico.maze import World
from sim.config import SimConfig
from sim.formats.heightmap import load_heightmap
from sim.formats.images import is_pgm, is_png
from sim.formats.micromouse import load_micromouse
from sim.formats.pico_toml import load_pico_world
from sim.formats.validate import validate_world

__all__ = ["load_world", "validate_world"]


def load_world(path: Path, cfg: SimConfig) -> World:
    """Load any supported world file. Raises WorldError naming the file (and line or pixel)."""
    kind = _format_of(path)
    if kind == "heightmap":
        return load_heightmap(path, cfg.heightmap)
    if kind == "micromouse":
        return load_micromouse(path, cfg.micromouse)
    return load_pico_world(path)


def _format_of(path: Path) -> str:
    suffix = path.suffix.lower()
    if suffix in (".pgm", ".png"):
        return "heightmap"
    if suffix in (".txt", ".maz"):
        return "micromouse"
    if suffix == ".toml":
        return "pico"
    try:
        with path.open("rb") as f:
            head = f.read(64)
    except OSError as exc:
        raise WorldError(f"cannot read the world file ({exc.strerror})", source=str(path)) from None
    if is_pgm(head) or is_png(head):
        return "heightmap"
    if head.lstrip().startswith(b"o---") or head.lstrip().startswith(b"o   "):
        return "micromouse"
    if head.strip():
        return "pico"
    raise WorldError("empty file: not a world (heightmap, micromouse maze or pico TOML)", source=str(path))
