"""The rungs of the ladder: builders by name, each `(mbs, deck) -> Vehicle`."""
from __future__ import annotations

from typing import Callable

BUILDERS: dict[str, Callable] = {}


def register(name: str):
    """Decorator: add a builder to the registry under `name`."""
    def wrap(fn):
        BUILDERS[name] = fn
        return fn
    return wrap


def builder(name: str) -> Callable:
    """The builder registered as `name`; ValueError listing the known ones otherwise."""
    _load()
    if name not in BUILDERS:
        raise ValueError(f"unknown fidelity {name!r}; expected one of {', '.join(rungs())}")
    return BUILDERS[name]


def rungs() -> list[str]:
    """Registered rung names, simplest first."""
    _load()
    order = ["roll_stiffness", "lumped_mass", "swing_arm", "linkage"]
    return [n for n in order if n in BUILDERS] + sorted(set(BUILDERS) - set(order))


def _load():
    # Builders register themselves on import.
    import models.linkage  # noqa: F401
    import models.lumped_mass  # noqa: F401
    import models.roll_stiffness  # noqa: F401
    import models.swing_arm  # noqa: F401
