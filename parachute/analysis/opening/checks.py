"""Input checks of the opening models: finite reals, positive numbers, tabulated columns.

Each raises a ``ValueError`` that names the field, its value and the valid range.
"""

from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["real", "positive", "nonnegative", "table"]


def real(name: str, value, unit: str = "") -> float:
    """``value`` as a finite float, or a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : float
        The value to check (a bool is refused).
    unit : str, optional
        The unit, for the message (``" [m]"``).

    Returns
    -------
    float
    """
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"{name} must be a real number{unit}, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} must be finite{unit}, got {value!r}")
    return v


def positive(name: str, value, unit: str = "") -> float:
    """``value`` as a finite float > 0, or a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : float
        The value to check.
    unit : str, optional
        The unit, for the message.

    Returns
    -------
    float
    """
    v = real(name, value, unit)
    if v <= 0.0:
        raise ValueError(f"{name} must be > 0{unit}, got {value!r}")
    return v


def nonnegative(name: str, value, unit: str = "") -> float:
    """``value`` as a finite float >= 0, or a ValueError naming ``name``.

    Parameters
    ----------
    name : str
        The field's name, for the message.
    value : float
        The value to check.
    unit : str, optional
        The unit, for the message.

    Returns
    -------
    float
    """
    v = real(name, value, unit)
    if v < 0.0:
        raise ValueError(f"{name} must be >= 0{unit}, got {value!r}")
    return v


def table(name: str, values, *, times: bool) -> tuple[float, ...]:
    """A tabulated column as a tuple of finite floats (times: starting at 0, increasing).

    Parameters
    ----------
    name : str
        The column's name, for the message.
    values : array_like
        At least two values.
    times : bool
        True for a time column (from 0 s, strictly increasing), False for values >= 0.

    Returns
    -------
    tuple of float
    """
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of real numbers, got {values!r}") from None
    if arr.ndim != 1 or arr.size < 2:
        raise ValueError(f"{name} must be a 1-D sequence of at least 2 values, "
                         f"got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {arr.tolist()!r}")
    if times:
        if arr[0] != 0.0:
            raise ValueError(f"{name} must start at line stretch, 0 s; got {arr[0]!r} s")
        if np.any(np.diff(arr) <= 0.0):
            raise ValueError(f"{name} must be strictly increasing [s], got {arr.tolist()!r}")
    elif np.any(arr < 0.0):
        raise ValueError(f"{name} must be >= 0 everywhere, got {arr.tolist()!r}")
    return tuple(float(x) for x in arr)

