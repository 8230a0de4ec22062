"""TOML -> frozen dataclasses, with errors that name the file, the key, what was
expected and what was found.

Layers are merged in order (the shipped config.toml, then ``--config FILE``,
then each ``--set key=value``); every leaf remembers which layer set it, so an
error points at the file or the override the user must change.
"""

from __future__ import annotations

import dataclasses
import math
import tomllib
import types
import typing
from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal, TypeVar, get_args, get_origin

from pico.errors import ConfigError

T = TypeVar("T")


def bounded(lo: float | None = None, hi: float | None = None) -> Any:
    """A dataclass field whose value must lie in [lo, hi] (either side optional)."""
    return dataclasses.field(metadata={"lo": lo, "hi": hi})


def shared(table: str) -> Any:
    """A dataclass field built from the top-level table ``table``, not from its own section.

    For a value several sections need (PICO's footprint): it is written once,
    and every section that declares the field gets the same one.
    """
    return dataclasses.field(metadata={"shared": table})


@dataclasses.dataclass(slots=True)
class Layers:
    """The merged raw tables plus, for every leaf key path, where it came from."""

    data: dict[str, Any] = dataclasses.field(default_factory=dict)
    origin: dict[str, str] = dataclasses.field(default_factory=dict)

    def add(self, table: Mapping[str, Any], source: str, prefix: str = "") -> None:
        _merge(self.data, table, source, self.origin, prefix)

    def add_file(self, path: Path) -> None:
        try:
            text = path.read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"cannot read config file ({exc.strerror})", source=str(path)) from None
        except UnicodeDecodeError as exc:
            raise ConfigError(f"not a UTF-8 text file (byte {exc.start})", source=str(path)) from None
        try:
            table = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise ConfigError(f"not valid TOML: {exc}", source=str(path)) from None
        except RecursionError:  # tomllib recurses per nesting level
            raise ConfigError("not valid TOML: nested too deeply", source=str(path)) from None
        self.add(table, str(path))

    def add_override(self, assignment: str) -> None:
        """Apply one ``section.key=value`` (value in TOML syntax, or a bare word)."""
        source = f"--set {assignment}"
        key, sep, raw = assignment.partition("=")
        key = key.strip()
        if not sep or not key or any(not part for part in key.split(".")):
            raise ConfigError("expected section.key=value", source=source)
        try:
            value = tomllib.loads(f"v = {raw.strip()}")["v"]
        except (tomllib.TOMLDecodeError, RecursionError):
            value = raw.strip()  # a bare word such as --set sim.laser.miss=inf
        table: dict[str, Any] = {}
        node = table
        parts = key.split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
        self.add(table, source)


def _merge(
    dst: dict[str, Any], src: Mapping[str, Any], source: str, origin: dict[str, str], prefix: str
) -> None:
    for key, value in src.items():
        path = f"{prefix}{key}"
        if isinstance(value, Mapping):
            node = dst.get(key)
            if not isinstance(node, dict):
                node = {}
                dst[key] = node
            _merge(node, value, source, origin, f"{path}.")
        else:
            dst[key] = value
            origin[path] = source


def build(cls: type[T], layers: Layers, foreign: tuple[str, ...] = ()) -> T:
    """Build the dataclass tree ``cls`` from the merged layers, checking every leaf.

    ``foreign`` names top-level tables that another part of the program owns
    and checks when it loads them (the robot's ``Config`` leaves ``[sim.*]``
    to the simulator): they are skipped here, not rejected as unknown.
    """
    table = {key: value for key, value in layers.data.items() if key not in foreign}
    return _build(cls, table, layers, "")


def _shared(tp: Any, f: dataclasses.Field[Any], table: Mapping[str, Any], layers: Layers, prefix: str) -> Any:
    """The value of a ``shared`` field: its own top-level table, built like any section."""
    home = f.metadata["shared"]
    if f.name in table:
        path = f"{prefix}{f.name}"
        raise ConfigError(f"set [{home}] instead: it is shared", source=_source_of(layers, path), where=path)
    sub = layers.data.get(home, {})
    if not isinstance(sub, Mapping):
        raise ConfigError(
            f"expected a table, found {_describe(sub)}", source=_source_of(layers, home), where=home
        )
    # The home table may hold more than this field needs (``[robot]`` also
    # names the devices): take the field's own keys; the table's owner checks it whole.
    own = {g.name for g in dataclasses.fields(tp)}
    return _build(tp, {k: v for k, v in sub.items() if k in own}, layers, f"{home}.")


def _build(cls: type[T], table: Mapping[str, Any], layers: Layers, prefix: str) -> T:
    hints = typing.get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls)}  # type: ignore[arg-type]
    for key in table:
        if key not in fields:
            path = f"{prefix}{key}"
            source = _source_of(layers, path)
            known = ", ".join(sorted(fields))
            raise ConfigError(f"unknown key (this table has: {known})", source=source, where=path)
    values: dict[str, Any] = {}
    for name, f in fields.items():
        path = f"{prefix}{name}"
        tp = hints[name]
        if "shared" in f.metadata:
            values[name] = _shared(tp, f, table, layers, prefix)
            continue
        if dataclasses.is_dataclass(tp):
            sub = table.get(name, {})
            if not isinstance(sub, Mapping):
                raise ConfigError(
                    f"expected a table, found {_describe(sub)}", source=_source_of(layers, path), where=path
                )
            values[name] = _build(tp, sub, layers, f"{path}.")  # type: ignore[arg-type]
            continue
        if name not in table:
            raise ConfigError("missing key", source=_source_of(layers, prefix.rstrip(".")), where=path)
        values[name] = _check(tp, table[name], f, layers, path)
    return cls(**values)


def _source_of(layers: Layers, path: str) -> str:
    if path in layers.origin:
        return layers.origin[path]
    # a table: name the layer of any key below it
    for key, source in layers.origin.items():
        if key.startswith(f"{path}."):
            return source
    return "config"


def _describe(value: Any) -> str:
    if isinstance(value, bool):
        return f"boolean {str(value).lower()}"
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, list):
        return f"an array {value!r}"
    return f"{type(value).__name__} {value!r}"


def _check(tp: Any, value: Any, f: dataclasses.Field[Any], layers: Layers, path: str) -> Any:
    def fail(expected: str) -> ConfigError:
        return ConfigError(
            f"expected {expected}, found {_describe(value)}", source=_source_of(layers, path), where=path
        )

    origin = get_origin(tp)
    if origin is Literal:
        choices = get_args(tp)
        if value not in choices:
            raise fail("one of " + ", ".join(repr(c) for c in choices))
        return value
    if origin in (tuple, list):
        item_tp = get_args(tp)[0]
        if not isinstance(value, list):
            raise fail("an array")
        return tuple(_check(item_tp, v, f, layers, path) for v in value)
    if origin in (types.UnionType, typing.Union):
        raise TypeError(f"config schema: unions are not supported ({path})")
    if tp is bool:
        if not isinstance(value, bool):
            raise fail("true or false")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise fail("an integer")
        _check_range(value, f, fail)
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise fail("a finite number")
        _check_range(float(value), f, fail)
        return float(value)
    if tp is str:
        if not isinstance(value, str):
            raise fail("a string")
        return value
    raise TypeError(f"config schema: unsupported type {tp!r} at {path}")


def _check_range(value: float, f: dataclasses.Field[Any], fail: typing.Callable[[str], ConfigError]) -> None:
    lo, hi = f.metadata.get("lo"), f.metadata.get("hi")
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        lo_s = "-inf" if lo is None else f"{lo:g}"
        hi_s = "inf" if hi is None else f"{hi:g}"
        raise fail(f"a number in [{lo_s}, {hi_s}]")
