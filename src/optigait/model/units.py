"""The few units a parameter file may use, and their conversion to SI.

A field declares the dimension it needs; a file's unit must have that dimension. Angles and
dimensionless numbers are kept apart on purpose, so that a range given as "1" where "deg" is
expected is caught instead of silently read as radians.
"""

from __future__ import annotations

import math

# unit -> (dimension, factor to the SI unit of that dimension)
_UNITS: dict[str, tuple[str, float]] = {
    "1": ("dimensionless", 1.0),
    "m": ("length", 1.0),
    "cm": ("length", 1e-2),
    "mm": ("length", 1e-3),
    "kg": ("mass", 1.0),
    "g": ("mass", 1e-3),
    "N": ("force", 1.0),
    "kN": ("force", 1e3),
    "s": ("time", 1.0),
    "ms": ("time", 1e-3),
    "rad": ("angle", 1.0),
    "deg": ("angle", math.pi / 180.0),
    "kg*m^2": ("moment of inertia", 1.0),
    "m/s^2": ("acceleration", 1.0),
    "m/s": ("speed", 1.0),
    "1/s": ("rate", 1.0),
    "1/m": ("per length", 1.0),
    "s/m": ("per speed", 1.0),
    "N/m^3": ("cubic stiffness", 1.0),
    "N*m/rad": ("rotational stiffness", 1.0),
    "N*m/deg": ("rotational stiffness", 180.0 / math.pi),
    "Nm/rad": ("rotational stiffness", 1.0),
    "Nm/deg": ("rotational stiffness", 180.0 / math.pi),
    "N*m*s/rad": ("rotational damping", 1.0),
    "Nms/rad": ("rotational damping", 1.0),
    "Pa": ("pressure", 1.0),
    "kPa": ("pressure", 1e3),
    "MPa": ("pressure", 1e6),
    "kg/m^3": ("density", 1.0),
    "W/kg": ("specific power", 1.0),
}


def units_of(dimension: str) -> list[str]:
    """All accepted spellings of a dimension, for error messages."""
    return [u for u, (d, _) in _UNITS.items() if d == dimension]


def to_si(value: float, unit: str, dimension: str, quote: bool = True) -> float:
    """Convert ``value`` in ``unit`` to SI; ValueError if the unit is not of ``dimension``.
    ``quote``: the message may quote the unit (typed on the command line), not one read from a
    user's file (errors.shown)."""
    if unit not in _UNITS or _UNITS[unit][0] != dimension:
        allowed = ", ".join(repr(u) for u in units_of(dimension))
        said = f"unit {unit!r}" if quote else "the unit"
        raise ValueError(f"{said} is not a unit of {dimension} (allowed: {allowed})")
    return value * _UNITS[unit][1]
