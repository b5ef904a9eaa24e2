"""Sobol' indices of one output with their bootstrap intervals (SALib), and which inputs matter.

Part of :mod:`parachute.studies.sensitivity` (its docstring describes the outputs and the inputs).
"""

from __future__ import annotations

from typing import Callable
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from ..ensemble import Distribution
from ...model.params import Parachute
from ...systems.presets import Preset, get_preset

from .inputs import OUTPUT_PRESETS, check_output, default_inputs, problem, sample
from .evaluation import check_names, evaluate

__all__ = ["SobolResult", "sobol", "resolved", "NEGLIGIBLE", "verdict"]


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

    check_output(output)
    preset = get_preset(OUTPUT_PRESETS[output] if preset is None else preset) if not isinstance(preset, Preset) else preset
    if not (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)):
        raise ValueError(f"seed must be an integer, got {seed!r}")
    inputs = dict(default_inputs(output, preset, params)) if defaults else {}
    inputs.update(vary or {})
    check_names(output, preset, inputs)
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


