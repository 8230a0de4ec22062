"""The occupancy grid as a ROS map_server / nav2 map: a YAML description plus a binary PGM.

The YAML holds ``image`` (the PGM, relative to the YAML), ``mode: trinary``,
``resolution`` (m per pixel), ``origin: [x, y, yaw]`` (the lower-left
pixel's corner in the map frame), ``negate: 0``, ``occupied_thresh`` and
``free_thresh``. The PGM (P5, 8 bit) has its first row at the top, that is
at the largest y, and reads 0 for a wall, 254 for free and 205 for unknown,
so map_server, nav2 and any image viewer open it as they open their own.

Only that small subset of YAML is read (``key: value`` lines, numbers,
plain or quoted strings, one flow list of numbers), by the few lines
below instead of a YAML library: PyYAML is not installed and the binary has
less than 5 MB to spare. Anything else in the file is an error that names
the file, the line and what is wrong; so is an image that is missing,
truncated, padded or of another size, and a map of another resolution or
rotated against the map frame. The caller logs the error and goes on
without the map.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pico.errors import MapFileError
from pico.mapping.grid import OccupancyGrid
from pico.mapping.grid_params import OccupancyConfig

# The trinary pixels and the thresholds that read them back as such: p = (255 - v) / 255,
# so 0 -> 1.0 (wall), 254 -> 0.004 (free) and 205 -> 0.196 (unknown: not below 0.196).
WALL_PIXEL, FREE_PIXEL, UNKNOWN_PIXEL = 0, 254, 205
OCCUPIED_THRESH, FREE_THRESH = 0.65, 0.196
YAML_LIMIT = 64 * 1024  # bytes: a map description is ~200; a bigger file is not one
REQUIRED = ("image", "resolution", "origin", "negate", "occupied_thresh", "free_thresh")
Scalar = float | str
Value = Scalar | list[float]


def save_map(grid: OccupancyGrid, yaml_path: Path) -> Path:
    """Write ``yaml_path`` and the PGM beside it (same stem); returns the PGM's path."""
    pgm_path = yaml_path.with_suffix(".pgm")
    pixels = trinary(grid)
    ny, nx = grid.shape
    header = f"P5\n# pico occupancy grid, {grid.resolution} m per pixel\n{nx} {ny}\n255\n".encode("ascii")
    pgm_path.write_bytes(header + np.ascontiguousarray(pixels[::-1]).tobytes())
    ox, oy = grid.origin
    yaml_path.write_text(
        f"image: {pgm_path.name}\n"
        "mode: trinary\n"
        f"resolution: {grid.resolution!r}\n"
        f"origin: [{ox!r}, {oy!r}, 0.0]\n"
        "negate: 0\n"
        f"occupied_thresh: {OCCUPIED_THRESH}\n"
        f"free_thresh: {FREE_THRESH}\n",
        encoding="utf-8",
    )
    return pgm_path


def trinary(grid: OccupancyGrid) -> npt.NDArray[np.uint8]:
    """The grid as map pixels (wall 0, free 254, unknown 205), indexed [iy, ix] like the grid."""
    pixels = np.full(grid.shape, UNKNOWN_PIXEL, dtype=np.uint8)
    pixels[grid.free()] = FREE_PIXEL
    pixels[grid.occupied()] = WALL_PIXEL
    return pixels


def load_map(yaml_path: Path, cfg: OccupancyConfig) -> OccupancyGrid:
    """The grid saved at ``yaml_path``; MapFileError for anything unreadable or made for another grid."""
    meta = _read_meta(yaml_path, cfg)
    pixels = _read_pgm(meta.image, cfg)
    grid = OccupancyGrid(cfg)
    # map_server's reading of a pixel, then a confident log-odds for what it says.
    p = (255.0 - pixels[::-1].astype(np.float64)) / 255.0
    logodds = np.zeros(p.shape, dtype=np.float32)
    logodds[p > meta.occupied_thresh] = cfg.logodds_max
    logodds[p < meta.free_thresh] = cfg.logodds_min
    grid.replace(meta.cell0, logodds)
    return grid


@dataclass(frozen=True, slots=True)
class _Meta:
    image: Path
    cell0: tuple[int, int]
    occupied_thresh: float
    free_thresh: float


def _read_meta(path: Path, cfg: OccupancyConfig) -> _Meta:
    src = str(path)
    try:
        with path.open("rb") as f:
            raw = f.read(YAML_LIMIT + 1)
    except OSError as exc:
        raise MapFileError(f"cannot read map file ({exc.strerror or exc})", source=src) from None
    if len(raw) > YAML_LIMIT:
        raise MapFileError(f"larger than {YAML_LIMIT} bytes: not a map description", source=src)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise MapFileError(f"not UTF-8 text (byte {exc.start})", source=src) from None
    table = parse_yaml_subset(text, src)
    for key in REQUIRED:
        if key not in table:
            raise MapFileError("missing key", source=src, where=key)
    image = _string(table, "image", src)
    mode = table.get("mode", "trinary")
    if mode != "trinary":
        raise MapFileError(f"mode {mode!r} is not supported (only trinary)", source=src, where="mode")
    resolution = _number(table, "resolution", src)
    if not math.isclose(resolution, cfg.resolution, rel_tol=1e-9):
        raise MapFileError(
            f"resolution {resolution} m does not match this configuration's {cfg.resolution} m",
            source=src,
            where="resolution",
        )
    origin = table["origin"]
    if not (isinstance(origin, list) and len(origin) == 3):
        raise MapFileError("expected [x, y, yaw]", source=src, where="origin")
    if not all(math.isfinite(v) for v in origin):
        raise MapFileError("not finite", source=src, where="origin")
    if origin[2] != 0.0:
        raise MapFileError(
            f"yaw {origin[2]} rad: the grid is axis aligned, yaw must be 0", source=src, where="origin"
        )
    cell0 = []
    for v in origin[:2]:
        c = v / cfg.resolution
        if abs(c) > 1e9 or abs(c - round(c)) > 1e-6:
            raise MapFileError(
                f"{v} m is not on this grid's {cfg.resolution} m lattice", source=src, where="origin"
            )
        cell0.append(round(c))
    if _number(table, "negate", src) != 0.0:
        raise MapFileError("only negate: 0 is supported", source=src, where="negate")
    occ, free = _number(table, "occupied_thresh", src), _number(table, "free_thresh", src)
    if not (0.0 < free < occ < 1.0):
        raise MapFileError(
            f"need 0 < free_thresh < occupied_thresh < 1, found {free} and {occ}",
            source=src,
            where="free_thresh",
        )
    image_path = Path(image) if Path(image).is_absolute() else path.parent / image
    return _Meta(image_path, (cell0[0], cell0[1]), occ, free)


def _string(table: dict[str, Value], key: str, src: str) -> str:
    v = table[key]
    if not isinstance(v, str) or not v:
        raise MapFileError("expected a file name", source=src, where=key)
    return v


def _number(table: dict[str, Value], key: str, src: str) -> float:
    v = table[key]
    if not isinstance(v, float) or not math.isfinite(v):
        raise MapFileError(f"expected a number, found {v!r}", source=src, where=key)
    return v


_LINE = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)[ \t]*:(?:[ \t]+(.*?))?[ \t]*")
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def parse_yaml_subset(text: str, src: str) -> dict[str, Value]:
    """``key: value`` lines (comments and blank lines skipped) into a dict; an error names the line."""
    table: dict[str, Value] = {}
    for n, line in enumerate(text.splitlines(), start=1):
        body = _strip_comment(line)
        if not body.strip():
            continue
        m = _LINE.fullmatch(body)
        if m is None:
            raise MapFileError("expected 'key: value'", source=src, where=f"line {n}")
        key, raw = m.group(1), m.group(2) or ""
        if key in table:
            raise MapFileError(f"{key!r} given twice", source=src, where=f"line {n}")
        table[key] = _value(raw, src, n)
    return table


def _strip_comment(line: str) -> str:
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1] in " \t"):
            return line[:i]
    return line


def _value(raw: str, src: str, n: int) -> Value:
    if raw.startswith("[") and raw.endswith("]"):
        items = [item.strip() for item in raw[1:-1].split(",")]
        if not all(_NUMBER.fullmatch(item) for item in items):
            raise MapFileError("expected a list of numbers", source=src, where=f"line {n}")
        return [float(item) for item in items]
    if len(raw) >= 2 and raw[0] == raw[-1] and raw[0] in "'\"":
        return raw[1:-1]
    if _NUMBER.fullmatch(raw):
        return float(raw)
    if not raw or raw[0] in "[]{}&*!|>'\"%@`,":
        raise MapFileError(f"unsupported value {raw!r}", source=src, where=f"line {n}")
    return raw


def _read_pgm(path: Path, cfg: OccupancyConfig) -> npt.NDArray[np.uint8]:
    """The pixels of a binary (P5) 8-bit PGM, row 0 at the top."""
    src = str(path)
    limit = int(cfg.max_side / cfg.resolution)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise MapFileError(f"cannot read map image ({exc.strerror or exc})", source=src) from None
    except ValueError:  # a NUL byte in the name
        raise MapFileError("cannot read map image (not a file name)", source=src) from None
    fields: list[int] = []
    pos = 2
    if data[:2] != b"P5":
        raise MapFileError("not a binary PGM (expected 'P5' at byte 0)", source=src)
    while len(fields) < 3:
        while pos < len(data) and (data[pos : pos + 1].isspace() or data[pos] == ord("#")):
            if data[pos] == ord("#"):
                end = data.find(b"\n", pos)
                pos = len(data) if end < 0 else end
            pos += 1
        start = pos
        while pos < len(data) and data[pos : pos + 1].isdigit():
            pos += 1
        if pos == start or pos - start > 9:
            raise MapFileError(f"bad PGM header at byte {start}", source=src)
        fields.append(int(data[start:pos]))
    width, height, maxval = fields
    if pos >= len(data) or not data[pos : pos + 1].isspace():
        raise MapFileError(f"bad PGM header at byte {pos}", source=src)
    pos += 1
    if maxval != 255:
        raise MapFileError(f"maxval {maxval}: expected an 8-bit image (255)", source=src)
    if not (0 < width <= limit and 0 < height <= limit):
        raise MapFileError(f"{width} x {height} pixels: a map is 1 to {limit} pixels a side", source=src)
    size = width * height
    if len(data) - pos != size:
        what = "truncated" if len(data) - pos < size else "trailing bytes"
        raise MapFileError(f"{what}: {len(data) - pos} pixel bytes for {width} x {height}", source=src)
    return np.frombuffer(data, dtype=np.uint8, count=size, offset=pos).reshape(height, width)
