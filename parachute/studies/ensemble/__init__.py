"""Monte Carlo ensembles over the uncertain parameters (apparent inertia above all).

:func:`draw` samples parameter sets and initial states from stated distributions
with a seeded ``numpy.random.Generator``; :func:`run` flies them (compiled fast path
by default, ``solve_ivp`` RK45 reference path on request, a Dask cluster with
``scheduler=``) and returns one row of summaries per run.

Distributions are written ``uniform(A,B)`` or ``normal(MU,SIGMA)``.  Names are
fields of :class:`~parachute.model.params.Parachute`, ``density_scale`` (multiplies the
atmosphere's density everywhere) and initial-state values (``u v w`` [m/s],
``p q r`` [rad/s], ``phi_deg theta_deg psi_deg``, ``h`` [m]), which replace the
preset's starting value.  The two-body presets (``mars-ringsail-9dof``,
``baseline-9dof``) fly the 9-DoF model on the same paths and add the joint's names
``confluence``, ``joint_stiffness`` and ``joint_damping``; their ``long_stable`` and
``lat_verdict`` are those of the same system as one rigid body (the paper's
small-disturbance analysis; :mod:`parachute.studies.rigidity` has the free joint's modes).

Examples
--------
>>> from parachute import ensemble
>>> draws = ensemble.draw("mars-ringsail", n=4, seed=1)
>>> runs = ensemble.run(draws, "mars-ringsail", method="reference", duration=2.0, dt=0.5)
>>> list(runs["ground"])
[False, False, False, False]
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Callable

import numpy as np

from ...model.aero import DEG
from ...model.dynamics import DISTURBANCES, IDX, Model
from ...analysis.equilibrium import NoEquilibriumError
from ...model.params import TWO_BODY_FIELD_DOCS, Parachute
from ...systems.contract import BatchRowError, Capability
from ...systems.presets import Preset, as_preset
from ...integrate.simulate import (
    IntegrationError, check_keywords, preset_model, simulate, stiffness_note, summarize,
)
from ...integrate.simulate import SUMMARY_COLUMNS as RUN_COLUMNS
from ...analysis.sweep import ParameterBatch, analyze_many

if TYPE_CHECKING:  # pandas is loaded where a frame is made: a compiled ensemble needs none
    import pandas as pd

__all__ = [
    "VaryError",
    "DrawError",
    "Distribution",
    "parse_distribution",
    "parse_vary",
    "default_vary",
    "draw",
    "check_vary",
    "run",
    "run_model",
    "pack_runs",
    "montecarlo",
    "MonteCarloSummary",
    "RESERVOIR",
    "percentiles",
    "omega_envelope",
    "trajectories",
    "SUMMARY_COLUMNS",
]

#: Per-run summary columns of :func:`run`: those of
#: :func:`parachute.integrate.simulate.summarize`, the start's stability and why a run failed.
SUMMARY_COLUMNS = RUN_COLUMNS + ("long_stable", "lat_verdict", "failed")


class VaryError(ValueError):
    """A distribution or its draws are not valid; ``name`` is the varied name.

    Parameters
    ----------
    name : str
        The varied name ('' when the item itself is malformed).
    message : str
        What is wrong.
    """

    def __init__(self, name: str, message: str):
        super().__init__(f"{name}: {message}" if name else message)
        self.name = name


class DrawError(RuntimeError):
    """One drawn run could not be set up or flown; ``run`` is its label, ``cause`` why.

    Parameters
    ----------
    run : int
        The draw's label (index of :func:`draw`'s frame).
    cause : Exception
        What went wrong.
    """

    #: The command line gives a draw's failure its cause's exit status, naming the draw.
    wraps_cause = True

    def __init__(self, run: int, cause: Exception):
        super().__init__(f"draw {run}: {cause}")
        self.run = run
        self.cause = cause


_STATE_NAMES = tuple(n for n in DISTURBANCES)
_PARAM_NAMES = tuple(f.name for f in dataclasses.fields(Parachute) if f.name != "first_moment")
#: The joint's fields, which only the two-body (9-DoF) presets have.
_JOINT_NAMES = tuple(TWO_BODY_FIELD_DOCS)


def _own_fields(params: Parachute) -> tuple[str, ...]:
    """The fields ``params``' class adds to :class:`~parachute.model.params.Parachute` (a joint's)."""
    return tuple(f.name for f in dataclasses.fields(params) if f.name not in _PARAM_NAMES + ("first_moment",))


def _count(value, name: str, minimum: int = 1) -> int:
    """``value`` as an int of at least ``minimum`` (a bool is no count), else a ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        what = "a positive integer" if minimum == 1 else "a non-negative integer"
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class Distribution:
    """``uniform(a, b)`` or ``normal(a = mean, b = standard deviation)``.

    Attributes
    ----------
    kind : {"uniform", "normal"}
        The family.
    a, b : float
        Bounds (uniform) or mean and standard deviation (normal).
    """

    kind: str
    a: float
    b: float

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws from ``rng``.

        Parameters
        ----------
        rng : numpy.random.Generator
            The seeded generator.
        n : int
            How many draws.

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        if self.kind == "uniform":
            return rng.uniform(self.a, self.b, n)
        return rng.normal(self.a, self.b, n)

    def bounds(self) -> tuple[float, float]:
        """Range that holds the draws (uniform) or mean ± 4 sigma (normal)."""
        if self.kind == "uniform":
            return self.a, self.b
        return self.a - 4 * self.b, self.a + 4 * self.b

    def __str__(self) -> str:
        return f"{self.kind}({self.a:g},{self.b:g})"


_DIST = re.compile(r"^\s*(uniform|normal)\s*\(\s*([^,()]+)\s*,\s*([^,()]+)\s*\)\s*$")


def parse_distribution(text: str, name: str = "value") -> Distribution:
    """Parse ``uniform(A,B)`` or ``normal(MU,SIGMA)``.

    Parameters
    ----------
    text : str
        The distribution as written.
    name : str
        The varied name, for messages.

    Returns
    -------
    Distribution

    Raises
    ------
    VaryError
        For another form, numbers that do not parse, B < A, or SIGMA < 0.
    """
    m = _DIST.match(text)
    if not m:
        raise VaryError(name, f"{text!r} is not a distribution; use uniform(A,B) or normal(MU,SIGMA)")
    kind = m.group(1)
    try:
        a, b = float(m.group(2)), float(m.group(3))
    except ValueError:
        raise VaryError(name, f"{text!r} holds a value that is not a number") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise VaryError(name, f"{text!r} must have finite numbers")
    if kind == "uniform" and b < a:
        raise VaryError(name, f"uniform({a:g},{b:g}) has a negative width (B < A)")
    if kind == "normal" and b < 0:
        raise VaryError(name, f"normal({a:g},{b:g}) has a negative sigma")
    return Distribution(kind, a, b)


def parse_vary(items, *, check_names: bool = True) -> dict[str, Distribution]:
    """``["NAME=dist(...)", ...]`` to ``{name: Distribution}``.

    Parameters
    ----------
    items : sequence of str
        ``NAME=uniform(A,B)`` or ``NAME=normal(MU,SIGMA)``.
    check_names : bool
        Refuse a name an ensemble cannot vary (the sensitivity analysis checks its own).

    Returns
    -------
    dict

    Raises
    ------
    VaryError
        For a malformed item, an unknown name, a name given twice or a bad distribution.
    """
    out = {}
    for item in items or []:
        if "=" not in item:
            raise VaryError("", f"expects NAME=uniform(A,B) or NAME=normal(MU,SIGMA), got {item!r}")
        name, spec = (s.strip() for s in item.split("=", 1))
        known = _PARAM_NAMES + _JOINT_NAMES + ("density_scale",) + _STATE_NAMES
        if check_names and name not in known:
            raise VaryError("", f"unknown name {name!r}; known: {', '.join(known)}")
        if name in out:
            first = f"{out[name].kind}({out[name].a:g},{out[name].b:g})"
            raise VaryError(name, f"{name} is given twice ({item!r} after {first}); give each input once")
        out[name] = parse_distribution(spec, name)
    return out


def default_vary(preset: Preset, params: Parachute | None = None) -> dict[str, Distribution]:
    """The stated default spread around a preset's nominal case.

    Parameters
    ----------
    preset : Preset
        Gives the starting state the angles are drawn around.
    params : Parachute, optional
        The nominal parameters the coefficients are drawn around (default the
        preset's; the CLI passes them after ``--set``).

    Returns
    -------
    dict
        ``{name: Distribution}``.

    Notes
    -----
    The ranges of the scorecard's gap engine (:data:`parachute.repro.gaps.GAPS`,
    :data:`parachute.repro.gaps.START_SPREAD`; ``tests/test_gaps.py`` checks they agree):
    ``k55`` uniform(0, 1) (0, neglected, to the top of the paper's K_ij range 0.2-1);
    ``k15`` uniform(-0.05, 0.05); ``density_scale`` uniform(0.75, 1.25) (the Mars ρ0 gap,
    0.015-0.025 about 0.020 kg/m^3); ``phi_deg``, ``theta_deg`` normal about the start
    with half their last printed digit (0.025° and 0.25°, Table 7); ``p``, ``q``, ``r``
    normal(0, 0.002 rad/s) (not printed).  ``ai_scale`` uniform(0.2, 1.0) is the common
    scale k of Eq. (23) (not the K_ij values); ``k11``, ``k33``, ``cn_alpha`` normal
    with 10 % sigma about their printed values.  No inertia and no z_CG is drawn: each
    moves only with its identities (I_xx = I_yy, K_1 = m z_CG), which the gap engine
    keeps and a field-by-field draw could not.
    """
    p = preset.params if params is None else params
    start = preset.initial
    return {
        "ai_scale": Distribution("uniform", 0.2, 1.0),
        "k11": Distribution("normal", p.k11, 0.1 * p.k11),
        "k33": Distribution("normal", p.k33, 0.1 * p.k33),
        "k55": Distribution("uniform", 0.0, 1.0),
        "k15": Distribution("uniform", -0.05, 0.05),
        "cn_alpha": Distribution("normal", p.cn_alpha, 0.1 * abs(p.cn_alpha)),
        "density_scale": Distribution("uniform", 0.75, 1.25),
        "phi_deg": Distribution("normal", start.get("phi_deg", 0.0), 0.025),
        "theta_deg": Distribution("normal", start.get("theta_deg", 0.0), 0.25),
        "p": Distribution("normal", 0.0, 0.002),
        "q": Distribution("normal", 0.0, 0.002),
        "r": Distribution("normal", 0.0, 0.002),
    }


class _Draws:
    """Drawn runs as columns: ``ids`` (the run labels) and ``{name: array}``.

    The compiled ensemble's own table: :func:`draw` and :func:`run` wrap it in a
    ``pandas.DataFrame`` for people and notebooks, :func:`montecarlo` streams it
    without one (pandas alone took longer to import than a 1,000-run ensemble flies).
    """

    def __init__(self, ids: np.ndarray, cols: dict):
        self.ids = np.asarray(ids, dtype=np.int64)
        self.cols = cols

    @classmethod
    def from_frame(cls, df: pd.DataFrame) -> _Draws:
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

    d = _draw(preset, n, seed, vary, params, defaults)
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
    _draw(preset, 1, seed, vary, params, defaults)


def _draw(preset, n, seed, vary=None, params=None, defaults=True) -> _Draws:
    """:func:`draw` as a :class:`_Draws` table (runs labelled from 0)."""
    preset = as_preset(preset)
    _count(n, "n")
    if not isinstance(seed, np.random.Generator):
        try:
            _count(seed, "seed", 0)
        except ValueError:
            raise ValueError(f"seed must be a non-negative integer or a numpy Generator, got {seed!r}") from None
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(int(seed))
    base = preset.params if params is None else params
    dists = dict(default_vary(preset, base)) if defaults else {}
    dists.update(vary or {})
    own = _own_fields(base)
    for name in dists:
        if name in _JOINT_NAMES and name not in own:
            raise VaryError(name, f"{name} is a field of the two-body (9-DoF) presets only; "
                                  f"{preset.name} is one rigid body")  # fmt: skip
    for name, d in dists.items():  # a range that gives invalid parameters fails up front
        if name in _PARAM_NAMES + own and d.kind == "uniform":
            for v in d.bounds():
                if (why := _invalid(base, name, v)) is not None:
                    raise VaryError(name, f"{d}: {why}")
        if name == "density_scale" and d.bounds()[0] <= 0 and d.kind == "uniform":
            raise VaryError(name, f"{d}: density_scale must be > 0")
    cols = {name: d.sample(rng, n) for name, d in dists.items()}
    for name, col in cols.items():
        if name in _PARAM_NAMES:  # every draw checked at once, by the batch's validation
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
    return _Draws(np.arange(n), cols)


def _invalid(base, name, v) -> str | None:
    """Why ``name = v`` is not a valid parameter, or None."""
    try:
        base.replace(**{name: float(v)})
    except ValueError as exc:
        return str(exc)
    return None


def _setup(preset: Preset, base: Parachute, row: dict):
    """The model (``preset.model``), density scale and initial state of one drawn run.

    Drawn values replace the preset's: with an explicit start they are part of the start
    the model builds (a two-body model keeps its joint straight, the payload turning with
    the canopy); with a glide start they replace its values after it (a two-body model
    keeps its payload hanging).
    """
    changes = {k: float(v) for k, v in row.items() if k in _PARAM_NAMES + _own_fields(base)}
    params = base.replace(**changes) if changes else base
    scale = float(row.get("density_scale", 1.0))
    model = preset_model(preset, params, density_scale=scale)
    drawn = {name: float(row[name]) for name in _STATE_NAMES if name in row}
    initial = dict(preset.initial)
    if initial.get("equilibrium"):
        x0 = model.initial_state(initial)
        for name, val in drawn.items():  # drawn initial values replace the glide's
            x0[model.state_names.index(name.removesuffix("_deg"))] = val * (DEG if name.endswith("_deg") else 1.0)
    else:  # explicit values: the drawn ones replace them
        x0 = model.initial_state({**initial, **drawn})
    return model, scale, x0


def _start_stability(params: Parachute, scale: float) -> tuple[bool, str]:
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


def _stability(draws: _Draws, base: Parachute, out: dict) -> None:
    """``long_stable`` and ``lat_verdict`` of every draw's start, batched, into ``out``: of the
    same system as one rigid body (:meth:`~parachute.model.params.Parachute.rigid`)."""
    n = len(draws)
    drawn = draws.floats(_PARAM_NAMES)
    # n rows even when only start values are drawn (a batch of scalars would be one row)
    batch = ParameterBatch.from_base(base.rigid(), **(drawn or {"mass": np.full(n, base.mass)}))
    scale = np.asarray(draws["density_scale"], float) if "density_scale" in draws else np.ones(n)
    st = analyze_many(batch.replace(density=batch.density * scale))
    out["long_stable"] = st.long_stable
    out["lat_verdict"] = st.lat_verdict


def _pack_each(draws: _Draws, preset: Preset, base: Parachute, stability: bool) -> dict:
    """:func:`_pack` one draw at a time through the model contract (``initial_state``,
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
            model, scale, x0 = _setup(preset, base, row)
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


def _pack(draws: _Draws, preset: Preset, base: Parachute, stability: bool) -> dict:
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


def _pack_batched(draws: _Draws, preset: Preset, base: Parachute, stability: bool) -> dict:
    """:func:`_pack` vectorized: ``preset.model.pack_batch`` rows, ``preset.model.glides`` starts."""
    from ...integrate import fast
    from ...core import kernel
    from ...model.aero import PolynomialAero

    n = len(draws)
    drawn = draws.floats(_PARAM_NAMES)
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
    for name in _STATE_NAMES:  # drawn initial values replace the preset's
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
    pk = _pack(_Draws.from_frame(draws), preset, base, stability)
    if pk["no_start"].any():
        i = int(np.flatnonzero(pk["no_start"])[0])
        raise DrawError(int(draws.index[i]), NoEquilibriumError(pk["no_start_why"][i]))
    stab = list(zip(pk["long_stable"], pk["lat_verdict"])) if stability else []
    return pk["y0s"], pk["ps"], pk["aps"], pk["eps"], stab


def _chunk_fast(args):
    """Worker entry (local or Dask): compiled summaries of one chunk."""
    from ...integrate import fast

    y0s, ps, aps, eps, duration, dt, rtol, atol = args
    return fast.solve_many(y0s, ps, aps, eps, duration, dt, rtol, atol)


def run_model(model: Model, x0, duration: float, dt: float, rtol: float, atol: float) -> dict:
    """Fly one run on the reference path (``solve_ivp`` RK45) and summarize it.

    Parameters
    ----------
    model : Model
        Parameters, aerodynamics and environment.
    x0 : array_like, shape (12,)
        Initial state.
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        RK45 tolerances.

    Returns
    -------
    dict
        :func:`parachute.integrate.simulate.summarize` of the run.
    """
    return summarize(simulate(model, x0, duration, dt, rtol=rtol, atol=atol, method="RK45"))


def _callback(progress):
    """``progress`` as a callable or None (``False`` also means none)."""
    if progress is None or progress is False:
        return None
    if not callable(progress):
        raise ValueError(f"progress must be a callable progress(done, total) or None, got {progress!r}")
    return progress


def _check_run_args(method, duration, dt, rtol, atol, chunk, on_error) -> None:
    if method not in ("fast", "reference"):
        raise ValueError(f"method must be 'fast' or 'reference', got {method!r}")
    if on_error not in ("raise", "record"):
        raise ValueError(f"on_error must be 'raise' or 'record', got {on_error!r}")
    for name, val in (("duration", duration), ("dt", dt), ("rtol", rtol), ("atol", atol)):
        if isinstance(val, bool) or not isinstance(val, (int, float, np.floating, np.integer)):
            raise ValueError(f"{name} must be a number, got {val!r}")
        if not (math.isfinite(val) and val > 0):
            raise ValueError(f"{name} must be finite and > 0, got {val!r}")
    if dt > duration:
        raise ValueError(f"dt ({dt!r}) must not exceed duration ({duration!r})")
    if rtol < 1e-13:
        raise ValueError(f"rtol must be >= 1e-13 (RK45 cannot resolve less), got {rtol!r}")
    _count(chunk, "chunk")


def run(
    draws: pd.DataFrame,
    preset: Preset | str,
    *,
    params: Parachute | None = None,
    duration: float = 400.0,
    dt: float = 0.05,
    rtol: float = 1e-8,
    atol: float = 1e-8,
    method: str = "fast",
    scheduler: str | None = None,
    chunk: int = 250,
    progress: Callable[[int, int], None] | None = None,
    on_error: str = "raise",
) -> pd.DataFrame:
    """Fly every drawn run and summarize it.

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case (its aerodynamics, environment and starting state).
    params : Parachute, optional
        Nominal parameters the draws modify (default the preset's).
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        Integration tolerances (both paths use RK45 at these tolerances).
    method : {"fast", "reference"}
        Compiled path (numba) or ``solve_ivp`` RK45 one run at a time.
    scheduler : str or dask.distributed.Client, optional
        A Dask scheduler's address (or a connected client); chunks of the fast path
        are sent there.
    chunk : int
        Runs per chunk (progress granularity and Dask task size).
    progress : callable, optional
        Called as ``progress(done, total)`` as chunks finish (the CLI draws a bar).
    on_error : {"raise", "record"}
        A draw that cannot be set up or flown raises :class:`DrawError` naming it,
        or is recorded: ``failed`` holds the reason and its summaries are NaN.

    Returns
    -------
    pandas.DataFrame
        The draws joined with :data:`SUMMARY_COLUMNS`.

    Raises
    ------
    DrawError
        For a draw that cannot be set up or flown (with ``on_error="raise"``).
    ValueError
        For bad arguments, or a model the compiled path cannot fly.
    """
    import pandas as pd

    if not isinstance(draws, pd.DataFrame) or len(draws) == 0:
        raise ValueError("draws must be a non-empty DataFrame from draw()")
    cols = _run(_Draws.from_frame(draws), preset, params=params, duration=duration, dt=dt, rtol=rtol,
                atol=atol, method=method, scheduler=scheduler, chunk=chunk, progress=progress,
                on_error=on_error)  # fmt: skip
    out = draws.copy()
    for col in SUMMARY_COLUMNS:
        out[col] = cols[col]
    return out


def _run(draws: _Draws, preset, *, params=None, duration=400.0, dt=0.05, rtol=1e-8, atol=1e-8,
         method="fast", scheduler=None, chunk=250, progress=None, on_error="raise") -> dict:  # fmt: skip
    """:func:`run` on a :class:`_Draws` table: ``{column: array}`` of :data:`SUMMARY_COLUMNS`
    (``ground`` as booleans)."""
    _check_run_args(method, duration, dt, rtol, atol, chunk, on_error)
    progress = _callback(progress)
    preset = as_preset(preset)
    base = preset.params if params is None else params
    if method == "reference":
        rows = _run_reference(draws, preset, base, duration, dt, rtol, atol, progress, on_error)
        cols = {c: np.array([r[c] for r in rows], dtype=object if c in ("lat_verdict", "failed") else None)
                for c in SUMMARY_COLUMNS}  # fmt: skip
    else:
        cols = _run_fast(draws, preset, base, duration, dt, rtol, atol, scheduler, chunk,
                         progress, on_error)  # fmt: skip
    cols["ground"] = np.asarray(cols["ground"]) == 1.0
    return cols


def _failed_row(why: str) -> dict:
    row = dict.fromkeys(RUN_COLUMNS, math.nan)
    row.update(long_stable=False, lat_verdict="failed", failed=why)
    return row


def _run_reference(draws, preset, base, duration, dt, rtol, atol, progress, on_error) -> list:
    rows = []
    for done, (run_id, row) in enumerate(draws.rows(), start=1):
        try:
            model, scale, x0 = _setup(preset, base, row)
            summ = run_model(model, x0, duration, dt, rtol, atol)
        except (NoEquilibriumError, IntegrationError) as exc:
            if on_error == "raise":
                raise DrawError(run_id, exc) from exc
            rows.append(_failed_row(str(exc)))
        else:
            long_ok, lat = _start_stability(model.params, scale)
            rows.append({**summ, "long_stable": long_ok, "lat_verdict": lat, "failed": ""})
        if progress is not None:
            progress(done, len(draws))
    return rows


def _run_fast(draws, preset, base, duration, dt, rtol, atol, scheduler, chunk, progress,
              on_error) -> dict:  # fmt: skip
    """The compiled path: ``{column: array}`` of :data:`SUMMARY_COLUMNS` for every draw."""
    from ...integrate import fast

    pk = _pack(draws, preset, base, stability=True)
    if pk["no_start"].any() and on_error == "raise":
        first = int(np.flatnonzero(pk["no_start"])[0])
        raise DrawError(int(draws.ids[first]), NoEquilibriumError(pk["no_start_why"][first]))
    keep = ~pk["no_start"]
    y0s, ps, aps, eps = (pk[k][keep] for k in ("y0s", "ps", "aps", "eps"))
    n_good = int(keep.sum())
    parts = [
        (y0s[i : i + chunk], ps[i : i + chunk], aps[i : i + chunk], eps[i : i + chunk],
         duration, dt, rtol, atol)
        for i in range(0, n_good, chunk)
    ]  # fmt: skip
    res: list = [None] * len(parts)
    done = len(draws) - n_good
    if scheduler:
        import contextlib

        from dask.distributed import Client, as_completed

        own = isinstance(scheduler, str)
        with (Client(scheduler, timeout="10s") if own else contextlib.nullcontext(scheduler)) as client:
            futs = client.map(_chunk_fast, parts, pure=False)
            order = {f.key: i for i, f in enumerate(futs)}
            for fut in as_completed(futs):
                res[order[fut.key]] = fut.result()
                done += len(res[order[fut.key]])
                if progress is not None:
                    progress(done, len(draws))
    else:
        for i, part in enumerate(parts):
            res[i] = _chunk_fast(part)
            done += len(part[0])
            if progress is not None:
                progress(done, len(draws))
    summ = np.vstack(res) if res else np.empty((0, len(fast.SUMMARY_FIELDS)))
    status = summ[:, fast.SUMMARY_FIELDS.index("status")].astype(int)
    bad = np.flatnonzero(status != fast.STATUS_OK)
    good_ids = draws.ids[keep]
    if bad.size and on_error == "raise":
        i = int(bad[0])
        msg = _fast_failure(int(status[i]), ps[i], preset.model)
        if preset.model.capabilities & Capability.JOINTED:  # say what flies a stiff joint
            msg += (" (the compiled path treats a stiff joint damper implicitly, ROS34PW2, but a stiff "
                    "spring explicitly, RK45: fly it alone with simulate(method='LSODA'))")  # fmt: skip
        raise DrawError(int(good_ids[i]), IntegrationError(msg, float(summ[i, 0]), y0s[i],
                                                           names=preset.model.state_names))  # fmt: skip
    cols = {c: np.full(len(draws), np.nan) for c in RUN_COLUMNS}
    for c in RUN_COLUMNS:
        vals = summ[:, fast.SUMMARY_FIELDS.index(c)].copy()
        vals[bad] = np.nan
        cols[c][keep] = vals
    long_stable = np.zeros(len(draws), dtype=bool)
    long_stable[keep] = pk["long_stable"][keep] & (status == fast.STATUS_OK)
    verdict = np.full(len(draws), "failed", dtype=object)
    ok_verdict = pk["lat_verdict"][keep].copy()
    ok_verdict[bad] = "failed"
    verdict[keep] = ok_verdict
    why = np.full(len(draws), "", dtype=object)
    why[~keep] = [f"no equilibrium: {w}" for w in pk["no_start_why"][~keep]]
    sub = why[keep]
    for i in bad:
        sub[i] = _fast_failure(int(status[i]), ps[i], preset.model)
    why[keep] = sub
    cols.update(long_stable=long_stable, lat_verdict=verdict, failed=why)
    return cols


def _fast_failure(status: int, p_row: np.ndarray, model: type) -> str:
    """Why a compiled run failed, in words; a run past its step budget names what made it stiff
    (:func:`~parachute.integrate.simulate.stiffness_note`: a two-body run's joint)."""
    from ...integrate import fast

    msg = f"compiled integration failed: {fast.STATUS_MESSAGES.get(status, status)}"
    if status == fast.STATUS_STEP_BUDGET:
        msg += stiffness_note(model, p_row)
    return msg


def percentiles(df: pd.DataFrame, q=(5, 50, 95)) -> pd.DataFrame:
    """Percentile table of the numeric summary columns (rows: percentiles).

    Parameters
    ----------
    df : pandas.DataFrame
        From :func:`run`.
    q : sequence of float
        Percentiles [%].

    Returns
    -------
    pandas.DataFrame
    """
    import pandas as pd

    cols = [c for c in SUMMARY_COLUMNS if c in df.columns and df[c].dtype.kind in "fi"]
    labels, table = _quantiles(df[cols].to_numpy(float), q)
    return pd.DataFrame(table, index=labels, columns=cols)


def _quantiles(values: np.ndarray, q) -> tuple[list, np.ndarray]:
    """Row labels (``p5``...) and the ``q`` percentiles [%] of each column of ``values``
    (shape ``(runs, columns)``), NaN left out, linear between order statistics (pandas'
    ``DataFrame.quantile`` and numpy's default): the one formula of :func:`percentiles`
    and :func:`montecarlo`."""
    import warnings

    fractions = np.asarray(q, dtype=float) / 100.0
    with warnings.catch_warnings():  # a column with no value (every run NaN) is NaN, silently
        warnings.simplefilter("ignore", RuntimeWarning)
        table = np.nanquantile(values, fractions, axis=0) if len(values) else np.full(
            (len(fractions), values.shape[1]), np.nan)  # fmt: skip
    return [f"p{round(v * 100)}" for v in fractions], np.atleast_2d(table)


def trajectories(draws, preset, runs=None, *, duration: float = 400.0, dt: float = 0.05,
                 rtol: float = 1e-8, atol: float = 1e-8) -> dict[int, pd.DataFrame]:  # fmt: skip
    """Dense trajectories (``Trajectory.to_frame`` columns) of some drawn runs (compiled).

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case the draws belong to.
    runs : sequence of int, optional
        Run labels (default all).
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        RK45 tolerances.

    Returns
    -------
    dict
        ``{run: DataFrame}``.

    Raises
    ------
    ValueError
        If ``runs`` names a label that ``draws`` does not have.
    TypeError
        If ``runs`` is not a sequence.
    DrawError
        If a run's integration fails (its cause an IntegrationError naming the status).
    """
    from ...integrate import fast
    from ...integrate.simulate import Trajectory

    preset = as_preset(preset)
    if runs is None:
        sel = draws
    else:
        if isinstance(runs, (str, bytes)) or not hasattr(runs, "__iter__"):
            raise TypeError(f"runs must be a sequence of run labels, got {runs!r}")
        runs = list(runs)
        missing = [r for r in runs if r not in draws.index]
        if missing:
            raise ValueError(f"runs: {missing[0]!r} is not a run label of draws "
                             f"(labels {draws.index.min()}..{draws.index.max()}, {len(draws)} runs)")  # fmt: skip
        sel = draws.loc[runs]
    y0s, ps, aps, eps, _ = pack_runs(sel, preset, preset.params, stability=False)
    out = {}
    for i, (run_id, row) in enumerate(sel.iterrows()):
        t, x, _, reason, status = fast.solve_one(y0s[i], ps[i], aps[i], eps[i], duration, dt, rtol, atol)
        if status != fast.STATUS_OK:  # a failed run is an error, never a short trajectory
            raise DrawError(int(run_id), IntegrationError(_fast_failure(int(status), ps[i], preset.model),
                                                          float(t[-1]) if len(t) else 0.0, y0s[i],
                                                          names=preset.model.state_names))  # fmt: skip
        changes = {k: float(v) for k, v in row.items() if k in _PARAM_NAMES + _own_fields(preset.params)}
        params = preset.params.replace(**changes) if changes else preset.params  # the draw's own
        tr = Trajectory(t, x, "ground" if reason else "duration", f"run {run_id}", params)
        out[int(run_id)] = tr.to_frame()
    return out


def omega_envelope(draws, preset, n_runs: int = 100, bin_m: float = 250.0, **kwargs) -> pd.DataFrame:
    """Ω percentiles against altitude over the first ``n_runs`` runs (compiled).

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
        The case the draws belong to.
    n_runs : int
        How many runs to fly densely.
    bin_m : float
        Altitude bin [m].
    **kwargs
        Passed to :func:`trajectories`.

    Returns
    -------
    pandas.DataFrame
        Index altitude bin centre [m]; columns p5, p50, p95 [deg/s].
    """
    import pandas as pd

    check_keywords("omega_envelope", kwargs, trajectories, taken=("draws", "preset", "runs"))
    frames = trajectories(draws, preset, draws.index[:n_runs], **kwargs)
    h = np.concatenate([f["h"].to_numpy() for f in frames.values()])
    om = np.concatenate([f["omega_deg_s"].to_numpy() for f in frames.values()])
    b = np.floor(h / bin_m) * bin_m + bin_m / 2
    g = pd.DataFrame({"h": b, "omega": om}).groupby("h")["omega"]
    return pd.DataFrame({"p5": g.quantile(0.05), "p50": g.quantile(0.5), "p95": g.quantile(0.95)})


#: Percentiles of :func:`montecarlo` come from a uniform sample of at most this many runs
#: (exact up to it); the fractions and counts are exact at any ``n``.
RESERVOIR = 1_000_000


@dataclass(frozen=True)
class MonteCarloSummary:
    """Streamed summary of a Monte Carlo ensemble (:func:`montecarlo`).

    Attributes
    ----------
    n : int
        Runs flown.
    seed : int
        The seed.
    ground_fraction : float
        Share of the runs that flew which reached the ground.
    long_stable_fraction : float
        Share of them whose start is longitudinally stable.
    lateral : dict
        Count of each lateral verdict among them.
    failed : int
        Draws recorded as failed (``on_error="record"``), left out of the rest.
    table : dict
        The percentiles of the numeric summaries as ``{column: {"p5": value, ...}}``
        (:attr:`percentiles` is the same as a frame).
    sample_size : int
        How many runs the percentiles are taken over (every run that flew, up to
        :data:`RESERVOIR`; a uniform sample of them beyond).
    first_failure : tuple of (int, str), optional
        The run label and reason of the first draw that failed, or None.
    """

    n: int
    seed: int
    ground_fraction: float
    long_stable_fraction: float
    lateral: dict
    failed: int
    table: dict
    sample_size: int
    first_failure: tuple | None = None

    @property
    def percentiles(self) -> pd.DataFrame:
        """:func:`percentiles` of the numeric summaries (rows p5, p50, p95), as a frame."""
        import pandas as pd

        return pd.DataFrame(self.table)


class _Reservoir:
    """A uniform sample of at most ``size`` rows of a stream (Algorithm R, a batch at a time)."""

    def __init__(self, size: int, width: int, rng: np.random.Generator):
        self.sample = np.empty((size, width))
        self.rng = rng  # the reservoir's own stream
        self.seen = 0

    def add(self, vals: np.ndarray) -> None:
        """Offer the rows ``vals``; the last write to a slot wins."""
        k = np.arange(self.seen, self.seen + len(vals))
        self.seen += len(vals)
        fill = k < len(self.sample)
        self.sample[k[fill]] = vals[fill]
        if (~fill).any():
            j = self.rng.integers(0, k[~fill] + 1)
            hit = j < len(self.sample)
            slots, rows = j[hit], vals[~fill][hit]
            last = len(slots) - 1 - np.unique(slots[::-1], return_index=True)[1]
            self.sample[slots[last]] = rows[last]

    def rows(self) -> np.ndarray:
        """The sample so far."""
        return self.sample[: min(self.seen, len(self.sample))]


def montecarlo(
    preset: Preset | str,
    n: int,
    seed: int,
    vary: dict[str, Distribution] | None = None,
    *,
    params: Parachute | None = None,
    defaults: bool = True,
    batch: int = 20_000,
    on_batch: Callable[[pd.DataFrame], None] | None = None,
    progress: Callable[[int, int], None] | None = None,
    **run_kwargs,
) -> MonteCarloSummary:
    """Draw and fly ``n`` runs in batches, keeping memory bounded whatever ``n``.

    Each batch is drawn from its own child of ``numpy.random.SeedSequence(seed)``
    (so the same ``seed``, ``n`` and ``batch`` give the same bits), flown by
    :func:`run`, summarized into exact counters and a uniform reservoir sample of at
    most :data:`RESERVOIR` runs for the percentiles, handed to ``on_batch`` (the CLI
    writes it to a Parquet file) and dropped.

    Parameters
    ----------
    preset : Preset or str
        The case.
    n : int
        Number of runs (> 0).
    seed : int
        Non-negative seed.
    vary : dict, optional
        Distributions (see :func:`draw`).
    params : Parachute, optional
        Nominal parameters (default the preset's).
    defaults : bool
        Start from :func:`default_vary`.
    batch : int
        Runs per batch (memory is about 2 kB per run of a batch).
    on_batch : callable, optional
        Called with each batch's :func:`run` frame (index: the global run number).
    progress : callable, optional
        ``progress(done, n)`` as runs finish.
    **run_kwargs
        Passed to :func:`run` (``duration``, ``dt``, ``method``, ``scheduler``,
        ``chunk``, ``on_error``...).

    Returns
    -------
    MonteCarloSummary

    Raises
    ------
    ValueError
        For bad arguments; :class:`VaryError` and :class:`DrawError` as :func:`draw`
        and :func:`run` raise them.

    Examples
    --------
    >>> s = montecarlo("mars-ringsail", 6, seed=1, duration=2.0, dt=0.5, batch=4)
    >>> s.n, s.sample_size, s.ground_fraction
    (6, 6, 0.0)
    """
    check_keywords("montecarlo", run_kwargs, _run, taken=("draws", "preset", "params", "progress"))
    _count(n, "n")
    _count(seed, "seed", 0)
    _count(batch, "batch")
    progress = _callback(progress)
    preset = as_preset(preset)
    n_batches = -(-int(n) // int(batch))
    children = np.random.SeedSequence(int(seed)).spawn(n_batches + 1)
    numeric = [c for c in RUN_COLUMNS if c != "ground"]
    reservoir = _Reservoir(min(int(n), RESERVOIR), len(numeric), np.random.default_rng(children[-1]))
    ground = stable = failed = seen = 0  # the counters cover the draws that flew
    lateral: dict = {}
    first_failure = None
    for b in range(n_batches):
        size = min(int(batch), int(n) - b * int(batch))
        d = _draw(preset, size, np.random.default_rng(children[b]), vary, params=params, defaults=defaults)
        d.ids = np.arange(seen, seen + size)

        def part_progress(done, total, _seen=seen):
            if progress is not None:
                progress(_seen + done, int(n))

        out = _run(d, preset, params=params, progress=part_progress, **run_kwargs)
        flew = out["failed"] == ""
        failed += size - int(flew.sum())
        if first_failure is None and not flew.all():
            i = int(np.flatnonzero(~flew)[0])
            first_failure = (int(d.ids[i]), str(out["failed"][i]))
        ground += int(out["ground"][flew].sum())
        stable += int(np.asarray(out["long_stable"], bool)[flew].sum())
        names, counts = np.unique(out["lat_verdict"][flew].astype(str), return_counts=True)
        for k, v in sorted(zip(names, counts), key=lambda kv: -kv[1]):  # most frequent first
            lateral[str(k)] = lateral.get(str(k), 0) + int(v)
        reservoir.add(np.column_stack([np.asarray(out[c], float)[flew] for c in numeric]))
        seen += size
        if on_batch is not None:
            on_batch(d.frame(out))
    rows = reservoir.rows()
    labels, table = _quantiles(rows, (5, 50, 95))
    flown = max(reservoir.seen, 1)
    return MonteCarloSummary(
        n=int(n), seed=int(seed), ground_fraction=ground / flown, long_stable_fraction=stable / flown,
        lateral=lateral, failed=failed, sample_size=len(rows), first_failure=first_failure,
        table={c: {r: float(table[i, j]) for i, r in enumerate(labels)} for j, c in enumerate(numeric)},
    )  # fmt: skip
