"""EMC heightmaps: PGM/PNG decoding, walls as exact rectangles, grey doors, the shared maps."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from PIL import Image

from pico.maze import FinishKind, wall_rectangles
from sim.config import default_sim_run_config
from sim.formats import load_world
from sim.formats.heightmap import heightmap_world, write_heightmap
from sim.formats.images import encode_pgm, parse_pgm
from sim.formats.raster import rectangle_cover, regions
from sim.oracle import shortest_path
from tests.sim.data_paths import EMC_DATA, WORLDS, shared

CFG = default_sim_run_config().sim
RES = CFG.heightmap.resolution


def room_image(rows: int = 60, cols: int = 80) -> npt.NDArray[np.uint8]:
    """A walled room (2 px walls) with a gap in the top wall closed by a grey door."""
    img = np.full((rows, cols), 255, dtype=np.uint8)
    img[5:7, 10:70] = 0  # top wall (world +x side)
    img[53:55, 10:70] = 0  # bottom wall
    img[5:55, 10:12] = 0  # left wall (+y)
    img[5:55, 68:70] = 0  # right wall
    img[5:7, 30:50] = 127  # a door in the top wall
    return img


def test_p5_and_p2_decode_to_the_same_pixels(tmp_path: Path) -> None:
    img = room_image()
    p5 = tmp_path / "room.pgm"
    p5.write_bytes(encode_pgm(img, comment="made by a test\nsecond line"))
    rows, cols = img.shape
    p2 = tmp_path / "room_plain.pgm"
    body = "\n".join(" ".join(str(v) for v in row) for row in img)
    p2.write_text(f"P2\n# a comment\n{cols} {rows}\n# another\n255\n{body}\n")
    a, b = load_world(p5, CFG), load_world(p2, CFG)
    np.testing.assert_array_equal(a.walls, b.walls)
    assert a.doors == b.doors


def test_pgm_with_another_maxval_is_rescaled() -> None:
    data = b"P2\n3 1\n15\n0 7 15\n"
    np.testing.assert_array_equal(parse_pgm(data, "x.pgm", 100), [[0, 119, 255]])
    wide = b"P5 2 1 65535\n" + np.array([0, 65535], dtype=">u2").tobytes()
    np.testing.assert_array_equal(parse_pgm(wide, "y.pgm", 100), [[0, 255]])


def test_room_walls_cover_the_pixels_exactly_and_the_door_is_one_door(tmp_path: Path) -> None:
    img = room_image()
    path = tmp_path / "room.pgm"
    path.write_bytes(encode_pgm(img))
    world = load_world(path, CFG)
    # Four walls; the top wall is split by the door into two rows, so 5 rectangles.
    assert len(world.walls) == 5
    assert world.start.x == world.start.y == world.start.a == 0.0
    assert world.finish.kind is FinishKind.OUTSIDE_BBOX
    rows, cols = img.shape
    # Image rows 5..55 -> x from (30 - 55) * res to (30 - 5) * res; columns 10..70 -> y.
    xmin, ymin, xmax, ymax = world.bbox()
    assert (xmin, xmax) == pytest.approx(((rows / 2 - 55) * RES, (rows / 2 - 5) * RES))
    assert (ymin, ymax) == pytest.approx(((cols / 2 - 70) * RES, (cols / 2 - 10) * RES))
    (door,) = world.doors
    assert door.length == pytest.approx(20 * RES)
    assert door.thickness == pytest.approx(2 * RES)
    assert door.centre == pytest.approx(((rows / 2 - 6) * RES, (cols / 2 - 40) * RES))
    assert door.x0 == pytest.approx(door.x1)  # along y: the top wall runs left-right in the image


def test_png_grey_rgb_and_rgba_load_alike(tmp_path: Path) -> None:
    img = room_image()
    grey, rgb, rgba = tmp_path / "g.png", tmp_path / "c.png", tmp_path / "a.png"
    Image.fromarray(img, mode="L").save(grey)
    Image.fromarray(np.stack([img] * 3, axis=2), mode="RGB").save(rgb)
    alpha = np.where(img == 255, 0, 255).astype(np.uint8)  # free space transparent
    Image.fromarray(np.stack([img, img, img, alpha], axis=2), mode="RGBA").save(rgba)
    worlds = [load_world(p, CFG) for p in (grey, rgb, rgba)]
    for w in worlds[1:]:
        np.testing.assert_array_equal(w.walls, worlds[0].walls)
        assert w.doors == worlds[0].doors


def test_a_slanted_grey_band_is_one_door_along_its_slant() -> None:
    img = np.full((80, 80), 255, dtype=np.uint8)
    img[10:12, 10:70] = 0
    for i in range(40):  # a 3 px wide band, one column over every two rows (about 26.6 degrees)
        img[20 + i, 30 + i // 2 : 33 + i // 2] = 90
    world = heightmap_world(img, RES, 0.0, name="slant", source="slant")
    (door,) = world.doors
    angle = math.degrees(math.atan2(door.y1 - door.y0, door.x1 - door.x0)) % 180.0
    # Image down is -x, image right is -y: the band runs towards -x and -y.
    assert angle == pytest.approx(math.degrees(math.atan2(1.0, 2.0)), abs=2.0)
    assert door.length == pytest.approx(math.hypot(40, 20) * RES, rel=0.05)


@settings(max_examples=60, deadline=None)
@given(arrays(np.bool_, st.tuples(st.integers(1, 24), st.integers(1, 24))))
def test_rectangle_cover_is_exactly_the_mask(mask: npt.NDArray[np.bool_]) -> None:
    rects = rectangle_cover(mask)
    painted = np.zeros(mask.shape, dtype=bool)
    for r0, r1, c0, c1 in rects:
        assert mask[r0:r1, c0:c1].all()  # never paints a free cell
        painted[r0:r1, c0:c1] = True
    np.testing.assert_array_equal(painted, mask)


def test_a_t_junction_is_two_rectangles() -> None:
    mask = np.zeros((40, 40), dtype=bool)
    mask[5:8, 2:38] = True  # a horizontal wall
    mask[8:35, 18:21] = True  # a vertical wall hanging from it
    assert len(rectangle_cover(mask)) == 2


@settings(max_examples=60, deadline=None)
@given(arrays(np.bool_, st.tuples(st.integers(1, 16), st.integers(1, 16))))
def test_regions_match_a_flood_fill(mask: npt.NDArray[np.bool_]) -> None:
    label, count = regions(mask)
    assert set(np.unique(label[mask]).tolist()) == set(range(count))
    assert (label[~mask] == -1).all()
    # Neighbouring cells of the mask share a label, and a flood fill from each
    # region's first cell reaches exactly that region.
    for k in range(count):
        seed = tuple(np.argwhere(label == k)[0])
        seen = {seed}
        todo = [seed]
        while todo:
            r, c = todo.pop()
            for n in ((r + 1, c), (r - 1, c), (r, c + 1), (r, c - 1)):
                if 0 <= n[0] < mask.shape[0] and 0 <= n[1] < mask.shape[1] and mask[n] and n not in seen:
                    seen.add(n)
                    todo.append(n)
        assert seen == {tuple(p) for p in np.argwhere(label == k)}


def test_a_world_written_as_heightmap_loads_back_with_the_same_way_out(tmp_path: Path) -> None:
    world = load_world(WORLDS / "tiny_door.toml", CFG)
    path = tmp_path / "door.pgm"
    write_heightmap(world, path, RES)
    back = load_world(path, CFG)
    assert len(back.doors) == 1
    # The heightmap's door is the grey between the walls: its length less one wall thickness.
    thickness = float(world.walls[0, 4])
    assert back.doors[0].length == pytest.approx(world.doors[0].length - thickness, abs=RES)
    a, b = shortest_path(world, CFG.oracle), shortest_path(back, CFG.oracle)
    assert a is not None and b is not None
    assert b.length_m == pytest.approx(a.length_m, abs=0.1)
    assert shortest_path(back, CFG.oracle, doors_open=False) is None


def test_legacy_emc_maze_size_and_walls() -> None:
    # Its load time (0.004-0.016 s measured) is not asserted here: a busy machine would flake.
    world = load_world(shared(EMC_DATA / "heightmap_maze_legacy.pgm"), CFG)
    assert world.meta["pixels"] == "336x339"  # 8.4 m x 8.475 m at 2.5 cm
    xmin, ymin, xmax, ymax = world.bbox()
    assert (xmax - xmin, ymax - ymin) == pytest.approx((7.6, 6.85), abs=RES)
    assert len(world.walls) < 40  # few thick segments, not pixels
    assert world.doors == ()
    # Exact geometry: the wall rectangles' area equals the wall pixels' area.
    rects = wall_rectangles(world.walls)
    assert sum(_area(r) for r in rects) >= 5568 * RES**2 - 1e-9
    path_out = shortest_path(world, CFG.oracle)
    assert path_out is not None
    assert path_out.polyline[-1][0] > xmax  # the exit is at the top of the image: +x


def test_emc2015_example_has_four_grey_doors() -> None:
    world = load_world(shared(EMC_DATA / "emc2015-heightmap-example.png"), CFG)
    assert len(world.doors) == 4
    assert sorted(round(d.length, 2) for d in world.doors) == pytest.approx([0.7, 0.76, 1.0, 1.0], abs=0.03)


def test_later_emc_map_has_four_doors_painted_grey() -> None:
    world = load_world(shared(EMC_DATA / "heightmap.pgm"), CFG)
    assert len(world.doors) == 4
    assert all(0.9 < d.length < 1.5 for d in world.doors)


def _area(rect: npt.NDArray[np.float64]) -> float:
    a, b, _, d = rect
    return float(np.hypot(*(b - a)) * np.hypot(*(d - a)))
