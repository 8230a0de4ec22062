"""pico's own world files (TOML): walls, doors, a start pose and a finish, in metres.

See docs/worlds.md for the format with an example. Every error names the
file and the key (TOML syntax errors also the line), and unknown keys are
errors so that a typo cannot silently drop a wall.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from pico.errors import WorldError
from pico.maze import Door, Finish, FinishKind, World
from pico.types import FloatArray, Pose2D

_TOP_KEYS = {"name", "thickness", "walls", "doors", "start", "finish"}
_START_KEYS = {"x", "y", "heading_deg"}
_FINISH_KEYS = {"kind", "margin", "from", "to"}


def load_pico_world(path: Path) -> World:
    source = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise WorldError(f"cannot read the world file ({exc.strerror})", source=source) from None
    except UnicodeDecodeError:
        raise WorldError("not a UTF-8 text file", source=source) from None
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise WorldError(f"not valid TOML: {exc}", source=source) from None
    except RecursionError:  # tomllib recurses per nesting level
        raise WorldError("not valid TOML: nested too deeply", source=source) from None
    return world_from_table(table, source, default_name=path.stem)


def world_from_table(table: Mapping[str, Any], source: str, default_name: str) -> World:
    _known(table, _TOP_KEYS, "", source)
    name = table.get("name", default_name)
    if not isinstance(name, str):
        raise WorldError("expected a string", source=source, where="name")
    thickness = _number(table.get("thickness", 0.05), "thickness", source, positive=True)
    walls = _segments(table.get("walls"), "walls", thickness, source)
    if walls.shape[0] == 0:
        raise WorldError("a world needs at least one wall", source=source, where="walls")
    doors = tuple(
        Door(*(float(v) for v in row))
        for row in _segments(table.get("doors", []), "doors", thickness, source)
    )
    return World(
        name=name,
        walls=walls,
        doors=doors,
        start=_start(table.get("start"), source),
        finish=_finish(table.get("finish"), source),
        source=source,
        meta={"format": "pico"},
    )


def _known(table: Mapping[str, Any], keys: set[str], prefix: str, source: str) -> None:
    for key in table:
        if key not in keys:
            raise WorldError(
                f"unknown key (expected one of: {', '.join(sorted(keys))})", source=source, where=prefix + key
            )


def _number(value: Any, where: str, source: str, *, positive: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise WorldError(f"expected a finite number, found {value!r}", source=source, where=where)
    if positive and value <= 0:
        raise WorldError(f"expected a number > 0, found {value!r}", source=source, where=where)
    return float(value)


def _segments(value: Any, key: str, thickness: float, source: str) -> FloatArray:
    """``[[x0, y0, x1, y1], [x0, y0, x1, y1, thickness], ...]`` as (N, 5) rows."""
    if value is None:
        raise WorldError(
            "missing: an array of [x0, y0, x1, y1] or [x0, y0, x1, y1, thickness]", source=source, where=key
        )
    if not isinstance(value, list):
        raise WorldError("expected an array of segments", source=source, where=key)
    rows = []
    for i, item in enumerate(value):
        where = f"{key}[{i}]"
        if not isinstance(item, list) or len(item) not in (4, 5):
            raise WorldError(
                f"expected [x0, y0, x1, y1] or [x0, y0, x1, y1, thickness], found {item!r}",
                source=source,
                where=where,
            )
        numbers = [_number(v, where, source) for v in item]
        if len(numbers) == 4:
            numbers.append(thickness)
        elif numbers[4] <= 0:
            raise WorldError(f"thickness must be > 0, found {numbers[4]!r}", source=source, where=where)
        rows.append(numbers)
    return np.array(rows, dtype=np.float64).reshape(-1, 5)


def _start(value: Any, source: str) -> Pose2D:
    if value is None:
        raise WorldError("no start: add a [start] table with x, y and heading_deg", source=source)
    if not isinstance(value, Mapping):
        raise WorldError("expected a table", source=source, where="start")
    _known(value, _START_KEYS, "start.", source)
    for key in ("x", "y"):
        if key not in value:
            raise WorldError("missing", source=source, where=f"start.{key}")
    return Pose2D(
        _number(value["x"], "start.x", source),
        _number(value["y"], "start.y", source),
        math.radians(_number(value.get("heading_deg", 0.0), "start.heading_deg", source)),
    )


def _finish(value: Any, source: str) -> Finish:
    if value is None:
        return Finish(FinishKind.OUTSIDE_BBOX)
    if not isinstance(value, Mapping):
        raise WorldError("expected a table", source=source, where="finish")
    _known(value, _FINISH_KEYS, "finish.", source)
    kind = value.get("kind", "outside_bbox")
    if kind == "outside_bbox":
        for key in ("from", "to"):
            if key in value:
                raise WorldError("only a line finish has end points", source=source, where=f"finish.{key}")
        margin = _number(value.get("margin", 0.0), "finish.margin", source)
        return Finish(FinishKind.OUTSIDE_BBOX, margin=margin)
    if kind == "line":
        if "margin" in value:
            raise WorldError("only an outside_bbox finish has a margin", source=source, where="finish.margin")
        a, b = (_point(value.get(key), f"finish.{key}", source) for key in ("from", "to"))
        if a == b:
            raise WorldError("the finish line has zero length", source=source, where="finish")
        return Finish(FinishKind.LINE, a=a, b=b)
    raise WorldError(f"expected 'outside_bbox' or 'line', found {kind!r}", source=source, where="finish.kind")


def _point(value: Any, where: str, source: str) -> tuple[float, float]:
    if value is None:
        raise WorldError(
            "missing: a line finish needs from = [x, y] and to = [x, y]", source=source, where=where
        )
    if not isinstance(value, list) or len(value) != 2:
        raise WorldError(f"expected [x, y], found {value!r}", source=source, where=where)
    return (_number(value[0], where, source), _number(value[1], where, source))


def world_to_toml(world: World, header: str = "") -> str:
    """The world as a pico TOML file (coordinates to 0.1 mm); ``header`` becomes leading comments."""
    out = [f"# {line}".rstrip() for line in header.splitlines()]
    out.append(f"name = {_quote(world.name)}")
    thickness = float(world.walls[0, 4]) if len(world.walls) else 0.05
    out.append(f"thickness = {_num(thickness)}")
    out.append("walls = [")
    out += [f"  [{_seg(row, thickness)}]," for row in world.walls]
    out.append("]")
    out.append("doors = [")
    out += [f"  [{_seg((d.x0, d.y0, d.x1, d.y1, d.thickness), thickness)}]," for d in world.doors]
    out.append("]")
    out.append("")
    out.append("[start]")
    out.append(f"x = {_num(world.start.x)}")
    out.append(f"y = {_num(world.start.y)}")
    out.append(f"heading_deg = {_num(math.degrees(world.start.a))}")
    out.append("")
    out.append("[finish]")
    out.append(f'kind = "{world.finish.kind.value}"')
    if world.finish.kind is FinishKind.LINE:
        out.append(f"from = [{_num(world.finish.a[0])}, {_num(world.finish.a[1])}]")
        out.append(f"to = [{_num(world.finish.b[0])}, {_num(world.finish.b[1])}]")
    else:
        out.append(f"margin = {_num(world.finish.margin)}")
    return "\n".join(out) + "\n"


def _seg(values: Any, thickness: float) -> str:
    """x0, y0, x1, y1 and the thickness only where it differs from the file's default."""
    numbers = [float(v) for v in values]
    if numbers[4] == thickness:
        numbers = numbers[:4]
    return ", ".join(_num(v) for v in numbers)


def _num(v: float) -> str:
    text = f"{round(v, 4):.4f}".rstrip("0")
    text = text + "0" if text.endswith(".") else text
    return "0.0" if text == "-0.0" else text


def _quote(s: str) -> str:
    return '"' + s.replace("\\", "\\\\").replace('"', '\\"') + '"'
