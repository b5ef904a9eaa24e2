"""The rigid-riser axial opening: Eqs. (1)-(2) of :mod:`parachute.analysis.opening` integrated.

The riser force F = ½ρV²CdS + d/dt(m_a V) along a straight path, segment by segment over the
smooth pieces of the growth (``parachute.analysis.opening.inflation.pieces_of``).
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from .checks import nonnegative, positive, real
from .inflation import Inflation, Reefing, pieces_of

__all__ = ["StagePeak", "OpeningLoad", "opening_load", "peaks_by_stage"]


@dataclass(frozen=True)
class StagePeak:
    """The peak riser force of one flown stage of an opening.

    Attributes
    ----------
    stage : int
        The stage's place in the opening, 0 first (the full-open stage last).
    reefing_index : int or None
        Its index in ``Reefing.stages``; None for the full-open stage.
    ratio : float
        The drag-area ratio the stage grows to, CdS / CdS_0 [-].
    start, end : float
        The stage's interval, from its growth start to the next stage's [s].
    peak_force : float
        The largest riser force in the interval [N].
    peak_time : float
        When it happens [s].
    """

    stage: int
    reefing_index: int | None
    ratio: float
    start: float
    end: float
    peak_force: float
    peak_time: float


def peaks_by_stage(segment_peaks, reefing, fill_time) -> tuple[StagePeak, ...]:
    """The peak of each flown stage from the peaks of the integration's segments.

    Parameters
    ----------
    segment_peaks : list of tuple
        ``(stage, peak_force, peak_time, t0, t1)`` per segment, in time order.
    reefing : Reefing or None
        The schedule flown (it names the stages).
    fill_time : float
        The unreefed fill time [s] (:meth:`Reefing.transitions`).

    Returns
    -------
    tuple of StagePeak
    """
    if reefing is None:
        labels = [(None, 1.0)]
    else:
        labels = [(tr.index, tr.r_to) for tr in reefing.transitions(fill_time)]
    out = []
    for j, (index, ratio) in enumerate(labels):
        mine = [s for s in segment_peaks if s[0] == j]
        if not mine:
            continue
        best = max(mine, key=lambda s: s[1])
        out.append(StagePeak(j, index, ratio, mine[0][3], mine[-1][4], best[1], best[2]))
    return tuple(out)


@dataclass(frozen=True, eq=False)
class OpeningLoad:
    """The result of :func:`opening_load`: time histories on a dense grid and the peaks.

    Samples are ordered in time; a kink time (the end of a fill, a disreef) appears twice,
    with the left and the right limit of the riser force (ṁ_a jumps there).

    Attributes
    ----------
    time : numpy.ndarray
        t from line stretch [s].
    speed : numpy.ndarray
        V(t) along the path [m/s].
    force : numpy.ndarray
        F(t), the riser force on the payload [N] (Eq. 2 of the module).
    drag_area : numpy.ndarray
        CdS(t) [m²].
    apparent_mass : numpy.ndarray
        m_a(t) [kg] (zeros when the apparent mass is off).
    mass : float
        The payload mass m [kg].
    peak_force : float
        max F [N].
    peak_time : float
        When it happens [s].
    load_factor : float
        X = F_max / (½ ρ V_s² CdS_0) [-].
    ballistic_mass_ratio : float
        A = 2 m / (ρ CdS_0 V_s t_f) with the inflation's t_f [-].
    stage_peaks : tuple of StagePeak
        The peak of each flown stage (one for an unreefed opening).
    solutions : tuple
        The raw ``scipy.integrate.solve_ivp`` results, one per segment.
    """

    time: np.ndarray
    speed: np.ndarray
    force: np.ndarray
    drag_area: np.ndarray
    apparent_mass: np.ndarray
    mass: float
    peak_force: float
    peak_time: float
    load_factor: float
    ballistic_mass_ratio: float
    stage_peaks: tuple[StagePeak, ...]
    solutions: tuple

    @property
    def momentum(self) -> np.ndarray:
        """(m + m_a) V, the momentum of payload and entrained air [kg m/s]."""
        return (self.mass + self.apparent_mass) * self.speed


def opening_load(mass, line_stretch_speed, inflation, density, gravity=0.0,
                 flight_path_angle=math.pi / 2, apparent_mass=True, reefing=None, *,
                 drag=True, duration=None, rtol=1e-8, atol=None, samples=400) -> OpeningLoad:
    """Integrate the axial opening, Eq. (1) of the module, and find the peak riser force.

    Parameters
    ----------
    mass : float
        Payload mass m [kg], > 0 (the canopy's own mass is neglected).
    line_stretch_speed : float
        V_s, the speed along the path at line stretch, t = 0 [m/s], > 0.
    inflation : Inflation
        The drag-area and apparent-mass growth.
    density : float
        Air density ρ [kg/m³], > 0, constant over the opening.
    gravity : float, optional
        g [m/s²], >= 0 (default 0: no gravity).
    flight_path_angle : float, optional
        γ, the path's inclination below the horizontal [rad], in [−π/2, π/2], held
        constant (default π/2, a vertical descent).  The payload's weight adds m g sin γ along
        the path; the apparent mass has no weight.
    apparent_mass : bool, optional
        True (default) to include the inflation's apparent mass, False for m_a ≡ 0.
    reefing : Reefing, optional
        A reefing schedule (power-law inflations only); None for an unreefed opening.
    drag : bool, optional
        False switches the drag off, leaving CdS(t) only to drive the apparent mass's growth
        (a check: with g = 0, (m + m_a) V is then conserved).  Default True.
    duration : float, optional
        The end of the integration [s], > 0 (default: the end of the last fill; with g = 0
        the load only falls afterwards).
    rtol : float, optional
        The solver's relative tolerance, in (0, 0.1] (default 1e-8).
    atol : float, optional
        Its absolute tolerance on V [m/s], > 0 (default 1e-6 rtol V_s).
    samples : int, optional
        Grid points per integration segment, >= 10 (default 400); the peak is then refined
        on the solver's dense output.

    Returns
    -------
    OpeningLoad

    Raises
    ------
    ValueError
        For an input out of range (naming it), for reefing with a tabulated curve, or, with
        the apparent mass on, for an exponent that makes ṁ_a unbounded at the start of a fill
        (n k < 1 from a closed canopy, n < 1 from a reefed one; F would be infinite there).
    RuntimeError
        When the solver fails on a segment (its message attached).

    Notes
    -----
    The state is V; Eq. (1) expanded is

        dV/dt = (−½ρV²CdS − ṁ_a V + m g sin γ) / (m + m_a),

    integrated with ``solve_ivp`` (DOP853) piecewise: every kink of CdS(t) — the end of a
    fill, each growth start and disreef, every node of a tabulated curve — is a segment
    boundary, so no step straddles one.  The riser force is Eq. (2),
    F = m (½ρV²CdS + ṁ_a V + m_a g sin γ) / (m + m_a).

    Examples
    --------
    >>> from parachute.analysis.opening import pflanz_x1
    >>> infl = Inflation(drag_area=50.0, fill_time=1.0, exponent=1.0)
    >>> run = opening_load(100.0, 60.0, infl, 1.2, apparent_mass=False, rtol=1e-10)
    >>> A = infl.ballistic_mass_ratio(100.0, 1.2, 60.0)
    >>> bool(abs(run.load_factor / pflanz_x1(A, 1.0) - 1.0) < 1e-6)
    True
    """
    m = positive("mass", mass, " [kg]")
    vs = positive("line_stretch_speed", line_stretch_speed, " [m/s]")
    if not isinstance(inflation, Inflation):
        raise ValueError(f"inflation must be an Inflation, got {type(inflation).__name__}")
    rho = positive("density", density, " [kg/m^3]")
    g = nonnegative("gravity", gravity, " [m/s^2]")
    gamma = real("flight_path_angle", flight_path_angle, " [rad]")
    if abs(gamma) > math.pi / 2:
        raise ValueError(f"flight_path_angle must be in [-pi/2, pi/2] [rad], got {gamma!r}")
    for name, flag in (("apparent_mass", apparent_mass), ("drag", drag)):
        if not isinstance(flag, bool):
            raise ValueError(f"{name} must be True or False, got {flag!r}")
    if reefing is not None:
        if not isinstance(reefing, Reefing):
            raise ValueError(f"reefing must be a Reefing or None, got {type(reefing).__name__}")
        if inflation.is_tabulated:
            raise ValueError("reefing needs a power-law Inflation; a tabulated curve holds its "
                             "own stages")
    end = None if duration is None else positive("duration", duration, " [s]")
    rtol = positive("rtol", rtol)
    if rtol > 0.1:
        raise ValueError(f"rtol must be in (0, 0.1], got {rtol!r}")
    atol = 1e-6 * rtol * vs if atol is None else positive("atol", atol, " [m/s]")
    if isinstance(samples, bool) or not isinstance(samples, numbers.Integral) or samples < 10:
        raise ValueError(f"samples must be an integer >= 10, got {samples!r}")

    n, k = inflation.exponent, inflation.mass_exponent
    with_mass = apparent_mass and (inflation.full_apparent_mass > 0.0
                                   or inflation.mass_curve_time is not None)
    if with_mass and inflation.mass_curve_time is None and not inflation.is_tabulated:
        if n * k < 1.0 - 1e-12:
            raise ValueError(f"exponent must be >= 1/mass_exponent = {1.0 / k!r} with the "
                             f"apparent mass on (ṁ_a ∝ t^(n k − 1) is unbounded at line "
                             f"stretch), got {n!r}")
        if reefing is not None and n < 1.0:
            raise ValueError(f"exponent must be >= 1 for a reefed opening with the apparent mass "
                             f"on (ṁ_a ∝ s^(n−1) is unbounded at each disreef), got {n!r}")

    pieces, _ = pieces_of(inflation, reefing, end)
    sin_g = math.sin(gamma) * g
    q0 = 0.5 * rho * vs**2 * inflation.drag_area
    drag_on = 1.0 if drag else 0.0

    def parts(p, t, v):
        a = p.area(t)
        if with_mass:
            ma, mdot = p.mass(t), p.mass_rate(t)
        else:
            ma = mdot = np.zeros(np.shape(t))
        d = drag_on * 0.5 * rho * v * v * a
        return a, ma, mdot, d

    def force(p, t, v):
        a, ma, mdot, d = parts(p, t, v)
        return m * (d + mdot * v + ma * sin_g) / (m + ma)

    ts, vs_, fs, areas, mas, sols, seg_peaks = [], [], [], [], [], [], []
    v0 = vs
    for p in pieces:
        if p.t1 <= p.t0:
            continue

        def rhs(t, y, p=p):
            a, ma, mdot, d = parts(p, t, y[0])
            return [(-d - mdot * y[0] + m * sin_g) / (m + ma)]

        sol = solve_ivp(rhs, (p.t0, p.t1), [v0], method="DOP853", rtol=rtol, atol=atol,
                        dense_output=True)
        if not sol.success:
            raise RuntimeError(f"solve_ivp failed on [{p.t0}, {p.t1}] s: {sol.message}")
        tt = np.linspace(p.t0, p.t1, samples)
        vv = sol.sol(tt)[0]
        ff = force(p, tt, vv)
        i = int(np.argmax(ff))
        t_pk, f_pk = float(tt[i]), float(ff[i])
        if 0 < i < samples - 1:
            res = minimize_scalar(lambda t, p=p, s=sol: -float(force(p, t, s.sol(t)[0])),
                                  bounds=(tt[i - 1], tt[i + 1]), method="bounded",
                                  options={"xatol": 1e-12 * max(p.t1, 1.0)})
            if -res.fun > f_pk:
                t_pk, f_pk = float(res.x), float(-res.fun)
        seg_peaks.append((p.stage, f_pk, t_pk, p.t0, p.t1))
        a, ma, _, _ = parts(p, tt, vv)
        ts.append(tt)
        vs_.append(vv)
        fs.append(ff)
        areas.append(np.broadcast_to(a, tt.shape).astype(float))
        mas.append(np.broadcast_to(ma, tt.shape).astype(float))
        sols.append(sol)
        v0 = float(sol.y[0, -1])

    stage_peaks = peaks_by_stage(seg_peaks, reefing, inflation.fill_time)
    top = max(seg_peaks, key=lambda s: s[1])

    def frozen(parts_):
        arr = np.concatenate(parts_)
        arr.setflags(write=False)
        return arr

    return OpeningLoad(
        time=frozen(ts), speed=frozen(vs_), force=frozen(fs), drag_area=frozen(areas),
        apparent_mass=frozen(mas), mass=m, peak_force=top[1], peak_time=top[2],
        load_factor=top[1] / q0,
        ballistic_mass_ratio=inflation.ballistic_mass_ratio(m, rho, vs),
        stage_peaks=stage_peaks, solutions=tuple(sols))
