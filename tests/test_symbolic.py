"""The sympy derivation backs the errata and the lateral proof."""

import sympy as sp

from parachute import symbolic as sy


def test_corrected_eq7_8_equal_kirchhoff():
    lhs = sy.kirchhoff_lhs()
    fixed = sy.paper_eq7_8(corrected=True)
    for i in range(5):
        assert sp.expand(lhs[i] - fixed[i]) == 0


def test_cn0_from_equilibrium():
    a11, a33 = sy.SYMBOLS["A_11"], sy.SYMBOLS["A_33"]
    u0, w0, zc = sp.symbols("u_0 w_0 z_CG", real=True)
    assert sp.simplify(sy.equilibrium_cn0_qs() + (a33 - a11) * u0 * w0 / zc) == 0


def test_lateral_null_vector():
    assert all(e == 0 for e in sy.lateral_null_residual())


def test_lateral_trace_factor():
    """trace(A_lat) = w0 (A33 - A11)(Ixx + A55) / (z_CG det): the sign of A33 - A11."""
    a, s = sy.lateral_matrix()
    assert sp.simplify(a.trace() - sy.lateral_trace()) == 0
    k = sy.K1 + sy.A15
    det = (sy.m + sy.A11) * (sy.Ixx + sy.A55) - k**2
    expected = s["w_0"] * (sy.A33 - sy.A11) * (sy.Ixx + sy.A55) / (s["z_CG"] * det)
    assert sp.simplify(sy.lateral_trace() - expected) == 0


def test_lateral_minor_sum_closed_form():
    assert sp.simplify(sy.lateral_minor_sum() - sy.lateral_minor_sum_closed_form()) == 0


def test_lateral_block_determinant_vanishes():
    a, _ = sy.lateral_matrix()
    assert sp.simplify(a.extract([0, 1, 3], [0, 1, 3]).det()) == 0
