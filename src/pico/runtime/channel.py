"""Latest-value channels: the only way stages hand data to each other.

A producer overwrites, a consumer reads the newest sample; nobody waits, so a
slow stage can never hold up a fast one. The sequence number lets a consumer
tell a sample it has already handled from a new one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Generic, TypeVar

T = TypeVar("T")


@dataclass(frozen=True, slots=True)
class Sample(Generic[T]):
    value: T
    stamp: float  # loop time at which it was published
    seq: int  # 1 for the first sample, then +1 per publication


class Latest(Generic[T]):
    """Holds the newest sample of one stream."""

    __slots__ = ("_sample", "name")

    def __init__(self, name: str) -> None:
        self.name = name
        self._sample: Sample[T] | None = None

    def publish(self, value: T, stamp: float) -> Sample[T]:
        seq = 1 if self._sample is None else self._sample.seq + 1
        self._sample = Sample(value, stamp, seq)
        return self._sample

    @property
    def sample(self) -> Sample[T] | None:
        return self._sample

    @property
    def value(self) -> T | None:
        return None if self._sample is None else self._sample.value

    def age(self, now: float) -> float:
        """Seconds since the last publication (inf if never)."""
        return float("inf") if self._sample is None else now - self._sample.stamp
