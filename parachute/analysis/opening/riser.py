"""An elastic riser: the payload and the canopy as two masses joined by a tension-only spring-damper.

The axial opening of :mod:`parachute.analysis.opening` with the rigid riser replaced by an
elastic one (issue 36).  Along a straight path inclined γ below the horizontal, the payload
(mass m, speed V_p) and the canopy (its own mass m_c plus the air it carries, m_a(t), speed
V_c) are joined by a riser of stiffness k = EA / L and damping c, unstretched at line stretch.
With the riser's extension e (ė = V_p − V_c) its tension is

    T = k e + c ė   where e > 0 and k e + c ė > 0,   T = 0 otherwise (it cannot push),   (3)

and the two bodies move as

    m dV_p/dt = m g sin γ − T,
    d/dt[(m_c + m_a) V_c] = T − ½ ρ V_c² CdS(t) + m_c g sin γ.                          (4)

The canopy's drag pulls it back, the riser stretches, and the tension overshoots the load the
rigid model gives (the snatch) and rings at the riser's period 2π √(μ / k), μ the reduced mass
of the two bodies.  As k → ∞ the two speeds coincide and the tension tends to m / (m + m_c)
times the rigid model's force for the whole mass m + m_c (the rigid riser's tension on the
payload alone).

Energy: with the kinetic energy K = ½ m V_p² + ½ (m_c + m_a) V_c² and the riser's elastic
energy U = ½ k max(e, 0)²,

    K + U = K_0 − W_drag − W_riser − W_entrain + W_gravity,                              (5)

with W_drag = ∫ ½ρV_c³CdS dt, W_riser = ∫ (T ė − dU/dt) dt >= 0 (the damper, and the elastic
energy lost when the tension is clipped at 0), W_entrain = ∫ ½ ṁ_a V_c² dt (entraining air is
an inelastic collision) and W_gravity = ∫ g sin γ (m V_p + m_c V_c) dt.  The four works are
integrated beside the motion (the result's ``work``), so Eq. (5) checks the integration.

The system is stiff for a stiff riser (the ringing is fast beside the fill), so it is
integrated with scipy's implicit ``Radau`` (or ``BDF``) and the analytic Jacobian of
``riser_jacobian``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from .checks import nonnegative, positive, real
from .axial import StagePeak, peaks_by_stage
from .inflation import Inflation, Reefing, pieces_of

__all__ = ["Riser", "ElasticOpening", "elastic_opening", "riser_period", "riser_rhs", "riser_jacobian",
           "MIN_STEPS_PER_PERIOD", "MAX_SAMPLES", "MAX_DAMPING_RATIO"]

#: The output must sample the riser's shortest period at least this many times (else refused).
MIN_STEPS_PER_PERIOD = 8
#: The most output samples an elastic opening may ask for (a stiffer riser is refused).
MAX_SAMPLES = 2_000_000
#: The largest damping ratio a riser may have (overdamped ten times: far past any textile's).
MAX_DAMPING_RATIO = 10.0
#: The state: payload speed, canopy speed, extension, then the four works of Eq. (5).
STATE = ("payload_speed", "canopy_speed", "extension", "drag_work", "riser_work", "entrain_work",
         "gravity_work")


@dataclass(frozen=True)
class Riser:
    """A tension-only spring-damper riser between the payload and the canopy.

    Attributes
    ----------
    stiffness : float
        k = EA / L [N/m], > 0 (:meth:`from_axial_rigidity`).
    canopy_mass : float
        m_c, the canopy's own mass (fabric, lines) [kg], > 0: it, not the payload, is what the
        drag decelerates first.  Without it a closed canopy would have no inertia at all.
    damping_ratio : float
        ζ [-], in [0, ``MAX_DAMPING_RATIO``] (default 0), the riser's damping as a fraction of critical for the two
        bodies fully open: c = 2 ζ √(k μ_open), μ_open = m (m_c + m_a0) / (m + m_c + m_a0).

    Raises
    ------
    ValueError
        For a field out of range, naming it.
    """

    stiffness: float
    canopy_mass: float
    damping_ratio: float = 0.0

    def __post_init__(self):
        object.__setattr__(self, "stiffness", positive("stiffness", self.stiffness, " [N/m]"))
        object.__setattr__(self, "canopy_mass", positive("canopy_mass", self.canopy_mass, " [kg]"))
        zeta = nonnegative("damping_ratio", self.damping_ratio, " [-]")
        if zeta > MAX_DAMPING_RATIO:
            raise ValueError(f"damping_ratio must be in [0, {MAX_DAMPING_RATIO:g}] [-] (a riser's is well below 1), "
                             f"got {self.damping_ratio!r}")
        object.__setattr__(self, "damping_ratio", zeta)

    @classmethod
    def from_axial_rigidity(cls, axial_rigidity, length, canopy_mass, damping_ratio=0.0):
        """A riser of axial rigidity EA and length L: k = EA / L.

        Parameters
        ----------
        axial_rigidity : float
            EA, the riser's (and lines') axial rigidity [N], > 0 (the load per unit strain).
        length : float
            L, its unstretched length [m], > 0.
        canopy_mass : float
            m_c [kg], > 0.
        damping_ratio : float, optional
            ζ [-], >= 0.

        Returns
        -------
        Riser
        """
        ea = positive("axial_rigidity", axial_rigidity, " [N]")
        length = positive("length", length, " [m]")
        return cls(ea / length, canopy_mass, damping_ratio)

    def damping(self, payload_mass: float, full_apparent_mass: float = 0.0) -> float:
        """c = 2 ζ √(k μ_open) [N s/m], μ_open the reduced mass of the open system.

        Parameters
        ----------
        payload_mass : float
            m [kg], > 0.
        full_apparent_mass : float, optional
            m_a0, the open canopy's apparent mass [kg], >= 0.

        Returns
        -------
        float
        """
        m = positive("payload_mass", payload_mass, " [kg]")
        mc = self.canopy_mass + nonnegative("full_apparent_mass", full_apparent_mass, " [kg]")
        return 2.0 * self.damping_ratio * math.sqrt(self.stiffness * m * mc / (m + mc))


def riser_period(riser: Riser, payload_mass: float) -> float:
    """The riser's shortest period, 2π √(μ_0 / k), μ_0 = m m_c / (m + m_c) [s].

    Parameters
    ----------
    riser : Riser
        The riser.
    payload_mass : float
        m [kg], > 0.

    Returns
    -------
    float
        The period at line stretch, before the apparent mass adds to the canopy's inertia (it
        only lengthens afterwards): what the output step must resolve.
    """
    m = positive("payload_mass", payload_mass, " [kg]")
    mu = m * riser.canopy_mass / (m + riser.canopy_mass)
    return 2.0 * math.pi * math.sqrt(mu / riser.stiffness)


def _tension(k, c, e, edot):
    t = k * e + c * edot
    return np.where((e > 0.0) & (t > 0.0), t, 0.0)


def riser_rhs(t, y, m, mc, k, c, area, ma, mdot, rho, gs, drag_on=1.0):
    """dy/dt of Eqs. (3)-(5): the speeds, the extension and the four works.

    Parameters
    ----------
    t : float
        Time from line stretch [s] (the growth enters through ``area``, ``ma``, ``mdot``).
    y : array_like
        The state (``STATE``): V_p, V_c [m/s], e [m], then the works [J].
    m, mc : float
        Payload and canopy mass [kg].
    k, c : float
        Riser stiffness [N/m] and damping [N s/m].
    area, ma, mdot : float
        CdS [m²], m_a [kg] and dm_a/dt [kg/s] at t.
    rho : float
        Air density [kg/m³].
    gs : float
        g sin γ [m/s²].
    drag_on : float, optional
        1 with drag, 0 without.

    Returns
    -------
    numpy.ndarray
        Seven derivatives.
    """
    vp, vc, e = y[0], y[1], y[2]
    edot = vp - vc
    tens = float(_tension(k, c, e, edot))
    drag = drag_on * 0.5 * rho * vc * vc * area
    mtot = mc + ma
    riser_power = tens * edot - (k * e * edot if e > 0.0 else 0.0)
    return np.array([gs - tens / m, (tens - drag - mdot * vc + mc * gs) / mtot, edot,
                     drag * vc, riser_power, 0.5 * mdot * vc * vc, gs * (m * vp + mc * vc)])


def riser_jacobian(t, y, m, mc, k, c, area, ma, mdot, rho, gs, drag_on=1.0):
    """The analytic Jacobian ∂(dy/dt)/∂y of :func:`riser_rhs` (7 × 7).

    Parameters
    ----------
    t : float
        Time from line stretch [s].
    y : array_like
        The state (``STATE``).
    m, mc : float
        Payload and canopy mass [kg].
    k, c : float
        Riser stiffness [N/m] and damping [N s/m].
    area, ma, mdot : float
        CdS [m²], m_a [kg] and dm_a/dt [kg/s] at t.
    rho : float
        Air density [kg/m³].
    gs : float
        g sin γ [m/s²].
    drag_on : float, optional
        1 with drag, 0 without.

    Returns
    -------
    numpy.ndarray
        Shape (7, 7); the works' columns are zero (nothing depends on them).  Where the
        tension switches (Eq. 3) the one-sided derivative of the branch in force is given.
    """
    vp, vc, e = y[0], y[1], y[2]
    edot = vp - vc
    active = e > 0.0 and k * e + c * edot > 0.0
    kk, cc = (k, c) if active else (0.0, 0.0)  # dT/de, dT/dedot
    mtot = mc + ma
    drag = drag_on * 0.5 * rho * vc * vc * area
    ddrag = drag_on * rho * vc * area  # d drag / d V_c
    jac = np.zeros((7, 7))
    jac[0, :3] = [-cc / m, cc / m, -kk / m]
    jac[1, :3] = [cc / mtot, (-cc - ddrag - mdot) / mtot, kk / mtot]
    jac[2, :3] = [1.0, -1.0, 0.0]
    jac[3, 1] = ddrag * vc + drag
    if active:  # P = c edot^2
        jac[4, :3] = [2.0 * cc * edot, -2.0 * cc * edot, 0.0]
    elif e > 0.0:  # clipped: P = -k e edot
        jac[4, :3] = [-k * e, k * e, -k * edot]
    jac[5, 1] = mdot * vc
    jac[6, :2] = [gs * m, gs * mc]
    return jac


@dataclass(frozen=True, eq=False)
class ElasticOpening:
    """The result of :func:`elastic_opening`: histories on an even grid and the peak tension.

    Attributes
    ----------
    time : numpy.ndarray
        t from line stretch [s] (a segment boundary appears twice).
    payload_speed, canopy_speed : numpy.ndarray
        V_p, V_c [m/s].
    extension : numpy.ndarray
        e, the riser's stretch [m] (negative: slack).
    tension : numpy.ndarray
        T [N], Eq. (3), never negative.
    drag_area, apparent_mass : numpy.ndarray
        CdS [m²] and m_a [kg].
    work : dict of numpy.ndarray
        ``drag``, ``riser``, ``entrain``, ``gravity``: the works of Eq. (5) so far [J].
    initial_energy : float
        K_0, the kinetic energy at line stretch [J].
    payload_mass : float
        m [kg].
    riser : Riser
        The riser flown.
    damping : float
        c [N s/m].
    period : float
        The riser's shortest period [s] (:func:`riser_period`).
    output_step : float
        The grid's step [s], at most period / ``MIN_STEPS_PER_PERIOD``.
    peak_force : float
        max T [N].
    peak_time : float
        When it happens [s].
    load_factor : float
        X = T_max / (½ ρ V_s² CdS_0) [-].
    stage_peaks : tuple of StagePeak
        The peak tension of each flown stage.
    solutions : tuple
        The raw ``solve_ivp`` results, one per segment.
    """

    time: np.ndarray
    payload_speed: np.ndarray
    canopy_speed: np.ndarray
    extension: np.ndarray
    tension: np.ndarray
    drag_area: np.ndarray
    apparent_mass: np.ndarray
    work: dict
    initial_energy: float
    payload_mass: float
    riser: Riser
    damping: float
    period: float
    output_step: float
    peak_force: float
    peak_time: float
    load_factor: float
    stage_peaks: tuple[StagePeak, ...]
    solutions: tuple

    @property
    def force(self) -> np.ndarray:
        """The riser tension T [N] (the name :class:`OpeningLoad` uses for its riser force)."""
        return self.tension

    @property
    def kinetic_energy(self) -> np.ndarray:
        """K = ½ m V_p² + ½ (m_c + m_a) V_c² [J]."""
        return 0.5 * self.payload_mass * self.payload_speed**2 + 0.5 * (
            self.riser.canopy_mass + self.apparent_mass) * self.canopy_speed**2

    @property
    def energy_residual(self) -> np.ndarray:
        """K + U − (K_0 − W_drag − W_riser − W_entrain + W_gravity) [J]: zero by Eq. (5)."""
        w = self.work
        return (self.kinetic_energy + self.elastic_energy - self.initial_energy + w["drag"] + w["riser"]
                + w["entrain"] - w["gravity"])

    @property
    def elastic_energy(self) -> np.ndarray:
        """U = ½ k max(e, 0)² [J]."""
        return 0.5 * self.riser.stiffness * np.maximum(self.extension, 0.0) ** 2


def elastic_opening(payload_mass, line_stretch_speed, inflation, density, riser, gravity=0.0,
                    flight_path_angle=math.pi / 2, apparent_mass=True, reefing=None, *, drag=True,
                    canopy_speed=None, duration=None, output_step=None, method="Radau", rtol=1e-8,
                    atol=None, jacobian=True) -> ElasticOpening:
    """Integrate the two-mass opening with an elastic riser, Eqs. (3)-(5), and find the peak tension.

    Parameters
    ----------
    payload_mass : float
        m [kg], > 0 (the canopy's mass is the riser's ``canopy_mass``).
    line_stretch_speed : float
        V_s, the payload's speed at line stretch [m/s], > 0.
    inflation : Inflation
        The drag-area and apparent-mass growth.
    density : float
        ρ [kg/m³], > 0.
    riser : Riser
        The riser and the canopy's mass.
    gravity : float, optional
        g [m/s²], >= 0 (default 0).
    flight_path_angle : float, optional
        γ below the horizontal [rad], in [−π/2, π/2] (default π/2).
    apparent_mass : bool, optional
        Include the inflation's apparent mass (default True).
    reefing : Reefing, optional
        A reefing schedule (power-law inflations only).
    drag : bool, optional
        False switches the drag off (a check of Eq. 5).
    canopy_speed : float, optional
        V_c at line stretch [m/s], >= 0 (default V_s: the riser unstretched and both moving
        together; a slower canopy gives a snatch at once).
    duration : float, optional
        End of the run [s], > 0 (default the end of the last fill plus two riser periods).
    output_step : float, optional
        The grid's step [s], > 0 (default period / 16); refused above
        period / ``MIN_STEPS_PER_PERIOD``.
    method : {"Radau", "BDF"}, optional
        The implicit solver (default Radau).
    rtol : float, optional
        Relative tolerance, in (0, 0.1] (default 1e-8).
    atol : float, optional
        Absolute tolerance on the speeds [m/s] (default 1e-6 rtol V_s; scaled for the
        extension and the works).
    jacobian : bool, optional
        True (default) to give the solver ``riser_jacobian``; False leaves it to
        ``solve_ivp``'s finite differences (for the benchmark).

    Returns
    -------
    ElasticOpening

    Raises
    ------
    ValueError
        For an input out of range, naming it; ``stiffness`` when the riser's period is shorter
        than ``MIN_STEPS_PER_PERIOD`` output steps or needs more than ``MAX_SAMPLES``
        samples (the output could not resolve its ringing); all before any integration.
    RuntimeError
        When the solver fails on a segment.

    Notes
    -----
    Each smooth piece of the growth is one ``solve_ivp`` call with ``jac`` =
    ``riser_jacobian``; the peak is refined on the dense output.

    Examples
    --------
    >>> infl = Inflation(drag_area=50.0, fill_time=1.0)
    >>> run = elastic_opening(100.0, 60.0, infl, 1.2, Riser(1e5, 2.0, 0.1), apparent_mass=False)
    >>> bool(run.tension.min() >= 0.0 and run.peak_force > 0.0)
    True
    """
    m = positive("payload_mass", payload_mass, " [kg]")
    vs = positive("line_stretch_speed", line_stretch_speed, " [m/s]")
    if not isinstance(inflation, Inflation):
        raise ValueError(f"inflation must be an Inflation, got {type(inflation).__name__}")
    rho = positive("density", density, " [kg/m^3]")
    if not isinstance(riser, Riser):
        raise ValueError(f"riser must be a Riser, got {type(riser).__name__}")
    g = nonnegative("gravity", gravity, " [m/s^2]")
    gamma = real("flight_path_angle", flight_path_angle, " [rad]")
    if abs(gamma) > math.pi / 2:
        raise ValueError(f"flight_path_angle must be in [-pi/2, pi/2] [rad], got {gamma!r}")
    for name, flag in (("apparent_mass", apparent_mass), ("drag", drag), ("jacobian", jacobian)):
        if not isinstance(flag, bool):
            raise ValueError(f"{name} must be True or False, got {flag!r}")
    if reefing is not None:
        if not isinstance(reefing, Reefing):
            raise ValueError(f"reefing must be a Reefing or None, got {type(reefing).__name__}")
        if inflation.is_tabulated:
            raise ValueError("reefing needs a power-law Inflation; a tabulated curve holds its own stages")
    vc0 = vs if canopy_speed is None else nonnegative("canopy_speed", canopy_speed, " [m/s]")
    if method not in ("Radau", "BDF"):
        raise ValueError(f"method must be 'Radau' or 'BDF' (an implicit solver), got {method!r}")
    rtol = positive("rtol", rtol)
    if rtol > 0.1:
        raise ValueError(f"rtol must be in (0, 0.1], got {rtol!r}")
    atol = 1e-6 * rtol * vs if atol is None else positive("atol", atol, " [m/s]")

    period = riser_period(riser, m)
    step = period / 16.0 if output_step is None else positive("output_step", output_step, " [s]")
    if step > period / MIN_STEPS_PER_PERIOD:
        k_max = riser.stiffness * (period / (MIN_STEPS_PER_PERIOD * step)) ** 2
        raise ValueError(
            f"stiffness = {riser.stiffness:.6g} N/m gives a riser period of {period:.3g} s, shorter than "
            f"{MIN_STEPS_PER_PERIOD} output steps of {step:.3g} s: the output cannot resolve its ringing; "
            f"give stiffness <= {k_max:.6g} N/m or output_step <= {period / MIN_STEPS_PER_PERIOD:.3g} s")
    with_mass = apparent_mass and (inflation.full_apparent_mass > 0.0 or inflation.mass_curve_time is not None)
    n, kexp = inflation.exponent, inflation.mass_exponent
    if with_mass and inflation.mass_curve_time is None and not inflation.is_tabulated:
        if n * kexp < 1.0 - 1e-12:
            raise ValueError(f"exponent must be >= 1/mass_exponent = {1.0 / kexp!r} with the apparent mass on "
                             f"(ṁ_a is unbounded at line stretch), got {n!r}")
        if reefing is not None and n < 1.0:
            raise ValueError(f"exponent must be >= 1 for a reefed opening with the apparent mass on, got {n!r}")
    _, fill_end = pieces_of(inflation, reefing)
    end = fill_end + 2.0 * period if duration is None else positive("duration", duration, " [s]")
    pieces, _ = pieces_of(inflation, reefing, end)
    total = sum((p.t1 - p.t0) / step for p in pieces if p.t1 > p.t0)  # a float: no huge integers
    if total > MAX_SAMPLES:
        if output_step is not None:
            raise ValueError(f"output_step = {step:.3g} s needs {total:.3g} output samples over {end:.3g} s, more "
                             f"than {MAX_SAMPLES}; give a longer step (<= {period / MIN_STEPS_PER_PERIOD:.3g} s)")
        raise ValueError(
            f"stiffness = {riser.stiffness:.6g} N/m: its period {period:.3g} s needs {total:.3g} output samples "
            f"over {end:.3g} s, more than {MAX_SAMPLES}; give a softer riser or a shorter duration")
    counts = [max(int(math.ceil((p.t1 - p.t0) / step)) + 1, 2) for p in pieces if p.t1 > p.t0]

    mc = riser.canopy_mass
    k = riser.stiffness
    c = riser.damping(m, inflation.full_apparent_mass if with_mass else 0.0)
    gs = g * math.sin(gamma)
    d_on = 1.0 if drag else 0.0
    zero = lambda t: np.zeros(np.shape(t))  # noqa: E731

    def growth(p, t):
        a = p.area(t)
        return (a, p.mass(t), p.mass_rate(t)) if with_mass else (a, zero(t), zero(t))

    e_scale = max(vs * period, 1e-12)
    energy = 0.5 * (m + mc) * vs * vs
    atols = np.array([atol, atol, atol * e_scale / vs] + [rtol * 1e-3 * energy] * 4)
    ma0 = float(growth(pieces[0], 0.0)[1])
    y = np.array([vs, vc0, 0.0, 0.0, 0.0, 0.0, 0.0])
    kin0 = 0.5 * m * vs * vs + 0.5 * (mc + ma0) * vc0 * vc0

    cols = {name: [] for name in ("t", "y", "T", "A", "ma")}
    sols, peaks = [], []
    for p, count in zip([p for p in pieces if p.t1 > p.t0], counts):
        def fun(t, yy, p=p):
            a, ma, md = growth(p, t)
            return riser_rhs(t, yy, m, mc, k, c, float(a), float(ma), float(md), rho, gs, d_on)

        def jac(t, yy, p=p):
            a, ma, md = growth(p, t)
            return riser_jacobian(t, yy, m, mc, k, c, float(a), float(ma), float(md), rho, gs, d_on)

        sol = solve_ivp(fun, (p.t0, p.t1), y, method=method, jac=jac if jacobian else None, rtol=rtol,
                        atol=atols, dense_output=True)
        if not sol.success:
            raise RuntimeError(f"solve_ivp ({method}) failed on [{p.t0}, {p.t1}] s: {sol.message}")
        tt = np.linspace(p.t0, p.t1, count)
        yy = sol.sol(tt)
        tens = _tension(k, c, yy[2], yy[0] - yy[1])
        i = int(np.argmax(tens))
        t_pk, f_pk = float(tt[i]), float(tens[i])
        if 0 < i < count - 1:
            def neg(t, s=sol):
                z = s.sol(t)
                return -float(_tension(k, c, z[2], z[0] - z[1]))

            res = minimize_scalar(neg, bounds=(tt[i - 1], tt[i + 1]), method="bounded",
                                  options={"xatol": 1e-12 * max(p.t1, 1.0)})
            if -res.fun > f_pk:
                t_pk, f_pk = float(res.x), float(-res.fun)
        peaks.append((p.stage, f_pk, t_pk, p.t0, p.t1))
        a, ma, _ = growth(p, tt)
        cols["t"].append(tt)
        cols["y"].append(yy)
        cols["T"].append(tens)
        cols["A"].append(np.broadcast_to(a, tt.shape).astype(float))
        cols["ma"].append(np.broadcast_to(ma, tt.shape).astype(float))
        sols.append(sol)
        y = sol.y[:, -1].copy()

    def frozen(arr):
        arr = np.ascontiguousarray(arr)
        arr.setflags(write=False)
        return arr

    ys = np.concatenate(cols["y"], axis=1)
    top = max(peaks, key=lambda q: q[1])
    work = {name: frozen(ys[3 + j]) for j, name in enumerate(("drag", "riser", "entrain", "gravity"))}
    return ElasticOpening(
        time=frozen(np.concatenate(cols["t"])), payload_speed=frozen(ys[0]), canopy_speed=frozen(ys[1]),
        extension=frozen(ys[2]), tension=frozen(np.concatenate(cols["T"])),
        drag_area=frozen(np.concatenate(cols["A"])), apparent_mass=frozen(np.concatenate(cols["ma"])),
        work=work, initial_energy=kin0, payload_mass=m, riser=riser, damping=c, period=period, output_step=step,
        peak_force=top[1], peak_time=top[2], load_factor=top[1] / (0.5 * rho * vs * vs * inflation.drag_area),
        stage_peaks=peaks_by_stage(peaks, reefing, inflation.fill_time), solutions=tuple(sols))
