"""Units of a flight log's channels: the accepted names, their exact factors to SI, the conversion."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np

__all__ = ["UNITS", "to_si"]  # fmt: skip


# ------------------------------------------------------------------ units
_DEG = math.pi / 180.0
#: Exact factor of one pound-force per square inch in Pa: lbf = 0.45359237 kg x 9.80665 m/s^2
#: (NIST SP 811, B.8 footnote), in = 0.0254 m.
_PSI = 0.45359237 * 9.80665 / 0.0254**2

#: Every unit a description may name: ``unit -> (quantity, factor, offset)``, with
#: ``SI value = factor * value + offset``.  Exact factors (NIST SP 811, 2008, Appendix B).
UNITS: dict[str, tuple[str, float, float]] = {
    "m": ("length", 1.0, 0.0), "km": ("length", 1e3, 0.0), "ft": ("length", 0.3048, 0.0),
    "m/s": ("velocity", 1.0, 0.0), "km/h": ("velocity", 1.0 / 3.6, 0.0),
    "ft/s": ("velocity", 0.3048, 0.0),
    "m/s^2": ("acceleration", 1.0, 0.0), "ft/s^2": ("acceleration", 0.3048, 0.0),
    "g": ("acceleration", 9.80665, 0.0),
    "rad/s": ("angular rate", 1.0, 0.0), "deg/s": ("angular rate", _DEG, 0.0),
    "Pa": ("pressure", 1.0, 0.0), "hPa": ("pressure", 100.0, 0.0),
    "kPa": ("pressure", 1e3, 0.0), "mbar": ("pressure", 100.0, 0.0),
    "bar": ("pressure", 1e5, 0.0), "psi": ("pressure", _PSI, 0.0),
    "rad": ("angle", 1.0, 0.0), "deg": ("angle", _DEG, 0.0),
    "s": ("time", 1.0, 0.0), "ms": ("time", 1e-3, 0.0), "us": ("time", 1e-6, 0.0),
    "K": ("temperature", 1.0, 0.0), "degC": ("temperature", 1.0, 273.15),
    "1": ("dimensionless", 1.0, 0.0),
}  # fmt: skip
#: Other spellings accepted for the same units.
UNIT_ALIASES = {
    "m/s2": "m/s^2", "m/s**2": "m/s^2", "ft/s2": "ft/s^2", "ft/s**2": "ft/s^2",
    "dps": "deg/s", "°/s": "deg/s", "°": "deg", "µs": "us", "μs": "us", "°C": "degC",
    "sec": "s", "m/s/s": "m/s^2", "ft/s/s": "ft/s^2", "deg/sec": "deg/s", "rad/sec": "rad/s",
    "millibar": "mbar", "mb": "mbar", "feet": "ft", "meters": "m", "metres": "m",
}  # fmt: skip
#: Time units exactly, for epoch stamps (subtracted before any rounding).
TIME_EXACT = {"s": Fraction(1), "ms": Fraction(1, 1000), "us": Fraction(1, 1_000_000)}
SI_NAME = {
    "length": "m", "velocity": "m/s", "acceleration": "m/s^2", "angular rate": "rad/s",
    "pressure": "Pa", "angle": "rad", "time": "s", "temperature": "K", "dimensionless": "1",
}  # fmt: skip


def _accepted(quantity: str | None) -> str:
    names = [u for u, (q, _, _) in UNITS.items() if quantity is None or q == quantity]
    return ", ".join(names)


def _a(word: str) -> str:
    return ("an " if word[0] in "aeiou" else "a ") + word


def lookup_unit(unit, quantity: str | None, where: str) -> tuple[str, float, float]:
    """Look up ``unit`` for a channel that must be a ``quantity`` (None: any)."""
    if not isinstance(unit, str):
        raise ValueError(f"{where}: unit must be a string, got {unit!r}")
    name = UNIT_ALIASES.get(unit, unit)
    if name not in UNITS:
        kind = _a(quantity) if quantity else "a channel"
        raise ValueError(
            f"{where}: unit {unit!r} cannot be converted to SI; {kind} takes one of: "
            f"{_accepted(quantity)}"
        )
    q, factor, offset = UNITS[name]
    if quantity is not None and q != quantity:
        raise ValueError(
            f"{where}: unit {unit!r} is {_a(q)}, not {_a(quantity)}; {_a(quantity)} takes one "
            f"of: {_accepted(quantity)}"
        )
    return q, factor, offset


def to_si(values, unit: str, scale: float = 1.0) -> np.ndarray:
    """Convert ``scale * values`` from ``unit`` to SI (and radians).

    Parameters
    ----------
    values : array_like
        Raw values as logged.
    unit : str
        The unit of ``scale * values``: a key of ``UNITS`` (or an accepted spelling).
    scale : float, optional
        Factor applied to the raw values first (default 1).

    Returns
    -------
    numpy.ndarray
        The values in SI units (float64).

    Raises
    ------
    ValueError
        If ``unit`` is not one of ``UNITS``.
    """
    _, factor, offset = lookup_unit(unit, None, "to_si")
    return np.asarray(values, dtype=float) * scale * factor + offset

