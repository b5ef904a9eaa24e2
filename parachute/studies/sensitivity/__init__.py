"""Global sensitivity: which of the paper's unprinted (and uncertain) inputs move its results.

Sobol' first-order (S1) and total (ST) indices with bootstrap confidence intervals,
computed with SALib: Saltelli's sampling scheme on a scrambled Sobol' sequence
(``SALib.sample.sobol.sample``) and its estimators (``SALib.analyze.sobol.analyze``).
Nothing here estimates an index by hand.

Outputs (:data:`OUTPUTS`):

``cn_alpha_min``
    Minimum C_Nα for longitudinal stability [1/deg] (Section IV.B prints 0.012 at
    ρ = 1 kg/m^3 for the baseline; other presets at their own density), batched by
    :mod:`parachute.analysis.sweep`.
``limit_cycle_deg``
    Half the peak-to-peak θ of the Fig. 11 limit cycle [deg] (printed ±35.7°):
    C_Nα = 0.010 /deg, ρ = 1 kg/m^3, θ' = 10° from the glide, 120 s, measured after
    80 s, as :func:`parachute.integrate.simulate.pitching_amplitude`; flown on the compiled
    path (:func:`parachute.studies.ensemble.pack_runs`, :func:`parachute.integrate.fast.solve_one`).
``omega_median``, ``t_ground``
    Median total rotation rate Ω [deg/s] (Eq. 31, Fig. 17) and time to the ground
    [s] of the Mars ringsail from Table 7, flown by :func:`parachute.studies.ensemble.run`
    (the compiled ensemble path; summary columns ``omega_deg_s_median`` and
    ``t_ground``).

Inputs are named as in ``parachute montecarlo --vary``: fields of
:class:`~parachute.model.params.Parachute`, ``density_scale`` (multiplies the density:
the Section IV 1 kg/m^3 for the first two outputs, the Mars atmosphere for the
last two), initial-state names (Mars outputs only), and ``canopy_mass`` [kg]: the
canopy-and-lines mass of :func:`parachute.systems.presets.lumped_inertia` (baseline only).
``canopy_mass`` sets I_zz, and also I_xx and I_yy when those are not varied
themselves; varied beside them, it acts through I_zz alone.  ``iyy`` varied
without ``ixx`` sets both (the model is axisymmetric, I_xx = I_yy); ``ixx`` named
on its own moves the roll inertia alone, a direction off that symmetry.  The default ranges are
:func:`default_inputs`; the book's chapter states and justifies them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import pandas as pd

from ..ensemble import Distribution, VaryError
from ...model.params import Parachute
from ...systems.presets import BASELINE_PAYLOAD_RADIUS, Preset, as_preset, get_preset, lumped_inertia
from ...integrate.simulate import LIMIT_CYCLE_DURATION, PITCHING_CASES, SECTION4_DENSITY, limit_cycle_amplitude

__all__ = [
    "OUTPUTS",
    "OUTPUT_PRESETS",
    "SobolResult",
    "default_inputs",
    "nominal",
    "problem",
    "sample",
    "evaluate",
    "sobol",
    "K_RANGE",
    "STUDY",
    "study_spec", "study_compute",
    "study",
    "study_frame",
    "resolved",
    "NEGLIGIBLE",
    "verdict",
]

#: Output name: what it is (units).
OUTPUTS = {
    "cn_alpha_min": "minimum C_N_alpha for longitudinal stability at rho = 1 kg/m^3 [1/deg]",
    "limit_cycle_deg": "Fig. 11 pitching limit-cycle amplitude [deg]",
    "omega_median": "median total rotation rate of the Mars descent [deg/s]",
    "t_ground": "time to the ground of the Mars descent [s]",
}

#: The preset each output is defined on by default.
OUTPUT_PRESETS = {
    "cn_alpha_min": "baseline",
    "limit_cycle_deg": "baseline",
    "omega_median": "mars-ringsail",
    "t_ground": "mars-ringsail",
}

#: Fig. 11's C_Nα [1/deg] and θ' [deg] (:data:`parachute.integrate.simulate.PITCHING_CASES`).
FIG11_DISTURBANCE_DEG, FIG11_CN_ALPHA = PITCHING_CASES["fig11"]

_STATE_NAMES = ("u", "v", "w", "p", "q", "r", "phi_deg", "theta_deg", "psi_deg", "h")
_PARAM_NAMES = tuple(f for f in Parachute.__dataclass_fields__ if f != "first_moment")
_LUMPED_PRESETS = ("baseline", "eaton-comparison")
#: The range of the apparent-inertia coefficients K_ij "in relevant studies" (Section I.A).
K_RANGE = (0.2, 1.0)
#: Longest descent flown for the Mars outputs [s] (the nominal one lands in about 2 minutes).
_MAX_DESCENT_S = 1500.0


def _check_output(output: str) -> None:
    if output not in OUTPUTS:
        raise ValueError(f"unknown output {output!r}; known outputs: {', '.join(OUTPUTS)}")


def nominal(output: str, params: Parachute, preset: Preset | str = "baseline") -> Parachute:
    """The parameters an output is evaluated around.

    Parameters
    ----------
    output : str
        One of :data:`OUTPUTS`.
    params : Parachute
        The preset's parameters (after any ``--set``).
    preset : Preset or str
        The case: Section IV's conditions apply to the baseline family only.

    Returns
    -------
    Parachute
        Baseline family: ``cn_alpha_min`` at ρ = 1 kg/m^3 (Section IV) and
        ``limit_cycle_deg`` also at C_Nα = 0.010 /deg (Fig. 11).  Other presets, and
        the Mars outputs (whose simulation takes ρ from the atmosphere): ``params``
        unchanged.
    """
    _check_output(output)
    name = preset if isinstance(preset, str) else preset.name
    if name not in _LUMPED_PRESETS:
        return params
    if output == "cn_alpha_min":
        return params.replace(density=SECTION4_DENSITY)
    if output == "limit_cycle_deg":
        return params.replace(density=SECTION4_DENSITY, cn_alpha=FIG11_CN_ALPHA)
    return params


def default_inputs(output: str, preset: Preset | str, params: Parachute | None = None) -> dict[str, Distribution]:
    """The stated default input ranges of an output.

    Parameters
    ----------
    output : str
        One of :data:`OUTPUTS`.
    preset : Preset or str
        The case.
    params : Parachute, optional
        Its parameters (default the preset's).

    Returns
    -------
    dict
        ``{name: Distribution}``, all uniform.

    Notes
    -----
    Unprinted inputs.  Baseline: ``iyy`` from m z_CG² (all mass at the centre of
    mass, a hard lower bound) to 1.4 m z_CG² (the lumped model gives 1.06-1.26
    m z_CG² for a 5-20 kg canopy), with I_xx following it (the model is
    axisymmetric, I_xx = I_yy; see :func:`evaluate`); ``canopy_mass`` 5-20 kg
    (preset 10 kg; acts through I_zz; not an input of the planar limit cycle).  Mars
    prints I_yy (Table 4) and so, by axisymmetry, I_xx: no inertia is varied.  Both:
    ``k55`` over 0.2-1, the range the paper states for the K_ij (Section I.A, its
    Refs. 2, 3, 5; the presets' Lamb estimate, 0.052, lies below it); ``k15`` ±0.05
    (Eaton and the paper take 0; 0.05 makes A_15 about 6 % of K_1 for the
    baseline).  Printed but uncertain: baseline ``k11`` 0.2-0.3 and ``k33`` 0.35-0.6
    (Table 1's 0.25 and 0.4, measured, and Eaton's later 0.3 and 0.6, fitted to
    flight data: a narrower range than 0.2-1, from the paper's own cited values);
    Mars ``k11``, ``k33`` ±15 % about Table 6 (an ellipsoid estimate; the ranges
    straddle K_33 = K_11, so their indices mostly measure on which side of that
    switch a sample falls); ``cn_alpha`` ±10 % about the nominal (Fig. 11's 0.010
    /deg, Table 1's or Table 5's fit); ``density_scale`` 0.8-1.2 (as ``parachute
    montecarlo``).
    """
    _check_output(output)
    preset = as_preset(preset)
    p = nominal(output, preset.params if params is None else params, preset)
    u = lambda a, b: Distribution("uniform", float(a), float(b))  # noqa: E731
    cna = p.cn_alpha
    out: dict[str, Distribution] = {}
    if preset.name in _LUMPED_PRESETS:
        lo = p.mass * p.z_cg**2
        out.update(iyy=u(lo, 1.4 * lo), k55=u(*K_RANGE), canopy_mass=u(5.0, 20.0),
                   k15=u(-0.05, 0.05), k11=u(0.2, 0.3), k33=u(0.35, 0.6))  # fmt: skip
        if output == "limit_cycle_deg":  # planar: I_zz, the canopy mass's only path here, is not in it
            del out["canopy_mass"]
    else:
        out.update(k55=u(*K_RANGE), k15=u(-0.05, 0.05),
                   k11=u(0.85 * p.k11, 1.15 * p.k11), k33=u(0.85 * p.k33, 1.15 * p.k33))  # fmt: skip
    out.update(cn_alpha=u(min(0.9 * cna, 1.1 * cna), max(0.9 * cna, 1.1 * cna)), density_scale=u(0.8, 1.2))
    return out


def problem(inputs: dict[str, Distribution]) -> dict:
    """The SALib problem of a set of input distributions.

    Parameters
    ----------
    inputs : dict
        ``{name: Distribution}`` (``uniform(A,B)`` or ``normal(MU,SIGMA)``).

    Returns
    -------
    dict
        ``{"num_vars", "names", "bounds", "dists"}`` (``unif`` with [A, B], ``norm``
        with [MU, SIGMA], SALib's conventions).

    Raises
    ------
    ValueError
        For no inputs, or a distribution of zero width.
    """
    if not inputs:
        raise ValueError("a sensitivity analysis needs at least one varied input")
    names, bounds, dists = [], [], []
    for name, d in inputs.items():
        if not (np.isfinite(d.a) and np.isfinite(d.b)):
            raise VaryError(name, f"{d} is not finite (a default range follows the nominal parameters)")
        if (d.kind == "uniform" and not d.b > d.a) or (d.kind == "normal" and not d.b > 0):
            raise VaryError(name, f"{d}: the distribution has zero width")
        names.append(name)
        bounds.append([d.a, d.b])
        dists.append("unif" if d.kind == "uniform" else "norm")
    return {"num_vars": len(names), "names": names, "bounds": bounds, "dists": dists}


def sample(inputs: dict[str, Distribution], n: int, seed: int) -> pd.DataFrame:
    """Saltelli's sample of ``n * (d + 2)`` input sets (SALib, first and total order).

    Parameters
    ----------
    inputs : dict
        ``{name: Distribution}``.
    n : int
        Base sample size, a power of 2 (the balance of the Sobol' sequence).
    seed : int
        Seed of the scrambling.

    Returns
    -------
    pandas.DataFrame
        One column per input, one row per model evaluation, in SALib's order.

    Raises
    ------
    ValueError
        For ``n`` not a power of 2 or a bad distribution.
    """
    from SALib.sample import sobol as sobol_sample

    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2 or (n & (n - 1)):
        raise ValueError(f"n must be a power of 2 (2, 4, ..., 256, ...) for Sobol' sampling, got {n!r}")
    prob = problem(inputs)
    x = sobol_sample.sample(prob, int(n), calc_second_order=False, scramble=True, seed=int(seed))
    return pd.DataFrame(x, columns=prob["names"])


def _check_names(output: str, preset: Preset, names) -> None:
    known = _PARAM_NAMES + ("density_scale", "canopy_mass") + _STATE_NAMES
    for name in names:
        if name not in known:
            raise VaryError("", f"unknown name {name!r}; known: {', '.join(known)}")
        if name in _STATE_NAMES and output not in ("omega_median", "t_ground"):
            raise VaryError(name, "initial-state names are inputs of omega_median and t_ground only")
        if name == "canopy_mass" and preset.name not in _LUMPED_PRESETS:
            raise VaryError(
                "canopy_mass", f"only presets whose inertia is lumped from a canopy mass "
                f"({', '.join(_LUMPED_PRESETS)}) have one; {preset.name} prints its inertia"
            )


def _columns(samples: pd.DataFrame, base: Parachute, preset: Preset) -> pd.DataFrame:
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
    runs = pd.DataFrame({c: getattr(batch, c) for c in _PARAM_NAMES}, index=cols.index)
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
    _check_output(output)
    preset = get_preset(OUTPUT_PRESETS[output] if preset is None else preset) if not isinstance(preset, Preset) else preset
    _check_names(output, preset, samples.columns)
    base = nominal(output, preset.params if params is None else params, preset)
    cols = _columns(samples, base, preset)
    if output == "cn_alpha_min":
        from ...analysis.sweep import min_cn_alpha_many

        y = min_cn_alpha_many(_params_batch(cols, base), progress=progress)
        if np.isnan(y).any():
            i = int(np.nonzero(np.isnan(y))[0][0])
            raise ValueError(f"cn_alpha_min: no stability boundary for input set {i} ({dict(samples.iloc[i])})")
        return y
    if output == "limit_cycle_deg":
        return _limit_cycles(cols, base, preset, progress, scheduler)
    return _descents(cols, base, preset, progress, scheduler, (output,))[output]


def _descents(cols, base, preset, progress, scheduler, outputs) -> dict[str, np.ndarray]:
    """The Mars outputs from one set of descents (compiled ensemble path)."""
    from ..ensemble import run

    df = run(cols, preset, params=base, duration=_MAX_DESCENT_S, progress=progress, scheduler=scheduler)
    if "t_ground" in outputs and not df["ground"].all():
        i = int(np.nonzero(~df["ground"].to_numpy(bool))[0][0])
        raise ValueError(f"t_ground: input set {i} did not reach the ground within {_MAX_DESCENT_S:g} s")
    return {"omega_median": df["omega_deg_s_median"].to_numpy(float),
            "t_ground": df["t_ground" if "t_ground" in df else "t_end"].to_numpy(float)}  # fmt: skip


@dataclass(frozen=True)
class SobolResult:
    """Sobol' indices of one output.

    Attributes
    ----------
    output : str
        The output name.
    preset : str
        The case.
    n : int
        Base sample size (``n * (d + 2)`` evaluations).
    seed : int
        Seed of the sampling and of the bootstrap.
    names : tuple of str
        The inputs, in order.
    S1, S1_conf, ST, ST_conf : numpy.ndarray
        First-order and total indices and the half-widths of their confidence
        intervals (bootstrap, ``conf_level``).
    conf_level : float
        Confidence level of the intervals.
    inputs : dict
        ``{name: Distribution}`` used.
    samples : pandas.DataFrame
        The Saltelli sample.
    values : numpy.ndarray
        The output at each sample.
    """

    output: str
    preset: str
    n: int
    seed: int
    names: tuple
    S1: np.ndarray
    S1_conf: np.ndarray
    ST: np.ndarray
    ST_conf: np.ndarray
    conf_level: float
    inputs: dict = field(repr=False)
    samples: pd.DataFrame = field(repr=False)
    values: np.ndarray = field(repr=False)

    def to_frame(self) -> pd.DataFrame:
        """The indices, one row per input.

        Returns
        -------
        pandas.DataFrame
            Index input name; columns ``S1, S1_conf, ST, ST_conf``.
        """
        return pd.DataFrame(
            {"S1": self.S1, "S1_conf": self.S1_conf, "ST": self.ST, "ST_conf": self.ST_conf},
            index=pd.Index(self.names, name="input"),
        )

    def to_dict(self) -> dict:
        """The ``parachute sensitivity --json`` record.

        Returns
        -------
        dict
            ``output``, ``n``, ``seed``, ``conf_level``, ``ranges`` (each input's
        distribution: ``kind``, ``a``, ``b``), ``indices`` (per input: ``S1``,
        ``S1_conf``, ``ST``, ``ST_conf`` and ``ST_status``, the status of
        :func:`verdict`) and ``verdict`` (``winner``, ``decided``, ``reason``).
        """
        frame = self.to_frame()
        v = verdict(frame)
        return {
            "output": self.output,
            "n": self.n,
            "seed": self.seed,
            "conf_level": self.conf_level,
            "ranges": {name: {"kind": d.kind, "a": float(d.a), "b": float(d.b)} for name, d in self.inputs.items()},
            "indices": {
                name: {**{k: float(row[k]) for k in ("S1", "S1_conf", "ST", "ST_conf")}, "ST_status": v["status"][name]}
                for name, row in frame.iterrows()
            },
            "verdict": {"winner": v["winner"], "decided": v["decided"], "reason": v["reason"]},
        }


def sobol(
    output: str,
    preset: Preset | str | None = None,
    *,
    vary: dict[str, Distribution] | None = None,
    defaults: bool = True,
    n: int = 256,
    seed: int = 0,
    params: Parachute | None = None,
    num_resamples: int = 200,
    conf_level: float = 0.95,
    progress: Callable[[int, int], None] | None = None,
) -> SobolResult:
    """Sobol' first-order and total indices of one output (SALib).

    Parameters
    ----------
    output : str
        One of :data:`OUTPUTS`.
    preset : Preset or str, optional
        The case (default :data:`OUTPUT_PRESETS`).
    vary : dict, optional
        ``{name: Distribution}`` replacing or adding to the defaults.
    defaults : bool
        Start from :func:`default_inputs` (else only ``vary``).
    n : int
        Base sample size, a power of 2; ``n * (d + 2)`` evaluations.
    seed : int
        Seeds the sample's scrambling and the bootstrap: the same seed gives the
        same indices.
    params : Parachute, optional
        The preset's parameters (default its own; e.g. after ``--set``).
    num_resamples : int
        Bootstrap resamples for the intervals.
    conf_level : float
        Confidence level of the intervals.
    progress : callable, optional
        ``progress(done, total)`` in evaluations.

    Returns
    -------
    SobolResult

    Raises
    ------
    ValueError
        For an unknown output or input, a bad range, ``n`` not a power of 2, or a
        sample for which the output does not exist.

    Notes
    -----
    Saltelli (2002) sampling and the Saltelli et al. (2010) / Jansen estimators as
    implemented by ``SALib.analyze.sobol.analyze`` with ``calc_second_order=False``.
    """
    from SALib.analyze import sobol as sobol_analyze

    _check_output(output)
    preset = get_preset(OUTPUT_PRESETS[output] if preset is None else preset) if not isinstance(preset, Preset) else preset
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    inputs = dict(default_inputs(output, preset, params)) if defaults else {}
    inputs.update(vary or {})
    _check_names(output, preset, inputs)
    x = sample(inputs, n, seed)
    y = evaluate(output, x, preset, params, progress)
    if not np.all(np.isfinite(y)):
        raise ValueError(f"{output}: {int(np.sum(~np.isfinite(y)))} evaluations are not finite")
    if not np.var(y) > 0:
        raise ValueError(f"{output} does not vary over these inputs (variance 0): no indices to compute")
    res = sobol_analyze.analyze(problem(inputs), y, calc_second_order=False, num_resamples=int(num_resamples),
                                conf_level=float(conf_level), print_to_console=False, seed=int(seed))  # fmt: skip
    return SobolResult(
        output=output, preset=preset.name, n=int(n), seed=int(seed), names=tuple(inputs),
        S1=np.asarray(res["S1"], float), S1_conf=np.asarray(res["S1_conf"], float),
        ST=np.asarray(res["ST"], float), ST_conf=np.asarray(res["ST_conf"], float),
        conf_level=float(conf_level), inputs=inputs, samples=x, values=y,
    )  # fmt: skip


#: The book's study (chapter 11): output -> base sample size N of the *half* sample.
#: :func:`study` evaluates 2N (the Saltelli rows of N are the first rows of those of 2N,
#: the Sobol' sequence's prefix) and analyses both, for the N-against-2N check.
STUDY = {"cn_alpha_min": 4096, "limit_cycle_deg": 512, "omega_median": 512, "t_ground": 512}
#: Seed of the book's study.
STUDY_SEED = 1


def study_spec(sizes: dict | None = None, seed: int = STUDY_SEED, num_resamples: int = 200,
               conf_level: float = 0.95) -> dict:  # fmt: skip
    """The specification of a :func:`study`, as written in code.

    Parameters
    ----------
    sizes : dict, optional
        ``{output: N}`` (default :data:`STUDY`).
    seed : int
        Seed of the samples and the bootstrap.
    num_resamples : int
        Bootstrap resamples.
    conf_level : float
        Confidence level of the intervals.

    Returns
    -------
    dict
        ``sizes``, ``seed``, ``num_resamples``, ``conf_level`` and, per output, its
        preset's name and its inputs as declared (:func:`default_inputs`: kind and the
        two numbers of each distribution).  No derived parameter enters: the presets'
        values are the presets' code, which :mod:`parachute.io.cache` hashes.

    Raises
    ------
    ValueError
        For an unknown output.
    """
    sizes = dict(STUDY if sizes is None else sizes)
    spec = {"sizes": {k: int(v) for k, v in sizes.items()}, "seed": int(seed), "num_resamples": int(num_resamples),
            "conf_level": float(conf_level), "outputs": {}}  # fmt: skip
    for out in sizes:
        _check_output(out)
        preset = get_preset(OUTPUT_PRESETS[out])
        spec["outputs"][out] = {"preset": preset.name,
                                "inputs": {k: [d.kind, d.a, d.b] for k, d in default_inputs(out, preset).items()}}
    return spec


def study_compute(spec: dict) -> dict:
    """Run the study a specification names (:func:`study_spec`).

    Parameters
    ----------
    spec : dict
        From :func:`study_spec`.

    Returns
    -------
    dict
        :func:`study`'s record.
    """
    return study(spec["sizes"], spec["seed"], spec["num_resamples"], spec["conf_level"])


def _indices(prob, y, num_resamples, conf_level, seed) -> dict:
    from SALib.analyze import sobol as sobol_analyze

    res = sobol_analyze.analyze(prob, y, calc_second_order=False, num_resamples=int(num_resamples),
                                conf_level=float(conf_level), print_to_console=False, seed=int(seed))  # fmt: skip
    return {k: [float(v) for v in res[k]] for k in ("S1", "S1_conf", "ST", "ST_conf")}


def _summary(x: pd.DataFrame, y: np.ndarray, output: str) -> dict:
    out = {"min": float(y.min()), "median": float(np.median(y)), "max": float(y.max())}
    if output == "limit_cycle_deg":
        cycle = y >= 1.0
        out.update(no_cycle_pct=float(100 * np.mean(~cycle)), cycle_median=float(np.median(y[cycle])))
    if "k11" in x and "k33" in x:  # the A33 = A11 switch
        below = (x["k33"] < x["k11"]).to_numpy()
        out.update(k33_below_k11_pct=float(100 * below.mean()))
        if below.any() and (~below).any():
            out.update(median_k33_below=float(np.median(y[below])), median_k33_above=float(np.median(y[~below])))
    return out


def study(sizes: dict | None = None, seed: int = STUDY_SEED, num_resamples: int = 200, conf_level: float = 0.95,
          scheduler=None, progress: Callable[[str, int, int], None] | None = None) -> dict:  # fmt: skip
    """The book's sensitivity study: every output's indices at N and 2N, as one record.

    Parameters
    ----------
    sizes : dict, optional
        ``{output: N}`` (default :data:`STUDY`); each output is evaluated at 2N.
    seed : int
        Seed of the samples and the bootstrap.
    num_resamples : int
        Bootstrap resamples.
    conf_level : float
        Confidence level of the intervals.
    scheduler : str or dask.distributed.Client, optional
        Dask scheduler for the flown runs (:func:`evaluate`).
    progress : callable, optional
        ``progress(output, done, total)``.

    Returns
    -------
    dict
        JSON-ready ``{"outputs": ...}``:
        ``{output: {"names", "n" (2N), "n_half" (N), "full", "half", "summary"}}``,
        ``full`` and ``half`` each ``{"S1", "S1_conf", "ST", "ST_conf"}`` (lists in
        the order of ``names``); ``summary`` the output's range and, where K_11 and
        K_33 are inputs, the share of samples with K_33 < K_11 and the median output
        on each side.

    Notes
    -----
    The Mars outputs share their descents when they share N.  Caching is
    :mod:`parachute.io.cache`'s (study ``"sensitivity_study"``, :func:`study_spec`).
    """
    sizes = STUDY if sizes is None else sizes
    for out in sizes:
        _check_output(out)
    outputs, flown = {}, {}
    for out, n in sizes.items():
        preset = get_preset(OUTPUT_PRESETS[out])
        inputs = default_inputs(out, preset)
        prob = problem(inputs)
        x = sample(inputs, 2 * int(n), seed)
        cb = None if progress is None else (lambda d, t, out=out: progress(out, d, t))
        if out in ("omega_median", "t_ground"):
            tag = (preset.name, int(n))
            if tag not in flown:
                cols = _columns(x, nominal(out, preset.params, preset), preset)
                flown[tag] = _descents(cols, preset.params, preset, cb, scheduler, ("omega_median", "t_ground"))
            y = flown[tag][out]
        else:
            y = evaluate(out, x, preset, progress=cb, scheduler=scheduler)
        if not np.all(np.isfinite(y)):
            raise ValueError(f"{out}: {int(np.sum(~np.isfinite(y)))} evaluations are not finite")
        half = int(n) * (prob["num_vars"] + 2)
        outputs[out] = {
            "names": list(inputs), "n": 2 * int(n), "n_half": int(n),
            "full": _indices(prob, y, num_resamples, conf_level, seed),
            "half": _indices(prob, y[:half], num_resamples, conf_level, seed),
            "summary": _summary(x, y, out),
        }  # fmt: skip
    return {"outputs": outputs}


def resolved(value, conf):
    """Whether an index is resolved: its interval, value ± conf, narrower than half the value.

    Parameters
    ----------
    value : float or array_like
        The index.
    conf : float or array_like
        Half-width of its confidence interval.

    Returns
    -------
    bool or numpy.ndarray
        ``2 conf < value / 2`` (and so value > 0).
    """
    return 2.0 * np.asarray(conf) < 0.5 * np.asarray(value)


#: A total index whose whole interval lies below this does not matter (it cannot be
#: resolved: its value is near 0 and its interval is not narrower than half of it).
NEGLIGIBLE = 0.05


def verdict(frame: pd.DataFrame) -> dict:
    """Which input matters most, named only where the intervals separate it from the next.

    Parameters
    ----------
    frame : pandas.DataFrame
        Indexed by input, with columns ``ST`` and ``ST_conf`` (:meth:`SobolResult.to_frame`).

    Returns
    -------
    dict
        ``status``: ``{name: "resolved" | "negligible" | "unresolved"}`` (:func:`resolved`;
        negligible: ``ST + ST_conf`` below :data:`NEGLIGIBLE`); ``winner``: the input with
        the largest total index when its interval lies wholly above every other's, else
        ``None`` (the runner-up it is compared with is the input whose interval reaches
        highest); ``decided``: whether no index is unresolved; ``reason``: one sentence.
    """
    st, conf = frame["ST"].to_numpy(float), frame["ST_conf"].to_numpy(float)
    names = list(frame.index)
    status = {}
    for name, x, c in zip(names, st, conf):
        status[name] = "resolved" if resolved(x, c) else ("negligible" if x + c < NEGLIGIBLE else "unresolved")
    decided = "unresolved" not in status.values()
    if not names:
        return {"status": status, "winner": None, "decided": decided, "reason": "no inputs"}
    order = np.argsort(-st, kind="stable")
    top = order[0]
    if len(names) == 1:
        return {"status": status, "winner": names[top], "decided": decided, "reason": "the only input"}
    # the runner-up is the other input whose interval reaches highest, not the second-largest value
    others = order[1:]
    nxt = others[np.argmax(st[others] + conf[others])]
    lo, hi = st[top] - conf[top], st[nxt] + conf[nxt]
    if lo > hi:
        reason = (f"{names[top]} matters most: its total index {st[top]:.2f} ± {conf[top]:.2f} lies above "
                  f"the next, {names[nxt]} {st[nxt]:.2f} ± {conf[nxt]:.2f}")  # fmt: skip
        return {"status": status, "winner": names[top], "decided": decided, "reason": reason}
    reason = (f"no input can be named first: {names[top]} {st[top]:.2f} ± {conf[top]:.2f} and {names[nxt]} "
              f"{st[nxt]:.2f} ± {conf[nxt]:.2f} overlap; a larger N narrows the intervals")  # fmt: skip
    return {"status": status, "winner": None, "decided": decided, "reason": reason}


def study_frame(record: dict, output: str, which: str = "full") -> pd.DataFrame:
    """One output's indices from a :func:`study` record.

    Parameters
    ----------
    record : dict
        From :func:`study` (or its cached JSON).
    output : str
        One of the record's outputs.
    which : {"full", "half"}
        The 2N sample or its first half (N).

    Returns
    -------
    pandas.DataFrame
        Index input name; columns ``S1, S1_conf, ST, ST_conf`` and ``S1_resolved``,
        ``ST_resolved`` (:func:`resolved`).

    Raises
    ------
    ValueError
        For an output the record does not hold or a bad ``which``.
    """
    if output not in record["outputs"]:
        raise ValueError(f"the study holds no output {output!r}; it holds {', '.join(record['outputs'])}")
    if which not in ("full", "half"):
        raise ValueError(f"which must be 'full' or 'half', got {which!r}")
    r = record["outputs"][output]
    f = pd.DataFrame(r[which], index=pd.Index(r["names"], name="input"))
    f["S1_resolved"] = resolved(f.S1, f.S1_conf)
    f["ST_resolved"] = resolved(f.ST, f.ST_conf)
    return f
