"""Map files: a round trip, the nav2 conventions, and every corrupt or mismatched file rejected in one line."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pico.errors import MapFileError
from pico.mapping.grid import OccupancyGrid
from pico.mapping.mapfile import load_map, save_map
from sim.config import default_sim_run_config
from tests.mapping.scenes import cell_centres, mapped, world_of

CFG = default_sim_run_config()
OCC = CFG.occupancy
HEADER = b"P5\n4 3\n255\n"


@pytest.fixture(scope="module")
def grid() -> OccupancyGrid:
    world = world_of(3, CFG)
    return mapped(world, CFG, cell_centres(world, CFG)[:6])


@pytest.fixture
def saved(tmp_path: Path, grid: OccupancyGrid) -> Path:
    path = tmp_path / "maze.yaml"
    save_map(grid, path)
    return path


def test_a_map_round_trips(saved: Path, grid: OccupancyGrid) -> None:
    back = load_map(saved, OCC)
    assert back.shape == grid.shape
    assert back.origin == pytest.approx(grid.origin, abs=1e-12)
    assert (back.occupied() == grid.occupied()).all()
    assert (back.free() == grid.free()).all()
    assert (back.known() == (grid.occupied() | grid.free())).all()


def test_the_files_follow_map_server(saved: Path, grid: OccupancyGrid) -> None:
    text = saved.read_text()
    for key in (
        "image: maze.pgm",
        "mode: trinary",
        "resolution: 0.05",
        "negate: 0",
        "occupied_thresh: 0.65",
        "free_thresh: 0.196",
    ):
        assert key in text
    ox, oy = grid.origin
    assert f"origin: [{ox!r}, {oy!r}, 0.0]" in text
    data = saved.with_suffix(".pgm").read_bytes()
    ny, nx = grid.shape
    header = f"{nx} {ny}\n255\n".encode()
    assert data.startswith(b"P5\n") and header in data
    pixels = np.frombuffer(data[data.index(header) + len(header) :], dtype=np.uint8).reshape(ny, nx)
    assert set(np.unique(pixels)) <= {0, 205, 254}
    # Walls 0, free 254, unknown 205; the image's first row is the map's top (largest y).
    expected = np.full(grid.shape, 205, dtype=np.uint8)
    expected[grid.free()] = 254
    expected[grid.occupied()] = 0
    assert (pixels == expected[::-1]).all()


def _edit_yaml(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new))


YAML_CASES = [
    ("resolution: 0.05\n", "", "resolution: missing key"),
    ("image: maze.pgm", "image: gone.pgm", "gone.pgm: cannot read map image"),
    ("resolution: 0.05", "resolution: 0.1", "resolution 0.1 m does not match"),
    ("resolution: 0.05", "resolution: fine", "expected a number"),
    ("mode: trinary", "mode: scale", "mode 'scale' is not supported"),
    ("negate: 0", "negate: 1", "only negate: 0"),
    (", 0.0]", ", 0.3]", "yaw must be 0"),
    (", 0.0]", "]", "expected [x, y, yaw]"),
    ("origin: [", "origin: [0.013, ", "expected [x, y, yaw]"),
    ("free_thresh: 0.196", "free_thresh: 0.9", "need 0 < free_thresh < occupied_thresh < 1"),
    ("negate: 0\n", "negate: 0\nnegate: 0\n", "given twice"),
    ("mode: trinary\n", "mode trinary\n", "line 2: expected 'key: value'"),
    ("mode: trinary\n", "mode: {a: 1}\n", "unsupported value"),
    ("origin: [", "origin: [x, ", "expected a list of numbers"),
]


@pytest.mark.parametrize(("old", "new", "message"), YAML_CASES, ids=[c[2] for c in YAML_CASES])
def test_a_bad_description_is_rejected_in_one_line(saved: Path, old: str, new: str, message: str) -> None:
    _edit_yaml(saved, old, new)
    with pytest.raises(MapFileError) as err:
        load_map(saved, OCC)
    text = str(err.value)
    assert message in text and "\n" not in text
    assert text.startswith(str(saved.parent))


def test_an_origin_off_this_grids_lattice_is_rejected(saved: Path, grid: OccupancyGrid) -> None:
    ox = grid.origin[0]
    _edit_yaml(saved, f"[{ox!r}, ", f"[{ox + 0.013!r}, ")
    with pytest.raises(MapFileError, match="lattice"):
        load_map(saved, OCC)


def _image(saved: Path) -> Path:
    return saved.with_suffix(".pgm")


PGM_CASES = [
    (lambda b: b[:-1], "truncated"),
    (lambda b: b[: len(b) // 2], "truncated"),
    (lambda b: b + b"\x00\x00", "trailing bytes"),
    (lambda b: b"P2" + b[2:], "not a binary PGM"),
    (lambda b: b[:10], "bad PGM header"),
    (lambda b: b"", "not a binary PGM"),
    (lambda b: b.replace(b"\n255\n", b"\n65535\n", 1), "expected an 8-bit image"),
]


@pytest.mark.parametrize(
    ("corrupt", "message"), PGM_CASES, ids=[f"{i}-{c[1]}" for i, c in enumerate(PGM_CASES)]
)
def test_a_corrupt_image_is_rejected_in_one_line(saved: Path, corrupt: object, message: str) -> None:
    img = _image(saved)
    img.write_bytes(corrupt(img.read_bytes()))  # type: ignore[operator]
    with pytest.raises(MapFileError) as err:
        load_map(saved, OCC)
    assert message in str(err.value) and "maze.pgm" in str(err.value) and "\n" not in str(err.value)


def test_an_image_too_big_for_this_grid_is_rejected(saved: Path) -> None:
    small = dataclasses.replace(OCC, max_side=2.0)
    with pytest.raises(MapFileError, match="a map is 1 to 40 pixels a side"):
        load_map(saved, small)


def test_a_description_that_is_not_text_is_rejected(saved: Path) -> None:
    saved.write_bytes(b"image: m\xff.pgm\n")
    with pytest.raises(MapFileError, match="not UTF-8 text"):
        load_map(saved, OCC)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.one_of(st.binary(max_size=400), st.text(max_size=400).map(str.encode)))
def test_any_bytes_as_a_description_give_a_map_file_error(tmp_path: Path, data: bytes) -> None:
    path = tmp_path / "fuzz.yaml"
    path.write_bytes(data)
    with pytest.raises(MapFileError):
        load_map(path, OCC)


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.binary(max_size=400), keep=st.integers(0, len(HEADER)))
def test_any_bytes_as_an_image_give_a_grid_or_a_map_file_error(
    tmp_path: Path, data: bytes, keep: int
) -> None:
    path = tmp_path / "fuzz.yaml"
    path.write_text(
        "image: fuzz.pgm\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n"
    )
    # A prefix of a valid header before the bytes, so the fuzzing also reaches the size and pixel checks.
    (tmp_path / "fuzz.pgm").write_bytes(HEADER[:keep] + data)
    try:
        grid = load_map(path, OCC)
    except MapFileError as err:
        assert "\n" not in str(err)
    else:
        assert grid.shape[0] * grid.shape[1] > 0
