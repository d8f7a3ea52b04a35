"""Fiala tyre: pure equations, property files, contact kinematics and the Exudyn force element.

The package imports nothing of the vehicle: a tyre is attached to whatever body carries a wheel.
"""
from tyres.fiala import FialaParameters, fiala_forces, fiala_point
from tyres.property_file import TyreFileError, load_tyre

__all__ = ["FialaParameters", "fiala_forces", "fiala_point", "load_tyre", "TyreFileError"]
