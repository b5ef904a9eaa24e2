"""Batched stability: equilibria, A_long, A_lat and the C_Nα boundary of many parameter sets.

The one-at-a-time path (:func:`parachute.equilibrium.eaton_equilibrium`,
:func:`parachute.linear.appendix_a`, :func:`parachute.stability.min_cn_alpha`) solves
one parameter set per call.  Sweeps (Figs. 6-7, the stability atlas, Monte Carlo
set-up, Sobol' samples) need thousands; here every step works on arrays of N sets:

* **Equilibrium** (Eqs. 14-17).  Dividing the Eq. (16) balance by z_CG C_Nα α gives
  G(α) = α/α_t − 1 + κ h(α) with h(α) = sin 2α / 2α and κ = 2 (A_33 − A_11) /
  (ρ S z_CG C_Nα) (radians).  For z_CG C_Nα > 0 and α_t < 45° the root is unique
  whenever it exists: for κ ≤ 0, G increases everywhere; for κ > 0 every root lies
  below α_t, where G' ≥ cos 2α_t / (α_t h(α_t)) > 0 once κ h(α_t) ≤ 1, and no root
  exists when κ h(α_t) > 1.  Those sets are solved by a vectorized, bracketed
  Newton iteration.  Any other set (negative z_CG or C_Nα, α_t ≥ 45°) goes through
  the same 1781-point scan as the one-at-a-time solver, vectorized, and the root
  nearest α_t is refined by bisection.
* **Linearization**: Appendix A's Eqs. (32)-(40) from
  :func:`parachute.linear.appendix_a_long` and :func:`~parachute.linear.appendix_a_lat`,
  which :func:`parachute.linear.appendix_a` calls for one set: the entries are
  written once, on arrays.
* **Eigenvalues**: ``numpy.linalg.eigvals`` on stacked 4x4 matrices for A_long; for
  A_lat the characteristic polynomial is λ³ (λ² − T λ + c₂) (three zero
  eigenvalues), so the live pair comes in closed form from T = tr A_lat and c₂.
* **Boundary** (minimum C_Nα): the same geometric scan and first + → − bracket as
  :func:`parachute.stability.min_cn_alpha`, then a vectorized Illinois (regula falsi)
  iteration with a bisection guard, to an absolute tolerance on C_Nα.

SI units and radians inside; the C_Nα values are per degree, like the
:class:`~parachute.params.Parachute` field they stand for.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Callable, Iterable, Mapping, Sequence

import numpy as np

from .aero import PolynomialAero
from .kernel import polynomial_aero
from .inertia import apparent_terms
from .linear import appendix_a_lat, appendix_a_long
from .params import FIELD_RULES, Parachute

__all__ = [
    "FIELDS",
    "ParameterBatch",
    "EquilibriumBatch",
    "StabilityBatch",
    "equilibria",
    "long_matrices",
    "lat_matrices",
    "lateral_pair",
    "max_real_long_many",
    "min_cn_alpha_many",
    "analyze_many",
]

_DEG = math.pi / 180.0

#: The numeric fields of :class:`~parachute.params.Parachute`, in declaration order.
FIELDS = tuple(f.name for f in dataclasses.fields(Parachute))

#: Growth rate [1/s] of trial C_Nα values without a glide (as in ``stability``).
_NO_GLIDE = 1e3

#: The equilibrium scan of :func:`parachute.equilibrium.eaton_equilibrium`.
_SCAN = np.linspace(1e-4, 89.0 * _DEG, 1781)



class ParameterBatch:
    """N parameter sets as one float array per :class:`~parachute.params.Parachute` field.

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
            ``(a11, a33, a55, a15)``, as :func:`parachute.inertia.apparent_terms`.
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


def _h(alpha):
    x = 2.0 * alpha
    return np.sin(x) / x


def _newton_g(lo, hi, at, kappa, iters: int = 60):
    """Root of G(α) = α/α_t − 1 + κ h(α), increasing on [lo, hi] with G(lo) < 0 < G(hi)."""
    x = np.clip(at * (1.0 - kappa * _h(at)), lo, hi)  # first order in κ
    lo, hi = lo.copy(), hi.copy()
    active = np.ones(x.shape, bool)
    for _ in range(iters):
        xa, ka, ta = x[active], kappa[active], at[active]
        s2, c2 = np.sin(2 * xa), np.cos(2 * xa)
        h = s2 / (2 * xa)
        g = xa / ta - 1.0 + ka * h
        dg = 1.0 / ta + ka * (2 * xa * c2 - s2) / (2 * xa * xa)
        la, ha = lo[active], hi[active]
        neg = g < 0
        la = np.where(neg, xa, la)
        ha = np.where(neg, ha, xa)
        with np.errstate(divide="ignore", invalid="ignore"):
            xn = xa - g / dg
        bad = ~np.isfinite(xn) | (xn <= la) | (xn >= ha)
        xn = np.where(bad, 0.5 * (la + ha), xn)
        done = (np.abs(xn - xa) <= 1e-15 * np.maximum(1.0, xa)) | (g == 0) | (ha - la <= 1e-16)
        xn = np.where(g == 0, xa, xn)
        idx = np.nonzero(active)[0]
        x[idx], lo[idx], hi[idx] = xn, la, ha
        active[idx[done]] = False
        if not active.any():
            break
    return x


def _scan_roots(cna, ctt, cta, at, zc, c):
    """The one-at-a-time scan, vectorized: the root nearest α_t (NaN where none)."""
    n = cna.size
    out = np.full(n, np.nan)
    grid = _SCAN
    for start in range(0, n, 256):
        sl = slice(start, min(n, start + 256))
        a = grid[None, :]
        cn, _ = polynomial_aero(a, cna[sl, None], ctt[sl, None], cta[sl, None], at[sl, None])
        f = zc[sl, None] * cn + c[sl, None] * np.sin(a) * np.cos(a)
        g = f / a
        sg = np.sign(g)
        change = sg[:, :-1] * sg[:, 1:] <= 0
        mid = 0.5 * (grid[:-1] + grid[1:])
        dist = np.where(change, np.abs(mid[None, :] - at[sl, None]), np.inf)
        k = np.argmin(dist, axis=1)
        has = np.isfinite(dist[np.arange(dist.shape[0]), k])
        rows = np.nonzero(has)[0]
        if rows.size == 0:
            continue
        lo, hi = grid[k[rows]], grid[k[rows] + 1]
        glo = g[rows, k[rows]]
        args = (cna[sl][rows], ctt[sl][rows], cta[sl][rows], at[sl][rows], zc[sl][rows], c[sl][rows])

        def fval(x, args=args):
            cn_, _ = polynomial_aero(x, *args[:4])
            return args[4] * cn_ + args[5] * np.sin(x) * np.cos(x)

        flo = np.where(glo == 0, 0.0, fval(lo))
        exact = flo == 0
        for _ in range(64):
            m = 0.5 * (lo + hi)
            fm = fval(m)
            left = np.sign(fm) == np.sign(flo)
            lo = np.where(left, m, lo)
            flo = np.where(left, fm, flo)
            hi = np.where(left, hi, m)
        root = np.where(exact, grid[k[rows]], 0.5 * (lo + hi))
        out[np.arange(n)[sl][rows]] = root
    return out


def equilibria(batch: ParameterBatch) -> EquilibriumBatch:
    """Eaton gliding equilibria (Eqs. 14-17) of every set of ``batch``.

    Parameters
    ----------
    batch : ParameterBatch
        The parameter sets (polynomial aerodynamics, Eqs. 9-10).

    Returns
    -------
    EquilibriumBatch
        ``glide`` is False where :func:`parachute.equilibrium.eaton_equilibrium`
        raises :class:`~parachute.equilibrium.NoEquilibriumError` (no root below 89°,
        or C_T ≤ 0 at the root); u, w, θ, α are NaN there.

    Notes
    -----
    The root is the one the one-at-a-time solver picks (see the module docstring);
    it is converged to about 1e-15 rad.  The one-at-a-time solver's residual check
    of the nonlinear right-hand side is not repeated.
    """
    cna, ctt, cta, at = batch.aero()
    a11, a33, _, _ = batch.apparent()
    rho, s, zc = batch.density, batch.area, batch.z_cg
    c = 2.0 * (a33 - a11) / (rho * s)
    a = zc * cna
    alpha = np.full(batch.n, np.nan)
    fast = (a > 0) & (at < 45.0 * _DEG)
    lo_s, hi_s = _SCAN[0], _SCAN[-1]
    if fast.any():
        idx = np.nonzero(fast)[0]
        kap = c[idx] / a[idx]
        ta = at[idx]

        def big_g(x):
            return x / ta - 1.0 + kap * _h(x)

        g_lo = big_g(np.full(idx.size, lo_s))
        hi = np.where(kap > 0, np.minimum(ta, hi_s), hi_s)
        g_hi = big_g(hi)
        has = (g_lo < 0) & (g_hi >= 0) & ~((kap > 0) & (kap * _h(ta) > 1.0))
        exact_hi = has & (g_hi == 0)
        sel = has & ~exact_hi
        root = np.full(idx.size, np.nan)
        root[exact_hi] = hi[exact_hi]
        if sel.any():
            root[sel] = _newton_g(np.full(sel.sum(), lo_s), hi[sel], ta[sel], kap[sel])
        alpha[idx] = root
    slow = ~fast
    if slow.any():
        idx = np.nonzero(slow)[0]
        alpha[idx] = _scan_roots(cna[idx], ctt[idx], cta[idx], at[idx], zc[idx], c[idx])
    cn, ct = polynomial_aero(alpha, cna, ctt, cta, at)
    with np.errstate(invalid="ignore"):
        glide = np.isfinite(alpha) & (ct > 0)
    alpha = np.where(glide, alpha, np.nan)
    cn, ct = np.where(glide, cn, np.nan), np.where(glide, ct, np.nan)
    qs = batch.mass * batch.gravity / np.hypot(cn, ct)
    v = np.sqrt(2.0 * qs / (rho * s))
    theta = np.arctan2(-cn, ct)
    return EquilibriumBatch(u=v * np.sin(alpha), w=v * np.cos(alpha), theta=theta, alpha=alpha, glide=glide)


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
    :func:`parachute.linear.appendix_a_long` on arrays, the entries (and errata)
    that :func:`parachute.linear.appendix_a` uses for one set.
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
    :func:`parachute.linear.appendix_a_lat` on arrays, the entries (and errata)
    that :func:`parachute.linear.appendix_a` uses for one set.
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
        :func:`parachute.stability.lateral_margin` closed form), the larger real part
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
    a11, a33, a55, a15 = batch.apparent()
    k = batch.k1 + a15
    zc, m, w0 = batch.z_cg, batch.mass, eq.w
    det = (m + a11) * (batch.ixx + a55) - k * k
    num = (a33 - a11) * w0**2 * (zc * (m + a33) - k) + m * batch.gravity * zc * np.cos(eq.theta) * (
        zc * (m + a11) - k
    )
    c2 = num / (zc * det)
    disc = 0.25 * tr * tr - c2
    with np.errstate(invalid="ignore"):
        root = np.sqrt(np.abs(disc))
        growth = 0.5 * tr + np.where(disc > 0, root, 0.0)
        freq = np.where(disc < 0, root, 0.0)
    return tr, c2, growth, freq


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
        As :func:`parachute.stability.max_real_long`, with the no-glide value that
        :func:`parachute.stability.min_cn_alpha` uses.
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
        :func:`parachute.stability.min_cn_alpha` raises ``BoundaryNotFoundError``).

    Notes
    -----
    The scan and the choice of bracket are those of
    :func:`parachute.stability.min_cn_alpha`; inside the bracket an Illinois
    iteration replaces ``brentq``, so the two agree to about ``xtol``.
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


def _boundary_chunk(sub: ParameterBatch, grid: np.ndarray, xtol: float) -> np.ndarray:
    n, ns = sub.n, grid.size
    vals = _max_real_at(sub.repeat(ns), np.tile(grid, n)).reshape(n, ns)
    cross = (vals[:, :-1] > 0) & (vals[:, 1:] < 0)
    found = cross.any(axis=1)
    out = np.full(n, np.nan)
    if not found.any():
        return out
    rows = np.nonzero(found)[0]
    i = np.argmax(cross[rows], axis=1)
    a, b = grid[i], grid[i + 1]
    fa, fb = vals[rows, i], vals[rows, i + 1]
    part = sub.take(rows)
    x = _illinois(part, a, b, fa, fb, xtol)
    out[rows] = x
    return out


def _illinois(part: ParameterBatch, a, b, fa, fb, xtol: float, max_iter: int = 200):
    """Bracketed Illinois iteration on max Re λ(C_Nα), vectorized, with a bisection guard."""
    a, b, fa, fb = a.copy(), b.copy(), fa.copy(), fb.copy()
    best = b.copy()
    active = np.ones(a.size, bool)
    width0 = np.abs(b - a)
    side = np.zeros(a.size, int)  # which end was replaced last: +1 a, -1 b
    for it in range(max_iter):
        idx = np.nonzero(active)[0]
        if idx.size == 0:
            break
        aa, bb, faa, fbb = a[idx], b[idx], fa[idx], fb[idx]
        with np.errstate(divide="ignore", invalid="ignore"):
            x = (aa * fbb - bb * faa) / (fbb - faa)
        slow = np.abs(bb - aa) > 0.5 * width0[idx]
        bad = ~np.isfinite(x) | (x <= np.minimum(aa, bb)) | (x >= np.maximum(aa, bb))
        if it % 3 == 2:
            x = np.where(slow, 0.5 * (aa + bb), x)
            width0[idx] = np.abs(bb - aa)
        x = np.where(bad, 0.5 * (aa + bb), x)
        fx = _max_real_at(part.take(idx), x)
        # keep the bracket: the root lies between the ends whose values differ in sign
        same_a = np.sign(fx) == np.sign(faa)
        sd = side[idx]
        # replace a when fx has a's sign, else replace b; halve the stale end (Illinois)
        new_a = np.where(same_a, x, aa)
        new_fa = np.where(same_a, fx, np.where(sd == -1, 0.5 * faa, faa))
        new_b = np.where(same_a, bb, x)
        new_fb = np.where(same_a, np.where(sd == 1, 0.5 * fbb, fbb), fx)
        side[idx] = np.where(same_a, 1, -1)
        a[idx], b[idx], fa[idx], fb[idx] = new_a, new_b, new_fa, new_fb
        best[idx] = x
        done = (np.abs(new_b - new_a) <= xtol) | (fx == 0)
        active[idx[done]] = False
    return best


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
        :func:`parachute.stability.lateral_verdict` (``"divergent"`` where the rule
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
        Agrees set by set with :func:`parachute.stability.max_real_long`,
        :func:`~parachute.stability.lateral_verdict` and
        :func:`~parachute.stability.lateral_margin`.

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
    a11, a33, _, _ = batch.apparent()
    neutral = np.isclose(a33, a11, rtol=1e-12, atol=0.0)
    rule = np.where(neutral, "neutral", np.where(a33 > a11, "unstable", "stable")).astype(object)
    with np.errstate(invalid="ignore", divide="ignore"):
        _, c2, growth, freq = lateral_pair(batch, eq)
        verdict = np.where((rule == "stable") & (c2 < 0), "divergent", rule).astype(object)
    verdict[~glide] = "no-glide"
    return StabilityBatch(
        equilibrium=eq, long_growth=long_growth, long_stable=long_stable, lat_rule=rule,
        lat_verdict=verdict, lat_c2=c2, lat_growth=growth, lat_freq=freq,
    )  # fmt: skip
