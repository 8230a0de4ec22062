"""Paths the simulator tests read: the shipped worlds, and the unlicensed reference data
(never copied into the repo), for which tests skip when it is absent."""

from __future__ import annotations

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
WORLDS = REPO / "sim" / "worlds"
SHARED_DATA = REPO / ".." / "shared" / "data"
EMC_DATA = SHARED_DATA / "emc" / "emc_simulator" / "data"
MICROMOUSE = SHARED_DATA / "micromouse"


def shared(path: Path) -> Path:
    """``path`` if the shared data is present, else skip the test."""
    if not path.exists():
        pytest.skip(f"shared reference data not present: {path}")
    return path
