"""A compiled path for many trajectories (numba, optional extra ``[fast]``).

* The right-hand side is :mod:`parachute.kernel` — the very source the reference
  path runs — compiled by numba (``_compiled_kernel`` executes that file's code
  once more with numba's ``njit`` applied; nothing is copied by hand).
* The integrator is scipy's ``RK45`` (Dormand-Prince 5(4), its step-size controller,
  initial-step rule and quartic dense output, with the Butcher tables read from
  ``scipy.integrate._ivp.rk.RK45``) written in numba.  Why not a maintained
  compiled integrator: CyRK 0.20's ``nbsolve_ivp`` recompiles for every new
  process (5.6 s measured here; its numba specialization cannot be cached), which
  alone breaks the 2 s budget of ``parachute montecarlo --n 1000``; this one is
  ``cache=True`` throughout.  ``tests/test_fast.py`` checks it step for step
  against ``solve_ivp(method="RK45")``.
* The ground event is located on the dense output by bisection to machine
  precision (scipy uses brentq on the same polynomial).

Only the polynomial aerodynamics of Eqs. (9)-(10), constant or exponential density
and constant or inverse-square gravity are compiled; other models use the
reference path.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate._ivp.rk import MAX_FACTOR, MIN_FACTOR, RK45, SAFETY

from . import kernel
from .aero import PolynomialAero
from .environment import (
    ConstantDensity,
    ConstantGravity,
    Environment,
    ExponentialAtmosphere,
    InverseSquareGravity,
)

__all__ = ["env_vector", "aero_vector", "solve_one", "solve_many", "SUMMARY_FIELDS", "available"]

try:
    import numba as nb
except ImportError:  # pragma: no cover - optional extra
    nb = None

#: Columns of the per-run summary array returned by :func:`solve_many`.
SUMMARY_FIELDS = (
    "t_end", "ground", "V_end", "cone_deg_max", "omega_deg_s_min", "omega_deg_s_p5",
    "omega_deg_s_median", "omega_deg_s_p95", "omega_deg_s_max", "status",
)  # fmt: skip

_A = np.ascontiguousarray(RK45.A, dtype=float)
_B = np.ascontiguousarray(RK45.B, dtype=float)
_C = np.ascontiguousarray(RK45.C, dtype=float)
_E = np.ascontiguousarray(RK45.E, dtype=float)
_P = np.ascontiguousarray(RK45.P, dtype=float)
_EXPONENT = -1.0 / (RK45.error_estimator_order + 1)
_SAFETY, _MIN_FACTOR, _MAX_FACTOR = float(SAFETY), float(MIN_FACTOR), float(MAX_FACTOR)


def available() -> bool:
    """True when numba is installed."""
    return nb is not None


def env_vector(env: Environment, density_scale: float = 1.0) -> np.ndarray:
    """``[kind_rho, rho0, H, kind_g, g0_or_gm, R]`` for the compiled environment.

    Raises
    ------
    ValueError
        For an atmosphere or gravity model the fast path does not compile.
    """
    atm, grav = env.atmosphere, env.gravity
    if isinstance(atm, ConstantDensity):
        a = (0.0, atm.rho * density_scale, 1.0)
    elif isinstance(atm, ExponentialAtmosphere):
        a = (1.0, atm.rho0 * density_scale, atm.scale_height)
    else:
        raise ValueError(f"the fast path has no compiled atmosphere {type(atm).__name__}")
    if isinstance(grav, ConstantGravity):
        g = (0.0, grav.g, 1.0)
    elif isinstance(grav, InverseSquareGravity):
        g = (1.0, grav.gm, grav.radius)
    else:
        raise ValueError(f"the fast path has no compiled gravity {type(grav).__name__}")
    return np.array(a + g, dtype=float)


def aero_vector(aero: PolynomialAero) -> np.ndarray:
    """``[cn_alpha, ct_trim, ct_alpha, alpha_trim]`` (radians) of Eqs. (9)-(10)."""
    if not isinstance(aero, PolynomialAero):
        raise ValueError("the fast path compiles only the polynomial aerodynamics of Eqs. (9)-(10)")
    return np.array([aero.cn_alpha, aero.ct_trim, aero.ct_alpha, aero.alpha_trim], dtype=float)


def _compiled_kernel():
    """Execute ``kernel.py``'s own code with its functions wrapped by ``njit``."""
    import sys
    import types

    name = "parachute._kernel_jit"
    if name in sys.modules:
        return sys.modules[name].__dict__
    path = kernel.__file__
    with open(path, encoding="utf-8") as fh:
        code = compile(fh.read(), path, "exec")
    mod = types.ModuleType(name)
    mod.__file__ = path
    sys.modules[name] = mod  # numba's cache finds the globals by module name
    exec(code, mod.__dict__)  # noqa: S102 - our own module's source, compiled from its file
    jit = nb.njit(cache=True)
    for fn in ("polynomial_aero", "total_alpha", "loads", "rhs"):
        mod.__dict__[fn] = jit(mod.__dict__[fn])
    return mod.__dict__


if nb is not None:
    _K = _compiled_kernel()
    _rhs_k, _alpha_k, _aero_k = _K["rhs"], _K["total_alpha"], _K["polynomial_aero"]

    @nb.njit(cache=True)
    def _fun(y, p, ap, ep, out):
        h = y[11]
        rho = ep[1] * np.exp(-h / ep[2]) if ep[0] == 1.0 else ep[1]
        g = ep[4] / (ep[5] + h) ** 2 if ep[3] == 1.0 else ep[4]
        cn, ct = _aero_k(_alpha_k(y[0], y[1], y[2]), ap[0], ap[1], ap[2], ap[3])
        _rhs_k(y, p, rho, g, cn, ct, out)

    @nb.njit(cache=True)
    def _rms(x):
        return np.sqrt(np.sum(x * x) / x.size)

    @nb.njit(cache=True)
    def _dense(y_old, q, h, x, out):
        # y(t_old + x h) = y_old + h Q [x, x^2, x^3, x^4]   (scipy RkDenseOutput)
        p1 = x
        p2 = p1 * x
        p3 = p2 * x
        p4 = p3 * x
        for i in range(y_old.size):
            out[i] = y_old[i] + h * (q[i, 0] * p1 + q[i, 1] * p2 + q[i, 2] * p3 + q[i, 3] * p4)

    @nb.njit(cache=True)
    def _integrate(y0, p, ap, ep, t_bound, dt, rtol, atol, ground, samples, steps):
        """RK45 as in scipy.  Fills ``samples`` (rows t_k = k dt, then the end state)
        and ``steps`` (accepted step end times).  Returns (n_samples, n_steps, t_end,
        reason, status): reason 1 = ground, 0 = duration; status 0 ok, -1 step collapse,
        -2 non-finite, -3 buffer full."""
        n = y0.size
        k = np.empty((7, n))  # the six stages and f(t + h, y_new)
        y = y0.copy()
        t = 0.0
        f = np.empty(n)
        _fun(y, p, ap, ep, f)
        # initial step (scipy common.select_initial_step, order 4)
        scale = atol + np.abs(y) * rtol
        d0 = _rms(y / scale)
        d1 = _rms(f / scale)
        h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
        h0 = min(h0, t_bound)
        y1 = y + h0 * f
        f1 = np.empty(n)
        _fun(y1, p, ap, ep, f1)
        d2 = _rms((f1 - f) / scale) / h0
        if d1 <= 1e-15 and d2 <= 1e-15:
            h1 = max(1e-6, h0 * 1e-3)
        else:
            h1 = (0.01 / max(d1, d2)) ** (1.0 / 5.0)
        h_abs = min(100 * h0, h1, t_bound)

        ys = np.empty(n)
        y_new = np.empty(n)
        f_new = np.empty(n)
        q = np.empty((n, 4))
        yd = np.empty(n)
        n_steps = 0
        max_samp = samples.shape[0]
        samples[0, :] = y0
        n_samp = 1
        next_k = 1
        reason = 0
        status = 0
        while t < t_bound:
            min_step = 10.0 * np.abs(np.nextafter(t, np.inf) - t)
            if h_abs < min_step:
                h_abs = min_step
            accepted = False
            rejected = False
            while not accepted:
                if h_abs < min_step:
                    return n_samp, n_steps, t, reason, -1
                t_new = t + h_abs
                if t_new - t_bound > 0:
                    t_new = t_bound
                h = t_new - t
                h_abs = np.abs(h)
                # rk_step
                k[0, :] = f
                for s in range(1, 6):
                    for i in range(n):
                        acc = 0.0
                        for j in range(s):
                            acc += k[j, i] * _A[s, j]
                        ys[i] = y[i] + acc * h
                    _fun(ys, p, ap, ep, k[s])
                for i in range(n):
                    acc = 0.0
                    for j in range(6):
                        acc += k[j, i] * _B[j]
                    y_new[i] = y[i] + h * acc
                _fun(y_new, p, ap, ep, f_new)
                k[6, :] = f_new
                err2 = 0.0
                finite = True
                for i in range(n):
                    e = 0.0
                    for j in range(7):
                        e += k[j, i] * _E[j]
                    sc = atol + max(np.abs(y[i]), np.abs(y_new[i])) * rtol
                    r_ = e * h / sc
                    err2 += r_ * r_
                    if not np.isfinite(f_new[i]):
                        finite = False
                if not finite:
                    return n_samp, n_steps, t, reason, -2
                error_norm = np.sqrt(err2 / n)
                if error_norm < 1:
                    if error_norm == 0:
                        factor = _MAX_FACTOR
                    else:
                        factor = min(_MAX_FACTOR, _SAFETY * error_norm**_EXPONENT)
                    if rejected:
                        factor = min(1.0, factor)
                    h_abs *= factor
                    accepted = True
                else:
                    h_abs *= max(_MIN_FACTOR, _SAFETY * error_norm**_EXPONENT)
                    rejected = True
            # dense output of the step
            for i in range(n):
                for c in range(4):
                    acc = 0.0
                    for j in range(7):
                        acc += k[j, i] * _P[j, c]
                    q[i, c] = acc
            t_end_step = t_new
            hit = False
            if ground and y[11] > 0.0 and y_new[11] <= 0.0:
                lo, hi = t, t_new
                for _ in range(200):
                    mid = 0.5 * (lo + hi)
                    if mid <= lo or mid >= hi:
                        break
                    _dense(y, q, h, (mid - t) / h, yd)
                    if yd[11] > 0.0:
                        lo = mid
                    else:
                        hi = mid
                t_end_step = hi
                hit = True
            if n_steps < steps.size:
                steps[n_steps] = t_end_step
            n_steps += 1
            while next_k * dt <= t_end_step + 1e-12 * dt and next_k * dt <= t_bound:
                tk = next_k * dt
                if n_samp >= max_samp:
                    return n_samp, n_steps, t, reason, -3
                _dense(y, q, h, (tk - t) / h, samples[n_samp])
                n_samp += 1
                next_k += 1
            if hit:
                _dense(y, q, h, (t_end_step - t) / h, y_new)
                t = t_end_step
                reason = 1
                break
            t = t_new
            y[:] = y_new
            f[:] = f_new
        # the end state as the last sample (as Trajectory does), unless it is one already
        last_t = (next_k - 1) * dt
        if t - last_t > 1e-9:
            if n_samp >= max_samp:
                return n_samp, n_steps, t, reason, -3
            samples[n_samp, :] = y_new if reason == 1 else y
            n_samp += 1
        else:
            samples[n_samp - 1, :] = y_new if reason == 1 else y
        return n_samp, n_steps, t, reason, status

    @nb.njit(cache=True)
    def _summarize(samples, n_samp, t_end, reason, status, out):
        om = np.empty(n_samp)
        cone_max = 0.0
        for i in range(n_samp):
            s = samples[i]
            om[i] = np.sqrt(s[3] * s[3] + s[4] * s[4] + s[5] * s[5]) * 180.0 / np.pi
            c = np.cos(s[6]) * np.cos(s[7])
            c = min(1.0, max(-1.0, c))
            cone_max = max(cone_max, np.arccos(c) * 180.0 / np.pi)
        e = samples[n_samp - 1]
        out[0] = t_end
        out[1] = reason
        out[2] = np.sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2])
        out[3] = cone_max
        out[4] = np.min(om)
        out[5] = np.percentile(om, 5.0)
        out[6] = np.median(om)
        out[7] = np.percentile(om, 95.0)
        out[8] = np.max(om)
        out[9] = status

    @nb.njit(cache=True, parallel=True)
    def _many(y0s, ps, aps, eps, t_bound, dt, rtol, atol, ground, out):
        n_runs = y0s.shape[0]
        max_samp = int(t_bound / dt) + 3
        for r in nb.prange(n_runs):
            samples = np.empty((max_samp, y0s.shape[1]))
            steps = np.empty(0)
            ns, _, t_end, reason, status = _integrate(
                y0s[r], ps[r], aps[r], eps[r], t_bound, dt, rtol, atol, ground, samples, steps
            )
            _summarize(samples, ns, t_end, reason, status, out[r])


def solve_one(y0, p, ap, ep, duration, dt, rtol=1e-8, atol=1e-8, ground=True, max_steps=100_000):
    """One compiled run.

    Returns
    -------
    (t, x, steps, reason, status)
        Sample times and states (like :class:`~parachute.simulate.Trajectory`), the
        accepted step end times, 1 for ground / 0 for duration, and 0 on success.
    """
    if nb is None:  # pragma: no cover
        raise ImportError("the fast path needs numba: pip install '.[fast]'")
    max_samp = int(duration / dt) + 3
    samples = np.empty((max_samp, 12))
    steps = np.empty(max_steps)
    ns, nst, t_end, reason, status = _integrate(
        np.asarray(y0, float), p, ap, ep, float(duration), float(dt), rtol, atol, ground, samples, steps
    )
    from .simulate import sample_times

    t = sample_times(t_end, dt)
    return t[:ns], samples[:ns].copy(), steps[: min(nst, max_steps)].copy(), int(reason), int(status)


def solve_many(y0s, ps, aps, eps, duration, dt, rtol=1e-8, atol=1e-8, ground=True) -> np.ndarray:
    """Summaries of many compiled runs, in parallel threads (``numba.prange``).

    Returns
    -------
    numpy.ndarray, shape (n, len(SUMMARY_FIELDS))
    """
    if nb is None:  # pragma: no cover
        raise ImportError("the fast path needs numba: pip install '.[fast]'")
    y0s = np.ascontiguousarray(y0s, float)
    out = np.empty((y0s.shape[0], len(SUMMARY_FIELDS)))
    _many(y0s, np.ascontiguousarray(ps, float), np.ascontiguousarray(aps, float),
          np.ascontiguousarray(eps, float), float(duration), float(dt), rtol, atol, ground, out)  # fmt: skip
    return out
