"""Tolerances for comparing two numerical paths, each derived from a bound.

Two paths that implement the same mathematics (compiled against reference, batched against
one at a time, sympy against the kernel) agree only up to rounding, and rounding differs by
CPU, libm and compiler (fused multiply-adds, vectorized math, reassociation).  A tolerance
must therefore follow from what rounding *can* do, never from what one machine showed:

* :func:`eval_tol`: one evaluation of the same expression.  Each result is a sum of terms
  evaluated with a few dozen roundings each, possibly after a linear solve; its error is at
  most ``n_ops * eps * (sum of |terms|) * cond``.  We do not trace every term, so the scale
  is the largest magnitude in the vector and the budget is 1e3 roundings times the
  condition number of any linear solve on the way.
* :func:`global_error`: two integrations of one ODE by the same adaptive method at the same
  tolerance take step sequences that rounding may move; each then differs from the exact
  solution by its global error ``E``, and from each other by at most about ``2 E``.  ``E`` is
  measured against a run at ``rtol = 1e-12`` (its own error is 1e-4 of ``E`` or less), per
  column as the largest error along the run (an error crosses zero pointwise, so pointwise
  values are no bound).  A measured error can still be accidentally small (a single
  summary such as the time to ground, where one step sequence happens to land close), so
  the error scale is never taken below the local tolerance, ``rtol`` times the column's
  scale: an adaptive method keeps each step's error near that, and the global error is
  not expected below it.  The paths must agree within ``10`` times that scale: the factor
  2 of the triangle inequality times 5 for a step sequence whose error constant differs
  from the measured one.  A wrong method (a coefficient off, a missed stage) misses this
  by orders of magnitude.
"""

from __future__ import annotations

import numpy as np

EPS = np.finfo(float).eps
#: Roundings allowed per evaluated component (a kernel evaluation is a few hundred flops).
N_ROUNDINGS = 1e3
#: Triangle inequality (2) times a step-sequence allowance (5): see the module docstring.
GLOBAL_FACTOR = 10.0


def eval_tol(values, cond: float = 1.0) -> float:
    """Absolute tolerance for one evaluation of the same expression on two paths.

    Parameters
    ----------
    values : array_like
        The reference values (their largest magnitude sets the scale).
    cond : float, optional
        Condition number of a linear solve inside the evaluation (1 if none).

    Returns
    -------
    float
        ``N_ROUNDINGS * eps * cond * max|values|``.
    """
    scale = float(np.max(np.abs(values))) if np.size(values) else 0.0
    return N_ROUNDINGS * EPS * max(cond, 1.0) * max(scale, np.finfo(float).tiny)


def global_error(at_rtol, truth) -> np.ndarray:
    """Per-column global error of an adaptive integration, measured against a tight run.

    Parameters
    ----------
    at_rtol, truth : array_like, shape (n,) or (n, k)
        The run at the tolerance under test and one at ``rtol = 1e-12``, at the same
        output times.

    Returns
    -------
    numpy.ndarray, shape (k,) or ()
        The largest absolute difference of each column along the run.
    """
    d = np.abs(np.asarray(at_rtol, float) - np.asarray(truth, float))
    return d.max(axis=0) if d.ndim > 1 else d.max()


def assert_within_global_error(a, b, truth, what: str = "", rtol: float = 1e-8) -> None:
    """Assert that two paths agree within the bound of :func:`global_error`.

    Parameters
    ----------
    a, b : array_like
        The two paths' results at the same tolerance and the same output times.
    truth : array_like
        ``b``'s problem at ``rtol = 1e-12``.
    what : str, optional
        A label for the failure message.
    rtol : float, optional
        The relative tolerance both paths ran at (the floor of the error scale).
    """
    a, b = np.asarray(a, float), np.asarray(b, float)
    scale = np.abs(b).max(axis=0) if b.ndim > 1 else np.abs(b).max()
    tol = GLOBAL_FACTOR * np.maximum(global_error(b, truth), rtol * np.maximum(scale, 1.0))
    err = np.abs(a - b).max(axis=0) if a.ndim > 1 else np.abs(a - b).max()
    bad = np.atleast_1d(err > tol)
    assert not bad.any(), (
        f"{what}: paths differ beyond 10x the global error scale in columns {np.flatnonzero(bad).tolist()}: "
        f"difference {np.atleast_1d(err)[bad]} against bound {np.atleast_1d(tol)[bad]}"
    )


def eig_tol(a, da, which=None) -> float:
    """Bound on how far the eigenvalues of ``a`` move when ``a`` moves by ``da``.

    First-order perturbation theory: ``|dλ_i| <= κ_i ||dA||_2`` with ``κ_i = 1 / |y_i^H x_i|``
    for unit left and right eigenvectors (Wilkinson).  A factor 10 covers the second order
    and the eigen-solver's own backward error (``eval_tol`` of the matrix, added to ``dA``).

    Parameters
    ----------
    a : array_like, shape (n, n)
        The reference matrix.
    da : array_like, shape (n, n)
        The other path's matrix minus ``a``.
    which : array_like of int, optional
        Indices of the eigenvalues (in ``scipy.linalg.eig`` order) that are compared; a
        (nearly) defective one (κ > 1e8) gets the square-root bound of a 2x2 Jordan block
        (larger blocks must be left out).  Default: all.

    Returns
    -------
    float
    """
    from scipy.linalg import eig

    a = np.asarray(a, float)
    lam, yl, xr = eig(a, left=True, right=True)
    yl = yl / np.linalg.norm(yl, axis=0)
    xr = xr / np.linalg.norm(xr, axis=0)
    overlap = np.abs(np.sum(yl.conj() * xr, axis=0))
    idx = np.arange(lam.size) if which is None else np.asarray(which)
    size = np.linalg.norm(np.asarray(da, float), 2) + eval_tol(a)
    if (overlap[idx] < 1e-8).any():
        # κ > 1e8: a (nearly) defective eigenvalue, a 2x2 Jordan block here (a planar glide's
        # double zero); it moves as the square root of the perturbation (Lidskii)
        return float(10.0 * np.sqrt(size * np.linalg.norm(a, 2)))
    return float(10.0 * (1.0 / overlap[idx]).max() * size)
