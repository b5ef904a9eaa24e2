"""parachute: Eaton's 6-DoF parachute model with apparent inertia.

Reproduces "Parachute Dynamic Stability and the Effects of Apparent Inertia":
equilibrium glide (Eqs. 14-17), small-disturbance stability (Appendix A), the
ellipsoid estimate of apparent inertia (Eqs. 26-30) and nonlinear simulations.

The names below are loaded on first use (PEP 562), so ``import parachute`` costs
little more than ``import numpy``; each submodule documents its own ``__all__``.
"""

import importlib

__version__ = "0.1.0"

#: Top-level name -> submodule that defines it.
_EXPORTS = {
    "Parachute": "params", "load_toml": "params", "save_toml": "io",
    "PRESETS": "presets", "get_preset": "presets",
    "PolynomialAero": "aero", "TabulatedAero": "aero", "NoAero": "aero", "AeroModel": "aero",
    "Model": "dynamics", "STATE": "dynamics", "Environment": "environment",
    "Equilibrium": "equilibrium", "NoEquilibriumError": "equilibrium",
    "eaton_equilibrium": "equilibrium", "white_wolf_equilibrium": "equilibrium",
    "apparent_inertia": "inertia", "mass_matrix": "inertia", "ellipsoid_estimate": "inertia",
    "lamb_coefficients": "inertia", "analyze": "stability", "simulate": "simulate",
    "Trajectory": "simulate",
}  # fmt: skip

__all__ = list(_EXPORTS)


def __getattr__(name: str):
    if name in _EXPORTS:
        value = getattr(importlib.import_module(f".{_EXPORTS[name]}", __name__), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_EXPORTS))
