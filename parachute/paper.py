"""Every number the paper prints that the package reproduces, with its source.

The one table of printed values: the tests compare against it and the book's
scorecard (:mod:`parachute.scorecard`) is generated from it.

Each entry: (value as printed, number of decimals printed, source).  The tolerance
of a comparison is half a unit in the last printed digit, so an entry passes only
when our value rounds to the printed one.
"""

__all__ = ["PAPER", "INPUTS", "INPUT_ERRATA", "tolerance", "matches"]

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


#: Printed inputs: (value, source, preset, field).  ``field`` is a Parachute field or
#: ``initial.<name>`` for a preset's starting state.
INPUTS = {
    "table1.ct_alpha": (-0.1, "Table 1", "baseline", "ct_alpha"),
    "table1.ct_trim": (0.7, "Table 1", "baseline", "ct_trim"),
    "table1.cn_alpha": (0.4, "Table 1", "baseline", "cn_alpha"),
    "table1.diameter": (6.5, "Table 1", "baseline", "diameter"),
    "table1.gravity": (9.81, "Table 1", "baseline", "gravity"),
    "table1.k11": (0.25, "Table 1", "baseline", "k11"),
    "table1.k33": (0.4, "Table 1", "baseline", "k33"),
    "table1.mass": (105.8, "Table 1", "baseline", "mass"),
    "table1.z_cg": (7.587, "Table 1", "baseline", "z_cg"),
    "table1.alpha_trim_deg": (25, "Table 1", "baseline", "alpha_trim_deg"),
    "table1.density": (1.225, "Table 1", "baseline", "density"),
    "table3.u": (-3, "Table 3", "eaton-comparison", "initial.u"),
    "table3.w": (5, "Table 3", "eaton-comparison", "initial.w"),
    "table3.theta_deg": (30, "Table 3", "eaton-comparison", "initial.theta_deg"),
    "table4.mass": (3354, "Table 4", "mars-ringsail", "mass"),
    "table4.iyy": (7.470e6, "Table 4", "mars-ringsail", "iyy"),
    "table4.izz": (5040.5, "Table 4", "mars-ringsail", "izz"),
    "table4.first_moment": (1.575e5, "Table 4", "mars-ringsail", "first_moment"),
    "table4.z_cg": (-9.186, "Table 4", "mars-ringsail", "z_cg"),
    "table4.diameter": (14.944, "Table 4", "mars-ringsail", "diameter"),
    "table5.alpha_trim_deg": (8.90, "Table 5", "mars-ringsail", "alpha_trim_deg"),
    "table5.cn_alpha": (0.00483, "Table 5", "mars-ringsail", "cn_alpha"),
    "table5.ct_trim": (0.636, "Table 5", "mars-ringsail", "ct_trim"),
    "table5.ct_alpha": (0.00582, "Table 5", "mars-ringsail", "ct_alpha"),
    "table6.a": (12.3, "Table 6", "-", "a"),
    "table6.c": (16.6, "Table 6", "-", "c"),
    "table6.k11_used": (0.398, "Table 6", "mars-ringsail", "k11"),
    "table6.k33_used": (0.468, "Table 6", "mars-ringsail", "k33"),
    "table7.u": (35, "Table 7", "mars-ringsail", "initial.u"),
    "table7.v": (20, "Table 7", "mars-ringsail", "initial.v"),
    "table7.w": (405, "Table 7", "mars-ringsail", "initial.w"),
    "table7.phi_deg": (0.5, "Table 7", "mars-ringsail", "initial.phi_deg"),
    "table7.theta_deg": (50, "Table 7", "mars-ringsail", "initial.theta_deg"),
    "table7.h": (8000, "Table 7", "mars-ringsail", "initial.h"),
}

#: Printed inputs the presets deliberately do not use as printed, and why.
INPUT_ERRATA = {
    "table4.z_cg": "inconsistent with K_1/m = 46.96 m and with I_yy; preset uses K_1/m",
}
