"""Opening loads: a parachute whose drag area and apparent mass grow during the fill, with reefing.

The axial (one-dimensional) opening model of issue 36.  A payload of mass m is attached by a
riser to a massless canopy.  From line stretch (t = 0, speed V_s) the canopy's drag area grows
as CdS(t) and so does the mass of the air it carries along, its apparent mass m_a(t).  Along
a straight flight path inclined γ below the horizontal, the momentum of payload plus entrained
air changes by the drag and the payload's weight:

    d/dt[(m + m_a(t)) V] = −½ ρ V² CdS(t) + m g sin γ.                      (1)

Only the physical mass has weight: the apparent mass is air set moving with the canopy, which
the surrounding air supports (it has inertia, not weight); the canopy's own mass and the
buoyancy of the air it encloses are neglected.  The path is held straight (γ constant, no
curvature): the model is the axial opening of Knacke's Chapter 5, not a trajectory.

The riser force, what the canopy pulls on the payload, follows from the payload's own
equation of motion, m dV/dt = m g sin γ − F.  Subtracting it from Eq. (1) leaves the
canopy-plus-entrained-air system, d/dt(m_a V) = F − ½ρV²CdS, hence

    F = ½ ρ V² CdS + d/dt(m_a V) = m (½ρV²CdS + ṁ_a V + m_a g sin γ) / (m + m_a).   (2)

The riser must supply the drag *and* the momentum the canopy gives the air it entrains (the
second form is Eq. 1 solved for dV/dt and substituted).  The other sign, F = ½ρV²CdS −
d/dt(m_a V), is not consistent with Eq. (1) (it would make d/dt[(m − m_a)V] = −½ρV²CdS); with
g = 0 and a growing canopy the second form of Eq. (2) is m(D + ṁ_a V)/(m + m_a) ≥ 0, so the
riser is never slack, as it must not be.

Without apparent mass and gravity, and with CdS = CdS_0 (t/t_f)^n, Eq. (1) has Pflanz's closed
form (:func:`pflanz_speed_ratio`, :func:`pflanz_x1`), against which the integration is tested.

The subpackage's modules: :mod:`~parachute.analysis.opening.inflation` (the growth and the
reefing schedule), :mod:`~parachute.analysis.opening.pflanz` (the closed form),
:mod:`~parachute.analysis.opening.axial` (the rigid riser, Eqs. 1-2),
:mod:`~parachute.analysis.opening.riser` (an elastic riser between two masses) and
:mod:`~parachute.analysis.opening.checks` (the input checks).  Every name is re-exported here.

Sources
-------
T. W. Knacke, *Parachute Recovery Systems Design Manual*, NWC TP 6575, Naval Weapons Center,
China Lake, 1991: Section 5.5 (inflation time t_f = n D_0 / V_s with the canopy fill constant
n, the drag-area growth exponent, the ballistic mass ratio A and the opening-load factor X_1).
E. Pflanz, "Zur Bestimmung der Verzögerungskräfte bei der Entfaltung von Fallschirmen", 1942
(the closed form, as Knacke quotes it).  No table of fill constants or opening-force
coefficients is included here: no stored copy of Knacke's tables could be read (they are
images in the copies found), and no published number is given from memory.
"""

from .axial import OpeningLoad, StagePeak, opening_load
from .inflation import Inflation, Reefing, ReefStage
from .riser import ElasticOpening, Riser, elastic_opening, riser_period
from .pflanz import ballistic_mass_ratio, pflanz_peak_time, pflanz_speed_ratio, pflanz_x1

__all__ = [
    "Inflation",
    "ReefStage",
    "Reefing",
    "StagePeak",
    "OpeningLoad",
    "opening_load",
    "ballistic_mass_ratio",
    "pflanz_x1",
    "pflanz_peak_time",
    "pflanz_speed_ratio",
    "Riser",
    "ElasticOpening",
    "elastic_opening",
    "riser_period",
]
