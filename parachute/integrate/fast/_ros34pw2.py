"""ROS34PW2 (Rang & Angermann 2005, BIT 45:761), the stiff step on a kernel's registered stiff part.

A Rosenbrock-W method: order 3 with any matrix T in place of the Jacobian (a W-method), an
embedded order-2 solution, L-stable, stiffly accurate.  Form (I - h g T) k_i = h f(y + sum_j
a_ij k_j) + h T sum_j c_ij k_j, y1 = y + sum b_i k_i.  ``tests/test_fast.py`` measures its
orders (3 and 2) with T = J, T = 0 and a random T.  T is the stiff part of the kernel's
registration (:class:`parachute.systems.registry.StiffPart`): T = -D Q G on the generalized
speeds it names, solved by Woodbury through the 3 x 3 matrix C = G Q (for the two-body
model, its joint damper, :func:`parachute.core.kernel9.damper_coupling`).

The stiff work ``sw`` the step receives is ``(dj, gm, qm, cm, em, gsum, v3)``: D (read at
the index the run-time vector :func:`parachute.integrate.fast._kernels.stiff_part` gives),
G (3, m), Q (m, 3), C (3, 3), and work for E = (I + h g D C)^-1, the stage sums and a
3-vector.  The coupling and the m speeds are those of the registration, compile-time
constants (:data:`SPEEDS`).
"""

from __future__ import annotations

import numpy as np

from ...core import kernel
from ._kernels import STIFF_SPEEDS, evaluate, stiff_coupling
from ._options import INLINE, JIT, STIFF_STEP_BELOW, nb

__all__ = ["W_GAMMA", "WA", "WC", "WB", "WE", "W_EXPONENT", "ros34pw2_step", "hermite_dense", "takes_stiff_step",
           "couple"]  # fmt: skip

W_GAMMA = 0.435866521508459
WA = np.array([
    [0.0, 0.0, 0.0],
    [0.87173304301691801, 0.0, 0.0],
    [0.84457060015369423, -0.11299064236484185, 0.0],
    [0.0, 0.0, 1.0],
])  # fmt: skip
WC = np.array([
    [0.0, 0.0, 0.0],
    [-0.87173304301691801, 0.0, 0.0],
    [-0.90338057013044082, 0.054180672388095326, 0.0],
    [0.24212380706095346, -1.2232505839045147, 0.54526025533510214],
])  # fmt: skip
WB = np.array([0.24212380706095346, -1.2232505839045147, 1.5452602553351020, 0.435866521508459])
WE = WB - np.array([0.37810903145819369, -0.096042292212423178, 0.5, 0.2179332607542295])
#: The step-size controller's exponent: the embedded solution is of order 2.
W_EXPONENT = -1.0 / 3.0
I_H = kernel.I_H
#: The generalized speeds of the inlined stiff part (its registration's ``speeds``), a
#: compile-time constant of the stiff step like its coupling.
SPEEDS = STIFF_SPEEDS
N_SPEEDS = SPEEDS.size

if nb is not None:

    @nb.njit(**INLINE)
    def couple(y, pk, ep, gm, qm, cm):
        """Fill G, Q and C of the registered stiff part at the state ``y``, the density at its altitude."""
        stiff_coupling(y, pk, kernel.density(ep, y[I_H]), gm, qm, cm)

    @nb.njit(**JIT)
    def takes_stiff_step(y0, pk, ep, method, sp, gm, qm, cm):
        """Whether a run takes the stiff step: ``method`` 1 yes, 0 no, and -1 (auto) when its
        stiff part's RK45 step bound 3.3 / (D tr C) is below :data:`STIFF_STEP_BELOW`
        (tr C >= the fastest relative mode's rate per D); never without a stiff part
        (``sp`` empty)."""
        if sp.size == 0 or method == 0.0:
            return False
        if method == 1.0:
            return True
        dj = pk[sp[0]]
        if not dj > 0.0:
            return False
        couple(y0, pk, ep, gm, qm, cm)
        rate = dj * (cm[0, 0] + cm[1, 1] + cm[2, 2])
        return 3.3 < rate * STIFF_STEP_BELOW

    @nb.njit(**JIT)
    def w_solve(hgd, gm, qm, em, r, v3):
        """r := (I + hgd Q G)^-1 r on the generalized speeds (Woodbury: r - hgd Q E G r,
        E = (I + hgd C)^-1 given in ``em``), the other states unchanged."""
        for i in range(3):
            acc = 0.0
            for j in range(N_SPEEDS):
                acc += gm[i, j] * r[SPEEDS[j]]
            v3[i] = acc
        e0 = em[0, 0] * v3[0] + em[0, 1] * v3[1] + em[0, 2] * v3[2]
        e1 = em[1, 0] * v3[0] + em[1, 1] * v3[1] + em[1, 2] * v3[2]
        e2 = em[2, 0] * v3[0] + em[2, 1] * v3[1] + em[2, 2] * v3[2]
        for j in range(N_SPEEDS):
            r[SPEEDS[j]] -= hgd * (qm[j, 0] * e0 + qm[j, 1] * e1 + qm[j, 2] * e2)

    @nb.njit(**JIT)
    def w_matrix(h, dj, cm, em):
        """Fill ``em`` with E = (I + h g D C)^-1 (C symmetric positive definite: the adjugate
        over the determinant) and return h g D, for the stages of a step of size h."""
        hgd = h * W_GAMMA * dj
        a00, a01, a02 = 1.0 + hgd * cm[0, 0], hgd * cm[0, 1], hgd * cm[0, 2]
        a11, a12, a22 = 1.0 + hgd * cm[1, 1], hgd * cm[1, 2], 1.0 + hgd * cm[2, 2]
        c00, c01, c02 = a11 * a22 - a12 * a12, a02 * a12 - a01 * a22, a01 * a12 - a02 * a11
        c11, c12, c22 = a00 * a22 - a02 * a02, a01 * a02 - a00 * a12, a00 * a11 - a01 * a01
        inv = 1.0 / (a00 * c00 + a01 * c01 + a02 * c02)
        em[0, 0], em[0, 1], em[0, 2] = c00 * inv, c01 * inv, c02 * inv
        em[1, 0], em[1, 1], em[1, 2] = c01 * inv, c11 * inv, c12 * inv
        em[2, 0], em[2, 1], em[2, 2] = c02 * inv, c12 * inv, c22 * inv
        return hgd

    @nb.njit(**JIT)
    def w_stage_state(s, y, k, ys, gsum):
        """The state of stage s, y + sum_j a_sj k_j, and sum_j c_sj k_j (j < s)."""
        for i in range(y.size):
            acc = 0.0
            gacc = 0.0
            for j in range(s):
                acc += WA[s, j] * k[j, i]
                gacc += WC[s, j] * k[j, i]
            ys[i] = y[i] + acc
            gsum[i] = gacc

    @nb.njit(**JIT)
    def w_stage_finish(h, dj, hgd, gm, qm, em, gsum, ks, v3):
        """Stage k_s from ``ks`` = f(stage state): (I - h g T)^-1 (h f + h T gsum),
        T v = -D Q (G v) on the generalized speeds (Woodbury, :func:`w_solve`)."""
        for i in range(3):
            acc = 0.0
            for j in range(N_SPEEDS):
                acc += gm[i, j] * gsum[SPEEDS[j]]
            v3[i] = acc
        for i in range(ks.size):
            ks[i] *= h
        for j in range(N_SPEEDS):
            ks[SPEEDS[j]] -= h * dj * (qm[j, 0] * v3[0] + qm[j, 1] * v3[1] + qm[j, 2] * v3[2])
        w_solve(hgd, gm, qm, em, ks, v3)

    @nb.njit(**INLINE)
    def ros34pw2_step(rhs, kid, pk, ap, ep, y, f, h, rtol, atol, k, ys, y_new, f_new, sw):
        """One ROS34PW2 step of size ``h`` from ``y``, T the stiff part at the step's start.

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
            Filled with the four stages (each carrying its h).
        ys, y_new, f_new : numpy.ndarray, shape (n,)
            Work (the stage state), the new state and its derivative.
        sw : tuple
            The stiff work (module docstring), G, Q and C filled by :func:`couple` at y.

        Returns
        -------
        (float, bool)
            The RMS norm of the embedded error scaled by ``atol + max(|y|, |y_new|) rtol``,
            and whether ``f_new`` is finite.
        """
        dj, gm, qm, cm, em, gsum, v3 = sw
        n = y.size
        k[0, :] = f
        hgd = w_matrix(h, dj, cm, em)
        w_stage_state(0, y, k, ys, gsum)
        w_stage_finish(h, dj, hgd, gm, qm, em, gsum, k[0], v3)
        for s in range(1, 4):  # one call site of the right-hand side for the stages
            w_stage_state(s, y, k, ys, gsum)
            evaluate(rhs, kid, ys, pk, ap, ep, k[s])
            w_stage_finish(h, dj, hgd, gm, qm, em, gsum, k[s], v3)
        for i in range(n):
            y_new[i] = y[i] + WB[0] * k[0, i] + WB[1] * k[1, i] + WB[2] * k[2, i] + WB[3] * k[3, i]
        evaluate(rhs, kid, y_new, pk, ap, ep, f_new)
        err2 = 0.0
        finite = True
        for i in range(n):
            e = 0.0
            for j in range(4):  # the W stages k_i carry their h
                e += k[j, i] * WE[j]
            sc = atol + max(np.abs(y[i]), np.abs(y_new[i])) * rtol
            r_ = e / sc
            err2 += r_ * r_
            if not np.isfinite(f_new[i]):
                finite = False
        return np.sqrt(err2 / n), finite

    @nb.njit(**INLINE)
    def hermite_dense(y, y_new, f, f_new, h, q):
        """Fill ``q`` with the cubic Hermite of y, f at both ends, in RK45's [x, x^2, x^3, x^4] form."""
        for i in range(y.size):
            dlt = (y_new[i] - y[i]) / h
            q[i, 0] = f[i]
            q[i, 1] = 3.0 * dlt - 2.0 * f[i] - f_new[i]
            q[i, 2] = f[i] + f_new[i] - 2.0 * dlt
            q[i, 3] = 0.0
