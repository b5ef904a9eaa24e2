"""Time-response analysis: decay rates, envelopes, periods, the linear regime.

The measurements the book uses to turn the paper's words about Figs. 8-12 and 14-17
into numbers: how fast an oscillation decays or grows (a straight-line fit of the
logarithm of its successive extrema against time, the log decrement), its period
(spacing of zero crossings), the linear model's prediction for the same start
(the matrix exponential of A), and when a nonlinear run leaves that prediction.

Plain floats and arrays in SI units and radians; nothing here prints or writes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

__all__ = [
    "EnvelopeFit",
    "extrema",
    "Developed",
    "developed_maximum",
    "envelope_fit",
    "Slowdown",
    "slowdown",
    "zero_crossings",
    "zero_crossing_period",
    "linear_response",
    "linear_regime_exit",
    "dominant_oscillatory",
]


@dataclass(frozen=True)
class EnvelopeFit:
    """An exponential envelope A exp(σ t) fitted to the extrema of an oscillation.

    Attributes
    ----------
    rate : float
        σ, the fitted growth rate [1/s]; negative for a decaying oscillation.  It
        is comparable with Re λ of the linear mode.
    period : float
        Twice the mean spacing of successive extrema [s].
    log_decrement : float
        δ = −σ × period, the logarithmic decrement per full cycle [-].
    n_extrema : int
        Number of extrema used in the fit.
    residual : float
        Root-mean-square residual of the fit of ln|extremum| [-].
    t_from, t_to : float
        The fitted time window [s].
    """

    rate: float
    period: float
    log_decrement: float
    n_extrema: int
    residual: float
    t_from: float
    t_to: float


def extrema(t: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Times and absolute values of the successive extrema of an oscillation.

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s], increasing.
    y : numpy.ndarray, shape (n,)
        The oscillating signal (a deviation from its equilibrium).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray)
        Times [s] and values of abs(y) at the local maxima of abs(y) that lie
        between two sign changes (one per half-cycle), each refined by a parabola
        through the sample and its neighbours.
    """
    t = np.asarray(t, dtype=float)
    a = np.abs(np.asarray(y, dtype=float))
    i = np.nonzero((a[1:-1] > a[:-2]) & (a[1:-1] >= a[2:]))[0] + 1
    tp, ap = [], []
    for k in i:
        y0, y1, y2 = a[k - 1], a[k], a[k + 1]
        den = y0 - 2 * y1 + y2
        s = 0.5 * (y0 - y2) / den if den != 0 else 0.0
        h = t[k + 1] - t[k]
        tp.append(t[k] + s * h)
        ap.append(y1 - 0.25 * (y0 - y2) * s)
    return np.asarray(tp), np.asarray(ap)


@dataclass(frozen=True)
class Developed:
    """The largest value a signal reaches after its start's transient.

    Attributes
    ----------
    t_settled : float
        End of the transient: the signal's first local minimum [s] (the last sample where it
        only falls).
    value : float
        The largest value from ``t_settled`` on.
    t_value : float
        When it is reached [s].
    start : float
        The value at the first sample (what a plain maximum reports when the start is largest).
    """

    t_settled: float
    value: float
    t_value: float
    start: float


def developed_maximum(t: np.ndarray, y: np.ndarray) -> Developed:
    """The largest value of ``y`` after its first local minimum: what develops, not the start.

    A descent started at a cone angle of 50° has its largest cone angle at the start, so a
    plain maximum reports the initial condition (issue 34).  After the first local minimum the
    start's transient has decayed, and the largest value from then on is the coning the motion
    develops.  A signal that only falls has its minimum at the end: its developed maximum is
    its last value.

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s], increasing, n >= 2.
    y : numpy.ndarray, shape (n,)
        The signal (a cone angle, say).

    Returns
    -------
    Developed
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.ndim != 1 or t.shape != y.shape or t.size < 2:
        raise ValueError(f"t and y must be 1-D of one length >= 2, got {t.shape} and {y.shape}")
    rising = np.nonzero(np.diff(y) > 0)[0]
    k = int(rising[0]) if rising.size else y.size - 1  # the first sample after which y rises
    j = k + int(np.argmax(y[k:]))
    return Developed(float(t[k]), float(y[j]), float(t[j]), float(y[0]))


def envelope_fit(
    t: np.ndarray, y: np.ndarray, t_from: float = 0.0, t_to: float = np.inf, floor: float = 0.0
) -> EnvelopeFit:
    """Fit A exp(σ t) to the extrema of ``y`` in a time window (the log decrement).

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s].
    y : numpy.ndarray, shape (n,)
        Deviation from equilibrium (θ − θ0 [rad], say).
    t_from : float
        Start of the window [s]; chosen after the non-oscillatory modes have died out.
    t_to : float
        End of the window [s].
    floor : float
        Extrema at or below this absolute value are ignored (integration noise).

    Returns
    -------
    EnvelopeFit

    Raises
    ------
    ValueError
        When fewer than three extrema lie in the window.
    """
    tp, ap = extrema(t, y)
    sel = (tp >= t_from) & (tp <= t_to) & (ap > floor)
    tp, ap = tp[sel], ap[sel]
    if len(tp) < 3:
        raise ValueError(
            f"envelope_fit: {len(tp)} extrema in [{t_from}, {t_to}] s; at least 3 are needed"
        )
    coef, res, *_ = np.polyfit(tp, np.log(ap), 1, full=True)
    rate = float(coef[0])
    period = float(2.0 * np.mean(np.diff(tp)))
    rms = float(np.sqrt(res[0] / len(tp))) if len(res) else 0.0
    return EnvelopeFit(rate, period, -rate * period, int(len(tp)), rms, float(tp[0]), float(tp[-1]))


@dataclass(frozen=True)
class Slowdown:
    """How much more slowly a large disturbance decays than a small one, over one window.

    Attributes
    ----------
    rate : float
        σ_large − σ_small [1/s]: positive when the large disturbance decays more slowly.
    relative : float
        ``rate / |Re λ|`` [-], against the linear mode's exact rate (NaN when Re λ ≥ 0:
        no decay to compare with).
    period_change : float
        period_large / period_small − 1 [-].
    """

    rate: float
    relative: float
    period_change: float


def slowdown(small: EnvelopeFit, large: EnvelopeFit, re_lambda: float) -> Slowdown:
    """Compare two envelope fits of one system, a small and a large disturbance.

    Both fits should cover the same window.  There the modes that have not died out
    yet are mixed into both runs alike (to first order in the small run's amplitude),
    so the *difference* of the two rates measures the large run's own slowdown; the
    ratio of the two fitted rates does not, since the small run's fitted rate is not
    its mode's rate while the modes mix, and passes through zero near the stability
    boundary.  The difference is therefore scaled by the linear mode's exact rate.

    Parameters
    ----------
    small, large : EnvelopeFit
        Fits of the small and the large disturbance over the same window.
    re_lambda : float
        Re λ of the linear oscillatory mode [1/s].

    Returns
    -------
    Slowdown

    Raises
    ------
    ValueError
        If the two fits cover different windows.

    Examples
    --------
    >>> a = EnvelopeFit(-0.10, 5.0, 0.5, 5, 0.0, 2.5, 12.0)
    >>> b = EnvelopeFit(-0.09, 5.1, 0.46, 5, 0.0, 2.5, 12.0)
    >>> s = slowdown(a, b, -0.1)
    >>> round(s.rate, 6), round(s.relative, 6), round(s.period_change, 6)
    (0.01, 0.1, 0.02)
    """
    if abs(small.t_from - large.t_from) > 0.5 * max(small.period, large.period) or abs(
        small.t_to - large.t_to
    ) > 0.5 * max(small.period, large.period):
        raise ValueError(
            f"slowdown: the fits cover different windows ({small.t_from:.3g}-{small.t_to:.3g} s "
            f"and {large.t_from:.3g}-{large.t_to:.3g} s)"
        )
    rate = large.rate - small.rate
    relative = rate / abs(re_lambda) if re_lambda < 0 else float("nan")
    return Slowdown(float(rate), float(relative), float(large.period / small.period - 1.0))


def zero_crossings(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Times of the upward zero crossings of ``y`` [s], by linear interpolation.

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s].
    y : numpy.ndarray, shape (n,)
        A signal oscillating about zero.

    Returns
    -------
    numpy.ndarray
        Crossing times, increasing.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    k = np.nonzero((y[:-1] < 0) & (y[1:] >= 0))[0]
    return t[k] - y[k] * (t[k + 1] - t[k]) / (y[k + 1] - y[k])


def zero_crossing_period(t: np.ndarray, y: np.ndarray, t_from: float = 0.0, t_to: float = np.inf) -> float:
    """Mean period of an oscillation from its upward zero crossings [s].

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s].
    y : numpy.ndarray, shape (n,)
        A signal oscillating about zero.
    t_from, t_to : float
        Window in which crossings are counted [s].

    Returns
    -------
    float
        (last crossing − first crossing) / (number of crossings − 1), crossings
        located by linear interpolation.

    Raises
    ------
    ValueError
        When fewer than two upward crossings lie in the window.
    """
    tc = zero_crossings(t, y)
    tc = tc[(tc >= t_from) & (tc <= t_to)]
    if len(tc) < 2:
        raise ValueError(f"zero_crossing_period: {len(tc)} upward crossings in [{t_from}, {t_to}] s")
    return float((tc[-1] - tc[0]) / (len(tc) - 1))


def linear_response(a: np.ndarray, x0: np.ndarray, t: np.ndarray) -> np.ndarray:
    """The linear model's response x'(t) = exp(A t) x'(0).

    Parameters
    ----------
    a : numpy.ndarray, shape (n, n)
        State matrix (A_long over u', w', q', θ', say) [1/s].
    x0 : numpy.ndarray, shape (n,)
        Initial disturbance, in the units of the states (m/s, rad/s, rad).
    t : numpy.ndarray, shape (m,)
        Times [s], evenly spaced from 0.

    Returns
    -------
    numpy.ndarray, shape (m, n)
        The disturbance at each time.
    """
    t = np.asarray(t, dtype=float)
    x0 = np.asarray(x0, dtype=float)
    out = np.empty((len(t), len(x0)))
    out[0] = x0
    if len(t) > 1:
        step = expm(np.asarray(a, dtype=float) * (t[1] - t[0]))
        for i in range(1, len(t)):
            out[i] = step @ out[i - 1]
    return out


def linear_regime_exit(t: np.ndarray, nonlinear: np.ndarray, linear: np.ndarray, rel_tol: float = 0.1) -> float:
    """First time a nonlinear run departs from the linear prediction [s].

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Sample times [s].
    nonlinear : numpy.ndarray, shape (n,)
        Disturbance of the nonlinear run (θ − θ0, say).
    linear : numpy.ndarray, shape (n,)
        The same disturbance predicted by :func:`linear_response`.
    rel_tol : float
        Departure threshold: the error abs(nonlinear − linear) as a fraction of
        the running maximum of abs(linear).

    Returns
    -------
    float
        The first time the error exceeds ``rel_tol`` times the running envelope,
        or ``inf`` if it never does.
    """
    err = np.abs(np.asarray(nonlinear, dtype=float) - np.asarray(linear, dtype=float))
    env = np.maximum.accumulate(np.abs(np.asarray(linear, dtype=float)))
    hit = np.nonzero(err > rel_tol * env)[0]
    return float(np.asarray(t, dtype=float)[hit[0]]) if len(hit) else float("inf")


def dominant_oscillatory(a: np.ndarray) -> complex:
    """The oscillatory eigenvalue of ``a`` with the largest real part (Im λ > 0) [1/s].

    Parameters
    ----------
    a : numpy.ndarray, shape (n, n)
        State matrix [1/s].

    Returns
    -------
    complex

    Raises
    ------
    ValueError
        When ``a`` has no complex eigenvalue.
    """
    lam = np.linalg.eigvals(np.asarray(a, dtype=float))
    osc = lam[lam.imag > 1e-9 * max(1.0, np.max(np.abs(lam)))]
    if len(osc) == 0:
        raise ValueError("dominant_oscillatory: the matrix has no oscillatory eigenvalue")
    return complex(osc[np.argmax(osc.real)])
