"""The canopy's growth from line stretch: the drag area, the apparent mass, reefing.

:class:`Inflation` (Knacke's power law or a tabulated curve), :class:`ReefStage` and
:class:`Reefing`, and the smooth pieces of CdS(t) and m_a(t) the integrators run over
(``pieces_of``).  The model is described in :mod:`parachute.analysis.opening`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
from scipy.interpolate import PchipInterpolator

from .checks import nonnegative, positive, real, table
from .pflanz import ballistic_mass_ratio

__all__ = ["Inflation", "ReefStage", "Reefing"]


# --------------------------------------------------------------------------- inflation


@dataclass(frozen=True)
class Inflation:
    """How the canopy's drag area and apparent mass grow from line stretch (t = 0).

    Either Knacke's power law CdS(t) = CdS_0 (t/t_f)^n for 0 <= t <= t_f, then CdS_0, or a
    user's own tabulated curve (``curve_time``, ``curve_drag_area``), interpolated by a
    monotone cubic (scipy's ``PchipInterpolator``: C¹, so the apparent mass's rate is
    continuous, and it never overshoots the tabulated values) and held at its last value
    after the table ends.

    The apparent mass grows with the drag area, by default

        m_a(t) = m_a0 (CdS(t) / CdS_0)^k,  k = 3/2,

    an assumption, not a measurement: the entrained air scales with the canopy's volume,
    which scales with its projected diameter cubed, while CdS scales with it squared.  Pass
    another ``mass_exponent`` k, or your own tabulated m_a(t) (``mass_curve_time``,
    ``mass_curve``).

    Attributes
    ----------
    drag_area : float
        CdS_0, the fully open drag area [m²]; the reference of the opening-load factor and of
        the apparent-mass law.  For a tabulated curve it defaults to the table's last value.
    fill_time : float or None
        t_f, the inflation (fill) time [s], > 0.  For a tabulated curve it is the table's last
        time (leave it None).  See :meth:`from_fill_constant` for t_f = n D_0 / V_s.
    exponent : float
        n, the drag-area growth exponent of the power law [-], > 0 (default 1, linear
        growth; a modelling choice, no published value is implied).
    full_apparent_mass : float
        m_a0, the apparent mass of the fully open canopy at the run's density [kg], >= 0
        (default 0: no apparent mass).
    mass_exponent : float
        k of the apparent-mass law [-], >= 1 (default 3/2).  Below 1 the apparent mass would
        grow infinitely fast from a closed canopy (ṁ_a ∝ CdS^(k−1) dCdS/dt).
    curve_time, curve_drag_area : tuple of float or None
        A tabulated drag-area curve: times from 0 [s], strictly increasing, and CdS [m²], >= 0.
    mass_curve_time, mass_curve : tuple of float or None
        A tabulated apparent mass: times from 0 [s], strictly increasing, and m_a [kg], >= 0;
        it replaces the law above (and ``full_apparent_mass``).

    Raises
    ------
    ValueError
        For a field out of range, naming the field, its value and the valid range.

    Notes
    -----
    Knacke (NWC TP 6575, §5.5) writes the fill time as t_f = n_fill D_0 / V_s with a canopy
    fill constant n_fill per canopy type (:meth:`from_fill_constant`).
    """

    drag_area: float | None = None
    fill_time: float | None = None
    exponent: float = 1.0
    full_apparent_mass: float = 0.0
    mass_exponent: float = 1.5
    curve_time: tuple[float, ...] | None = None
    curve_drag_area: tuple[float, ...] | None = None
    mass_curve_time: tuple[float, ...] | None = None
    mass_curve: tuple[float, ...] | None = None

    def __post_init__(self):
        put = object.__setattr__
        if (self.curve_time is None) != (self.curve_drag_area is None):
            raise ValueError("curve_time and curve_drag_area must be given together (a table)")
        if (self.mass_curve_time is None) != (self.mass_curve is None):
            raise ValueError("mass_curve_time and mass_curve must be given together (a table)")
        if self.curve_time is not None:
            t = table("curve_time", self.curve_time, times=True)
            a = table("curve_drag_area", self.curve_drag_area, times=False)
            if len(t) != len(a):
                raise ValueError(f"curve_time ({len(t)} values) and curve_drag_area "
                                 f"({len(a)} values) must have the same length")
            put(self, "curve_time", t)
            put(self, "curve_drag_area", a)
            if self.fill_time is not None and real("fill_time", self.fill_time, " [s]") != t[-1]:
                raise ValueError(f"fill_time must be None or the table's last time {t[-1]!r} s "
                                 f"for a tabulated curve, got {self.fill_time!r}")
            put(self, "fill_time", t[-1])
            if self.drag_area is None:
                put(self, "drag_area", a[-1])
        else:
            if self.fill_time is None:
                raise ValueError("fill_time must be given (> 0 [s]) for the power law, or give a "
                                 "tabulated curve")
            put(self, "fill_time", positive("fill_time", self.fill_time, " [s]"))
        if self.drag_area is None:
            raise ValueError("drag_area must be given (> 0 [m^2])")
        put(self, "drag_area", positive("drag_area", self.drag_area, " [m^2]"))
        put(self, "exponent", positive("exponent", self.exponent, " [-]"))
        put(self, "full_apparent_mass",
            nonnegative("full_apparent_mass", self.full_apparent_mass, " [kg]"))
        k = real("mass_exponent", self.mass_exponent, " [-]")
        if k < 1.0:
            raise ValueError(f"mass_exponent must be >= 1 [-], got {self.mass_exponent!r}")
        put(self, "mass_exponent", k)
        if self.mass_curve_time is not None:
            mt = table("mass_curve_time", self.mass_curve_time, times=True)
            mv = table("mass_curve", self.mass_curve, times=False)
            if len(mt) != len(mv):
                raise ValueError(f"mass_curve_time ({len(mt)} values) and mass_curve "
                                 f"({len(mv)} values) must have the same length")
            put(self, "mass_curve_time", mt)
            put(self, "mass_curve", mv)

    @classmethod
    def from_fill_constant(cls, drag_area, fill_constant, diameter, line_stretch_speed,
                           exponent=1.0, full_apparent_mass=0.0, mass_exponent=1.5):
        """The power law with Knacke's fill time t_f = n_fill D_0 / V_s.

        Parameters
        ----------
        drag_area : float
            CdS_0, fully open [m²], > 0.
        fill_constant : float
            n_fill, the canopy fill constant [-], > 0 (Knacke, NWC TP 6575, §5.5: the fill
            distance in nominal diameters).
        diameter : float
            D_0, the canopy's nominal diameter [m], > 0.
        line_stretch_speed : float
            V_s, the speed at line stretch [m/s], > 0.
        exponent : float, optional
            n, the drag-area growth exponent [-], > 0.
        full_apparent_mass : float, optional
            m_a0 [kg], >= 0.
        mass_exponent : float, optional
            k [-], >= 1.

        Returns
        -------
        Inflation

        Raises
        ------
        ValueError
            Naming ``fill_constant``, ``diameter`` or ``line_stretch_speed`` when not > 0.
        """
        n_fill = positive("fill_constant", fill_constant, " [-]")
        d0 = positive("diameter", diameter, " [m]")
        vs = positive("line_stretch_speed", line_stretch_speed, " [m/s]")
        return cls(drag_area=drag_area, fill_time=n_fill * d0 / vs, exponent=exponent,
                   full_apparent_mass=full_apparent_mass, mass_exponent=mass_exponent)

    @classmethod
    def tabulated(cls, time, drag_area, reference_drag_area=None, full_apparent_mass=0.0,
                  mass_exponent=1.5, mass_time=None, apparent_mass=None):
        """A user's own drag-area curve (and, optionally, apparent-mass curve).

        Parameters
        ----------
        time : array_like
            Times from line stretch [s], starting at 0, strictly increasing.
        drag_area : array_like
            CdS at those times [m²], >= 0; held at its last value afterwards.
        reference_drag_area : float, optional
            CdS_0 [m²] (default: the last tabulated value).
        full_apparent_mass : float, optional
            m_a0 of the law m_a0 (CdS/CdS_0)^k [kg], >= 0.
        mass_exponent : float, optional
            k [-], >= 1.
        mass_time, apparent_mass : array_like, optional
            A tabulated apparent mass m_a(t) [s], [kg] replacing the law.

        Returns
        -------
        Inflation
        """
        return cls(drag_area=reference_drag_area, exponent=1.0,
                   full_apparent_mass=full_apparent_mass, mass_exponent=mass_exponent,
                   curve_time=time, curve_drag_area=drag_area,
                   mass_curve_time=mass_time, mass_curve=apparent_mass)

    @property
    def is_tabulated(self) -> bool:
        """True for a user's tabulated drag-area curve, False for the power law."""
        return self.curve_time is not None

    def drag_area_at(self, t):
        """CdS(t) of the unreefed opening [m²].

        Parameters
        ----------
        t : float or array_like
            Time from line stretch [s].

        Returns
        -------
        float or numpy.ndarray
        """
        return _evaluate(pieces_of(self, None), t, "area")

    def apparent_mass_at(self, t):
        """m_a(t) of the unreefed opening [kg].

        Parameters
        ----------
        t : float or array_like
            Time from line stretch [s].

        Returns
        -------
        float or numpy.ndarray
        """
        return _evaluate(pieces_of(self, None), t, "mass")

    def ballistic_mass_ratio(self, mass, density, line_stretch_speed) -> float:
        """A = 2 m / (ρ CdS_0 V_s t_f) for this canopy (see :func:`ballistic_mass_ratio`).

        Parameters
        ----------
        mass : float
            Payload mass m [kg].
        density : float
            Air density ρ [kg/m³].
        line_stretch_speed : float
            V_s [m/s].

        Returns
        -------
        float
        """
        return ballistic_mass_ratio(mass, density, self.drag_area, line_stretch_speed,
                                    self.fill_time)


# --------------------------------------------------------------------------- reefing


@dataclass(frozen=True)
class ReefStage:
    """One reefed stage: the canopy grows to ``ratio`` CdS_0 and holds it until disreef.

    Attributes
    ----------
    ratio : float
        CdS_i / CdS_0, the reefed drag-area ratio [-], in (0, 1].
    fill_time : float
        The stage's own fill time [s], > 0: the time to grow into this stage from the stage
        before it (from the closed canopy for the first), with the inflation's exponent n.
    disreef_time : float
        When this stage's reefing line is cut, from line stretch [s], > 0.
    skipped : bool
        True when the stage does not happen (its reefing line is cut at once): the canopy goes
        from the stage before straight to the next one, at the earlier stage's disreef time and
        with the next stage's fill time.  A skipped stage is still validated.
    """

    ratio: float
    fill_time: float
    disreef_time: float
    skipped: bool = False

    def __post_init__(self):
        r = real("ratio", self.ratio, " [-]")
        if not 0.0 < r <= 1.0:
            raise ValueError(f"ratio must be in (0, 1] [-], got {self.ratio!r}")
        object.__setattr__(self, "ratio", r)
        object.__setattr__(self, "fill_time", positive("fill_time", self.fill_time, " [s]"))
        object.__setattr__(self, "disreef_time",
                           positive("disreef_time", self.disreef_time, " [s]"))
        if not isinstance(self.skipped, bool):
            raise ValueError(f"skipped must be True or False, got {self.skipped!r}")


@dataclass(frozen=True)
class Transition:
    """One flown stage: growth from r_from to r_to from ``start`` over ``fill``, held to ``end``.

    Attributes
    ----------
    index : int or None
        Its index in ``Reefing.stages``; None for the full-open stage.
    start, fill : float
        The growth's start and its fill time [s].
    r_from, r_to : float
        The drag-area ratios it grows between [-].
    end : float or None
        Its disreef time [s]; None for the full-open stage.
    """

    index: int | None  # in Reefing.stages; None for the full-open stage
    start: float
    fill: float
    r_from: float
    r_to: float
    end: float | None  # disreef time; None for the full-open stage


@dataclass(frozen=True)
class Reefing:
    """A reefing schedule: reefed stages in time order, then the full-open fill.

    Attributes
    ----------
    stages : tuple of ReefStage
        At least one, with disreef times strictly increasing and ratios strictly increasing.
    final_fill_time : float
        The fill time from the last flown reefed stage to full open [s], > 0.

    Raises
    ------
    ValueError
        Stages out of time order, ratios not increasing, a stage whose fill does not end by
        its disreef time, or a fill time <= 0; the message names ``stages[i]`` and the field.
    """

    stages: tuple[ReefStage, ...]
    final_fill_time: float

    def __post_init__(self):
        stages = tuple(self.stages) if not isinstance(self.stages, ReefStage) else (self.stages,)
        if not stages:
            raise ValueError("stages must hold at least one ReefStage, got none")
        for i, s in enumerate(stages):
            if not isinstance(s, ReefStage):
                raise ValueError(f"stages[{i}] must be a ReefStage, got {s!r}")
        for i in range(1, len(stages)):
            a, b = stages[i - 1], stages[i]
            if b.disreef_time <= a.disreef_time:
                raise ValueError(
                    f"stages must be in time order: stages[{i}].disreef_time = {b.disreef_time!r}"
                    f" s must be after stages[{i - 1}].disreef_time = {a.disreef_time!r} s")
            if b.ratio <= a.ratio:
                raise ValueError(
                    f"stages' ratios must increase: stages[{i}].ratio = {b.ratio!r} must exceed "
                    f"stages[{i - 1}].ratio = {a.ratio!r}")
        object.__setattr__(self, "stages", stages)
        object.__setattr__(self, "final_fill_time",
                           positive("final_fill_time", self.final_fill_time, " [s]"))
        for tr in self.transitions(1.0):
            if tr.end is not None and tr.start + tr.fill > tr.end:
                raise ValueError(
                    f"stages[{tr.index}].fill_time = {tr.fill!r} s, starting at {tr.start!r} s, "
                    f"must end by its disreef_time = {tr.end!r} s (fill_time <= "
                    f"{tr.end - tr.start!r} s)")

    def transitions(self, unreefed_fill_time: float) -> list[Transition]:
        """The stages as flown, skipped ones left out, the full-open stage last.

        Parameters
        ----------
        unreefed_fill_time : float
            The fill time used when every stage is skipped (the unreefed opening) [s].

        Returns
        -------
        list
            One transition per flown stage (growth start, fill time, ratios, disreef time).
        """
        out, t, r = [], 0.0, 0.0
        for i, s in enumerate(self.stages):
            if s.skipped:
                continue
            out.append(Transition(i, t, s.fill_time, r, s.ratio, s.disreef_time))
            t, r = s.disreef_time, s.ratio
        fill = self.final_fill_time if out else unreefed_fill_time
        out.append(Transition(None, t, fill, r, 1.0, None))
        return out


# --------------------------------------------------------------------------- the profile


@dataclass(frozen=True)
class Piece:
    """A smooth piece of CdS(t) and m_a(t) on [t0, t1]; ``stage`` counts the flown stages.

    Attributes
    ----------
    t0, t1 : float
        Its interval [s].
    stage : int
        The flown stage it belongs to, 0 first.
    area, mass, mass_rate : callable
        t -> CdS [m²], m_a [kg] and dm_a/dt [kg/s], broadcasting over t.
    """

    t0: float
    t1: float
    stage: int
    area: Callable  # t -> CdS [m^2]
    mass: Callable  # t -> m_a [kg]
    mass_rate: Callable  # t -> dm_a/dt [kg/s]


def _growth(t0, fill, a_from, a_to, n, m0, k, s0, stage) -> Piece:
    """CdS = a_from + (a_to − a_from) s^n, s = (t − t0)/fill, and the law m_a0 (CdS/S_0)^k."""
    da = a_to - a_from

    def s_of(t):
        return np.clip((np.asarray(t, dtype=float) - t0) / fill, 0.0, 1.0)

    def area(t):
        return a_from + da * s_of(t) ** n

    def mass(t):
        return m0 * (area(t) / s0) ** k

    if a_from == 0.0:
        # m_a = m0 (da/s0)^k s^(nk): its rate is finite at s = 0 when n k >= 1 (checked by
        # opening_load when the apparent mass is on); clamp the power for the other case.
        c = m0 * (da / s0) ** k * n * k / fill
        p = max(n * k - 1.0, 0.0)

        def mass_rate(t):
            return c * s_of(t) ** p
    else:
        p = max(n - 1.0, 0.0)

        def mass_rate(t):
            s = s_of(t)
            a = a_from + da * s**n
            return k * m0 * (a / s0) ** (k - 1.0) * (da / s0) * n * s**p / fill

    return Piece(t0, t0 + fill, stage, area, mass, mass_rate)


def _hold(t0, t1, a, m0, k, s0, stage) -> Piece:
    ma = m0 * (a / s0) ** k
    return Piece(t0, t1, stage, lambda t: np.full(np.shape(t), a, dtype=float),
                  lambda t: np.full(np.shape(t), ma, dtype=float),
                  lambda t: np.zeros(np.shape(t)))


def pieces_of(inflation: Inflation, reefing: Reefing | None, end: float | None = None):
    """The pieces of CdS(t), m_a(t), their stages, and the end of the last fill.

    Parameters
    ----------
    inflation : Inflation
        The growth.
    reefing : Reefing or None
        A reefing schedule.
    end : float, optional
        Where to stop [s] (default: the end of the last fill).

    Returns
    -------
    (list of Piece, float)
        The smooth pieces, in time order, and the end of the last fill [s].
    """
    s0, n = inflation.drag_area, inflation.exponent
    m0, k = inflation.full_apparent_mass, inflation.mass_exponent
    pieces: list[Piece] = []
    if inflation.is_tabulated:
        t = np.asarray(inflation.curve_time)
        cds = PchipInterpolator(t, np.asarray(inflation.curve_drag_area), extrapolate=False)
        dcds = cds.derivative()

        def area(x):
            return cds(np.clip(np.asarray(x, dtype=float), t[0], t[-1]))

        def mass(x):
            return m0 * (area(x) / s0) ** k

        def mass_rate(x):
            x = np.asarray(x, dtype=float)
            inside = (x >= t[0]) & (x <= t[-1])
            rate = dcds(np.clip(x, t[0], t[-1]))
            return np.where(inside, k * m0 * (area(x) / s0) ** (k - 1.0) * rate / s0, 0.0)

        for a, b in zip(t[:-1], t[1:]):
            pieces.append(Piece(float(a), float(b), 0, area, mass, mass_rate))
        pieces_end = float(t[-1])
    elif reefing is None:
        pieces.append(_growth(0.0, inflation.fill_time, 0.0, s0, n, m0, k, s0, 0))
        pieces_end = inflation.fill_time
    else:
        trs = reefing.transitions(inflation.fill_time)
        for j, tr in enumerate(trs):
            g = _growth(tr.start, tr.fill, tr.r_from * s0, tr.r_to * s0, n, m0, k, s0, j)
            pieces.append(g)
            if tr.end is not None and tr.end > g.t1:
                pieces.append(_hold(g.t1, tr.end, tr.r_to * s0, m0, k, s0, j))
        pieces_end = pieces[-1].t1
    final_area = float(pieces[-1].area(pieces[-1].t1))
    if inflation.mass_curve_time is not None:
        mt = np.asarray(inflation.mass_curve_time)
        mcurve = PchipInterpolator(mt, np.asarray(inflation.mass_curve), extrapolate=False)
        dm = mcurve.derivative()

        def tab_mass(x):
            return mcurve(np.clip(np.asarray(x, dtype=float), mt[0], mt[-1]))

        def tab_rate(x):
            x = np.asarray(x, dtype=float)
            inside = (x >= mt[0]) & (x <= mt[-1])
            return np.where(inside, dm(np.clip(x, mt[0], mt[-1])), 0.0)

        # split the pieces at the mass table's nodes, so no segment straddles one
        cuts = sorted(set(float(x) for x in mt) | {p.t0 for p in pieces} | {pieces[-1].t1})
        split = []
        for p in pieces:
            inner = [c for c in cuts if p.t0 <= c <= p.t1]
            for a, b in zip(inner[:-1], inner[1:]):
                split.append(Piece(a, b, p.stage, p.area, tab_mass, tab_rate))
        pieces = split
        pieces_end = max(pieces_end, float(mt[-1]))
        if pieces[-1].t1 < pieces_end:
            pieces.append(Piece(pieces[-1].t1, pieces_end, pieces[-1].stage, pieces[-1].area,
                                 tab_mass, tab_rate))
    stop = pieces_end if end is None else end
    if stop > pieces[-1].t1:
        last = pieces[-1]
        if inflation.mass_curve_time is None:
            pieces.append(_hold(last.t1, stop, final_area, m0, k, s0, last.stage))
        else:
            pieces.append(Piece(last.t1, stop, last.stage, last.area, last.mass, last.mass_rate))
    out = []
    for p in pieces:
        if p.t0 >= stop:
            break
        out.append(p if p.t1 <= stop else Piece(p.t0, stop, p.stage, p.area, p.mass,
                                                 p.mass_rate))
    return out, pieces_end


def _evaluate(profile, t, what: str):
    pieces, _ = profile
    x = np.asarray(t, dtype=float)
    out = np.empty(x.shape)
    flat, res = x.reshape(-1), out.reshape(-1)
    for i, ti in enumerate(flat):
        p = next((q for q in pieces if ti <= q.t1), pieces[-1])
        res[i] = float(getattr(p, what)(max(ti, 0.0)))
    return float(out) if out.ndim == 0 else out

