"""The manoeuvre catalogue: a static map from name to class, each with ``from_params(params)``.

The map names modules, not classes, so that listing the manoeuvres (``--help``, argument
checks) imports none of them.
"""
from __future__ import annotations

from importlib import import_module

# name -> "module:class"
CATALOGUE: dict[str, str] = {
    "constant_radius": "manoeuvres.constant_radius:ConstantRadius",
    "lane_change": "manoeuvres.lane_change:LaneChange",
    "step_steer": "manoeuvres.step_steer:StepSteer",
}


def names() -> list[str]:
    """The catalogue's manoeuvre names, sorted."""
    return sorted(CATALOGUE)


def make(name: str, params: dict | None = None):
    """A manoeuvre by name with parameters (raises ValueError naming the bad one)."""
    if name not in CATALOGUE:
        raise ValueError(f"unknown manoeuvre {name!r}; expected one of {', '.join(names())}")
    module, cls = CATALOGUE[name].split(":")
    return getattr(import_module(module), cls).from_params(params or {})
