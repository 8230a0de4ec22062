"""Pictures: a PNG of the right size, the trajectory where it was, the marks and the header."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageFont

from pico.cli import main
from pico.maze import World
from pico.telemetry import render as r
from pico.telemetry.commands import options, reference_path, world_png_paths
from pico.telemetry.readback import AttemptTrace, RunTrace, Track, read_run
from pico.telemetry.session import Telemetry
from sim.config import default_sim_run_config
from sim.formats import load_world
from tests.telemetry.simrun import run_attempt

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"
OPTIONS = r.RenderOptions(scale=50.0, margin=0.5, max_size=2000)


def corridor() -> World:
    return load_world(WORLDS / "tiny_corridor.toml", default_sim_run_config().sim)


def trace(world: World | None, report: dict[str, object] | None = None) -> RunTrace:
    s = np.linspace(0.0, 1.0, 200)
    truth = Track(10.0 * s, 3.0 * s, 0.3 * np.sin(math.pi * s), np.zeros_like(s))
    estimate = Track(10.0 * s, 3.0 * s, 0.3 * np.sin(math.pi * s) - 0.2, np.zeros_like(s))
    return RunTrace(
        source="test",
        run={"world": "tiny corridor", "strategy": "pledge", "seed": "4"},
        world=world,
        truth=truth,
        estimate=estimate,
        attempts=[AttemptTrace(1, 0.0, 10.0, report or {"result": "exited", "sim_time_s": 10.0})],
        nodes=[(3.5, 0.6, "corner"), (1.0, -0.6, "end")],
        doors=[(2.0, -0.55, 2.0, 0.55)],
        seen_walls=[(0.0, 0.6, 3.0, 0.6)],
    )


def projection_of(run: RunTrace) -> r.Projection:
    return r.layout(run, OPTIONS).projection


def test_size_follows_the_world_and_the_scale() -> None:
    world = corridor()
    run = trace(world)
    image = r.render(run, OPTIONS)
    x0, y0, x1, y1 = world.bbox()
    header = r.layout(run, OPTIONS).projection.top
    assert image.height == header + math.ceil((x1 - x0 + 1.0) * OPTIONS.scale)
    assert image.width == max(r.MIN_WIDTH, math.ceil((y1 - y0 + 1.0) * OPTIONS.scale))
    # The legend wraps to the width: its last swatch ends inside the image.
    last_x, _, label, _ = r.layout(run, OPTIONS).legend[-1]
    assert last_x + 14 + ImageFont.load_default(size=r.FONT_SIZE).getlength(label) <= image.width


def test_the_image_is_as_wide_as_the_longest_header_line() -> None:
    report: dict[str, object] = {"result": "timeout", "sim_time_s": 1200.0, "oracle_time_s": 285.3,
        "path_length_m": 498.6, "min_clearance_m": 0.19, "door_requests": 12, "collision_point": [12.25, -3.5]}  # fmt: skip
    run = trace(corridor(), report)
    font = ImageFont.load_default(size=r.FONT_SIZE)
    longest = max(font.getlength(line) for line in r.header_lines(run))
    assert longest > r.MIN_WIDTH  # the case: the corridor's map alone is narrower than the text
    assert r.render(run, OPTIONS).width >= longest + 2 * r.PAD


def test_the_true_path_is_drawn_where_it_went() -> None:
    run = trace(corridor())
    image = r.render(run, OPTIONS)
    proj = projection_of(run)
    # Skip the ends (start marker, the last point of the line) and check the middle of the path.
    for i in range(20, 180, 10):
        px, py = proj.point(float(run.truth.x[i]), float(run.truth.y[i]))
        assert image.getpixel((round(px), round(py))) == r.TRUTH, i
        ex, ey = proj.point(float(run.estimate.x[i]), float(run.estimate.y[i]))
        near = {image.getpixel((round(ex) + dx, round(ey) + dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1)}
        assert r.ESTIMATE in near, i  # a 2 px line: within a pixel of the point
    wall_x, wall_y = proj.point(2.0, 0.6)  # on the left wall of the corridor
    assert image.getpixel((round(wall_x), round(wall_y))) == r.WALL
    door_x, door_y = proj.point(2.0, -0.3)
    assert image.getpixel((round(door_x), round(door_y))) == r.DOOR_SEEN
    corner = proj.point(3.5, 0.6)
    assert image.getpixel((round(corner[0]), round(corner[1]))) == r.CORNER
    assert image.getpixel((2, 2)) == r.HEADER_BG


def test_a_collision_is_marked_and_named_in_the_header() -> None:
    report: dict[str, object] = {"result": "collision", "sim_time_s": 4.2, "collision_point": [1.5, -0.5]}
    run = trace(corridor(), report)
    assert "collision in 4.2 s" in r.header_lines(run)[1] and "(1.50, -0.50)" in r.header_lines(run)[1]
    image = r.render(run, OPTIONS)
    cx, cy = projection_of(run).point(1.5, -0.5)
    radius = max(6.0, 0.12 * OPTIONS.scale)
    ring = [
        image.getpixel((round(cx + radius * math.cos(a)), round(cy + radius * math.sin(a))))
        for a in np.linspace(0, 6.2, 24)
    ]
    assert sum(p == r.COLLISION for p in ring) >= 12


def test_a_real_run_draws_the_walls_it_saw() -> None:
    run = trace(None)
    image = r.render(run, OPTIONS)
    px, py = projection_of(run).point(1.5, 0.6)
    assert image.getpixel((round(px), round(py))) == r.SEEN_WALL
    assert r.header_lines(run)[0].startswith("pico: tiny corridor")


def test_world_command_renders_each_world(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    files = [WORLDS / "tiny_corridor.toml", WORLDS / "tiny_door.toml"]
    png = tmp_path / "w.png"
    assert main(["world", *[str(f) for f in files], "--render", str(png)]) == 0
    for out in world_png_paths(files, png):
        with Image.open(out) as image:
            assert image.format == "PNG"
            colours = {c for _, c in image.getcolors(maxcolors=1 << 16) or []}
            assert r.WALL in colours and r.REFERENCE in colours  # the maze and the oracle's way out
    assert "tiny corridor" in capsys.readouterr().out


def test_render_command_draws_a_recording(tmp_path: Path) -> None:
    cfg = default_sim_run_config()
    world = corridor()
    recording = tmp_path / "run.mcap"
    telemetry = Telemetry(cfg, record=recording, world=world, run_info={"world": world.name})
    attempt = run_attempt(world, cfg, time_budget=3.0, telemetry=telemetry)
    telemetry.close()
    png = tmp_path / "run.png"
    assert main(["render", str(recording), "-o", str(png)]) == 0
    with Image.open(png) as image:
        rgb = image.convert("RGB")
    run = read_run(recording)
    frame = r.layout(run, options(cfg), reference_path(world, cfg))
    assert (rgb.width, rgb.height) == (frame.width, frame.height)
    assert frame.lines[1].startswith(f"attempt 1: {attempt.report.result.value}")
    # The robot drove on from the start: the middle of its path is drawn blue.
    _, x_mid, y_mid, _ = attempt.trajectory[len(attempt.trajectory) // 2]
    assert x_mid > 0.2
    px, py = frame.projection.point(x_mid, y_mid)
    near = [rgb.getpixel((round(px) + dx, round(py) + dy)) for dx in (-1, 0, 1) for dy in (-1, 0, 1)]
    assert r.TRUTH in near


def test_a_missing_recording_is_the_users_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["render", str(tmp_path / "nope.mcap")]) == 2
    assert "nope.mcap: no such recording" in capsys.readouterr().err


def test_a_file_that_is_not_mcap_is_the_users_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(b"not an mcap file at all" * 10)
    assert main(["render", str(bad), "-o", str(tmp_path / "x.png")]) == 2
    assert "bad.mcap" in capsys.readouterr().err


@pytest.mark.parametrize("content", [b"", b"vm\n", b"\x89MCAP0\r\n", b"\x89MCAP0\r\n\x01\x02"])
def test_a_file_too_short_for_mcap_is_the_users_error(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes
) -> None:
    """Shorter than MCAP's header and footer: the reader's own unpacking failed with a traceback."""
    bad = tmp_path / "short.mcap"
    bad.write_bytes(content)
    assert main(["render", str(bad), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "short.mcap: not a" in err
    assert "Traceback" not in err


def test_render_command_draws_a_saved_map(tmp_path: Path) -> None:
    from pico.mapping.grid import OccupancyGrid
    from pico.mapping.mapfile import save_map

    cfg = default_sim_run_config()
    grid = OccupancyGrid(cfg.occupancy)
    logodds = np.zeros((40, 60), dtype=np.float32)  # 3 m along x, 2 m along y
    logodds[:, :30] = cfg.occupancy.logodds_min
    logodds[5, :] = cfg.occupancy.logodds_max
    grid.replace((0, 0), logodds)
    save_map(grid, tmp_path / "m.yaml")
    png = tmp_path / "m.png"
    assert main(["render", str(tmp_path / "m.yaml"), "-o", str(png)]) == 0
    image = Image.open(png).convert("RGB")
    scale = cfg.telemetry.render_scale * cfg.occupancy.resolution  # px per cell
    # Runs' orientation: +x up (60 cells -> rows), +y left (40 cells -> columns).
    assert image.size == (round(40 * scale), round(60 * scale))
    row_wall = (40 - 1 - 5 + 0.5) * scale  # grid row 5 (y = 0.25 m) is column 34 from the left
    assert image.getpixel((int(row_wall), int(10 * scale))) == r.WALL
    assert image.getpixel((int(10 * scale), int(50 * scale))) == r.BACKGROUND  # x = 0.45 m: free
    assert image.getpixel((int(10 * scale), int(10 * scale))) == r.MAP_UNKNOWN  # x = 2.5 m: unknown


def test_a_corrupt_map_is_the_users_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: nothing.pgm\n")
    assert main(["render", str(bad), "-o", str(tmp_path / "x.png")]) == 2
    err = capsys.readouterr().err
    assert "bad.yaml: resolution: missing key" in err and err.count("\n") == 1
