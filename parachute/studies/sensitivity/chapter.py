"""The book's study (chapter 11): its specification, its computation, and the verdict on each input.

Part of :mod:`parachute.studies.sensitivity` (its docstring describes the outputs and the inputs).
"""

from __future__ import annotations

from typing import Callable

import numpy as np
import pandas as pd

from ...systems.presets import get_preset

from .inputs import OUTPUT_PRESETS, check_output, default_inputs, nominal, problem, sample
from .evaluation import input_columns, fly_descents, evaluate
from .indices import resolved

__all__ = ["STUDY", "study_spec", "study_compute", "study", "study_frame"]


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
        check_output(out)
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
        check_output(out)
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
                cols = input_columns(x, nominal(out, preset.params, preset), preset)
                flown[tag] = fly_descents(cols, preset.params, preset, cb, scheduler, ("omega_median", "t_ground"))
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
