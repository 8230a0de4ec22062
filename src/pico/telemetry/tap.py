"""Taps on the runtime's latest-value channels: every sample, not only the newest, for the recorder.

A latest-value channel forgets a sample as soon as the next one is
published, so a reader that looks less often than the producer publishes
misses some. The recorder wants all of them but should look rarely (each
stage tick costs the loop), so it swaps each channel of a Runtime, before
the run starts, for a ``Tap``: the same channel (same name, same values, same
sequence numbers, so every stage behaves exactly as before) that also hands
each new sample to a callback, which only queues it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TypeVar

from pico.runtime.channel import Latest, Sample

T = TypeVar("T")


class Tap(Latest[T]):
    """A Latest that calls ``on_publish(sample)`` after each publication."""

    __slots__ = ("on_publish",)

    def __init__(self, original: Latest[T], on_publish: Callable[[Sample[T]], None]) -> None:
        if original.sample is not None:
            raise RuntimeError(f"channel {original.name!r} already has data: tap it before the run starts")
        super().__init__(original.name)
        self.on_publish = on_publish

    def publish(self, value: T, stamp: float) -> Sample[T]:
        sample = super().publish(value, stamp)
        self.on_publish(sample)
        return sample
