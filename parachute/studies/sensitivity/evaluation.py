"""Each output at every sampled row: batched boundaries, compiled limit cycles and descents.

Part of :mod:`parachute.studies.sensitivity` (its docstring describes the outputs and the inputs).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import pandas as pd

from ...systems.presets import BASELINE_PAYLOAD_RADIUS, Preset, get_preset, lumped_inertia
from ...integrate.simulate import LIMIT_CYCLE_DURATION, limit_cycle_amplitude
from ...model.params import Parachute
from ..ensemble import VaryError

from .inputs import FIG11_DISTURBANCE_DEG, OUTPUT_PRESETS, LUMPED_PRESETS, MAX_DESCENT_S, PARAM_NAMES, STATE_NAMES, check_output, nominal

__all__ = ["evaluate"]


def check_names(output: str, preset: Preset, names) -> None:
    known = PARAM_NAMES + ("density_scale", "canopy_mass") + STATE_NAMES
    for name in names:
        if name not in known:
            raise VaryError("", f"unknown name {name!r}; known: {', '.join(known)}")
        if name in STATE_NAMES and output not in ("omega_median", "t_ground"):
            raise VaryError(name, "initial-state names are inputs of omega_median and t_ground only")
        if name == "canopy_mass" and preset.name not in LUMPED_PRESETS:
            raise VaryError(
                "canopy_mass", f"only presets whose inertia is lumped from a canopy mass "
                f"({', '.join(LUMPED_PRESETS)}) have one; {preset.name} prints its inertia"
            )


def input_columns(samples: pd.DataFrame, base: Parachute, preset: Preset) -> pd.DataFrame:
    """Drawn inputs as ensemble columns: ``canopy_mass`` becomes I_zz (and I_xx, I_yy)."""
    cols = samples.copy()
    if "canopy_mass" in cols:
        mass = cols["mass"] if "mass" in cols else pd.Series(base.mass, index=cols.index)
        z = cols["z_cg"] if "z_cg" in cols else pd.Series(base.z_cg, index=cols.index)
        d = cols["diameter"] if "diameter" in cols else pd.Series(base.diameter, index=cols.index)
        it, iz = np.empty(len(cols)), np.empty(len(cols))
        for i, (mc, m, zc, dd) in enumerate(zip(cols["canopy_mass"], mass, z, d)):
            try:
                it[i], iz[i] = lumped_inertia(float(m), float(zc), float(mc), float(dd) / 2, BASELINE_PAYLOAD_RADIUS)
            except ValueError as exc:
                raise VaryError("canopy_mass", str(exc)) from None
        cols["izz"] = iz
        for name in ("ixx", "iyy"):
            if name not in samples:
                cols[name] = it
        cols = cols.drop(columns="canopy_mass")
    if "iyy" in samples and "ixx" not in samples:  # axisymmetric: the transverse inertia moves as one
        cols["ixx"] = cols["iyy"]
    return cols


def _params_batch(cols: pd.DataFrame, base: Parachute):
    from ...analysis.sweep import FIELDS, ParameterBatch

    fields = {c: cols[c].to_numpy(float) for c in cols if c in FIELDS}
    batch = ParameterBatch.from_base(base, **fields)
    if "density_scale" in cols and "density" not in cols:
        batch = batch.replace(density=batch.density * cols["density_scale"].to_numpy(float))
    return batch


def _limit_cycle_chunk(y0s, ps, aps, eps) -> tuple[np.ndarray, np.ndarray]:
    """Fly a chunk of Fig. 11 runs (compiled path): half the peak-to-peak θ after 80 s [deg], status."""
    from ...integrate import fast

    out, status = np.empty(len(y0s)), np.zeros(len(y0s), dtype=int)
    for i in range(len(y0s)):
        t, x, _, _, st = fast.solve_one(y0s[i], ps[i], aps[i], eps[i], LIMIT_CYCLE_DURATION, 0.05, 1e-9, 1e-9,
                                        ground=False)  # fmt: skip
        status[i] = st
        out[i] = limit_cycle_amplitude(t, np.degrees(x[:, 7])) if st == 0 else np.nan
    return out, status


def _limit_cycles(cols: pd.DataFrame, base: Parachute, preset: Preset, progress, scheduler=None,
                  chunk: int = 64) -> np.ndarray:  # fmt: skip
    from ..ensemble import pack_runs
    from ...analysis.sweep import equilibria

    batch = _params_batch(cols, base)
    eq = equilibria(batch)
    if not eq.glide.all():
        i = int(np.nonzero(~eq.glide)[0][0])
        raise ValueError(
            f"limit_cycle_deg: input set {i} ({dict(cols.iloc[i])}) has no gliding equilibrium to "
            "start from; narrow the ranges"
        )
    runs = pd.DataFrame({c: getattr(batch, c) for c in PARAM_NAMES}, index=cols.index)
    runs["theta_deg"] = np.degrees(eq.theta) + FIG11_DISTURBANCE_DEG
    runs["u"], runs["w"], runs["h"] = eq.u, eq.w, 10_000.0
    y0s, ps, aps, eps, _ = pack_runs(runs, preset, base, stability=False)
    starts = range(0, len(runs), chunk)
    parts = [(y0s[i:i + chunk], ps[i:i + chunk], aps[i:i + chunk], eps[i:i + chunk]) for i in starts]
    if scheduler is not None:  # one task per chunk on the Dask cluster
        from dask.distributed import Client

        client = scheduler if isinstance(scheduler, Client) else Client(scheduler, timeout="10s")
        results = client.gather(client.map(_limit_cycle_chunk, *zip(*parts), pure=False))
        if progress is not None:
            progress(len(runs), len(runs))
    else:
        results = []
        for j, part in enumerate(parts):
            results.append(_limit_cycle_chunk(*part))
            if progress is not None:
                progress(min(len(runs), (j + 1) * chunk), len(runs))
    out = np.concatenate([r[0] for r in results])
    status = np.concatenate([r[1] for r in results])
    if (status != 0).any():
        i = int(np.nonzero(status)[0][0])
        raise ValueError(f"limit_cycle_deg: the run of input set {i} failed (status {status[i]})")
    return out


def evaluate(
    output: str,
    samples: pd.DataFrame,
    preset: Preset | str | None = None,
    params: Parachute | None = None,
    progress: Callable[[int, int], None] | None = None,
    scheduler=None,
) -> np.ndarray:
    """The output at every row of ``samples``.

    Parameters
    ----------
    output : str
        One of :data:`OUTPUTS`.
    samples : pandas.DataFrame
        One column per input name (see the module docstring).
    preset : Preset or str, optional
        The case (default :data:`OUTPUT_PRESETS`).
    params : Parachute, optional
        The preset's parameters (default the preset's own); the output's
        :func:`nominal` is taken from them.
    progress : callable, optional
        ``progress(done, total)`` in evaluations.
    scheduler : str or dask.distributed.Client, optional
        Send the flown runs (``limit_cycle_deg`` and the Mars outputs) to this
        Dask scheduler; the boundary search stays here (it is batched).

    Returns
    -------
    numpy.ndarray
        One value per row, in the output's units.

    Raises
    ------
    ValueError
        For an unknown output or input name, inputs that give invalid parameters,
        or a set for which the output does not exist (no boundary, no glide).
    """
    check_output(output)
    preset = get_preset(OUTPUT_PRESETS[output] if preset is None else preset) if not isinstance(preset, Preset) else preset
    check_names(output, preset, samples.columns)
    base = nominal(output, preset.params if params is None else params, preset)
    cols = input_columns(samples, base, preset)
    if output == "cn_alpha_min":
        from ...analysis.sweep import min_cn_alpha_many

        y = min_cn_alpha_many(_params_batch(cols, base), progress=progress)
        if np.isnan(y).any():
            i = int(np.nonzero(np.isnan(y))[0][0])
            raise ValueError(f"cn_alpha_min: no stability boundary for input set {i} ({dict(samples.iloc[i])})")
        return y
    if output == "limit_cycle_deg":
        return _limit_cycles(cols, base, preset, progress, scheduler)
    return fly_descents(cols, base, preset, progress, scheduler, (output,))[output]


def fly_descents(cols, base, preset, progress, scheduler, outputs) -> dict[str, np.ndarray]:
    """The Mars outputs from one set of descents (compiled ensemble path)."""
    from ..ensemble import run

    df = run(cols, preset, params=base, duration=MAX_DESCENT_S, progress=progress, scheduler=scheduler)
    if "t_ground" in outputs and not df["ground"].all():
        i = int(np.nonzero(~df["ground"].to_numpy(bool))[0][0])
        raise ValueError(f"t_ground: input set {i} did not reach the ground within {MAX_DESCENT_S:g} s")
    return {"omega_median": df["omega_deg_s_median"].to_numpy(float),
            "t_ground": df["t_ground" if "t_ground" in df else "t_end"].to_numpy(float)}  # fmt: skip

