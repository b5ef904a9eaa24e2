"""parachute: Eaton's 6-DoF parachute model with apparent inertia.

Reproduces "Parachute Dynamic Stability and the Effects of Apparent Inertia":
equilibrium glide (Eqs. 14-17), small-disturbance stability (Appendix A), the
ellipsoid estimate of apparent inertia (Eqs. 26-30) and nonlinear simulations.
"""

__version__ = "0.1.0"

from .aero import NoAero, PolynomialAero, TabulatedAero
from .dynamics import STATE, Model
from .environment import Environment
from .equilibrium import Equilibrium, NoEquilibriumError, eaton_equilibrium, white_wolf_equilibrium
from .inertia import apparent_inertia, ellipsoid_estimate, lamb_coefficients, mass_matrix
from .io import save_toml
from .params import Parachute, load_toml
from .presets import PRESETS, get_preset

__all__ = [
    "Parachute", "load_toml", "save_toml", "PRESETS", "get_preset",
    "PolynomialAero", "TabulatedAero", "NoAero", "Model", "STATE", "Environment",
    "Equilibrium", "NoEquilibriumError", "eaton_equilibrium", "white_wolf_equilibrium",
    "apparent_inertia", "mass_matrix", "ellipsoid_estimate", "lamb_coefficients",
]  # fmt: skip
