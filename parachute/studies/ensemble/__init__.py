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


The parts: :mod:`.distributions`, :mod:`.sampling`, :mod:`.packing`, :mod:`.flights`,
:mod:`.summaries`, :mod:`.streaming`.
"""

from .distributions import VaryError, DrawError, Distribution, parse_distribution, parse_vary, default_vary
from .sampling import draw, check_vary
from .packing import pack_runs
from .flights import SUMMARY_COLUMNS, run, run_model
from .summaries import percentiles, trajectories, omega_envelope
from .streaming import RESERVOIR, MonteCarloSummary, montecarlo

# The data of the parts, bound here again with their doc-comments so that the API page
# documents them under this package's name (autodoc reads doc-comments of assignments only).

#: Per-run summary columns of :func:`run`: those of
#: :func:`parachute.integrate.simulate.summarize`, the start's stability and why a run failed.
SUMMARY_COLUMNS = SUMMARY_COLUMNS  # noqa: PLW0127 - from .flights

#: Percentiles of :func:`montecarlo` come from a uniform sample of at most this many runs
#: (exact up to it); the fractions and counts are exact at any ``n``.
RESERVOIR = RESERVOIR  # noqa: PLW0127 - from .streaming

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
