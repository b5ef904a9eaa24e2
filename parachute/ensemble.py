"""Monte Carlo ensembles over the uncertain parameters (apparent inertia above all).

:func:`draw` samples parameter sets and initial states from stated distributions
with a seeded ``numpy.random.Generator``; :func:`run` flies them (compiled fast path
by default, ``solve_ivp`` RK45 reference path on request, a Dask cluster with
``scheduler=``) and returns one row of summaries per run.

Distributions are written ``uniform(A,B)`` or ``normal(MU,SIGMA)``.  Names are
fields of :class:`~parachute.params.Parachute`, ``density_scale`` (multiplies the
atmosphere's density everywhere) and initial-state values (``u v w`` [m/s],
``p q r`` [rad/s], ``phi_deg theta_deg psi_deg``, ``h`` [m]), which replace the
preset's starting value.
"""

from __future__ import annotations

import dataclasses
import math
import re
import sys
from dataclasses import dataclass

import numpy as np
import pandas as pd

from .aero import DEG
from .dynamics import IDX, Model
from .params import Parachute
from .presets import Preset, get_preset
from .simulate import DISTURBANCES, initial_state, simulate

__all__ = [
    "Distribution",
    "parse_distribution",
    "parse_vary",
    "default_vary",
    "draw",
    "run",
    "percentiles",
    "omega_envelope",
    "trajectories",
    "SUMMARY_COLUMNS",
]

#: Per-run summary columns of :func:`run`.
SUMMARY_COLUMNS = (
    "t_ground", "ground", "V_ground", "cone_deg_max", "omega_deg_s_min", "omega_deg_s_p5",
    "omega_deg_s_median", "omega_deg_s_p95", "omega_deg_s_max", "long_stable", "lat_verdict",
)  # fmt: skip

_STATE_NAMES = tuple(n for n in DISTURBANCES)
_PARAM_NAMES = tuple(f.name for f in dataclasses.fields(Parachute) if f.name != "first_moment")


@dataclass(frozen=True)
class Distribution:
    """``uniform(a, b)`` or ``normal(a = mean, b = standard deviation)``."""

    kind: str
    a: float
    b: float

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws from ``rng``."""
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

    Raises
    ------
    ValueError
        For another form, numbers that do not parse, B < A, or SIGMA < 0.
    """
    m = _DIST.match(text)
    if not m:
        raise ValueError(
            f"--vary {name}: {text!r} is not a distribution; use uniform(A,B) or normal(MU,SIGMA)"
        )
    kind = m.group(1)
    try:
        a, b = float(m.group(2)), float(m.group(3))
    except ValueError:
        raise ValueError(f"--vary {name}: {text!r} holds a value that is not a number") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise ValueError(f"--vary {name}: {text!r} must have finite numbers")
    if kind == "uniform" and b < a:
        raise ValueError(f"--vary {name}: uniform({a:g},{b:g}) has a negative width (B < A)")
    if kind == "normal" and b < 0:
        raise ValueError(f"--vary {name}: normal({a:g},{b:g}) has a negative sigma")
    return Distribution(kind, a, b)


def parse_vary(items) -> dict[str, Distribution]:
    """``["NAME=dist(...)", ...]`` to ``{name: Distribution}`` (raises ValueError)."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"--vary expects NAME=uniform(A,B) or NAME=normal(MU,SIGMA), got {item!r}")
        name, spec = (s.strip() for s in item.split("=", 1))
        known = _PARAM_NAMES + ("density_scale",) + _STATE_NAMES
        if name not in known:
            raise ValueError(f"--vary: unknown name {name!r}; known: {', '.join(known)}")
        out[name] = parse_distribution(spec, name)
    return out


def default_vary(preset: Preset) -> dict[str, Distribution]:
    """The stated default spread around a preset.

    ``ai_scale`` uniform(0.2, 1.0) (the paper: coefficients range 0.2-1 across
    studies, here as a common scale); ``k11``, ``k33``, ``cn_alpha`` normal with 10 %
    sigma; ``density_scale`` uniform(0.8, 1.2); ``phi_deg``, ``theta_deg`` normal
    about the start with 1° and 2°; ``p``, ``q``, ``r`` normal(0, 0.02 rad/s).
    """
    p = preset.params
    start = preset.initial
    return {
        "ai_scale": Distribution("uniform", 0.2, 1.0),
        "k11": Distribution("normal", p.k11, 0.1 * p.k11),
        "k33": Distribution("normal", p.k33, 0.1 * p.k33),
        "cn_alpha": Distribution("normal", p.cn_alpha, 0.1 * abs(p.cn_alpha)),
        "density_scale": Distribution("uniform", 0.8, 1.2),
        "phi_deg": Distribution("normal", start.get("phi_deg", 0.0), 1.0),
        "theta_deg": Distribution("normal", start.get("theta_deg", 0.0), 2.0),
        "p": Distribution("normal", 0.0, 0.02),
        "q": Distribution("normal", 0.0, 0.02),
        "r": Distribution("normal", 0.0, 0.02),
    }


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
        For n <= 0 or a distribution that gives invalid parameters (the message
        names the field and the offending value).
    """
    preset = get_preset(preset) if isinstance(preset, str) else preset
    if not (isinstance(n, (int, np.integer)) and n > 0):
        raise ValueError(f"n must be a positive integer, got {n!r}")
    rng = seed if isinstance(seed, np.random.Generator) else np.random.default_rng(seed)
    dists = dict(default_vary(preset)) if defaults else {}
    dists.update(vary or {})
    base = preset.params if params is None else params
    for name, d in dists.items():  # a range that gives invalid parameters fails up front
        if name in _PARAM_NAMES and d.kind == "uniform":
            for v in d.bounds():
                if (why := _invalid(base, name, v)) is not None:
                    raise ValueError(f"--vary {name}={d}: {why}")
        if name == "density_scale" and d.bounds()[0] <= 0 and d.kind == "uniform":
            raise ValueError(f"--vary density_scale={d}: density_scale must be > 0")
    cols = {name: d.sample(rng, n) for name, d in dists.items()}
    df = pd.DataFrame(cols, index=pd.RangeIndex(n, name="run"))
    for name in df.columns:
        if name in _PARAM_NAMES:
            for v in df[name]:
                if (why := _invalid(base, name, v)) is not None:
                    raise ValueError(f"--vary {name}={dists[name]}: draw {v!r} is not a valid {name} ({why})")
        if name == "density_scale" and (df[name] <= 0).any():
            raise ValueError(f"--vary density_scale={dists[name]}: draws must be > 0")
    return df


def _invalid(base, name, v) -> str | None:
    """Why ``name = v`` is not a valid parameter, or None."""
    try:
        base.replace(**{name: float(v)})
    except ValueError as exc:
        return str(exc)
    return None


def _setup(preset: Preset, base: Parachute, row: pd.Series):
    """Parameters, environment and initial state of one drawn run."""
    changes = {k: float(v) for k, v in row.items() if k in _PARAM_NAMES}
    params = base.replace(**changes) if changes else base
    scale = float(row.get("density_scale", 1.0))
    env = preset.environment(params)
    x0 = initial_state(preset, params)
    for name in _STATE_NAMES:  # drawn initial values replace the preset's
        if name in row:
            deg = name.endswith("_deg")
            x0[IDX[name.removesuffix("_deg")]] = float(row[name]) * (DEG if deg else 1.0)
    return params, env, scale, x0


def _start_stability(params: Parachute, scale: float) -> tuple[bool, str]:
    from .equilibrium import NoEquilibriumError, eaton_equilibrium
    from .linear import appendix_a
    from .stability import lateral_verdict

    p = params.replace(density=params.density * scale)
    try:
        eq = eaton_equilibrium(p)
    except NoEquilibriumError:
        return False, "no-glide"
    long_ok = bool(np.max(np.linalg.eigvals(appendix_a(eq).a_long).real) < 0)
    return long_ok, lateral_verdict(eq)


def _fast_arrays(preset: Preset, base: Parachute, draws: pd.DataFrame, stability: bool = True):
    from . import fast, kernel
    from .aero import PolynomialAero

    n = len(draws)
    y0s, ps, aps, eps = np.empty((n, 12)), np.empty((n, kernel.N_PARAMS)), np.empty((n, 4)), np.empty((n, 6))
    stab = []
    for i, (_, row) in enumerate(draws.iterrows()):
        params, env, scale, x0 = _setup(preset, base, row)
        y0s[i] = x0
        ps[i] = kernel.pack(params)
        aps[i] = fast.aero_vector(PolynomialAero.from_params(params))
        eps[i] = fast.env_vector(env, scale)
        if stability:
            stab.append(_start_stability(params, scale))
    return y0s, ps, aps, eps, stab


def _chunk_fast(args):
    """Worker entry (local or Dask): compiled summaries of one chunk."""
    from . import fast

    y0s, ps, aps, eps, duration, dt, rtol, atol = args
    return fast.solve_many(y0s, ps, aps, eps, duration, dt, rtol, atol)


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
    progress: bool | None = None,
) -> pd.DataFrame:
    """Fly every drawn run and summarize it.

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
    params : Parachute, optional
        Nominal parameters the draws modify (default the preset's).
    duration, dt : float
        Longest run and output interval [s].
    rtol, atol : float
        Integration tolerances (both paths use RK45 at these tolerances).
    method : {"fast", "reference"}
        Compiled path (numba) or ``solve_ivp`` RK45 one run at a time.
    scheduler : str, optional
        Address of a Dask scheduler; chunks of the fast path are sent there.
    chunk : int
        Runs per chunk (progress granularity and Dask task size).
    progress : bool, optional
        Progress bar on stderr (default: when stderr is a terminal).

    Returns
    -------
    pandas.DataFrame
        The draws joined with :data:`SUMMARY_COLUMNS`.
    """
    preset = get_preset(preset) if isinstance(preset, str) else preset
    base = preset.params if params is None else params
    if method not in ("fast", "reference"):
        raise ValueError(f"method must be 'fast' or 'reference', got {method!r}")
    if progress is None:
        progress = sys.stderr.isatty()
    from tqdm import tqdm

    bar = tqdm(total=len(draws), unit="run", desc="montecarlo", file=sys.stderr, disable=not progress)
    try:
        if method == "reference":
            rows, stab = [], []
            for _, row in draws.iterrows():
                params, env, scale, x0 = _setup(preset, base, row)
                if scale != 1.0:
                    env = _scaled_env(env, scale)
                tr = simulate(Model(params, None, env), x0, duration, dt, rtol=rtol, atol=atol,
                              method="RK45", progress=False)  # fmt: skip
                om = tr.omega / DEG
                rows.append([tr.t[-1], float(tr.reason == "ground"), tr.V[-1], np.max(tr.cone) / DEG,
                             om.min(), np.percentile(om, 5), np.median(om), np.percentile(om, 95), om.max()])  # fmt: skip
                stab.append(_start_stability(params, scale))
                bar.update(1)
            summ = np.array(rows)
        else:
            y0s, ps, aps, eps, stab = _fast_arrays(preset, base, draws)
            parts = [
                (y0s[i : i + chunk], ps[i : i + chunk], aps[i : i + chunk], eps[i : i + chunk], duration, dt, rtol, atol)
                for i in range(0, len(draws), chunk)
            ]
            if scheduler:
                from dask.distributed import Client, as_completed

                with Client(scheduler) as client:
                    futs = client.map(_chunk_fast, parts, pure=False)
                    order = {f.key: i for i, f in enumerate(futs)}
                    res = [None] * len(parts)
                    for fut in as_completed(futs):
                        res[order[fut.key]] = fut.result()
                        bar.update(len(res[order[fut.key]]))
            else:
                res = []
                for part in parts:
                    res.append(_chunk_fast(part))
                    bar.update(len(part[0]))
            summ = np.vstack(res)
            bad = summ[:, 9] != 0
            if bad.any():
                i = int(np.nonzero(bad)[0][0])
                from .simulate import IntegrationError

                raise IntegrationError(f"compiled run {i} failed (status {int(summ[i, 9])})",
                                       float(summ[i, 0]), y0s[i])  # fmt: skip
            summ = summ[:, :9]
    finally:
        bar.close()
    out = draws.copy()
    for j, col in enumerate(SUMMARY_COLUMNS[:9]):
        out[col] = summ[:, j]
    out["ground"] = out["ground"].astype(bool)
    out["long_stable"] = [s[0] for s in stab]
    out["lat_verdict"] = [s[1] for s in stab]
    return out


def _scaled_env(env, scale: float):
    from .environment import ConstantDensity, Environment, ExponentialAtmosphere

    atm = env.atmosphere
    if isinstance(atm, ConstantDensity):
        atm = ConstantDensity(atm.rho * scale)
    elif isinstance(atm, ExponentialAtmosphere):
        atm = ExponentialAtmosphere(atm.rho0 * scale, atm.scale_height, atm.source)
    else:
        raise ValueError(f"density_scale is not supported for {type(atm).__name__}")
    return Environment(atm, env.gravity)


def percentiles(df: pd.DataFrame, q=(5, 50, 95)) -> pd.DataFrame:
    """Percentile table of the numeric summary columns (rows: percentiles)."""
    cols = [c for c in SUMMARY_COLUMNS if c in df.columns and df[c].dtype.kind in "fi"]
    return df[cols].quantile(np.asarray(q) / 100.0).rename(index=lambda v: f"p{round(v * 100)}")


def trajectories(draws, preset, runs=None, *, duration: float = 400.0, dt: float = 0.05,
                 rtol: float = 1e-8, atol: float = 1e-8) -> dict[int, pd.DataFrame]:  # fmt: skip
    """Dense trajectories (``Trajectory.to_frame`` columns) of some drawn runs (compiled).

    Parameters
    ----------
    draws : pandas.DataFrame
        From :func:`draw`.
    preset : Preset or str
    runs : sequence of int, optional
        Run labels (default all).

    Returns
    -------
    dict
        ``{run: DataFrame}``.
    """
    from . import fast
    from .simulate import Trajectory

    preset = get_preset(preset) if isinstance(preset, str) else preset
    sel = draws if runs is None else draws.loc[list(runs)]
    y0s, ps, aps, eps, _ = _fast_arrays(preset, preset.params, sel, stability=False)
    out = {}
    for i, run_id in enumerate(sel.index):
        t, x, _, reason, _ = fast.solve_one(y0s[i], ps[i], aps[i], eps[i], duration, dt, rtol, atol)
        tr = Trajectory(t, x, "ground" if reason else "duration", f"run {run_id}", preset.params)
        out[int(run_id)] = tr.to_frame()
    return out


def omega_envelope(draws, preset, n_runs: int = 100, bin_m: float = 250.0, **kwargs) -> pd.DataFrame:
    """Ω percentiles against altitude over the first ``n_runs`` runs (compiled).

    Returns
    -------
    pandas.DataFrame
        Index altitude bin centre [m]; columns p5, p50, p95 [deg/s].
    """
    frames = trajectories(draws, preset, draws.index[:n_runs], **kwargs)
    h = np.concatenate([f["h"].to_numpy() for f in frames.values()])
    om = np.concatenate([f["omega_deg_s"].to_numpy() for f in frames.values()])
    b = np.floor(h / bin_m) * bin_m + bin_m / 2
    g = pd.DataFrame({"h": b, "omega": om}).groupby("h")["omega"]
    return pd.DataFrame({"p5": g.quantile(0.05), "p50": g.quantile(0.5), "p95": g.quantile(0.95)})
