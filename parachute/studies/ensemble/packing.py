"""The compiled path's inputs of every drawn run, and the stability of each start.

Part of :mod:`parachute.studies.ensemble` (its docstring describes the ensemble).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...systems.contract import BatchRowError, Capability
from ...model.aero import DEG
from ...model.dynamics import IDX
from ...analysis.equilibrium import NoEquilibriumError
from ...model.params import Parachute
from ...analysis.sweep import ParameterBatch, analyze_many
from ...systems.presets import Preset, as_preset
from ...integrate.simulate import preset_model

from .distributions import DrawError, PARAM_NAMES, STATE_NAMES
from .sampling import Draws, setup_run

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["pack_runs"]


def start_stability(params: Parachute, scale: float) -> tuple[bool, str]:
    """(A_long stable, lateral verdict) at the glide of the run's parameters.

    For a two-body parameter set: of the same system as one rigid body.
    """
    from ...analysis.equilibrium import eaton_equilibrium
    from ...analysis.stability import lateral_verdict, max_real_long

    params = params.rigid()
    p = params.replace(density=params.density * scale)
    try:
        eq = eaton_equilibrium(p)
    except NoEquilibriumError:
        return False, "no-glide"
    return bool(max_real_long(p) < 0), lateral_verdict(eq)


#: Why a draw that starts on its glide cannot start (the batch solver gives no reason).
_NO_START = "the start is a glide that does not exist for this draw: Eqs. (14)-(17) have no root"


def _stability(draws: Draws, base: Parachute, out: dict) -> None:
    """``long_stable`` and ``lat_verdict`` of every draw's start, batched, into ``out``: of the
    same system as one rigid body (:meth:`~parachute.model.params.Parachute.rigid`)."""
    n = len(draws)
    drawn = draws.floats(PARAM_NAMES)
    # n rows even when only start values are drawn (a batch of scalars would be one row)
    batch = ParameterBatch.from_base(base.rigid(), **(drawn or {"mass": np.full(n, base.mass)}))
    scale = np.asarray(draws["density_scale"], float) if "density_scale" in draws else np.ones(n)
    st = analyze_many(batch.replace(density=batch.density * scale))
    out["long_stable"] = st.long_stable
    out["lat_verdict"] = st.lat_verdict


def _pack_each(draws: Draws, preset: Preset, base: Parachute, stability: bool) -> dict:
    """:func:`pack_draws` one draw at a time through the model contract (``initial_state``,
    ``pack``): any model; a start may need its own glide, a root search."""
    from ...integrate import fast

    n = len(draws)
    y0s = np.zeros((n, len(preset.model.state_names)))
    rows, aps, eps = [], [], []
    no_start = np.zeros(n, dtype=bool)
    why = np.full(n, "", dtype=object)
    fallback = None
    for i, (run_id, row) in enumerate(draws.rows()):
        try:
            model, scale, x0 = setup_run(preset, base, row)
        except NoEquilibriumError as exc:  # the glide this start needs does not exist
            no_start[i], why[i] = True, str(exc) if str(exc) else _NO_START
            if fallback is None:
                fallback = preset_model(preset, base).pack()
            p, ap, ep = fallback
        except ValueError as exc:  # a combination the model refuses (the two-body split)
            raise DrawError(run_id, exc) from None
        else:
            y0s[i] = x0
            p, ap, ep = model.pack()  # the model's environment is already scaled
        rows.append(p)
        aps.append(ap)
        eps.append(ep)
    out = {"y0s": y0s, "ps": np.array(rows), "aps": fast.pack_many(aps), "eps": np.array(eps),
           "no_start": no_start, "no_start_why": why}  # fmt: skip
    if stability:
        _stability(draws, base, out)
    return out


def pack_draws(draws: Draws, preset: Preset, base: Parachute, stability: bool) -> dict:
    """The compiled path's inputs of every draw (``model.pack()`` rows).

    Returns a dict of arrays: ``y0s, ps, aps, eps`` (the rows of the model's
    :meth:`~parachute.model.dynamics.Model.pack`), ``no_start`` (draws whose start is a glide
    that does not exist), ``no_start_why`` and, with ``stability``, ``long_stable`` and
    ``lat_verdict``.  A model class that packs a whole
    :class:`~parachute.analysis.sweep.ParameterBatch` at once (``pack_batch`` and ``glides``,
    :class:`~parachute.systems.rigid.RigidModel`) is set up vectorized, any other one draw at a time.
    """
    if not preset.model.capabilities & Capability.BATCH:
        return _pack_each(draws, preset, base, stability)
    return _pack_batched(draws, preset, base, stability)


def _pack_batched(draws: Draws, preset: Preset, base: Parachute, stability: bool) -> dict:
    """:func:`pack_draws` vectorized: ``preset.model.pack_batch`` rows, ``preset.model.glides`` starts."""
    from ...integrate import fast
    from ...core import kernel
    from ...model.aero import PolynomialAero

    n = len(draws)
    drawn = draws.floats(PARAM_NAMES)
    # n rows even when only start values are drawn (a batch of scalars would be one row)
    batch = ParameterBatch.from_base(base, **(drawn or {"mass": np.full(n, base.mass)}))  # validated
    scale = np.asarray(draws["density_scale"], float) if "density_scale" in draws else np.ones(n)
    try:
        ps = preset.model.pack_batch(batch)
    except BatchRowError as exc:
        raise DrawError(int(draws.ids[exc.row]), ValueError(str(exc))) from None
    if preset.aero is None:
        pa = PolynomialAero.from_params(batch)
        aps = np.column_stack(np.broadcast_arrays(
            kernel.AERO_POLYNOMIAL, pa.cn_alpha, pa.ct_trim, pa.ct_alpha, pa.alpha_trim))
    else:
        aps = fast.pack_many([preset.aero(batch.params(i)).packed() for i in range(n)])
    per_draw_env = bool({"density", "gravity"} & set(drawn))
    env0 = preset.environment(base)
    eps = np.array([
        (preset.environment(batch.params(i)) if per_draw_env else env0).scaled(float(scale[i])).packed()
        for i in range(n)
    ])  # fmt: skip
    y0s = np.zeros((n, kernel.N_STATE))
    init = dict(preset.initial)
    no_start = np.zeros(n, dtype=bool)
    if init.pop("equilibrium", False):
        eq = preset.model.glides(batch)
        no_start = ~eq.glide
        y0s[:, kernel.I_U], y0s[:, kernel.I_W], y0s[:, kernel.I_THETA] = eq.u, eq.w, eq.theta
    for name, val in init.items():  # as the model's initial_state: added to the start
        y0s[:, IDX[name.removesuffix("_deg")]] += val * (DEG if name.endswith("_deg") else 1.0)
    for name in STATE_NAMES:  # drawn initial values replace the preset's
        if name in draws:
            y0s[:, IDX[name.removesuffix("_deg")]] = np.asarray(draws[name], float) * (
                DEG if name.endswith("_deg") else 1.0)
    why = np.where(no_start, _NO_START, "").astype(object)
    out = {"y0s": y0s, "ps": ps, "aps": aps, "eps": eps, "no_start": no_start, "no_start_why": why}
    if stability:
        st = analyze_many(batch.replace(density=batch.density * scale))
        out["long_stable"] = st.long_stable
        out["lat_verdict"] = st.lat_verdict
    return out


def pack_runs(draws: pd.DataFrame, preset: Preset | str, params: Parachute | None = None,
              stability: bool = True):  # fmt: skip
    """The compiled path's inputs for every drawn run, set up together (vectorized).

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case (aerodynamics, environment, start).
    params : Parachute, optional
        Nominal parameters the draws modify (default the preset's).
    stability : bool
        Also analyse each run's start (``long_stable``, ``lat_verdict``) with
        :func:`parachute.analysis.sweep.analyze_many`.

    Returns
    -------
    (numpy.ndarray, numpy.ndarray, numpy.ndarray, numpy.ndarray, list)
        Initial states, parameter, aerodynamics and environment rows (see
        :func:`parachute.integrate.fast.pack`) and the start's (long_stable, lat_verdict) per run.

    Raises
    ------
    DrawError
        When a draw cannot be set up (a start on a glide that does not exist, or a
        mass matrix that is not positive definite).
    ValueError
        When the preset's aerodynamics or environment has no compiled form.
    """
    preset = as_preset(preset)
    base = preset.params if params is None else params
    pk = pack_draws(Draws.from_frame(draws), preset, base, stability)
    if pk["no_start"].any():
        i = int(np.flatnonzero(pk["no_start"])[0])
        raise DrawError(int(draws.index[i]), NoEquilibriumError(pk["no_start_why"][i]))
    stab = list(zip(pk["long_stable"], pk["lat_verdict"])) if stability else []
    return pk["y0s"], pk["ps"], pk["aps"], pk["eps"], stab

