"""RK45 (Dormand-Prince 5(4)) as scipy's: its tableau, its step and its quartic dense output.

The Butcher tables are copied from scipy 1.17.1, ``scipy/integrate/_ivp/rk.py`` (class
``RK45``), which cites Dormand & Prince (1980) and Shampine (1986) for the dense output;
``tests/test_fast.py`` checks them against the public ``scipy.integrate.RK45`` class.
:func:`rk45_step` has the signature of every step function of the compiled integrator
(:func:`parachute.integrate.fast._ros34pw2.ros34pw2_step`'s too).
"""

from __future__ import annotations

import numpy as np

from ._kernels import evaluate
from ._options import INLINE, JIT, nb

__all__ = ["C", "A", "B", "E", "P", "ERROR_ESTIMATOR_ORDER", "EXPONENT", "rk45_step", "rk45_dense"]

# Dormand-Prince 5(4) as in scipy 1.17.1 scipy/integrate/_ivp/rk.py, class RK45.
C = np.array([0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1])
A = np.array([
    [0, 0, 0, 0, 0],
    [1 / 5, 0, 0, 0, 0],
    [3 / 40, 9 / 40, 0, 0, 0],
    [44 / 45, -56 / 15, 32 / 9, 0, 0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
])  # fmt: skip
B = np.array([35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
E = np.array([-71 / 57600, 0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
P = np.array([
    [1, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
    [0, 0, 0, 0],
    [0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
    [0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
    [0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
    [0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
    [0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
])  # fmt: skip
ERROR_ESTIMATOR_ORDER = 4
#: The step-size controller's exponent for RK45's error: -1 / (order of the estimator + 1).
EXPONENT = -1.0 / (ERROR_ESTIMATOR_ORDER + 1)

if nb is not None:

    @nb.njit(**INLINE)
    def rk45_step(rhs, kid, pk, ap, ep, y, f, h, rtol, atol, k, ys, y_new, f_new, sw):
        """One RK45 step of size ``h`` from ``y`` (its derivative ``f``): scipy's ``rk_step``.

        Parameters
        ----------
        rhs, kid, pk, ap, ep
            The right-hand side as :func:`parachute.integrate.fast._kernels.evaluate` takes it.
        y, f : numpy.ndarray, shape (n,)
            The state at the step's start and its derivative.
        h : float
            The step [s].
        rtol, atol : float
            Tolerances of the error norm.
        k : numpy.ndarray, shape (7, n)
            Filled with the six stages' derivatives and f(y_new).
        ys, y_new, f_new : numpy.ndarray, shape (n,)
            Work (the stage state), the new state and its derivative.
        sw : tuple
            The stiff part's work, unused here (the step functions share one signature).

        Returns
        -------
        (float, bool)
            The RMS norm of the embedded error scaled by ``atol + max(|y|, |y_new|) rtol``,
            and whether ``f_new`` is finite.
        """
        n = y.size
        # one call site of the right-hand side for the stages and one for f(y_new), so that
        # the compiled kernels are inlined no more often than needed (each site is a copy)
        k[0, :] = f
        for s in range(1, 6):
            for i in range(n):
                acc = 0.0
                for j in range(s):
                    acc += k[j, i] * A[s, j]
                ys[i] = y[i] + acc * h
            evaluate(rhs, kid, ys, pk, ap, ep, k[s])
        for i in range(n):
            acc = 0.0
            for j in range(6):
                acc += k[j, i] * B[j]
            y_new[i] = y[i] + h * acc
        evaluate(rhs, kid, y_new, pk, ap, ep, f_new)
        k[6, :] = f_new
        err2 = 0.0
        finite = True
        for i in range(n):
            e = 0.0
            for j in range(7):
                e += k[j, i] * E[j]
            e *= h
            sc = atol + max(np.abs(y[i]), np.abs(y_new[i])) * rtol
            r_ = e / sc
            err2 += r_ * r_
            if not np.isfinite(f_new[i]):
                finite = False
        return np.sqrt(err2 / n), finite

    @nb.njit(**INLINE)
    def rk45_dense(k, q):
        """Fill ``q`` (n, 4) with the step's quartic dense output, Q = K^T P (scipy ``RkDenseOutput``).

        Parameters
        ----------
        k : numpy.ndarray, shape (7, n)
            The stages of :func:`rk45_step`.
        q : numpy.ndarray, shape (n, 4)
            y(t + x h) = y + h Q [x, x^2, x^3, x^4] (:func:`parachute.integrate.fast._dense.dense_eval`).
        """
        for i in range(q.shape[0]):
            for c in range(4):
                acc = 0.0
                for j in range(7):
                    acc += k[j, i] * P[j, c]
                q[i, c] = acc
