"""The distributions an ensemble draws from, the names it may vary, and its errors.

Part of :mod:`parachute.studies.ensemble` (its docstring describes the ensemble).
"""

from __future__ import annotations

import dataclasses
import math
import re
from dataclasses import dataclass

import numpy as np

from ...model.dynamics import DISTURBANCES
from ...model.params import Parachute, TWO_BODY_FIELD_DOCS
from ...systems.presets import Preset

__all__ = ["VaryError", "DrawError", "Distribution", "parse_distribution", "parse_vary", "default_vary"]


class VaryError(ValueError):
    """A distribution or its draws are not valid; ``name`` is the varied name.

    Parameters
    ----------
    name : str
        The varied name ('' when the item itself is malformed).
    message : str
        What is wrong.
    """

    def __init__(self, name: str, message: str):
        super().__init__(f"{name}: {message}" if name else message)
        self.name = name


class DrawError(RuntimeError):
    """One drawn run could not be set up or flown; ``run`` is its label, ``cause`` why.

    Parameters
    ----------
    run : int
        The draw's label (index of :func:`draw`'s frame).
    cause : Exception
        What went wrong.
    """

    #: The command line gives a draw's failure its cause's exit status, naming the draw.
    wraps_cause = True

    def __init__(self, run: int, cause: Exception):
        super().__init__(f"draw {run}: {cause}")
        self.run = run
        self.cause = cause


STATE_NAMES = tuple(n for n in DISTURBANCES)
PARAM_NAMES = tuple(f.name for f in dataclasses.fields(Parachute) if f.name != "first_moment")
#: The joint's fields, which only the two-body (9-DoF) presets have.
JOINT_NAMES = tuple(TWO_BODY_FIELD_DOCS)


def own_fields(params: Parachute) -> tuple[str, ...]:
    """The fields ``params``' class adds to :class:`~parachute.model.params.Parachute` (a joint's)."""
    return tuple(f.name for f in dataclasses.fields(params) if f.name not in PARAM_NAMES + ("first_moment",))


def check_count(value, name: str, minimum: int = 1) -> int:
    """``value`` as an int of at least ``minimum`` (a bool is no count), else a ValueError naming it."""
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        what = "a positive integer" if minimum == 1 else "a non-negative integer"
        raise ValueError(f"{name} must be {what}, got {value!r}")
    return int(value)


@dataclass(frozen=True)
class Distribution:
    """``uniform(a, b)`` or ``normal(a = mean, b = standard deviation)``.

    Attributes
    ----------
    kind : {"uniform", "normal"}
        The family.
    a, b : float
        Bounds (uniform) or mean and standard deviation (normal).
    """

    kind: str
    a: float
    b: float

    def sample(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` draws from ``rng``.

        Parameters
        ----------
        rng : numpy.random.Generator
            The seeded generator.
        n : int
            How many draws.

        Returns
        -------
        numpy.ndarray, shape (n,)
        """
        if self.kind == "uniform":
            return rng.uniform(self.a, self.b, n)
        return rng.normal(self.a, self.b, n)

    def bounds(self) -> tuple[float, float]:
        """Range that holds the draws (uniform) or mean ± 4 sigma (normal)."""
        if self.kind == "uniform":
            return self.a, self.b
        return self.a - 4 * self.b, self.a + 4 * self.b

    def __str__(self) -> str:
        return f"{self.kind}({self.a:g},{self.b:g})"


_DIST = re.compile(r"^\s*(uniform|normal)\s*\(\s*([^,()]+)\s*,\s*([^,()]+)\s*\)\s*$")


def parse_distribution(text: str, name: str = "value") -> Distribution:
    """Parse ``uniform(A,B)`` or ``normal(MU,SIGMA)``.

    Parameters
    ----------
    text : str
        The distribution as written.
    name : str
        The varied name, for messages.

    Returns
    -------
    Distribution

    Raises
    ------
    VaryError
        For another form, numbers that do not parse, B < A, or SIGMA < 0.
    """
    m = _DIST.match(text)
    if not m:
        raise VaryError(name, f"{text!r} is not a distribution; use uniform(A,B) or normal(MU,SIGMA)")
    kind = m.group(1)
    try:
        a, b = float(m.group(2)), float(m.group(3))
    except ValueError:
        raise VaryError(name, f"{text!r} holds a value that is not a number") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise VaryError(name, f"{text!r} must have finite numbers")
    if kind == "uniform" and b < a:
        raise VaryError(name, f"uniform({a:g},{b:g}) has a negative width (B < A)")
    if kind == "normal" and b < 0:
        raise VaryError(name, f"normal({a:g},{b:g}) has a negative sigma")
    return Distribution(kind, a, b)


def parse_vary(items, *, check_names: bool = True) -> dict[str, Distribution]:
    """``["NAME=dist(...)", ...]`` to ``{name: Distribution}``.

    Parameters
    ----------
    items : sequence of str
        ``NAME=uniform(A,B)`` or ``NAME=normal(MU,SIGMA)``.
    check_names : bool
        Refuse a name an ensemble cannot vary (the sensitivity analysis checks its own).

    Returns
    -------
    dict

    Raises
    ------
    VaryError
        For a malformed item, an unknown name, a name given twice or a bad distribution.
    """
    out = {}
    for item in items or []:
        if "=" not in item:
            raise VaryError("", f"expects NAME=uniform(A,B) or NAME=normal(MU,SIGMA), got {item!r}")
        name, spec = (s.strip() for s in item.split("=", 1))
        known = PARAM_NAMES + JOINT_NAMES + ("density_scale",) + STATE_NAMES
        if check_names and name not in known:
            raise VaryError("", f"unknown name {name!r}; known: {', '.join(known)}")
        if name in out:
            first = f"{out[name].kind}({out[name].a:g},{out[name].b:g})"
            raise VaryError(name, f"{name} is given twice ({item!r} after {first}); give each input once")
        out[name] = parse_distribution(spec, name)
    return out


def default_vary(preset: Preset, params: Parachute | None = None) -> dict[str, Distribution]:
    """The stated default spread around a preset's nominal case.

    Parameters
    ----------
    preset : Preset
        Gives the starting state the angles are drawn around.
    params : Parachute, optional
        The nominal parameters the coefficients are drawn around (default the
        preset's; the CLI passes them after ``--set``).

    Returns
    -------
    dict
        ``{name: Distribution}``.

    Notes
    -----
    The ranges of the scorecard's gap engine (:data:`parachute.repro.gaps.GAPS`,
    :data:`parachute.repro.gaps.START_SPREAD`; ``tests/test_gaps.py`` checks they agree):
    ``k55`` uniform(0, 1) (0, neglected, to the top of the paper's K_ij range 0.2-1);
    ``k15`` uniform(-0.05, 0.05); ``density_scale`` uniform(0.75, 1.25) (the Mars ρ0 gap,
    0.015-0.025 about 0.020 kg/m^3); ``phi_deg``, ``theta_deg`` normal about the start
    with half their last printed digit (0.025° and 0.25°, Table 7); ``p``, ``q``, ``r``
    normal(0, 0.002 rad/s) (not printed).  ``ai_scale`` uniform(0.2, 1.0) is the common
    scale k of Eq. (23) (not the K_ij values); ``k11``, ``k33``, ``cn_alpha`` normal
    with 10 % sigma about their printed values.  No inertia and no z_CG is drawn: each
    moves only with its identities (I_xx = I_yy, K_1 = m z_CG), which the gap engine
    keeps and a field-by-field draw could not.
    """
    p = preset.params if params is None else params
    start = preset.initial
    return {
        "ai_scale": Distribution("uniform", 0.2, 1.0),
        "k11": Distribution("normal", p.k11, 0.1 * p.k11),
        "k33": Distribution("normal", p.k33, 0.1 * p.k33),
        "k55": Distribution("uniform", 0.0, 1.0),
        "k15": Distribution("uniform", -0.05, 0.05),
        "cn_alpha": Distribution("normal", p.cn_alpha, 0.1 * abs(p.cn_alpha)),
        "density_scale": Distribution("uniform", 0.75, 1.25),
        "phi_deg": Distribution("normal", start.get("phi_deg", 0.0), 0.025),
        "theta_deg": Distribution("normal", start.get("theta_deg", 0.0), 0.25),
        "p": Distribution("normal", 0.0, 0.002),
        "q": Distribution("normal", 0.0, 0.002),
        "r": Distribution("normal", 0.0, 0.002),
    }

