"""What a bench's numbers depend on besides the code: the CPU and the BLAS kernel numpy runs.

The runs are deterministic on one machine, but numpy's linear algebra runs
the OpenBLAS kernel chosen for the CPU at load time, and kernels round the
last bit differently; a long run on an exact grid can turn that bit into
another route (docs/bench.md). A journal line therefore says which machine
made it, so that rows replayed from a journal made elsewhere can be named
as such rather than trusted to the bit.
"""

from __future__ import annotations

import ctypes
import functools
import platform
from pathlib import Path

import numpy as np

# OpenBLAS's own query for the kernel it picked, under the names its builds export: numpy's wheels
# bundle scipy-openblas (64-bit integers, prefixed symbols); a system OpenBLAS has the plain name.
_CORENAME_SYMBOLS = (
    "scipy_openblas_get_corename64_",
    "scipy_openblas_get_corename",
    "openblas_get_corename64_",
    "openblas_get_corename",
)
UNKNOWN = "unknown"


@functools.cache
def machine() -> dict[str, str]:
    """The CPU's model name, numpy's version and the BLAS kernel in use, as strings."""
    return {"cpu": _cpu_model(), "numpy": np.__version__, "blas": _blas_kernel()}


def describe(made_on: dict[str, str]) -> str:
    """One line for a message: ``blas OpenBLAS Haswell, cpu AMD EPYC, numpy 2.4.6``."""
    return ", ".join(f"{name} {made_on[name]}" for name in sorted(made_on))


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8", errors="replace").splitlines():
            name, _, value = line.partition(":")
            if name.strip() == "model name" and value.strip():
                return value.strip()
    except OSError:
        pass
    return platform.processor() or platform.machine() or UNKNOWN


def _blas_kernel() -> str:
    """The kernel the OpenBLAS numpy loaded reports, read from the library already in the process."""
    for path in _loaded_libraries():
        if "openblas" not in Path(path).name.lower():
            continue
        try:
            lib = ctypes.CDLL(path)  # already mapped: this only looks its symbols up
        except OSError:
            continue
        for symbol in _CORENAME_SYMBOLS:
            query = getattr(lib, symbol, None)
            if query is None:
                continue
            query.restype = ctypes.c_char_p
            name = query()
            if isinstance(name, bytes) and name:
                return "OpenBLAS " + name.decode("ascii", errors="replace").strip()
    return UNKNOWN


def _loaded_libraries() -> list[str]:
    """The shared objects mapped into this process (Linux; elsewhere none, and the kernel is unknown)."""
    try:
        maps = Path("/proc/self/maps").read_text(encoding="utf-8", errors="replace")
    except OSError:
        return []
    fields = (line.split(maxsplit=5) for line in maps.splitlines())
    return sorted({f[5].strip() for f in fields if len(f) == 6 and f[5].startswith("/") and ".so" in f[5]})
