"""Every number the paper prints that the package reproduces, with its source.

The one table of printed values: the tests compare against it and the book's
scorecard (:mod:`parachute.scorecard`) is generated from it.

Each entry: (value as printed, number of decimals printed, source).  The tolerance
of a comparison is half a unit in the last printed digit, so an entry passes only
when our value rounds to the printed one.
"""

__all__ = ["PAPER", "tolerance", "matches"]

PAPER = {
    # Table 2, equilibrium state for the baseline parameters (Table 1, rho = 1.225)
    "table2.white_wolf.u": (3.610, 3, "Table 2"),
    "table2.white_wolf.w": (7.741, 3, "Table 2"),
    "table2.white_wolf.V": (8.541, 3, "Table 2"),
    "table2.white_wolf.alpha_deg": (25, 0, "Table 2"),
    "table2.white_wolf.theta_deg": (0, 0, "Table 2"),
    "table2.eaton.u": (3.539, 3, "Table 2"),
    "table2.eaton.w": (7.646, 3, "Table 2"),
    "table2.eaton.V": (8.425, 3, "Table 2"),
    "table2.eaton.alpha_deg": (24.836, 3, "Table 2"),
    "table2.eaton.theta_deg": (5.209, 3, "Table 2"),
    # Table 6, ellipsoid estimate for the ringsail (a = 12.3 m, c = 16.6 m)
    "table6.K11": (0.398, 3, "Table 6"),
    "table6.K33": (0.468, 3, "Table 6"),
    # Section IV.B: minimum C_N_alpha at rho = 1 kg/m^3 (depends on the gap values)
    "sec4.cn_alpha_min": (0.012, 3, "Section IV.B text"),
    # Section IV.B, Fig. 11: pitching limit cycle amplitude (depends on the gap values)
    "fig11.theta_amplitude_deg": (35.7, 1, "Section IV.B text, Fig. 11"),
}


def tolerance(key: str) -> float:
    """Half a unit in the last printed digit of ``PAPER[key]``."""
    _, decimals, _ = PAPER[key]
    return 0.5 * 10.0 ** (-decimals)


def matches(key: str, ours: float) -> bool:
    """True when ``ours`` rounds to the printed value (within half a last digit)."""
    value = PAPER[key][0]
    return abs(ours - value) <= tolerance(key) + 1e-12
