"""Greyscale images in and out: a small PGM (P2/P5) reader and writer, PNG via Pillow.

Every reader returns an (rows, cols) uint8 array, row 0 at the top of the
image, 0 = black, 255 = white, whatever the file's bit depth or colour model.
"""

from __future__ import annotations

import re
import struct
import warnings
from pathlib import Path

import numpy as np
import numpy.typing as npt

from pico.errors import WorldError

GreyImage = npt.NDArray[np.uint8]

_PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
_HEADER_TOKEN = re.compile(rb"\s*(?:#[^\n]*\n\s*)*(\S+)")


def is_pgm(data: bytes) -> bool:
    return data[:2] in (b"P2", b"P5")


def is_png(data: bytes) -> bool:
    return data.startswith(_PNG_MAGIC)


def read_grey_image(path: Path, max_pixels: int) -> GreyImage:
    """A PGM or PNG file as grey levels, chosen by content rather than by name.

    An image whose header claims more than ``max_pixels`` is refused before
    its raster is decoded, so a corrupt or hostile header cannot make the
    loader allocate gigabytes.
    """
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise WorldError(f"cannot read the image ({exc.strerror})", source=str(path)) from None
    if is_pgm(data):
        return parse_pgm(data, str(path), max_pixels)
    if is_png(data):
        return parse_png(path, max_pixels)
    raise WorldError("not a PGM (P2/P5) or PNG image", source=str(path))


def parse_pgm(data: bytes, source: str, max_pixels: int) -> GreyImage:
    """Decode a plain (P2) or raw (P5) PGM; maxval other than 255 is rescaled to 0..255."""
    magic = data[:2]
    pos = 2
    header: list[int] = []
    for name in ("width", "height", "maxval"):
        m = _HEADER_TOKEN.match(data, pos)
        if m is None or not m.group(1).isdigit():
            found = "end of file" if m is None else repr(m.group(1)[:20].decode("latin-1"))
            raise WorldError(f"PGM header: expected the {name}, found {found}", source=source)
        header.append(int(m.group(1)))
        pos = m.end()
    cols, rows, maxval = header
    if cols == 0 or rows == 0 or not 0 < maxval < 65536:
        raise WorldError(f"PGM header: bad size {cols}x{rows} or maxval {maxval}", source=source)
    count = rows * cols
    _check_size(cols, rows, max_pixels, source)
    if magic == b"P5":
        pos += 1  # exactly one whitespace byte separates the header from the raster
        dtype = np.dtype(">u2") if maxval > 255 else np.dtype(np.uint8)
        raster = data[pos : pos + count * dtype.itemsize]
        if len(raster) < count * dtype.itemsize:
            raise WorldError(
                f"PGM raster truncated: {len(raster) // dtype.itemsize} of {count} pixels", source=source
            )
        values = np.frombuffer(raster, dtype=dtype).astype(np.int64)
    else:
        text = re.sub(rb"#[^\n]*", b" ", data[pos:])
        tokens = text.split()
        if len(tokens) < count:
            raise WorldError(f"PGM raster truncated: {len(tokens)} of {count} pixels", source=source)
        try:
            values = np.array(tokens[:count]).astype(np.int64)
        except ValueError:
            bad = next(i for i, t in enumerate(tokens[:count]) if not t.isdigit())
            raise WorldError(
                f"pixel ({bad % cols}, {bad // cols}): not a number: {tokens[bad][:20].decode('latin-1')!r}",
                source=source,
            ) from None
    over = np.flatnonzero(values > maxval)
    if over.size:
        i = int(over[0])
        raise WorldError(
            f"pixel ({i % cols}, {i // cols}): value {values[i]} exceeds maxval {maxval}", source=source
        )
    grey = values if maxval == 255 else np.rint(values * (255.0 / maxval))
    return grey.astype(np.uint8).reshape(rows, cols)


def _check_size(cols: int, rows: int, max_pixels: int, source: str) -> None:
    if cols * rows > max_pixels:
        raise WorldError(
            f"image header claims {cols}x{rows} pixels, more than sim.heightmap.max_pixels ({max_pixels})",
            source=source,
        )


def parse_png(path: Path, max_pixels: int) -> GreyImage:
    """Decode a PNG of any colour model into grey levels; transparency counts as white (free)."""
    from PIL import Image, UnidentifiedImageError  # imported here: only PNG worlds need Pillow

    try:
        with warnings.catch_warnings():
            # Pillow's own decompression-bomb limit is far above max_pixels: ours speaks first.
            warnings.simplefilter("ignore", Image.DecompressionBombWarning)
            img = Image.open(path)  # reads the header only
        with img:
            _check_size(img.width, img.height, max_pixels, str(path))
            img.load()
            if img.mode in ("I", "I;16", "I;16B", "I;16L", "F"):
                wide = np.asarray(img, dtype=np.float64)
                scale = 255.0 / 65535.0 if wide.max(initial=0.0) > 255.0 else 1.0
                return np.clip(np.rint(wide * scale), 0, 255).astype(np.uint8)
            if "A" in img.getbands() or "transparency" in img.info:
                rgba = img.convert("RGBA")
                white = Image.new("RGBA", rgba.size, (255, 255, 255, 255))
                return np.asarray(Image.alpha_composite(white, rgba).convert("L"), dtype=np.uint8).copy()
            return np.asarray(img.convert("L"), dtype=np.uint8).copy()
    except Image.DecompressionBombError:
        raise WorldError(
            f"image header claims more pixels than sim.heightmap.max_pixels ({max_pixels})", source=str(path)
        ) from None
    except (OSError, UnidentifiedImageError, ValueError, SyntaxError, EOFError, struct.error) as exc:
        # Pillow reports a broken PNG chunk as SyntaxError and a short read as struct.error
        raise WorldError(f"cannot decode the PNG image ({exc})", source=str(path)) from None


def encode_pgm(grey: GreyImage, comment: str = "") -> bytes:
    """A raw (P5) PGM with maxval 255."""
    rows, cols = grey.shape
    lines = [b"P5"]
    lines += [b"# " + line.encode("utf-8") for line in comment.splitlines()]
    lines.append(f"{cols} {rows}".encode())
    lines.append(b"255")
    return b"\n".join(lines) + b"\n" + np.ascontiguousarray(grey, dtype=np.uint8).tobytes()
