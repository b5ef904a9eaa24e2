"""The starts of the runs: a preset's model and initial state, the paper's Section IV cases.

:func:`parachute.integrate.simulate.run_preset` flies a preset from its printed start;
:func:`parachute.integrate.simulate.section4_start`, :data:`parachute.integrate.simulate.PITCHING_CASES`
and :func:`parachute.integrate.simulate.limit_cycle_amplitude` define Section IV's pitching runs
once (Figs. 8-11), for :mod:`parachute.repro.runs`, the gap engine and the sensitivity study.
"""

from __future__ import annotations

import math

import numpy as np

from ...model.aero import DEG, AeroModel
from ...model.dynamics import Model
from ...model.params import Parachute
from ...systems.presets import Preset, as_preset
from ...systems.rigid import RigidModel
from .core import MAX_DURATION, Trajectory, check_keywords, simulate

__all__ = [
    "initial_state", "run_preset", "preset_model", "pitching_amplitude", "PITCHING_CASES", "section4_start",
    "limit_cycle_amplitude", "LIMIT_CYCLE_DURATION", "LIMIT_CYCLE_SETTLE", "equilibrium_start", "SECTION4_DENSITY",
    "drifting_start",
]  # fmt: skip


def initial_state(
    preset: Preset, params: Parachute | None = None, disturb: dict[str, float] | None = None
) -> np.ndarray:
    """The preset's starting state plus disturbances (its model's ``initial_state``).

    ``baseline`` starts on its Eaton equilibrium (recomputed for ``params``),
    ``mars-ringsail`` from Table 7, ``eaton-comparison`` from Table 3; the two-body
    presets on the free-joint glide or with the joint straight.

    Parameters
    ----------
    preset : Preset
        The case.
    params : Parachute, optional
        Parameters the equilibrium is computed for (default ``preset.params``).
    disturb : dict, optional
        Additions by name (see :data:`~parachute.model.dynamics.DISTURBANCES`: ``phi_deg`` etc. in degrees,
        rates in rad/s).

    Returns
    -------
    numpy.ndarray
        ``len(preset.model.state_names)`` values.

    Raises
    ------
    ValueError
        For an unknown disturbance name.
    NoEquilibriumError
        If the preset starts on an equilibrium that does not exist.
    """
    return preset_model(preset, params).initial_state(preset.initial, disturb)


def preset_model(preset: Preset | str, params: Parachute | None = None, aero: AeroModel | None = None,
                 density_scale: float = 1.0, wind=None):  # fmt: skip
    """The model a preset flies: its class, with its aerodynamics and environment.

    Parameters
    ----------
    preset : Preset or str
        The case.
    params : Parachute, optional
        Parameters (default the preset's).
    aero : AeroModel, optional
        Aerodynamics (default the preset's ``aero``, else Eqs. 9-10).
    density_scale : float
        Multiplies the environment's density everywhere.
    wind : Wind, optional
        A steady horizontal wind (:class:`~parachute.model.environment.Wind`) added to the
        preset's environment; default still air.

    Returns
    -------
    object
        ``preset.model(params, aero, environment)``.
    """
    preset = as_preset(preset)
    params = preset.params if params is None else params
    if aero is None and preset.aero is not None:
        aero = preset.aero(params)
    env = preset.environment(params)
    if wind is not None:
        env = env.with_wind(wind)
    return preset.model(params, aero, env if density_scale == 1.0 else env.scaled(density_scale))


def run_preset(
    name: str,
    params: Parachute | None = None,
    disturb: dict[str, float] | None = None,
    duration: float | None = None,
    dt: float = 0.05,
    aero: AeroModel | None = None,
    label: str | None = None,
    wind=None,
    **kwargs,
) -> Trajectory:
    """Simulate a preset from its own starting state (the CLI's ``simulate``).

    Parameters
    ----------
    name : str
        Preset name (see :func:`parachute.systems.presets.get_preset`).
    params : Parachute, optional
        Parameters (default the preset's).
    disturb : dict, optional
        Added to the start (see :data:`~parachute.model.dynamics.DISTURBANCES`).
    duration : float, optional
        Longest run [s]; the default flies until the ground, at most
        :data:`MAX_DURATION` (every preset lands well within it).
    dt : float
        Output interval [s].
    aero : AeroModel, optional
        Aerodynamics (default the preset's ``aero``, else Eqs. 9-10).
    label : str, optional
        Name of the run (default the preset's).
    wind : Wind, optional
        A steady horizontal wind (:class:`~parachute.model.environment.Wind`; the 6-DoF
        presets only).  The start is then the preset's start relative to the air: it drifts
        with the wind at its altitude, ν = ν_start + Rᵀ W(h0).
    **kwargs
        Passed to :func:`simulate`.

    Returns
    -------
    Trajectory
    """
    check_keywords("run_preset", kwargs, simulate, taken=("model", "x0", "duration", "dt", "label"))
    preset = as_preset(name)
    model = preset_model(preset, params, aero, wind=wind)
    x0 = model.initial_state(preset.initial, disturb)
    if model.environment.windy:
        x0 = drifting_start(x0, model.environment.wind)
    if duration is None:
        duration = MAX_DURATION
    return simulate(model, x0, duration, dt, label=label or preset.name, **kwargs)


def drifting_start(x0, wind):
    """The start whose velocity relative to ``wind`` is ``x0``'s: ν = ν_0 + Rᵀ W(h0).

    Parameters
    ----------
    x0 : array_like, shape (>= 12,)
        A start in still air (its first 12 entries the 6-DoF state).
    wind : Wind
        The wind (:class:`~parachute.model.environment.Wind`).

    Returns
    -------
    numpy.ndarray
        ``x0`` with its velocity moved by the wind at its altitude, in body axes.
    """
    from ...core import kernel
    from ...model.dynamics import euler_to_dcm

    x = np.array(x0, dtype=float)
    wn, we, _, _ = wind.at(float(x[kernel.I_H]))
    x[:3] += euler_to_dcm(x[kernel.I_PHI], x[kernel.I_THETA], x[kernel.I_PSI]).T @ np.array([wn, we, 0.0])
    return x


#: Section IV: the baseline at a constant density of 1 kg/m^3.
SECTION4_DENSITY = 1.0
#: Figs. 8-11 of Section IV, by the paper's figure key: (θ' [deg], C_Nα [1/deg]) of each
#: pitching run, from the glide at ρ = 1 kg/m^3 (:func:`section4_start`).
PITCHING_CASES = {"fig08": (1.0, 0.015), "fig09": (1.0, 0.010), "fig10": (10.0, 0.015), "fig11": (10.0, 0.010)}
#: Fig. 11's limit cycle: the run's length and the time after which its amplitude is measured [s].
LIMIT_CYCLE_DURATION, LIMIT_CYCLE_SETTLE = 120.0, 80.0


def section4_start(cn_alpha: float, params: Parachute | None = None, **disturb_deg: float):
    """Section IV parameters (ρ = 1 kg/m^3) and their Eaton glide plus angle disturbances.

    Parameters
    ----------
    cn_alpha : float
        C_Nα [1/deg].
    params : Parachute, optional
        Parameters to start from (default the Table 1 baseline).
    **disturb_deg : float
        Angle disturbances by state name (``theta=1.0``) [deg].

    Returns
    -------
    (Parachute, numpy.ndarray)
        The parameters at ρ = 1 kg/m^3 and the disturbed start at h = 10 km.
    """
    base = as_preset("baseline").params if params is None else params
    p = base.replace(density=SECTION4_DENSITY, cn_alpha=cn_alpha)
    x0 = equilibrium_start(p, disturb={f"{k}_deg": v for k, v in disturb_deg.items()})
    return p, x0


def limit_cycle_amplitude(t, theta_deg, settle: float = LIMIT_CYCLE_SETTLE) -> float:
    """Fig. 11's measure of a limit cycle: half the peak-to-peak θ after ``settle`` [deg].

    Parameters
    ----------
    t : array_like
        Sample times [s].
    theta_deg : array_like
        θ at those times [deg].
    settle : float
        The cycle is measured over t > settle [s].

    Returns
    -------
    float
        [deg]; NaN where no sample is past ``settle``.
    """
    th = np.asarray(theta_deg, float)[np.asarray(t, float) > settle]
    return float(0.5 * (th.max() - th.min())) if th.size else math.nan


def equilibrium_start(
    params: Parachute, h: float = 10_000.0, disturb: dict[str, float] | None = None
) -> np.ndarray:
    """The Eaton glide of ``params`` at altitude ``h``, plus disturbances.

    Parameters
    ----------
    params : Parachute
        Parameters whose equilibrium (Eqs. 14-17) is the start.
    h : float
        Altitude [m].
    disturb : dict, optional
        Additions by name (see :data:`~parachute.model.dynamics.DISTURBANCES`; ``*_deg`` in degrees).

    Returns
    -------
    numpy.ndarray, shape (12,)

    Raises
    ------
    ValueError
        For an unknown disturbance name.
    NoEquilibriumError
        If ``params`` has no gliding equilibrium.
    """
    return RigidModel(params).initial_state({"equilibrium": True, "h": h}, disturb)


def pitching_amplitude(
    params: Parachute | None = None,
    cn_alpha: float = PITCHING_CASES["fig11"][1],
    disturbance_deg: float = PITCHING_CASES["fig11"][0],
    duration: float = LIMIT_CYCLE_DURATION,
    settle: float = LIMIT_CYCLE_SETTLE,
) -> float:
    """Half the peak-to-peak θ of the Fig. 11 limit cycle [deg].

    Parameters
    ----------
    params : Parachute, optional
        Defaults to the baseline; run at the Section IV density of 1 kg/m^3.
    cn_alpha : float
        C_Nα [1/deg] (0.010 in Fig. 11).
    disturbance_deg : float
        θ' [deg] (10 in Fig. 11).
    duration, settle : float
        Run length and the time after which the cycle is measured [s].
    """
    p, x0 = section4_start(cn_alpha, params, theta=disturbance_deg)
    tr = simulate(Model(p), x0, duration, 0.05, ground=False)
    return limit_cycle_amplitude(tr.t, tr["theta"] / DEG, settle)
