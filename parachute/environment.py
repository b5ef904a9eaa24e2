"""Atmospheres (density against altitude) and gravity models.

All functions take altitude h [m] above the reference surface and return SI values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol

__all__ = [
    "Atmosphere",
    "ConstantDensity",
    "ExponentialAtmosphere",
    "EarthStandardAtmosphere",
    "Gravity",
    "ConstantGravity",
    "InverseSquareGravity",
    "Environment",
    "MARS_ATMOSPHERE",
    "MARS_GRAVITY",
    "MARS_GM",
    "MARS_RADIUS",
    "EARTH_GRAVITY",
]

#: Mars GM [m^3/s^2] and volumetric mean radius [m]: NASA NSSDC Mars Fact Sheet
#: (D. R. Williams), GM = 42 828.37 km^3/s^2, R = 3389.5 km.
MARS_GM = 4.282837e13
MARS_RADIUS = 3.3895e6


class Atmosphere(Protocol):
    """Density as a function of altitude."""

    def density(self, h: float) -> float:  # pragma: no cover - protocol
        """Density at altitude ``h`` [m], in kg/m^3."""


class Gravity(Protocol):
    """Gravitational acceleration as a function of altitude."""

    def acceleration(self, h: float) -> float:  # pragma: no cover - protocol
        """Magnitude of gravity at altitude ``h`` [m], in m/s^2."""


@dataclass(frozen=True)
class ConstantDensity:
    """Uniform density rho [kg/m^3] (the paper's Section IV runs use 1 kg/m^3)."""

    rho: float

    def __post_init__(self):
        if not self.rho > 0:
            raise ValueError(f"rho must be > 0, got {self.rho!r}")

    def density(self, h: float) -> float:
        """Density [kg/m^3], the same at every altitude."""
        return self.rho


@dataclass(frozen=True)
class ExponentialAtmosphere:
    """rho(h) = rho0 exp(-h / H).

    Parameters
    ----------
    rho0 : float
        Surface density [kg/m^3].
    scale_height : float
        H [m].
    source : str
        Where the two numbers come from.
    """

    rho0: float
    scale_height: float
    source: str = ""

    def __post_init__(self):
        if not self.rho0 > 0:
            raise ValueError(f"rho0 must be > 0, got {self.rho0!r}")
        if not self.scale_height > 0:
            raise ValueError(f"scale_height must be > 0, got {self.scale_height!r}")

    def density(self, h: float) -> float:
        """Density at altitude ``h`` [m], in kg/m^3."""
        return self.rho0 * math.exp(-h / self.scale_height)


#: Mars: surface density 0.020 kg/m^3 and scale height 11.1 km, NASA NSSDC Mars
#: Fact Sheet.  The paper says only "an exponential Mars density model".
MARS_ATMOSPHERE = ExponentialAtmosphere(
    rho0=0.020, scale_height=11_100.0, source="NASA NSSDC Mars Fact Sheet"
)


class EarthStandardAtmosphere:
    """ICAO/ISA standard atmosphere (1993; identical to US 1976 below 32 km).

    Uses the maintained ``ambiance`` package (valid from -5 km to 81 km).
    """

    source = "ICAO Standard Atmosphere 1993 via the ambiance package"

    def __init__(self):
        from ambiance import Atmosphere as _Atm

        self._atm = _Atm

    def density(self, h: float) -> float:
        """Density at geometric altitude ``h`` [m], in kg/m^3."""
        if not -5000.0 <= h <= 81_020.0:
            raise ValueError(f"altitude {h!r} m is outside the ISA range [-5000, 81020] m")
        return float(self._atm(h).density[0])


@dataclass(frozen=True)
class ConstantGravity:
    """Uniform gravity g [m/s^2]."""

    g: float

    def __post_init__(self):
        if not self.g >= 0:
            raise ValueError(f"g must be >= 0, got {self.g!r}")

    def acceleration(self, h: float) -> float:
        """Gravity [m/s^2], the same at every altitude."""
        return self.g


@dataclass(frozen=True)
class InverseSquareGravity:
    """g(h) = GM / (R + h)^2 for a planet of gravitational parameter GM and radius R."""

    gm: float
    radius: float

    def __post_init__(self):
        if not (self.gm > 0 and self.radius > 0):
            raise ValueError("gm and radius must be > 0")

    def acceleration(self, h: float) -> float:
        """Gravity at altitude ``h`` [m], in m/s^2."""
        return self.gm / (self.radius + h) ** 2


MARS_GRAVITY = InverseSquareGravity(MARS_GM, MARS_RADIUS)
EARTH_GRAVITY = ConstantGravity(9.80665)


@dataclass(frozen=True)
class Environment:
    """An atmosphere and a gravity model, evaluated together along a path."""

    atmosphere: Atmosphere
    gravity: Gravity

    @classmethod
    def constant(cls, density: float, gravity: float) -> "Environment":
        """Uniform density and gravity (the analyses' setting)."""
        return cls(ConstantDensity(density), ConstantGravity(gravity))

    @classmethod
    def mars(cls) -> "Environment":
        """Exponential Mars atmosphere and inverse-square Mars gravity (Section V)."""
        return cls(MARS_ATMOSPHERE, MARS_GRAVITY)

    def at(self, h: float) -> tuple[float, float]:
        """``(density, gravity)`` at altitude ``h`` [m]."""
        return self.atmosphere.density(h), self.gravity.acceleration(h)
