"""Reading a recording that was never closed: every record before the cut.

A run that ends by ``kill -9``, a crash of the interpreter or the robot's
battery leaves its MCAP file without the summary and footer the writer adds
on close, and the library's seeking reader refuses such a file outright.
Yet the data section is whole up to the last chunk the writer flushed
(foxglove-sdk flushes a chunk per 1 MiB of messages, about 4 s of a run),
and that is exactly the run one most wants to see. So the records are read
in order from the start until the first one that does not parse; what lies
before it is the recording, what lies after it is lost.
"""

from __future__ import annotations

import struct
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.decoder import DecoderFactory
from mcap.exceptions import McapError
from mcap.records import Channel, Message, Metadata, Schema
from mcap.stream_reader import StreamReader

MCAP_MAGIC = b"\x89MCAP0\r\n"  # the first and last 8 bytes of every MCAP file (the MCAP spec)
# The end of what could be read: the library's own errors for a record it cannot parse, and
# struct.error or EOFError from the unpacking beneath it when the bytes run out mid-record.
CUT = (McapError, struct.error, EOFError)


def closed(path: Path) -> bool:
    """Whether the file ends as a closed MCAP file does (its last 8 bytes are the magic)."""
    with path.open("rb") as stream:
        size = stream.seek(0, 2)
        if size < 2 * len(MCAP_MAGIC):
            return False
        stream.seek(size - len(MCAP_MAGIC))
        return stream.read() == MCAP_MAGIC


@dataclass(frozen=True, slots=True)
class Salvage:
    """What the file held before the cut, and where the cut was."""

    metadata: dict[str, dict[str, str]]
    messages: list[tuple[str, int, Any]]  # topic, log time in ns, decoded message; in log-time order
    cut: str  # why reading stopped, from the record that did not parse


def salvage(path: Path, factories: Iterable[DecoderFactory], topics: Iterable[str] | None = None) -> Salvage:
    """Every metadata record and every message on ``topics`` (all when None) before the cut."""
    wanted = None if topics is None else frozenset(topics)
    factories = tuple(factories)
    schemas: dict[int, Schema] = {}
    channels: dict[int, Channel] = {}
    decoders: dict[int, Callable[[bytes], Any] | None] = {}
    meta: dict[str, dict[str, str]] = {}
    messages: list[tuple[str, int, Any]] = []
    cut = "the file ends without its summary"
    with path.open("rb") as stream:
        try:
            for record in StreamReader(stream).records:
                if isinstance(record, Schema):
                    schemas[record.id] = record
                elif isinstance(record, Channel):
                    channels[record.id] = record
                elif isinstance(record, Metadata):
                    meta[record.name] = dict(record.metadata)
                elif isinstance(record, Message):
                    channel = channels.get(record.channel_id)
                    if channel is None or (wanted is not None and channel.topic not in wanted):
                        continue
                    if channel.id not in decoders:
                        decoders[channel.id] = _decoder(channel, schemas, factories)
                    decode = decoders[channel.id]
                    if decode is not None:  # an encoding no factory reads (pico writes none) is skipped
                        messages.append((channel.topic, record.log_time, decode(record.data)))
        except CUT as exc:
            cut = str(exc) or type(exc).__name__
    messages.sort(key=lambda m: m[1])  # stable: equal stamps keep the order they were written in
    return Salvage(meta, messages, cut)


def _decoder(
    channel: Channel, schemas: dict[int, Schema], factories: tuple[DecoderFactory, ...]
) -> Callable[[bytes], Any] | None:
    schema = schemas.get(channel.schema_id)
    for factory in factories:
        decode = factory.decoder_for(channel.message_encoding, schema)
        if decode is not None:
            return decode
    return None
