"""The manoeuvre catalogue: name -> class with ``from_params(**params)``."""
from __future__ import annotations

from manoeuvres.step_steer import StepSteer

CATALOGUE = {StepSteer.name: StepSteer}


def make(name: str, params: dict | None = None):
    """A manoeuvre by name with parameters (raises ValueError naming the bad one)."""
    if name not in CATALOGUE:
        raise ValueError(f"unknown manoeuvre {name!r}; expected one of {', '.join(sorted(CATALOGUE))}")
    return CATALOGUE[name].from_params(params or {})
