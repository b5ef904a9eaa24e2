"""Many parameter sets as one batch of arrays (:class:`ParameterBatch`), validated as the one-set class is.

Part of :mod:`parachute.analysis.sweep` (its docstring describes the batched analysis).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Mapping, Sequence

import numpy as np

from ...model.params import FIELD_RULES, Parachute
from ...model.aero import PolynomialAero
from ...model.inertia import apparent_terms

__all__ = ["FIELDS", "ParameterBatch"]


#: The numeric fields of :class:`~parachute.model.params.Parachute`, in declaration order.
FIELDS = tuple(f.name for f in dataclasses.fields(Parachute))


class ParameterBatch:
    """N parameter sets as one float array per :class:`~parachute.model.params.Parachute` field.

    Parameters
    ----------
    columns : mapping of str to array_like
        One 1-D array (or scalar, broadcast) per field name of :data:`FIELDS`.
        ``first_moment`` may be omitted or NaN, meaning K_1 = m z_CG.

    Raises
    ------
    ValueError
        For an unknown or missing field, arrays of different lengths, a value that
        is not finite, or a value out of the range :class:`Parachute` accepts; the
        message names the field and the first offending value.

    Notes
    -----
    Validation mirrors ``Parachute.__post_init__`` element by element, so a batch
    holds exactly the parameter sets a list of :class:`Parachute` could hold.
    """

    __slots__ = ("_cols", "n")

    @classmethod
    def trusted(cls, columns: dict[str, np.ndarray]) -> "ParameterBatch":
        """A batch from columns known to be valid, without checking them again.

        For columns derived from a valid batch (its subsets, repeats, or finite trial C_Nα
        values inside a valid bracket): a root search builds thousands of them.

        Parameters
        ----------
        columns : dict of str to numpy.ndarray
            Every field of :data:`FIELDS`, each a float array of one length.

        Returns
        -------
        ParameterBatch
        """
        self = object.__new__(cls)
        self._cols = columns
        self.n = next(iter(columns.values())).size
        return self

    @property
    def columns(self) -> dict[str, np.ndarray]:
        """The batch's columns, field name to array (a new dict; the arrays are the batch's own)."""
        return dict(self._cols)

    def __init__(self, columns: Mapping[str, object]):
        unknown = set(columns) - set(FIELDS)
        if unknown:
            name = sorted(unknown)[0]
            raise ValueError(f"unknown parameter {name!r}; known parameters: {', '.join(FIELDS)}")
        missing = [f for f in FIELDS if f not in columns and f != "first_moment"]
        if missing:
            raise ValueError(f"parameter batch lacks {', '.join(missing)}")
        arrays = {}
        for name in FIELDS:
            raw = columns.get(name, np.nan)
            try:
                arr = np.atleast_1d(np.asarray(raw, dtype=float))
            except (TypeError, ValueError):
                raise ValueError(f"{name} must be real numbers, got {raw!r}") from None
            if arr.ndim != 1:
                raise ValueError(f"{name} must be a 1-D array, got shape {arr.shape}")
            arrays[name] = arr
        n = max(a.size for a in arrays.values())
        for name, arr in arrays.items():
            if arr.size not in (1, n):
                raise ValueError(f"{name} has {arr.size} values, expected 1 or {n}")
            arrays[name] = np.broadcast_to(arr, (n,)).copy() if arr.size != n else arr.copy()
        for name, arr in arrays.items():
            bad = ~np.isfinite(arr)
            if name == "first_moment":
                bad &= ~np.isnan(arr)
            if bad.any():
                raise ValueError(f"{name} must be finite, got {arr[bad][0]!r}")
        for names, test, text in FIELD_RULES:
            for name in names:
                ok = test(arrays[name])
                if not ok.all():
                    raise ValueError(f"{name} must be {text}, got {float(arrays[name][~ok][0])!r}")
        for arr in arrays.values():
            arr.setflags(write=False)
        self._cols = arrays
        self.n = n

    # -- construction
    @classmethod
    def from_params(cls, params: Parachute | Sequence[Parachute]) -> "ParameterBatch":
        """A batch holding the given parameter sets, in order.

        Parameters
        ----------
        params : Parachute or sequence of Parachute
            One set (a batch of one) or many.

        Returns
        -------
        ParameterBatch
        """
        seq = [params] if isinstance(params, Parachute) else list(params)
        if not seq:
            raise ValueError("params must hold at least one parameter set")
        cols = {
            f: np.array([np.nan if getattr(p, f) is None else getattr(p, f) for p in seq], dtype=float)
            for f in FIELDS
        }
        return cls(cols)

    @classmethod
    def from_base(cls, base: Parachute, **columns) -> "ParameterBatch":
        """``base`` with some fields replaced by arrays (all of one length, or scalars).

        Parameters
        ----------
        base : Parachute
            Values of every field not given.
        **columns : array_like
            Field name to values.

        Returns
        -------
        ParameterBatch
        """
        cols = {f: (np.nan if getattr(base, f) is None else getattr(base, f)) for f in FIELDS}
        unknown = set(columns) - set(FIELDS)
        if unknown:
            name = sorted(unknown)[0]
            raise ValueError(f"unknown parameter {name!r}; known parameters: {', '.join(FIELDS)}")
        cols.update(columns)
        return cls(cols)

    def replace(self, **columns) -> "ParameterBatch":
        """A copy with some fields replaced (arrays of length ``n`` or scalars).

        Parameters
        ----------
        **columns : array_like
            Field name to values.

        Returns
        -------
        ParameterBatch
        """
        cols = dict(self._cols)
        cols.update(columns)
        return ParameterBatch(cols)

    def take(self, index) -> "ParameterBatch":
        """The sets at ``index`` (integer array or boolean mask).

        Parameters
        ----------
        index : array_like
            Positions or mask.

        Returns
        -------
        ParameterBatch
        """
        return ParameterBatch.trusted({k: v[index] for k, v in self._cols.items()})

    def repeat(self, times: int) -> "ParameterBatch":
        """Each set repeated ``times`` times in a row (set i at rows i*times ... i*times+times-1).

        Parameters
        ----------
        times : int
            Repetitions (> 0).

        Returns
        -------
        ParameterBatch
        """
        return ParameterBatch.trusted({k: np.repeat(v, times) for k, v in self._cols.items()})

    def params(self, i: int) -> Parachute:
        """Set ``i`` as a :class:`Parachute`.

        Parameters
        ----------
        i : int
            Position.

        Returns
        -------
        Parachute
        """
        d = {k: float(v[i]) for k, v in self._cols.items()}
        if math.isnan(d["first_moment"]):
            d["first_moment"] = None
        return Parachute(**d)

    def __len__(self) -> int:
        return self.n

    def __getattr__(self, name: str) -> np.ndarray:
        try:
            return self._cols[name]
        except KeyError:
            raise AttributeError(name) from None

    def __repr__(self) -> str:
        return f"ParameterBatch(n={self.n})"

    # -- derived quantities (SI)
    @property
    def k1(self) -> np.ndarray:
        """K_1 [kg m]: ``first_moment`` where given, else m z_CG."""
        fm = self._cols["first_moment"]
        return np.where(np.isnan(fm), self._cols["mass"] * self._cols["z_cg"], fm)

    @property
    def area(self) -> np.ndarray:
        """Reference area π D_P²/4 [m²]."""
        return math.pi * self._cols["diameter"] ** 2 / 4.0

    def apparent(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """A_11, A_33 [kg], A_55 [kg m²], A_15 [kg m], Eqs. (4)-(6) and (23).

        Returns
        -------
        tuple of numpy.ndarray
            ``(a11, a33, a55, a15)``, as :func:`parachute.model.inertia.apparent_terms`.
        """
        t = apparent_terms(self)  # the one formula, on arrays
        return t.a11, t.a33, t.a55, t.a15

    def aero(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Eqs. (9)-(10) in radians: ``(cn_alpha, ct_trim, ct_alpha, alpha_trim)``.

        Returns
        -------
        tuple of numpy.ndarray
            Slopes per radian and the trim angle [rad].
        """
        a = PolynomialAero.from_params(self)  # the one per-degree conversion, on arrays
        return a.cn_alpha, a.ct_trim, a.ct_alpha, a.alpha_trim


