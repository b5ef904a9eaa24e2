"""Draw an ensemble's runs: a seeded table of parameters and initial states, and one run's set-up.

Part of :mod:`parachute.studies.ensemble` (its docstring describes the ensemble).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ...model.aero import DEG
from ...model.params import Parachute
from ...analysis.sweep import ParameterBatch
from ...systems.presets import Preset, as_preset
from ...integrate.simulate import preset_model

from .distributions import Distribution, VaryError, JOINT_NAMES, PARAM_NAMES, STATE_NAMES, check_count, own_fields, default_vary

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["draw", "check_vary"]


class Draws:
    """Drawn runs as columns: ``ids`` (the run labels) and ``{name: array}``.

    The compiled ensemble's own table: :func:`draw` and :func:`run` wrap it in a
    ``pandas.DataFrame`` for people and notebooks, :func:`montecarlo` streams it
    without one (pandas alone took longer to import than a 1,000-run ensemble flies).
    """

    def __init__(self, ids: np.ndarray, cols: dict):
        self.ids = np.asarray(ids, dtype=np.int64)
        self.cols = cols

    @classmethod
    def from_frame(cls, df: pd.DataFrame) -> Draws:
        """The table of a :func:`draw` frame (its index the run labels)."""
        return cls(df.index.to_numpy(), {str(k): df[k].to_numpy() for k in df.columns})

    def __len__(self) -> int:
        return len(self.ids)

    def __contains__(self, name) -> bool:
        return name in self.cols

    def __getitem__(self, name: str) -> np.ndarray:
        return self.cols[name]

    def floats(self, names) -> dict:
        """``{name: float array}`` of those of ``names`` that were drawn."""
        return {k: np.asarray(v, float) for k, v in self.cols.items() if k in names}

    def rows(self):
        """``(run label, {name: value})`` of each run, in order."""
        for i, run_id in enumerate(self.ids):
            yield int(run_id), {k: v[i] for k, v in self.cols.items()}

    def frame(self, extra: dict | None = None) -> pd.DataFrame:
        """A ``pandas.DataFrame`` (index ``run``) of the draws and the ``extra`` columns."""
        import pandas as pd

        return pd.DataFrame({**self.cols, **(extra or {})}, index=pd.Index(self.ids, name="run"))


def draw(
    preset: Preset | str,
    n: int,
    seed: int | np.random.Generator,
    vary: dict[str, Distribution] | None = None,
    params: Parachute | None = None,
    defaults: bool = True,
) -> pd.DataFrame:
    """Draw ``n`` parameter sets and initial states.

    Parameters
    ----------
    preset : Preset or str
    n : int
        Number of runs (> 0).
    seed : int or numpy.random.Generator
        The same seed gives the same draws to the last bit.
    vary : dict, optional
        Distributions by name; they replace or add to :func:`default_vary`.
    params : Parachute, optional
        The nominal parameters (default the preset's, e.g. after ``--set``).
    defaults : bool
        Start from :func:`default_vary` (else only ``vary``).

    Returns
    -------
    pandas.DataFrame
        One column per varied name, one row per run (index ``run``).

    Raises
    ------
    ValueError
        For n <= 0 or a bad seed.
    VaryError
        For a distribution that gives invalid parameters (the message names the
        field and the offending value).
    """
    import pandas as pd

    d = draw_table(preset, n, seed, vary, params, defaults)
    return pd.DataFrame(d.cols, index=pd.RangeIndex(len(d), name="run"))


def check_vary(preset: Preset | str, vary: dict[str, Distribution] | None = None, *, seed: int = 0,
               params: Parachute | None = None, defaults: bool = True) -> None:  # fmt: skip
    """Refuse, before any run, distributions that give invalid parameters: the checks of
    :func:`draw` on one draw, without making a frame.

    Parameters
    ----------
    preset : Preset or str
        The case.
    vary : dict, optional
        Distributions by name (as :func:`draw`).
    seed : int
        Seed of the one checked draw.
    params : Parachute, optional
        The nominal parameters (default the preset's).
    defaults : bool
        Start from :func:`default_vary`.

    Raises
    ------
    VaryError
        As :func:`draw` raises it.
    """
    draw_table(preset, 1, seed, vary, params, defaults)


def draw_table(preset, n, seed, vary=None, params=None, defaults=True) -> Draws:
    """:func:`draw` as a :class:`Draws` table (runs labelled from 0)."""
    preset = as_preset(preset)
    check_count(n, "n")
    if not isinstance(seed, np.random.Generator):
        try:
            check_count(seed, "seed", 0)
        except ValueError:
            raise ValueError(f"seed must be a non-negative integer or a numpy Generator, got {seed!r}") from None
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(int(seed))
    base = preset.params if params is None else params
    dists = dict(default_vary(preset, base)) if defaults else {}
    dists.update(vary or {})
    own = own_fields(base)
    for name in dists:
        if name in JOINT_NAMES and name not in own:
            raise VaryError(name, f"{name} is a field of the two-body (9-DoF) presets only; "
                                  f"{preset.name} is one rigid body")  # fmt: skip
    for name, d in dists.items():  # a range that gives invalid parameters fails up front
        if name in PARAM_NAMES + own and d.kind == "uniform":
            for v in d.bounds():
                if (why := _invalid(base, name, v)) is not None:
                    raise VaryError(name, f"{d}: {why}")
        if name == "density_scale" and d.bounds()[0] <= 0 and d.kind == "uniform":
            raise VaryError(name, f"{d}: density_scale must be > 0")
    cols = {name: d.sample(rng, n) for name, d in dists.items()}
    for name, col in cols.items():
        if name in PARAM_NAMES:  # every draw checked at once, by the batch's validation
            try:
                ParameterBatch.from_base(base, **{name: col})
            except ValueError as exc:
                raise VaryError(name, f"{dists[name]}: a draw is not a valid {name} ({exc})") from None
        if name in own:
            for v in col:
                if (why := _invalid(base, name, v)) is not None:
                    raise VaryError(name, f"{dists[name]}: a draw is not a valid {name} ({why})")
        if name == "density_scale" and (col <= 0).any():
            raise VaryError(name, f"{dists[name]}: draws must be > 0")
        if name == "h" and (col <= 0).any():
            raise VaryError(name, f"{dists[name]}: a start at or below the ground (h <= 0) cannot fly")
    return Draws(np.arange(n), cols)


def _invalid(base, name, v) -> str | None:
    """Why ``name = v`` is not a valid parameter, or None."""
    try:
        base.replace(**{name: float(v)})
    except ValueError as exc:
        return str(exc)
    return None


def setup_run(preset: Preset, base: Parachute, row: dict):
    """The model (``preset.model``), density scale and initial state of one drawn run.

    Drawn values replace the preset's: with an explicit start they are part of the start
    the model builds (a two-body model keeps its joint straight, the payload turning with
    the canopy); with a glide start they replace its values after it (a two-body model
    keeps its payload hanging).
    """
    changes = {k: float(v) for k, v in row.items() if k in PARAM_NAMES + own_fields(base)}
    params = base.replace(**changes) if changes else base
    scale = float(row.get("density_scale", 1.0))
    model = preset_model(preset, params, density_scale=scale)
    drawn = {name: float(row[name]) for name in STATE_NAMES if name in row}
    initial = dict(preset.initial)
    if initial.get("equilibrium"):
        x0 = model.initial_state(initial)
        for name, val in drawn.items():  # drawn initial values replace the glide's
            x0[model.state_names.index(name.removesuffix("_deg"))] = val * (DEG if name.endswith("_deg") else 1.0)
    else:  # explicit values: the drawn ones replace them
        x0 = model.initial_state({**initial, **drawn})
    return model, scale, x0

