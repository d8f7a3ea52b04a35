"""Numba's ``njit`` where numba is installed, else a decorator that leaves the function alone.

The tyre arithmetic of every step (`tyres.kernel`) is written once, in plain Python on floats
and float64 arrays, in the subset numba compiles. Compiled, one call evaluates all four tyres
in about a microsecond, against 50 us of interpreted Python per step (issue 13); without
numba, or with ``FIDELITY_NO_JIT=1`` in the environment, the same source runs interpreted:
slower, and the same numbers to round-off (tests/test_tyre_kernel.py holds both).
Compiled code is cached beside the source (``__pycache__``), so only a first run compiles.
"""
from __future__ import annotations

import os

try:
    if os.environ.get("FIDELITY_NO_JIT", "") not in ("", "0"):
        raise ImportError("FIDELITY_NO_JIT is set")
    from numba import __version__ as _version
    from numba import njit as _njit
    COMPILED = True
    MODE = f"compiled (numba {_version})"
except ImportError as exc:     # numba missing, or refusing this numpy (it names the versions)
    _njit = None
    COMPILED = False
    _why = str(exc).splitlines()[0] if str(exc) else "no numba"
    MODE = f"interpreted, several times slower ({_why})"


def njit(func):
    """`func` compiled in nopython mode with an on-disk cache, or `func` itself."""
    if _njit is None:
        return func
    return _njit(cache=True, nogil=True)(func)
