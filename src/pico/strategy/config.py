"""The strategy's parameters, loaded from the ``[strategy]`` table of config.toml."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal


@dataclass(frozen=True, slots=True, kw_only=True)
class StrategyConfig:
    name: Literal["pledge", "random"]
