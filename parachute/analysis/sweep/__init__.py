"""Batched stability: equilibria, A_long, A_lat and the C_Nα boundary of many parameter sets.

Sweeps (Figs. 6-7, the stability atlas, Monte Carlo set-up, Sobol' samples) need
thousands of parameter sets; here every result is written once, on arrays of N sets,
and the one-set API is its case N = 1: :func:`parachute.analysis.equilibrium.eaton_equilibrium`,
:func:`parachute.analysis.stability.min_cn_alpha`, :func:`~parachute.analysis.stability.lateral_criterion`
and :func:`~parachute.analysis.stability.lateral_margin` call the functions here (or
:func:`parachute.analysis.equilibrium.eaton_glides`) with one set.

* **Equilibrium** (Eqs. 14-17): :func:`parachute.analysis.equilibrium.eaton_glides`.
* **Linearization**: Appendix A's Eqs. (32)-(40) from
  :func:`parachute.analysis.linear.appendix_a_long` and :func:`~parachute.analysis.linear.appendix_a_lat`,
  which :func:`parachute.analysis.linear.appendix_a` calls for one set.
* **Eigenvalues**: ``numpy.linalg.eigvals`` on stacked 4x4 matrices for A_long; for
  A_lat the characteristic polynomial is λ³ (λ² − T λ + c₂) (three zero
  eigenvalues), so the live pair comes in closed form from T = tr A_lat and c₂
  (:func:`lateral_c2`).
* **Boundary** (minimum C_Nα): a geometric scan brackets the first + → − crossing of
  max Re λ(A_long), and ``scipy.optimize.elementwise.find_root`` (Chandrupatla's
  method) refines every bracket at once, to an absolute tolerance on C_Nα.

SI units and radians inside; the C_Nα values are per degree, like the
:class:`~parachute.model.params.Parachute` field they stand for.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np

from ...model.aero import PolynomialAero
from ..equilibrium import bracketed_roots, eaton_glides
from ...model.inertia import apparent_terms
from ..linear import appendix_a_lat, appendix_a_long
from ...model.params import FIELD_RULES, Parachute

__all__ = [
    "FIELDS",
    "ParameterBatch",
    "EquilibriumBatch",
    "StabilityBatch",
    "equilibria",
    "long_matrices",
    "lat_matrices",
    "lateral_pair",
    "lateral_rules",
    "lateral_c2",
    "max_real_long_many",
    "min_cn_alpha_many",
    "analyze_many",
]

_DEG = math.pi / 180.0

#: The numeric fields of :class:`~parachute.model.params.Parachute`, in declaration order.
FIELDS = tuple(f.name for f in dataclasses.fields(Parachute))

#: Growth rate [1/s] given to trial C_Nα values without a glide, so that the bracketing
#: search of :func:`min_cn_alpha_many` treats them as unstable (it needs only the sign).
_NO_GLIDE = 1e3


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
    def _trusted(cls, columns: dict[str, np.ndarray]) -> "ParameterBatch":
        """A batch from columns known to be valid (subsets, repeats, new C_Nα values)."""
        self = object.__new__(cls)
        self._cols = columns
        self.n = next(iter(columns.values())).size
        return self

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
        return ParameterBatch._trusted({k: v[index] for k, v in self._cols.items()})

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
        return ParameterBatch._trusted({k: np.repeat(v, times) for k, v in self._cols.items()})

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


@dataclass(frozen=True)
class EquilibriumBatch:
    """Eaton glides of a :class:`ParameterBatch` (NaN where there is none).

    Attributes
    ----------
    u, w : numpy.ndarray
        Body-axis velocity [m/s].
    theta : numpy.ndarray
        Pitch angle [rad].
    alpha : numpy.ndarray
        Angle of attack [rad].
    glide : numpy.ndarray of bool
        True where a gliding equilibrium exists.
    """

    u: np.ndarray
    w: np.ndarray
    theta: np.ndarray
    alpha: np.ndarray
    glide: np.ndarray

    @property
    def V(self) -> np.ndarray:  # noqa: N802 - the paper's symbol
        """Speed [m/s]."""
        return np.hypot(self.u, self.w)


def equilibria(batch: ParameterBatch) -> EquilibriumBatch:
    """Eaton gliding equilibria (Eqs. 14-17) of every set of ``batch``.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets (polynomial aerodynamics, Eqs. 9-10).

    Returns
    -------
    EquilibriumBatch
        ``glide`` is False where :func:`parachute.analysis.equilibrium.eaton_equilibrium`
        raises :class:`~parachute.analysis.equilibrium.NoEquilibriumError` (no root below 89°,
        or C_T ≤ 0 at the root); u, w, θ, α are NaN there.

    Notes
    -----
    :func:`parachute.analysis.equilibrium.eaton_glides` of the batch, the function that
    :func:`~parachute.analysis.equilibrium.eaton_equilibrium` calls for one set; the one-set
    API's residual check of the nonlinear right-hand side is not repeated.
    """
    u, w, theta, alpha, ct = eaton_glides(batch)
    with np.errstate(invalid="ignore"):
        glide = ~np.isnan(alpha) & (ct > 0)
    return EquilibriumBatch(u=u, w=w, theta=theta, alpha=np.where(glide, alpha, np.nan), glide=glide)


def _coefficients(batch: ParameterBatch, eq: EquilibriumBatch):
    """C_N, C_T and their slopes [1/rad] at each set's α0 (Eqs. 9-10)."""
    aero = PolynomialAero.from_params(batch)  # arrays of slopes and trim angles
    cn0, ct0 = aero.coefficients(eq.alpha)
    dcn, dct = aero.derivatives(eq.alpha)
    return cn0, ct0, dcn, dct


def long_matrices(batch: ParameterBatch, eq: EquilibriumBatch | None = None) -> np.ndarray:
    """A_long over (u', w', q', θ') of every set, Appendix A Eqs. (32), (34), (36), (39).

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    numpy.ndarray, shape (n, 4, 4)
        NaN where there is no glide.

    Notes
    -----
    :func:`parachute.analysis.linear.appendix_a_long` on arrays, the entries (and errata)
    that :func:`parachute.analysis.linear.appendix_a` uses for one set.
    """
    eq = equilibria(batch) if eq is None else eq
    cn0, ct0, dcn, dct = _coefficients(batch, eq)
    return appendix_a_long(batch, eq.u, eq.w, eq.theta, cn0, ct0, dcn, dct)


def lat_matrices(batch: ParameterBatch, eq: EquilibriumBatch | None = None) -> np.ndarray:
    """A_lat over (v', p', r', φ', ψ') of every set, Appendix A Eqs. (33), (35), (37), (38), (40).

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    numpy.ndarray, shape (n, 5, 5)
        NaN where there is no glide.

    Notes
    -----
    :func:`parachute.analysis.linear.appendix_a_lat` on arrays, the entries (and errata)
    that :func:`parachute.analysis.linear.appendix_a` uses for one set.
    """
    eq = equilibria(batch) if eq is None else eq
    cn0, _ = PolynomialAero.from_params(batch).coefficients(eq.alpha)
    return appendix_a_lat(batch, eq.u, eq.w, eq.theta, cn0)


def lateral_pair(batch: ParameterBatch, eq: EquilibriumBatch | None = None):
    """The live lateral pair, roots of λ² − T λ + c₂ = 0, in closed form.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray, numpy.ndarray)
        ``(trace, c2, growth, freq)``: T = tr A_lat [1/s], c₂ [1/s²] (the
        :func:`parachute.analysis.stability.lateral_margin` closed form), the larger real part
        of the pair [1/s] and its imaginary part abs(Im λ) [rad/s] (0 for a real pair).

    Notes
    -----
    A_lat has three zero eigenvalues (a zero ψ' column, a zero ṙ' row, and the
    glide's freedom of direction about the symmetry axis), so its characteristic
    polynomial is λ³ (λ² − T λ + c₂).
    """
    eq = equilibria(batch) if eq is None else eq
    a = lat_matrices(batch, eq)
    tr = a[:, 0, 0] + a[:, 1, 1]
    c2 = lateral_c2(batch, eq.w, eq.theta)
    disc = 0.25 * tr * tr - c2
    with np.errstate(invalid="ignore"):
        root = np.sqrt(np.abs(disc))
        growth = 0.5 * tr + np.where(disc > 0, root, 0.0)
        freq = np.where(disc < 0, root, 0.0)
    return tr, c2, growth, freq


def lateral_rules(params) -> np.ndarray:
    """Section III.C's rule of each set: ``"unstable"`` (A_33 > A_11), ``"neutral"`` or ``"stable"``.

    Parameters
    ----------
    params : Parachute or ParameterBatch
        One set (a batch of one) or many.

    Returns
    -------
    numpy.ndarray of str (object), shape (n,)
        ``"neutral"`` where A_33 and A_11 agree to 1e-12 relative (their rounding).
    """
    t = apparent_terms(params)
    a11, a33 = np.atleast_1d(t.a11), np.atleast_1d(t.a33)
    neutral = np.isclose(a33, a11, rtol=1e-12, atol=0.0)
    return np.where(neutral, "neutral", np.where(a33 > a11, "unstable", "stable")).astype(object)


def lateral_c2(params, w0, theta0) -> np.ndarray:
    """c₂, the product of the live lateral eigenvalues [1/s²], in closed form, on arrays.

    Parameters
    ----------
    params : Parachute or ParameterBatch
        One set (a batch of one) or many.
    w0 : array_like
        Equilibrium w [m/s].
    theta0 : array_like
        Equilibrium pitch θ0 [rad].

    Returns
    -------
    numpy.ndarray, shape (n,)
        c₂ = N / (z_CG det); negative means a real lateral divergence.

    Notes
    -----
    N = (A_33 − A_11) w0² [z_CG (m + A_33) − K] + m g z_CG cos θ0 [z_CG (m + A_11) − K],
    K = K_1 + A_15, det = (m + A_11)(I_xx + A_55) − K²
    (``parachute.analysis.symbolic.lateral_minor_sum_closed_form``).
    """
    t = apparent_terms(params)
    k = params.k1 + t.a15
    zc, m = params.z_cg, params.mass
    det = (m + t.a11) * (params.ixx + t.a55) - k * k
    num = (t.a33 - t.a11) * w0**2 * (zc * (m + t.a33) - k) + m * params.gravity * zc * np.cos(theta0) * (
        zc * (m + t.a11) - k
    )
    return np.atleast_1d(num / (zc * det))


def max_real_long_many(batch: ParameterBatch, eq: EquilibriumBatch | None = None) -> np.ndarray:
    """max Re λ(A_long) of every set [1/s]; a set without a glide gets +1e3.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets.
    eq : EquilibriumBatch, optional
        Their equilibria (computed when omitted).

    Returns
    -------
    numpy.ndarray
        As :func:`parachute.analysis.stability.max_real_long`, with the no-glide value that
        :func:`parachute.analysis.stability.min_cn_alpha` uses.
    """
    eq = equilibria(batch) if eq is None else eq
    out = np.full(batch.n, _NO_GLIDE)
    ok = eq.glide
    if ok.any():
        a = long_matrices(batch, eq)[ok]
        out[ok] = np.linalg.eigvals(a).real.max(axis=1)
    return out


def _max_real_at(batch: ParameterBatch, cn_alpha: np.ndarray) -> np.ndarray:
    cols = dict(batch._cols)
    cols["cn_alpha"] = np.asarray(cn_alpha, dtype=float)  # finite trial values: still valid
    return max_real_long_many(ParameterBatch._trusted(cols))


def min_cn_alpha_many(
    batch: ParameterBatch,
    lo: float = 1e-4,
    hi: float = 1.0,
    n_scan: int = 48,
    xtol: float = 1e-10,
    chunk: int = 2000,
    progress: Callable[[int, int], None] | None = None,
) -> np.ndarray:
    """Minimum C_Nα [1/deg] for longitudinal stability of every set (Figs. 6-7).

    Parameters
    ----------
    batch : ParameterBatch
        Every field but ``cn_alpha`` is held.
    lo, hi : float
        Search range [1/deg].
    n_scan : int
        Geometric scan points used to bracket the root.
    xtol : float
        Absolute tolerance on C_Nα [1/deg].
    chunk : int
        Sets solved together (bounds memory: ``chunk * n_scan`` equilibria at once).
    progress : callable, optional
        ``progress(done, total)`` after each chunk.

    Returns
    -------
    numpy.ndarray
        NaN where max Re λ does not change sign from + to − in [lo, hi] (where
        :func:`parachute.analysis.stability.min_cn_alpha` raises ``BoundaryNotFoundError``).

    Notes
    -----
    A geometric scan of ``n_scan`` points brackets the first crossing from + to −, and
    ``scipy.optimize.elementwise.find_root`` (Chandrupatla's method) refines every
    bracket at once, to ``xtol`` plus 4 eps relative.  At each trial C_Nα the
    equilibrium is recomputed (Eqs. 14-17), as Section III.B requires; trial values
    without a gliding equilibrium count as unstable.  :func:`parachute.analysis.stability.min_cn_alpha`
    is this function for one set.
    """
    if not (0 < lo < hi):
        raise ValueError(f"the C_N_alpha search range must satisfy 0 < lo < hi, got lo={lo!r}, hi={hi!r}")
    if n_scan < 2:
        raise ValueError(f"n_scan must be >= 2, got {n_scan!r}")
    grid = np.geomspace(lo, hi, n_scan)
    out = np.full(batch.n, np.nan)
    for start in range(0, batch.n, chunk):
        stop = min(batch.n, start + chunk)
        sub = batch.take(np.arange(start, stop))
        out[start:stop] = _boundary_chunk(sub, grid, xtol)
        if progress is not None:
            progress(stop, batch.n)
    return out


def _max_real_of(cn_alpha, *columns):
    """max Re λ(A_long) at trial ``cn_alpha`` of the sets whose :data:`FIELDS` are ``columns``.

    An elementwise function for ``find_root``: it may pass any shape, and subsets.
    """
    cols = {f: np.ravel(c) for f, c in zip(FIELDS, columns)}
    cols["cn_alpha"] = np.ravel(cn_alpha)  # finite trial values in a valid bracket: still valid
    return max_real_long_many(ParameterBatch._trusted(cols)).reshape(np.shape(cn_alpha))


def _boundary_chunk(sub: ParameterBatch, grid: np.ndarray, xtol: float) -> np.ndarray:
    n, ns = sub.n, grid.size
    vals = _max_real_at(sub.repeat(ns), np.tile(grid, n)).reshape(n, ns)
    cross = (vals[:, :-1] > 0) & (vals[:, 1:] < 0)
    found = cross.any(axis=1)
    out = np.full(n, np.nan)
    if not found.any():
        return out
    rows = np.nonzero(found)[0]
    i = np.argmax(cross[rows], axis=1)  # the first + -> - bracket
    part = sub.take(rows)
    out[rows] = bracketed_roots(_max_real_of, grid[i], grid[i + 1], tuple(part._cols[f] for f in FIELDS), xtol)
    return out


@dataclass(frozen=True)
class StabilityBatch:
    """Stability of N parameter sets at their own C_Nα (the per-draw analysis).

    Attributes
    ----------
    equilibrium : EquilibriumBatch
        Glides (``glide`` False where none).
    long_growth : numpy.ndarray
        max Re λ(A_long) [1/s] (NaN without a glide).
    long_stable : numpy.ndarray of bool
        max Re λ(A_long) < 0 (False without a glide).
    lat_rule : numpy.ndarray of str
        Section III.C's rule: ``"unstable"``, ``"neutral"`` or ``"stable"``.
    lat_verdict : numpy.ndarray of str
        :func:`parachute.analysis.stability.lateral_verdict` (``"divergent"`` where the rule
        says stable but c₂ < 0), or ``"no-glide"``.
    lat_c2 : numpy.ndarray
        c₂ [1/s²], product of the live lateral eigenvalues.
    lat_growth : numpy.ndarray
        Larger real part of the live lateral pair [1/s].
    lat_freq : numpy.ndarray
        abs(Im λ) of the live lateral pair [rad/s] (0 for a real pair).
    """

    equilibrium: EquilibriumBatch
    long_growth: np.ndarray
    long_stable: np.ndarray
    lat_rule: np.ndarray
    lat_verdict: np.ndarray
    lat_c2: np.ndarray
    lat_growth: np.ndarray
    lat_freq: np.ndarray

    def to_frame(self):
        """One row per set: equilibrium (degrees at the edge), verdicts and rates.

        Returns
        -------
        pandas.DataFrame
            Columns ``glide, u, w, V, alpha_deg, theta_deg, long_growth, long_stable,
            lat_rule, lat_verdict, lat_c2, lat_growth, lat_freq``.
        """
        import pandas as pd

        e = self.equilibrium
        return pd.DataFrame(
            {
                "glide": e.glide, "u": e.u, "w": e.w, "V": e.V,
                "alpha_deg": e.alpha / _DEG, "theta_deg": e.theta / _DEG,
                "long_growth": self.long_growth, "long_stable": self.long_stable,
                "lat_rule": self.lat_rule, "lat_verdict": self.lat_verdict,
                "lat_c2": self.lat_c2, "lat_growth": self.lat_growth, "lat_freq": self.lat_freq,
            }
        )  # fmt: skip


def _as_batch(params) -> ParameterBatch:
    if isinstance(params, ParameterBatch):
        return params
    if isinstance(params, Parachute):
        return ParameterBatch.from_params(params)
    if isinstance(params, Mapping):
        return ParameterBatch(params)
    if isinstance(params, Iterable):
        return ParameterBatch.from_params(list(params))
    raise ValueError(f"params must be a ParameterBatch, a Parachute or a sequence of them, got {type(params).__name__}")


def analyze_many(params) -> StabilityBatch:
    """Equilibrium, longitudinal stability and lateral verdict of many parameter sets.

    Parameters
    ----------
    params : ParameterBatch, Parachute, sequence of Parachute, or mapping
        The sets; a mapping of field name to arrays is passed to
        :class:`ParameterBatch`.

    Returns
    -------
    StabilityBatch
        Agrees set by set with :func:`parachute.analysis.stability.max_real_long`,
        :func:`~parachute.analysis.stability.lateral_verdict` and
        :func:`~parachute.analysis.stability.lateral_margin`.

    Raises
    ------
    ValueError
        For invalid parameters (the message names the field).
    """
    batch = _as_batch(params)
    eq = equilibria(batch)
    glide = eq.glide
    long_growth = np.full(batch.n, np.nan)
    if glide.any():
        long_growth[glide] = np.linalg.eigvals(long_matrices(batch, eq)[glide]).real.max(axis=1)
    with np.errstate(invalid="ignore"):
        long_stable = glide & (long_growth < 0)
    rule = lateral_rules(batch)
    with np.errstate(invalid="ignore", divide="ignore"):
        _, c2, growth, freq = lateral_pair(batch, eq)
        verdict = np.where((rule == "stable") & (c2 < 0), "divergent", rule).astype(object)
    verdict[~glide] = "no-glide"
    return StabilityBatch(
        equilibrium=eq, long_growth=long_growth, long_stable=long_stable, lat_rule=rule,
        lat_verdict=verdict, lat_c2=c2, lat_growth=growth, lat_freq=freq,
    )  # fmt: skip
