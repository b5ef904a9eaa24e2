"""The paper's cases as presets, each naming the tables it comes from.

The paper leaves gaps (no I_xx, I_yy, I_zz, K_1 or K_55 for the baseline; no I_xx or
K_55 for the ringsail) and Table 4 contradicts itself.  Every value chosen to fill a
gap is set here, with its reasoning, and is an ordinary field that ``--set`` can
change.  ``book/assumptions.md`` lists the same choices and shows how much the
results move with them.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..model.aero import DEG, AeroModel, PolynomialAero, TabulatedAero
from ..model.environment import MARS_ATMOSPHERE, MARS_GRAVITY, Environment
from ..model.inertia import ellipsoid_estimate, lamb_coefficients
from ..model.params import Parachute
from .rigid import RigidModel

__all__ = [
    "Preset", "PRESETS", "get_preset", "as_preset", "lumped_inertia", "eaton_standin_aero", "BASELINE",
    "MARS_RINGSAIL",
]  # fmt: skip


def lumped_inertia(
    mass: float,
    z_cg: float,
    canopy_mass: float,
    canopy_radius: float,
    payload_radius: float = 0.0,
) -> tuple[float, float]:
    """Transverse and axial moments of inertia about O of a two-body system.

    Parameters
    ----------
    mass : float
        System mass m [kg].
    z_cg : float
        Distance from O to the centre of mass along z [m].
    canopy_mass : float
        Canopy and lines m_c [kg], in [0, mass).
    canopy_radius : float
        Shell radius R [m].
    payload_radius : float
        Payload sphere radius r [m].

    The canopy (with its lines) is a thin hemispherical shell of mass
    ``canopy_mass`` centred on O; the payload is a solid sphere of radius
    ``payload_radius`` at the distance L on the axis that puts the centre of mass at
    ``z_cg``: L = m z_CG / (m − m_c).

    Returns
    -------
    (float, float)
        ``(I_transverse, I_axial)`` about O [kg m^2]: I_t = m_p L² + (2/3) m_c R² +
        (2/5) m_p r², I_z = (2/3) m_c R² + (2/5) m_p r².
    """
    if not 0 <= canopy_mass < mass:
        raise ValueError(f"canopy_mass must be in [0, mass), got {canopy_mass!r}")
    mp = mass - canopy_mass
    length = mass * z_cg / mp
    shell = 2.0 / 3.0 * canopy_mass * canopy_radius**2
    ball = 0.4 * mp * payload_radius**2
    return mp * length**2 + shell + ball, shell + ball


_BASE_M, _BASE_Z, _BASE_D = 105.8, 7.587, 6.5
#: Canopy + lines mass assumed for Eaton's 6.5 m (projected) circular parachute [kg].
BASELINE_CANOPY_MASS = 10.0
#: Payload radius assumed for the baseline [m].
BASELINE_PAYLOAD_RADIUS = 0.3


def eaton_standin_aero(params: Parachute | None = None, step_deg: float = 2.5) -> TabulatedAero:
    """A STAND-IN for Eaton's tabulated canopy aerodynamics (ref. 10, not printed).

    The paper's Table 3 comparison used measured data for a non-porous circular
    canopy, which it does not print.  This stand-in tabulates Eqs. (9)-(10) with the
    Table 1 values every ``step_deg`` from 0° to 90° and interpolates the table, so
    the run goes through the tabulated interface; it is *not* Eaton's data.

    Parameters
    ----------
    params : Parachute, optional
        Whose Eqs. (9)-(10) to tabulate (default the Table 1 baseline).
    step_deg : float
        Table spacing [deg].

    Returns
    -------
    TabulatedAero
    """
    params = _built()["BASELINE"] if params is None else params
    poly = PolynomialAero.from_params(params)
    a = np.arange(0.0, 90.0 + step_deg / 2, step_deg)
    cn, ct = poly.coefficients(a * DEG)
    return TabulatedAero(a, cn, ct, label="STAND-IN: Eqs. (9)-(10), Table 1, tabulated")


@dataclass(frozen=True)
class Preset:
    """A named case of the paper: parameters, where they come from, how to fly them.

    Attributes
    ----------
    name : str
    params : Parachute
    tables : str
        The paper's tables the values come from.
    description : str
    initial : dict
        Starting state for simulations (``"equilibrium"`` or explicit values with
        ``u, v, w`` [m/s], ``p, q, r`` [rad/s], ``phi_deg, theta_deg, psi_deg``, ``h`` [m]).
    environment : callable
        Builds the :class:`~parachute.model.environment.Environment` for simulations.
    canopy_shape : (float, float) or None
        Canopy ellipsoid semi-axes (a, c) [m] where the paper gives them (Table 6),
        used by the 3D viewer; ``None`` draws a generic shell of diameter D_P.
    aero : callable or None
        Builds the canopy aerodynamics (an :class:`~parachute.model.aero.AeroModel`) from
        the parameters; ``None`` means Eqs. (9)-(10) from the parameters.  The CLI,
        the ensembles and :func:`parachute.integrate.simulate.run_preset` all fly it, so a
        preset is flown the same way everywhere.
    model : type
        The model class that flies it, ``model(params, aero, environment)``: the 6-DoF
        :class:`~parachute.systems.rigid.RigidModel` (the default) or the two-body
        :class:`~parachute.systems.twobody.TwoBodyModel`; its ``initial_state(initial, disturb)``
        gives the start (the model contract, :mod:`parachute.systems.contract`).
    """

    name: str
    params: Parachute
    tables: str
    description: str
    initial: dict = field(default_factory=dict)
    environment: Callable[[Parachute], Environment] = field(
        default=lambda p: Environment.constant(p.density, p.gravity)
    )
    canopy_shape: tuple[float, float] | None = None
    aero: Callable[[Parachute], AeroModel] | None = None
    model: type = RigidModel


#: The values built on first use (the ellipsoid integrals load scipy.special, which is
#: slow to import; ``parachute --help`` and ``import parachute`` need none of it).
_LAZY = ("BASELINE", "MARS_RINGSAIL", "K55_ESTIMATE", "PRESETS")
_BUILT: dict = {}


def _built() -> dict:
    """The presets and their parameter sets, built once."""
    if not _BUILT:
        _BUILT.update(_build())
    return _BUILT


def __getattr__(name: str):
    if name in _LAZY:
        return _built()[name]
    if name == "PRESET_NAMES":  # the names of PRESETS as it is now (a preset added at run time too)
        return tuple(_built()["PRESETS"])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _baseline(k55: float) -> Parachute:
    """Table 1 baseline (Eaton's subsonic circular parachute), Table 2's equilibrium.

    ``k55`` is the Lamb estimate of :func:`_build`.

    Gaps filled (none of these is printed in the paper):

    * ``first_moment`` K_1 = m z_CG = 802.7 kg m: for a rigid body this is an identity,
      not a choice; any other value would put the centre of mass of the mass matrix
      somewhere else than the gravity moment's lever arm.
    * ``ixx = iyy`` = 6797 kg m^2 and ``izz`` = 74 kg m^2 from :func:`lumped_inertia`:
      a 10 kg canopy-and-lines hemispherical shell of radius D_P/2 at O and a 95.8 kg
      payload sphere of radius 0.3 m at L = 8.38 m, which puts the centre of mass at
      the printed z_CG.  All mass at the centre of mass (I = m z_CG^2 = 6090 kg m^2) is
      the lower bound; the chosen value is 1.12 times it.
    * ``k55`` = 0.052: Lamb's rotational coefficient of the Table 6 ringsail spheroid,
      halved as Kidane halves K_11.  A_55 is small next to I_yy either way (77 vs 6797
      kg m^2 at 1.225 kg/m^3).

    Section IV's minimum C_Nα at 1 kg/m^3 (printed 0.012 /deg) is a result of these
    choices; nothing here was fitted to it (see ``book/assumptions.md``).
    """
    it, iz = lumped_inertia(_BASE_M, _BASE_Z, BASELINE_CANOPY_MASS, _BASE_D / 2, BASELINE_PAYLOAD_RADIUS)
    return Parachute(
        mass=_BASE_M,  # Table 1
        diameter=_BASE_D,  # Table 1 (printed unit m^2 is a typo for m)
        density=1.225,  # Table 1
        gravity=9.81,  # Table 1
        k11=0.25,  # Table 1
        k33=0.4,  # Table 1
        k55=k55,  # gap: Lamb spheroid estimate (module docstring)
        k15=0.0,  # Eaton and the paper neglect A_15
        ai_scale=1.0,  # Eq. (23), k = 1
        cn_alpha=0.4,  # Table 1 [1/deg] (confirmed by Table 2)
        ct_trim=0.7,  # Table 1 (C_T0)
        ct_alpha=-0.1,  # Table 1, per degree (confirmed by Table 2)
        alpha_trim_deg=25.0,  # Table 1
        z_cg=_BASE_Z,  # Table 1
        ixx=it,  # gap: lumped_inertia, 10 kg canopy shell + 95.8 kg payload
        iyy=it,  # gap: as ixx (axisymmetric)
        izz=iz,  # gap: lumped_inertia
        first_moment=None,  # gap: K_1 = m z_CG, the rigid-body identity
    )


#: Mass [kg] and first moment K_1 [kg m] of Table 4, and the altitude of Table 7 [m].
_MARS_M, _MARS_K1, _MARS_H0 = 3354.0, 1.575e5, 8000.0


def _mars_ringsail(k55: float, table6) -> Parachute:
    """MSL-class ringsail on Mars: Tables 4 (mass), 5 (aerodynamics), 6 (K_11, K_33).

    ``k55`` is the Lamb estimate of :func:`_build`, ``table6`` the Table 6 ellipsoid
    estimate (:func:`~parachute.model.inertia.ellipsoid_estimate` of a = 12.3 m, c = 16.6 m).

    Table 4 is not consistent with itself: its K_1 = 1.575e5 kg m and m = 3354 kg put
    the centre of mass K_1/m = 46.96 m below the canopy, and its I_yy = 7.470e6 kg m^2
    agrees with that (m (K_1/m)^2 = 7.396e6 kg m^2, leaving 7.4e4 kg m^2 of own
    inertia), while its z_CG = -9.186 m puts the centre of mass 9.2 m *above* the canopy,
    which no parachute system hangs like and which is incompatible with K_1 = m z_CG.
    This preset keeps K_1 and I_yy and sets z_CG = K_1/m; ``--set z_cg=-9.186`` restores
    the printed value.  ``ixx`` is not printed: it equals I_yy by axisymmetry.  ``k55`` is
    the same Lamb estimate as the baseline's.  ``density`` and ``gravity`` are those of
    the exponential atmosphere and inverse-square gravity at the Table 7 altitude; the
    simulations take them from the altitude instead.
    """
    return Parachute(
        mass=_MARS_M,  # Table 4
        diameter=14.944,  # Table 4 (printed unit m^2 is a typo for m)
        density=MARS_ATMOSPHERE.density(_MARS_H0),  # at the Table 7 altitude, 8 km
        gravity=MARS_GRAVITY.acceleration(_MARS_H0),  # inverse-square Mars gravity at 8 km
        k11=round(table6.k11, 3),  # Table 6 (0.398)
        k33=round(table6.k33, 3),  # Table 6 (0.468)
        k55=k55,  # gap: Lamb spheroid estimate
        k15=0.0,  # neglected, as in the paper
        ai_scale=1.0,
        cn_alpha=0.00483,  # Table 5 [1/deg]
        ct_trim=0.636,  # Table 5
        ct_alpha=0.00582,  # Table 5 [1/deg]
        alpha_trim_deg=8.90,  # Table 5
        z_cg=_MARS_K1 / _MARS_M,  # erratum: K_1/m = 46.96 m, not the printed -9.186 m
        ixx=7.470e6,  # gap: = I_yy (axisymmetric)
        iyy=7.470e6,  # Table 4
        izz=5040.5,  # Table 4
        first_moment=_MARS_K1,  # Table 4
    )


def _build() -> dict:
    """The presets and the values the module exposes lazily (``_LAZY``)."""
    from .twobody import TwoBodyModel, TwoBodyParachute

    # Table 6 ringsail ellipsoid, used for the K_55 estimates of both presets
    _TABLE6 = ellipsoid_estimate(12.3, 16.6)
    # K_55 from Lamb's rotational coefficient of the Table 6 spheroid, halved like Kidane's
    # K_11 for a canopy open at its base: an estimate, not a paper value
    K55_ESTIMATE = 0.5 * lamb_coefficients(12.3, 16.6).k55
    BASELINE = _baseline(K55_ESTIMATE)
    MARS_RINGSAIL = _mars_ringsail(K55_ESTIMATE, _TABLE6)
    # Table 4's system split (parachute.systems.twobody): a 31.0 kg canopy shell of radius D_P/2 at O and
    # a 3323 kg payload sphere of radius 1.71 m whose centre is 47.40 m below O, which reproduce
    # m, K_1, I_yy and I_zz exactly; the confluence is 35 m below O (issue 16), so the payload
    # hangs 12.40 m below it.  The joint is free (joint_stiffness = joint_damping = 0).
    MARS_RINGSAIL_9DOF = TwoBodyParachute.from_rigid(MARS_RINGSAIL, confluence=35.0)
    # Table 1's system split: the 10 kg canopy shell and the 95.8 kg payload sphere of radius
    # 0.3 m of lumped_inertia (the split gives them back), the payload's centre 8.38 m below O;
    # the confluence at one projected diameter, 6.5 m below O (a stated choice: the paper gives
    # no rigging), 1.88 m above the payload's centre.
    BASELINE_9DOF = TwoBodyParachute.from_rigid(BASELINE, confluence=6.5)

    PRESETS: dict[str, Preset] = {
        "baseline": Preset(
            name="baseline",
            params=BASELINE,
            tables="Tables 1-2",
            description="Eaton's subsonic circular parachute; gaps filled (see docstring)",
            initial={"equilibrium": True, "h": 1000.0},
        ),
        "mars-ringsail": Preset(
            name="mars-ringsail",
            params=MARS_RINGSAIL,
            tables="Tables 4-7",
            description="MSL-class ringsail on Mars, exponential density, 1/r^2 gravity",
            initial={"u": 35.0, "v": 20.0, "w": 405.0, "phi_deg": 0.5, "theta_deg": 50.0, "h": 8000.0},
            environment=lambda p: Environment.mars(),
            canopy_shape=(_TABLE6.a, _TABLE6.c),
        ),
        "eaton-comparison": Preset(
            name="eaton-comparison",
            params=BASELINE,
            tables="Tables 1 and 3",
            description="Baseline flown from Table 3 (u=-3, w=5 m/s, theta=30 deg), Figs. 18-20",
            initial={"u": -3.0, "w": 5.0, "theta_deg": 30.0, "h": 1000.0},
            aero=eaton_standin_aero,
        ),
    }
    # the two-body presets: their rigid preset's start, environment and canopy, the system split
    for rigid, params, tables, description in (
        ("mars-ringsail", MARS_RINGSAIL_9DOF, "Tables 4-7, split into canopy and payload",
         "Mars ringsail with the payload on a free joint 35 m below the canopy (9-DoF)"),
        ("baseline", BASELINE_9DOF, "Tables 1-2, split into a 10 kg canopy and the payload",
         "Baseline with the payload on a free joint 6.5 m below O (9-DoF), free-joint glide"),
    ):  # fmt: skip
        PRESETS[f"{rigid}-9dof"] = dataclasses.replace(
            PRESETS[rigid], name=f"{rigid}-9dof", params=params, tables=tables, description=description,
            initial=dict(PRESETS[rigid].initial), model=TwoBodyModel,
        )  # fmt: skip
    # the elastic riser (parachute.systems.riser): Table 4's split as for the two-body preset, the
    # riser from the confluence 35 m below O to the payload's centre (12.4 m); k = 1e6 N/m is
    # EA = 1.24e7 N over that length (a Kevlar-class bridle strained 2.4 % at 300 kN, the peak
    # load class of a 21.5 m disk-gap-band, issue 36), 5 % of critical axial damping, and a
    # confluence damper of 300 N m s/rad, which damps the canopy's swing about the confluence
    # (about 38 rad/s at 8 km) by 5 % of critical, as the two-body benchmark's joint damper.
    from .riser import RiserModel, RiserParachute

    PRESETS["mars-ringsail-riser"] = dataclasses.replace(
        PRESETS["mars-ringsail"], name="mars-ringsail-riser",
        params=RiserParachute.from_rigid(MARS_RINGSAIL, confluence=35.0, riser_stiffness=1e6,
                                         riser_damping_ratio=0.05, confluence_damping=300.0),
        tables="Tables 4-7, split into canopy and a point-mass payload on an elastic riser",
        description="Mars ringsail with the payload on a 12.4 m elastic riser (k = 1e6 N/m) below the confluence",
        initial=dict(PRESETS["mars-ringsail"].initial), model=RiserModel,
    )  # fmt: skip
    return {"K55_ESTIMATE": K55_ESTIMATE, "BASELINE": BASELINE, "MARS_RINGSAIL": MARS_RINGSAIL, "PRESETS": PRESETS}


def get_preset(name: str) -> Preset:
    """The preset called ``name``.

    Parameters
    ----------
    name : str
        A key of ``PRESETS`` (``parachute presets`` lists them).

    Returns
    -------
    Preset

    Raises
    ------
    ValueError
        For an unknown name (the message lists the known ones).

    Examples
    --------
    >>> p = get_preset("baseline")
    >>> p.tables, p.params.mass
    ('Tables 1-2', 105.8)
    """
    try:
        return _built()["PRESETS"][name]
    except KeyError:
        raise ValueError(
            f"unknown preset {name!r}; known presets: {', '.join(_built()['PRESETS'])}"
        ) from None




def as_preset(preset: "Preset | str") -> Preset:
    """``preset`` itself, or the preset of that name (:func:`get_preset`).

    Parameters
    ----------
    preset : Preset or str
        A preset or its name.

    Returns
    -------
    Preset

    Raises
    ------
    ValueError
        For an unknown name.
    """
    return get_preset(preset) if isinstance(preset, str) else preset
