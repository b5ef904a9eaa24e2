"""The sympy derivation: Kirchhoff's equations with the axisymmetric tensor, the
paper's Eqs. (7)-(8) as printed, their errata, and the lateral-stability proof;
then the two-body (9-DoF) equations of :mod:`parachute.core.kernel9` derived afresh, and
the 6-DoF equations in a steady wind (:mod:`.wind`, for :func:`parachute.core.kernel.rhs_wind`).

Nothing numerical depends on this module; it is the evidence for the errata in
``book/assumptions.md`` and for the two-body kernel, and is exercised by
``tests/test_symbolic.py``, the model notebook and the two-body chapter.

The two-body derivation starts from the kinetic energy of canopy, fluid and
payload (:func:`two_body_kinetic_energy`), with R12 left as nine free symbols:
its Hessian in ν = (v, ω1, ω2) is the mass matrix, Hamel's equations on
SE(3) × SO(3) give the forcing, the spring potential's variation the joint
torque, and the total energy's rate the power balance.  :func:`two_body_gaps`
measures all of them against the kernel at a state.

The inflating canopy's equations (:mod:`parachute.core.kernel_open`) take the rigid
derivation with a time-varying tensor M(t) = B + s(t) A: the impulse's rate through s(t)
is the term Ṁ ν that the paper leaves out (:func:`omitted_term`); :func:`inflating_gaps`
measures the kernel against them.

The parts: :mod:`.rigid`, :mod:`.twobody`, :mod:`.wind`, :mod:`.inflating`.
"""

from .rigid import (
    SYMBOLS, generalized_mass_matrix, kirchhoff_lhs, paper_eq7_8, eq7_8_errata, kinetic_energy, lateral_trace,
    lateral_matrix, lateral_null_residual, lateral_minor_sum, lateral_minor_sum_closed_form, equilibrium_cn0_qs,
)  # fmt: skip
from .inflating import (
    inflating_mass_matrix, inflating_kirchhoff_lhs, omitted_term, inflating_gaps, two_body_omitted_term,
    two_body_inflating_gaps,
)  # fmt: skip
from .rigid import t, m, A11, A33, A55, A15, K1, Ixx, Iyy, Izz, u, v, w, p, q, r, ud, vd, wd, pd, qd, rd  # the symbols
from .twobody import (
    TWO_BODY_PARAMS, two_body_symbols, two_body_rotations, two_body_kinetic_energy, two_body_mass_matrix,
    joint_potential, joint_spring_force, joint_spring_residual, two_body_forcing, two_body_energy, two_body_gaps,
)  # fmt: skip
from .wind import WIND_SYMBOLS, wind_kirchhoff_lhs, wind_galilean_residual, wind_rhs_gap

# The data of the parts, bound here again with their doc-comments so that the API page
# documents them under this package's name (autodoc reads doc-comments of assignments only).

#: The symbols, by name, for callers that build on the derivation.
SYMBOLS = SYMBOLS  # noqa: PLW0127 - from .rigid

#: The wind's symbols (:mod:`.wind`): its body-axes components and their rates.
WIND_SYMBOLS = WIND_SYMBOLS  # noqa: PLW0127 - from .wind

#: The kernel's parameter order (:mod:`parachute.core.kernel9`); ``a_ij`` is A_ij / ρ.
TWO_BODY_PARAMS = TWO_BODY_PARAMS  # noqa: PLW0127 - from .twobody

__all__ = [
    "SYMBOLS",
    "generalized_mass_matrix",
    "kirchhoff_lhs",
    "paper_eq7_8",
    "eq7_8_errata",
    "kinetic_energy",
    "lateral_trace",
    "lateral_matrix",
    "lateral_null_residual",
    "lateral_minor_sum",
    "lateral_minor_sum_closed_form",
    "equilibrium_cn0_qs",
    "TWO_BODY_PARAMS",
    "two_body_symbols",
    "two_body_rotations",
    "two_body_kinetic_energy",
    "two_body_mass_matrix",
    "joint_potential",
    "joint_spring_force",
    "joint_spring_residual",
    "two_body_forcing",
    "two_body_energy",
    "two_body_gaps",
    "WIND_SYMBOLS",
    "wind_kirchhoff_lhs",
    "wind_galilean_residual",
    "wind_rhs_gap",
    "inflating_mass_matrix",
    "inflating_kirchhoff_lhs",
    "omitted_term",
    "inflating_gaps",
    "two_body_omitted_term",
    "two_body_inflating_gaps",
]
