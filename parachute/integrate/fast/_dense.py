"""Dense sampling of the compiled integrator's steps and the ground event on the dense output.

Each accepted step's dense output is y(t + x h) = y + h Q [x, x^2, x^3, x^4] (RK45's quartic,
:func:`parachute.integrate.fast._rk45.rk45_dense`, or ROS34PW2's cubic Hermite); the samples
at t_k = k dt and the ground crossing are read from it.  The ground event is located on
the dense output by bisection to machine precision (scipy uses brentq on the same
polynomial).
"""

from __future__ import annotations

from ...core import kernel
from ._options import INLINE, JIT, nb

__all__ = ["dense_eval", "ground_time", "emit_samples", "close_samples"]

I_H = kernel.I_H

if nb is not None:

    @nb.njit(**JIT)
    def dense_eval(y_old, q, h, x, out):
        """``out`` := y(t_old + x h) = y_old + h Q [x, x^2, x^3, x^4] (scipy ``RkDenseOutput``)."""
        p1 = x
        p2 = p1 * x
        p3 = p2 * x
        p4 = p3 * x
        for i in range(y_old.size):
            out[i] = y_old[i] + h * (q[i, 0] * p1 + q[i, 1] * p2 + q[i, 2] * p3 + q[i, 3] * p4)

    @nb.njit(**INLINE)
    def ground_time(y, y_new, q, h, t, t_new, yd):
        """(the step's end, whether it is the ground): the time the altitude ``y[I_H]`` reaches
        0 on the dense output of a step from ``t`` to ``t_new`` that crosses it (bisection)."""
        if not (y[I_H] > 0.0 and y_new[I_H] <= 0.0):
            return t_new, False
        lo, hi = t, t_new
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            if mid <= lo or mid >= hi:
                break
            dense_eval(y, q, h, (mid - t) / h, yd)
            if yd[I_H] > 0.0:
                lo = mid
            else:
                hi = mid
        return hi, True

    @nb.njit(**INLINE)
    def emit_samples(y, q, h, t, t_end_step, t_bound, dt, next_k, samples, n_samp):
        """Write the samples t_k = k dt of a step from ``t`` to ``t_end_step`` (k from ``next_k``).

        Returns (n_samp, next_k, full): ``full`` when ``samples`` had no room for one.
        """
        max_samp = samples.shape[0]
        while next_k * dt <= t_end_step + 1e-12 * dt and next_k * dt <= t_bound:
            tk = next_k * dt
            if n_samp >= max_samp:
                return n_samp, next_k, True
            dense_eval(y, q, h, (tk - t) / h, samples[n_samp])
            n_samp += 1
            next_k += 1
        return n_samp, next_k, False

    @nb.njit(**JIT)
    def close_samples(end, t, dt, next_k, samples, n_samp):
        """The end state ``end`` at ``t`` as the last sample (as Trajectory does), unless it is one already.

        Returns (n_samp, full): ``full`` when ``samples`` had no room for it.
        """
        if t - (next_k - 1) * dt > 1e-9:
            if n_samp >= samples.shape[0]:
                return n_samp, True
            samples[n_samp, :] = end
            return n_samp + 1, False
        samples[n_samp - 1, :] = end
        return n_samp, False
