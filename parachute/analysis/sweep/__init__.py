"""Batched stability: equilibria, A_long, A_lat and the C_Nα boundary of many parameter sets.

Sweeps (Figs. 6-7, the stability atlas, Monte Carlo set-up, Sobol' samples) need
thousands of parameter sets; here every result is written once, on arrays of N sets,
and the one-set API is its case N = 1: :func:`parachute.analysis.equilibrium.eaton_equilibrium`,
:func:`parachute.analysis.stability.min_cn_alpha`, :func:`~parachute.analysis.stability.lateral_criterion`
and :func:`~parachute.analysis.stability.lateral_margin` call the functions here (or
:func:`parachute.analysis.equilibrium.eaton_glides`) with one set.

* **Equilibrium** (Eqs. 14-17): :func:`parachute.analysis.equilibrium.eaton_glides`.
* **Linearization**: Appendix A's Eqs. (32)-(40) from
  :func:`parachute.analysis.linear.appendix_a_long` and :func:`~parachute.analysis.linear.appendix_a_lat`,
  which :func:`parachute.analysis.linear.appendix_a` calls for one set.
* **Eigenvalues**: ``numpy.linalg.eigvals`` on stacked 4x4 matrices for A_long; for
  A_lat the characteristic polynomial is λ³ (λ² − T λ + c₂) (three zero
  eigenvalues), so the live pair comes in closed form from T = tr A_lat and c₂
  (:func:`lateral_c2`).
* **Boundary** (minimum C_Nα): a geometric scan brackets the first + → − crossing of
  max Re λ(A_long), and ``scipy.optimize.elementwise.find_root`` (Chandrupatla's
  method) refines every bracket at once, to an absolute tolerance on C_Nα.

SI units and radians inside; the C_Nα values are per degree, like the
:class:`~parachute.model.params.Parachute` field they stand for.

The parts: :mod:`.batch`, :mod:`.matrices`, :mod:`.boundary`.
"""

from .batch import FIELDS, ParameterBatch
from .matrices import EquilibriumBatch, equilibria, long_matrices, lat_matrices, lateral_pair, lateral_rules, lateral_c2
from .boundary import StabilityBatch, max_real_long_many, min_cn_alpha_many, analyze_many

# The data of the parts, bound here again with their doc-comments so that the API page
# documents them under this package's name (autodoc reads doc-comments of assignments only).

#: The numeric fields of :class:`~parachute.model.params.Parachute`, in declaration order.
FIELDS = FIELDS  # noqa: PLW0127 - from .batch

__all__ = [
    "FIELDS",
    "ParameterBatch",
    "EquilibriumBatch",
    "StabilityBatch",
    "equilibria",
    "long_matrices",
    "lat_matrices",
    "lateral_pair",
    "lateral_rules",
    "lateral_c2",
    "max_real_long_many",
    "min_cn_alpha_many",
    "analyze_many",
]
