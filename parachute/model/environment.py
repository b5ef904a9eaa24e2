"""Atmospheres (density against altitude) and gravity models.

All functions take altitude h [m] above the reference surface and return SI values.
The formulas themselves live in :mod:`parachute.core.kernel`, which the compiled path
runs too.

Contract for a new model: an atmosphere has ``density(h)``, a gravity model
``acceleration(h)`` (see :class:`Atmosphere`, :class:`Gravity`).  Optionally,
``packed()`` returns the kernel's three numbers (kind, two constants), which lets the
compiled path (:mod:`parachute.integrate.fast`) fly it, and an atmosphere's ``scaled(f)``
returns the same atmosphere with every density multiplied by ``f`` (used by the
ensembles' ``density_scale``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Protocol

from ..core import kernel

__all__ = [
    "Atmosphere",
    "ConstantDensity",
    "ExponentialAtmosphere",
    "EarthStandardAtmosphere",
    "Gravity",
    "ConstantGravity",
    "InverseSquareGravity",
    "Wind",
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
        """Density at altitude ``h`` [m], in kg/m^3.

        Parameters
        ----------
        h : float
            Altitude above the reference surface [m].

        Returns
        -------
        float
            Density [kg/m^3].
        """


class Gravity(Protocol):
    """Gravitational acceleration as a function of altitude."""

    def acceleration(self, h: float) -> float:  # pragma: no cover - protocol
        """Magnitude of gravity at altitude ``h`` [m], in m/s^2.

        Parameters
        ----------
        h : float
            Altitude above the reference surface [m].

        Returns
        -------
        float
            Magnitude of gravity [m/s^2].
        """


@dataclass(frozen=True)
class ConstantDensity:
    """Uniform density rho [kg/m^3] (the paper's Section IV runs use 1 kg/m^3).

    Attributes
    ----------
    rho : float
        Density [kg/m^3] (> 0).
    """

    rho: float

    def __post_init__(self):
        if not self.rho > 0:
            raise ValueError(f"rho must be > 0, got {self.rho!r}")

    def density(self, h: float) -> float:
        """Density [kg/m^3], the same at every altitude.

        Parameters
        ----------
        h : float
            Altitude [m] (not used).

        Returns
        -------
        float
            Density [kg/m^3].
        """
        return self.rho

    def packed(self) -> tuple[float, float, float]:
        """``(kind, ρ, unused)`` for the kernel's environment vector."""
        return (kernel.ATM_CONSTANT, self.rho, 1.0)

    def scaled(self, factor: float) -> "ConstantDensity":
        """The same atmosphere with ρ multiplied by ``factor`` (> 0).

        Parameters
        ----------
        factor : float
            Multiplier of the density (> 0).

        Returns
        -------
        ConstantDensity
            The scaled atmosphere.
        """
        return dataclasses.replace(self, rho=self.rho * factor)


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
        """Density at altitude ``h`` [m], in kg/m^3.

        Parameters
        ----------
        h : float
            Altitude above the reference surface [m].

        Returns
        -------
        float
            Density [kg/m^3].
        """
        return float(kernel.exponential_density(self.rho0, self.scale_height, h))

    def packed(self) -> tuple[float, float, float]:
        """``(kind, ρ0, H)`` for the kernel's environment vector."""
        return (kernel.ATM_EXPONENTIAL, self.rho0, self.scale_height)

    def scaled(self, factor: float) -> "ExponentialAtmosphere":
        """The same atmosphere with ρ0 multiplied by ``factor`` (> 0).

        Parameters
        ----------
        factor : float
            Multiplier of the density (> 0).

        Returns
        -------
        ExponentialAtmosphere
            The scaled atmosphere.
        """
        return dataclasses.replace(self, rho0=self.rho0 * factor)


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
        """Density at geometric altitude ``h`` [m], in kg/m^3.

        Parameters
        ----------
        h : float
            Geometric altitude [m], in [-5000, 81020].

        Returns
        -------
        float
            Density [kg/m^3].
        """
        if not -5000.0 <= h <= 81_020.0:
            raise ValueError(f"altitude {h!r} m is outside the ISA range [-5000, 81020] m")
        return float(self._atm(h).density[0])


@dataclass(frozen=True)
class ConstantGravity:
    """Uniform gravity g [m/s^2].

    Attributes
    ----------
    g : float
        Gravity [m/s^2] (>= 0).
    """

    g: float

    def __post_init__(self):
        if not self.g >= 0:
            raise ValueError(f"g must be >= 0, got {self.g!r}")

    def acceleration(self, h: float) -> float:
        """Gravity [m/s^2], the same at every altitude.

        Parameters
        ----------
        h : float
            Altitude [m] (not used).

        Returns
        -------
        float
            Magnitude of gravity [m/s^2].
        """
        return self.g

    def packed(self) -> tuple[float, float, float]:
        """``(kind, g, unused)`` for the kernel's environment vector."""
        return (kernel.GRAVITY_CONSTANT, self.g, 1.0)


@dataclass(frozen=True)
class InverseSquareGravity:
    """g(h) = GM / (R + h)^2 for a planet of gravitational parameter GM and radius R.

    Attributes
    ----------
    gm : float
        Gravitational parameter GM [m^3/s^2].
    radius : float
        Planet radius R [m] (altitude is measured from it).
    """

    gm: float
    radius: float

    def __post_init__(self):
        if not (self.gm > 0 and self.radius > 0):
            raise ValueError("gm and radius must be > 0")

    def acceleration(self, h: float) -> float:
        """Gravity at altitude ``h`` [m], in m/s^2.

        Parameters
        ----------
        h : float
            Altitude above the reference surface [m].

        Returns
        -------
        float
            Magnitude of gravity [m/s^2].
        """
        return float(kernel.inverse_square_gravity(self.gm, self.radius, h))

    def packed(self) -> tuple[float, float, float]:
        """``(kind, GM, R)`` for the kernel's environment vector."""
        return (kernel.GRAVITY_INVERSE_SQUARE, self.gm, self.radius)


MARS_GRAVITY = InverseSquareGravity(MARS_GM, MARS_RADIUS)
EARTH_GRAVITY = ConstantGravity(9.80665)


@dataclass(frozen=True, eq=False)
class Wind:
    """A steady horizontal wind against altitude: north and east [m/s] at altitude knots.

    Linear between the knots and constant beyond the end ones
    (:func:`parachute.core.kernel.wind_at`); one knot is a uniform wind.  The wind is the
    air's velocity over the ground (where it blows *towards*).

    Attributes
    ----------
    altitude : tuple of float
        The knots [m], strictly increasing (one or more).
    north, east : tuple of float
        The wind towards north and east at each knot [m/s].
    """

    altitude: tuple
    north: tuple
    east: tuple

    def __post_init__(self):
        import numpy as np

        arrays = {}
        for name in ("altitude", "north", "east"):
            try:
                a = np.atleast_1d(np.asarray(getattr(self, name), dtype=float))
            except (TypeError, ValueError):
                raise ValueError(f"wind {name} must be numbers, got {getattr(self, name)!r}") from None
            if a.ndim != 1 or a.size == 0:
                raise ValueError(f"wind {name} must be a non-empty sequence of numbers")
            if not np.all(np.isfinite(a)):
                raise ValueError(f"wind {name} must be finite, got {a.tolist()}")
            arrays[name] = a
        n = arrays["altitude"].size
        for name in ("north", "east"):
            if arrays[name].size != n:
                raise ValueError(f"wind {name} has {arrays[name].size} values for {n} altitude knots")
        if n > 1 and not np.all(np.diff(arrays["altitude"]) > 0):
            raise ValueError(f"wind altitude knots must be strictly increasing, got {arrays['altitude'].tolist()}")
        for name, a in arrays.items():
            object.__setattr__(self, name, tuple(float(v) for v in a))
        object.__setattr__(self, "_packed", np.concatenate([[float(n)], arrays["altitude"], arrays["north"], arrays["east"]]))

    @classmethod
    def uniform(cls, north: float, east: float) -> "Wind":
        """The same wind at every altitude.

        Parameters
        ----------
        north, east : float
            The wind towards north and east [m/s].

        Returns
        -------
        Wind
        """
        return cls((0.0,), (north,), (east,))

    @property
    def calm(self) -> bool:
        """Whether the wind is zero everywhere (it is then left out of the equations)."""
        return not any(self.north) and not any(self.east)

    def packed(self):
        """The kernel's wind block ``[n, h.., north.., east..]`` (:mod:`parachute.core.kernel`).

        Returns
        -------
        numpy.ndarray, shape (1 + 3 n,)
        """
        return self._packed.copy()

    def at(self, h):
        """``(north, east, d north/dh, d east/dh)`` at altitude ``h`` [m, or complex for the complex step].

        Parameters
        ----------
        h : float or complex
            Altitude [m].

        Returns
        -------
        tuple
            The wind [m/s] and its altitude rates [1/s] (:func:`parachute.core.kernel.wind_at`).
        """
        return kernel.wind_at(self._packed, h)


@dataclass(frozen=True)
class Environment:
    """An atmosphere, a gravity model and a wind, evaluated together along a path.

    Attributes
    ----------
    atmosphere : Atmosphere
        Density against altitude.
    gravity : Gravity
        Gravity against altitude.
    wind : Wind or None
        A steady horizontal wind against altitude; None (or a calm :class:`Wind`) for still
        air, whose equations and packed vector are those of an environment without one.
    """

    atmosphere: Atmosphere
    gravity: Gravity
    wind: Wind | None = None

    def __post_init__(self):
        if self.wind is not None and not isinstance(self.wind, Wind):
            raise ValueError(f"wind must be a parachute.model.environment.Wind or None, got {type(self.wind).__name__}")

    @property
    def windy(self) -> bool:
        """Whether the environment carries a wind that is not calm."""
        return self.wind is not None and not self.wind.calm

    def with_wind(self, wind: Wind | None) -> "Environment":
        """The same atmosphere and gravity with ``wind``.

        Parameters
        ----------
        wind : Wind or None

        Returns
        -------
        Environment
        """
        return dataclasses.replace(self, wind=wind)

    @classmethod
    def constant(cls, density: float, gravity: float) -> "Environment":
        """Uniform density and gravity (the analyses' setting)."""
        return cls(ConstantDensity(density), ConstantGravity(gravity))

    @classmethod
    def mars(cls) -> "Environment":
        """Exponential Mars atmosphere and inverse-square Mars gravity (Section V)."""
        return cls(MARS_ATMOSPHERE, MARS_GRAVITY)

    def at(self, h: float) -> tuple[float, float]:
        """``(density, gravity)`` at altitude ``h`` [m].

        Parameters
        ----------
        h : float
            Altitude above the reference surface [m].

        Returns
        -------
        tuple of float
            ``(density [kg/m^3], gravity [m/s^2])``.
        """
        return self.atmosphere.density(h), self.gravity.acceleration(h)

    def scaled(self, factor: float) -> "Environment":
        """The same environment with every density multiplied by ``factor``.

        Parameters
        ----------
        factor : float
            Density scale (> 0).

        Returns
        -------
        Environment

        Raises
        ------
        ValueError
            For ``factor <= 0`` or an atmosphere without ``scaled``.
        """
        if not factor > 0:
            raise ValueError(f"density_scale must be > 0, got {factor!r}")
        if factor == 1.0:
            return self
        if not hasattr(self.atmosphere, "scaled"):
            raise ValueError(f"density_scale is not supported for {type(self.atmosphere).__name__}")
        return Environment(self.atmosphere.scaled(factor), self.gravity, self.wind)

    def packed(self):
        """The kernel's environment vector (see :mod:`parachute.core.kernel`).

        Returns
        -------
        numpy.ndarray, shape (6,), or (6 + 1 + 3 n,) in a wind of n knots
            A calm environment packs the six numbers alone, as one without a wind.

        Raises
        ------
        ValueError
            If the atmosphere or gravity model has no compiled form (no ``packed``).
        """
        import numpy as np

        parts = []
        for what, model in (("atmosphere", self.atmosphere), ("gravity", self.gravity)):
            if not hasattr(model, "packed"):
                raise ValueError(
                    f"the compiled path has no form of the {what} {type(model).__name__} "
                    "(it defines no packed()); use the reference path"
                )
            parts.extend(model.packed())
        if self.windy:
            parts.extend(self.wind.packed())
        return np.array(parts, dtype=float)
