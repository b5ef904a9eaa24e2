"""The step-size controller of the compiled integrator: scipy's initial step and its step factor.

Constants from scipy 1.17.1, ``scipy/integrate/_ivp/rk.py`` (``SAFETY``, ``MIN_FACTOR``,
``MAX_FACTOR``) and the initial-step rule of ``scipy/integrate/_ivp/common.py``
(``select_initial_step``, for the error estimator of order 4).
"""

from __future__ import annotations

import numpy as np

from ._kernels import evaluate
from ._options import INLINE, JIT, nb

__all__ = ["SAFETY", "MIN_FACTOR", "MAX_FACTOR", "initial_step", "adapt", "rms"]

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0

if nb is not None:

    @nb.njit(**JIT)
    def rms(x):
        """The root mean square of ``x``."""
        return np.sqrt(np.sum(x * x) / x.size)

    @nb.njit(**JIT)
    def initial_step(rhs, kid, y, f, pk, ap, ep, t_bound, rtol, atol):
        """The first step's size [s] (scipy ``select_initial_step``, order 4), ``f`` = dy/dt at ``y``."""
        n = y.size
        scale = atol + np.abs(y) * rtol
        d0 = rms(y / scale)
        d1 = rms(f / scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, t_bound)
        y1 = y + h0 * f
        f1 = np.empty(n)
        evaluate(rhs, kid, y1, pk, ap, ep, f1)
        d2 = rms((f1 - f) / scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
        return min(100 * h0, h1, t_bound)

    @nb.njit(**INLINE)
    def adapt(h_abs, error_norm, exponent, rejected):
        """The next trial step after a step of size ``h_abs`` with ``error_norm`` (scipy's controller).

        Returns (h_abs, accepted, rejected): an accepted step grows by at most MAX_FACTOR
        (by none after a rejection in the same step), a rejected one shrinks by at most MIN_FACTOR.
        """
        if error_norm < 1:
            if error_norm == 0:
                factor = MAX_FACTOR
            else:
                factor = min(MAX_FACTOR, SAFETY * error_norm**exponent)
            if rejected:
                factor = min(1.0, factor)
            return h_abs * factor, True, rejected
        return h_abs * max(MIN_FACTOR, SAFETY * error_norm**exponent), False, True
