"""The two-body parameters, their split into canopy shell and payload sphere, and the joint's checks.

Part of :mod:`parachute.systems.twobody` (its docstring describes the model and the split).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...analysis.equilibrium import NoEquilibriumError
from ...model.params import Parachute
from ...model.inertia import apparent_terms

__all__ = ["TwoBodyParachute", "Split", "split", "payload_sphere", "pack_params9", "critical_damping", "joint_time_scales", "check_physical", "check_glide", "MIN_JOINT_TIME_SCALE", "GLIDE_SPEED_RATIO", "NoFreeJointEquilibriumError"]


@dataclass(frozen=True)
class Split:
    """The rigid system split into canopy shell and payload sphere (module docstring).

    Attributes
    ----------
    canopy_mass : float
        m_c [kg].
    payload_mass : float
        m_p [kg].
    distance : float
        d, O to the payload's centre with the joint straight [m].
    hang : float
        L2 = d − l_c, confluence to the payload's centre [m].
    payload_radius : float
        r_p [m].
    canopy_inertia : float
        (2/3) m_c R² about O, every axis [kg m^2].
    payload_inertia : float
        (2/5) m_p r_p² about its centre [kg m^2].
    """

    canopy_mass: float
    payload_mass: float
    distance: float
    hang: float
    payload_radius: float
    canopy_inertia: float
    payload_inertia: float


def _split_values(mass, k1, iyy, izz, radius, confluence):
    """The split, or ``(None, message)`` naming what makes it impossible."""
    if not k1 > 0:
        return None, f"the first moment K_1 must be > 0 for a payload below the canopy, got {k1!r}"
    d = (iyy - izz) / k1
    if not d > 0:
        return None, f"iyy - izz must be > 0 (the payload's m_p d^2), got iyy={iyy!r}, izz={izz!r}"
    mp = k1 / d
    mc = mass - mp
    if not mc > 0:
        return None, (f"the split leaves no canopy mass: m_p = K_1^2/(iyy - izz) = {mp:.6g} kg "
                      f">= mass = {mass!r} kg")  # fmt: skip
    ic = 2.0 / 3.0 * mc * radius**2
    ip = izz - ic
    if not ip >= 0:
        return None, (f"izz = {izz!r} is below the canopy shell's own (2/3) m_c R^2 = {ic:.6g} kg m^2; "
                      "raise izz or lower the canopy mass")  # fmt: skip
    hang = d - confluence
    if not hang > 0:
        return None, (f"confluence must be < d = (iyy - izz)/K_1 = {d:.6g} m (the payload's centre), "
                      f"got {confluence!r}")  # fmt: skip
    return Split(mc, mp, d, hang, math.sqrt(ip / (0.4 * mp)), ic, ip), ""


@dataclass(frozen=True, kw_only=True)
class TwoBodyParachute(Parachute):
    """A :class:`~parachute.model.params.Parachute` whose payload swings on a spherical joint.

    The inherited fields describe the whole system as the 6-DoF model sees it
    (mass, K_1, I_xx = I_yy, I_zz about O); :func:`split` turns them into canopy
    and payload.  ``--set`` changes any field by name.

    Parameters
    ----------
    confluence : float
        l_c, distance from O down the canopy axis to the riser confluence [m], > 0
        and below the payload's centre d.
    joint_stiffness : float
        K_j, torsional spring about the joint on all three axes [N m/rad], >= 0.
    joint_damping : float
        D_j, torsional damper about the joint on all three axes [N m s/rad], >= 0.
    mass, diameter, density, gravity, k11, k33, k55, k15, ai_scale : float
        As :class:`~parachute.model.params.Parachute`: the whole system (mass m).
    cn_alpha, ct_trim, ct_alpha, alpha_trim_deg : float
        As :class:`~parachute.model.params.Parachute`: the canopy's aerodynamics.
    z_cg, first_moment, ixx, iyy, izz : float
        As :class:`~parachute.model.params.Parachute`: the whole system about O with the
        joint straight; :func:`split` derives canopy and payload from K_1, I_yy, I_zz.
    """

    confluence: float  # l_c [m]
    joint_stiffness: float = 0.0  # K_j [N m/rad]
    joint_damping: float = 0.0  # D_j [N m s/rad]

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.confluence > 0:
            raise ValueError(f"confluence must be > 0, got {self.confluence!r}")
        for name in ("joint_stiffness", "joint_damping"):
            if not getattr(self, name) >= 0:
                raise ValueError(f"{name} must be >= 0, got {getattr(self, name)!r}")
        if abs(self.ixx - self.iyy) > 1e-12 * self.iyy:
            raise ValueError(
                f"ixx must equal iyy for the axisymmetric two-body split, got ixx={self.ixx!r}, "
                f"iyy={self.iyy!r}; set both"
            )
        _, why = _split_values(self.mass, self.k1, self.iyy, self.izz, self.diameter / 2, self.confluence)
        if why:
            raise ValueError(why)

    @classmethod
    def from_rigid(cls, params: Parachute, confluence: float, joint_stiffness: float = 0.0,
                   joint_damping: float = 0.0) -> "TwoBodyParachute":  # fmt: skip
        """The two-body version of a rigid parameter set.

        Parameters
        ----------
        params : Parachute
            The rigid system (its fields are kept).
        confluence : float
            l_c [m].
        joint_stiffness : float
            K_j [N m/rad].
        joint_damping : float
            D_j [N m s/rad].

        Returns
        -------
        TwoBodyParachute
        """
        base = {f.name: getattr(params, f.name) for f in dataclasses.fields(Parachute)}
        return cls(**base, confluence=confluence, joint_stiffness=joint_stiffness,
                   joint_damping=joint_damping)  # fmt: skip

    def rigid(self) -> Parachute:
        """The same system as one rigid body (the 6-DoF parameters).

        Returns
        -------
        Parachute
            The inherited fields, without the joint's.
        """
        return Parachute(**{f.name: getattr(self, f.name) for f in dataclasses.fields(Parachute)})

    def check_physical(self) -> None:
        """Refuse inputs no physical system or integrator can fly (:func:`check_physical`).

        Raises
        ------
        ValueError
            Naming the field, its value and the bound.
        """
        check_physical(self)


def split(params: TwoBodyParachute) -> Split:
    """Canopy shell and payload sphere of ``params`` (module docstring).

    Parameters
    ----------
    params : TwoBodyParachute

    Returns
    -------
    Split

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`TwoBodyParachute` (a rigid set has no confluence:
        :meth:`TwoBodyParachute.from_rigid` makes one).
    """
    if not isinstance(params, TwoBodyParachute):
        raise TypeError(f"split(params): params must be a TwoBodyParachute, got {type(params).__name__}"
                        + (" (a rigid set: make one with TwoBodyParachute.from_rigid(params, confluence=...))"
                           if isinstance(params, Parachute) else ""))  # fmt: skip
    out, why = _split_values(params.mass, params.k1, params.iyy, params.izz, params.diameter / 2,
                             params.confluence)  # fmt: skip
    if out is None:  # pragma: no cover - refused at construction
        raise ValueError(why)
    return out


def payload_sphere(params: Parachute) -> tuple[float, float] | None:
    """Where the payload sphere of a rigid parameter set sits and how large it is.

    The split of the module docstring needs no confluence for these two numbers: the
    payload's centre d = (I_yy − I_zz) / K_1 below O and its radius r_p follow from m, K_1,
    I_yy, I_zz and D_P alone (the viewer draws the payload to scale with them).

    Parameters
    ----------
    params : Parachute
        A rigid or two-body parameter set.

    Returns
    -------
    (float, float) or None
        ``(d, r_p)`` [m], or None where the fields admit no split (no canopy mass left, or
        I_zz below the canopy shell's own), as for a set whose payload is not a sphere.
    """
    if not isinstance(params, Parachute):
        raise TypeError(f"payload_sphere(params): params must be a Parachute, got {type(params).__name__}")
    # any confluence above the payload's centre leaves d and r_p unchanged: take half of d
    d = (params.iyy - params.izz) / params.k1 if params.k1 > 0 else float("nan")
    if not d > 0:
        return None
    out, _ = _split_values(params.mass, params.k1, params.iyy, params.izz, params.diameter / 2, 0.5 * d)
    return None if out is None else (out.distance, out.payload_radius)


def pack_params9(params: TwoBodyParachute) -> np.ndarray:
    """The 9-DoF kernel's parameter vector (see :mod:`parachute.core.kernel9`).

    Parameters
    ----------
    params : TwoBodyParachute

    Returns
    -------
    numpy.ndarray, shape (14,)
        ``m_c, I_ct, I_cz, m_p, I_p, l_c, L2, K_j, D_j, A11/ρ, A33/ρ, A55/ρ, A15/ρ, S``.
    """
    s = split(params)
    t = apparent_terms(params, density=1.0)
    return np.array([
        s.canopy_mass, s.canopy_inertia, s.canopy_inertia, s.payload_mass, s.payload_inertia,
        params.confluence, s.hang, params.joint_stiffness, params.joint_damping,
        t.a11, t.a33, t.a55, t.a15, params.area,
    ], dtype=float)  # fmt: skip


#: Shortest joint time scale [s] a two-body run may have: a joint that settles in less than a
#: microsecond is a lock (fly the rigid preset); below it explicit steps number in the tens of
#: millions per minute flown, and a value such as 1e308 overflows the joint's torque.
MIN_JOINT_TIME_SCALE = 1e-6

#: Largest ratio between the free-joint glide speed and the rigid glide's (either way): the joint
#: changes the attitude of the glide, not its drag balance by an order of magnitude.
GLIDE_SPEED_RATIO = 3.0


def joint_time_scales(params: TwoBodyParachute) -> dict[str, float]:
    """The joint's time scales [s]: its spring's 1/ω and its damper's I/D (infinite when zero).

    Estimated with the payload's inertia about the confluence, I_C = I_p + m_p L2²
    (the canopy held still, as :func:`critical_damping`); the gravity pendulum stiffens
    the spring by m_p g L2.

    Parameters
    ----------
    params : TwoBodyParachute

    Returns
    -------
    dict
        ``{"joint_stiffness": sqrt(I_C / (K_j + m_p g L2)), "joint_damping": I_C / D_j}``.
    """
    s = split(params)
    ic = s.payload_inertia + s.payload_mass * s.hang**2
    spring = params.joint_stiffness + s.payload_mass * params.gravity * s.hang
    with np.errstate(all="ignore"):
        tk = math.sqrt(ic / spring) if spring > 0 else math.inf
        td = ic / params.joint_damping if params.joint_damping > 0 else math.inf
    return {"joint_stiffness": tk, "joint_damping": td}


def check_physical(params: TwoBodyParachute) -> None:
    """Refuse two-body inputs that no physical system or integrator can fly, before any work.

    * the riser confluence inside the canopy (``confluence`` < D_P/2, the split's shell
      radius), or so low that the payload sphere reaches above it (L2 < r_p);
    * a joint time scale (:func:`joint_time_scales`) below :data:`MIN_JOINT_TIME_SCALE`.

    Parameters
    ----------
    params : TwoBodyParachute

    Raises
    ------
    TypeError
        If ``params`` is not a :class:`TwoBodyParachute`.
    ValueError
        Naming the field, its value and the bound.
    """
    s = split(params)
    radius = params.diameter / 2
    if params.confluence < radius:
        raise ValueError(f"confluence = {params.confluence:.4g} m puts the riser confluence inside the canopy; "
                         f"it must be at least D_P/2 = {radius:.4g} m below O")  # fmt: skip
    if s.hang < s.payload_radius:
        raise ValueError(f"confluence = {params.confluence:.4g} m leaves no room for the payload: its centre hangs "
                         f"{s.hang:.3g} m below the confluence, less than its radius {s.payload_radius:.3g} m; "
                         f"lower confluence below {s.distance - s.payload_radius:.4g} m")  # fmt: skip
    units = {"joint_stiffness": "N m/rad", "joint_damping": "N m s/rad"}
    for name, tau in joint_time_scales(params).items():
        if not tau >= MIN_JOINT_TIME_SCALE:
            raise ValueError(f"{name} = {getattr(params, name):.3g} {units[name]} gives the joint a time scale of "
                             f"{tau:.2g} s, below the {MIN_JOINT_TIME_SCALE:g} s an integration can resolve "
                             "(a locked joint: fly the rigid preset)")  # fmt: skip


def check_glide(free: dict, rigid_speed: float) -> None:
    """Refuse a free-joint "glide" that is not one (exit 3 at the command line).

    Parameters
    ----------
    free : dict
        :meth:`FreeJointEquilibrium.to_dict` (``V``, ``alpha_deg``, ``theta_deg``,
        ``theta_payload_deg``).
    rigid_speed : float
        The rigid glide's speed V [m/s].

    Raises
    ------
    NoFreeJointEquilibriumError
        If an angle is outside a physical range (α within ±90°, θ within ±180°) or V is more than
        :data:`GLIDE_SPEED_RATIO` times off the rigid glide's.
    """
    why = []
    if not abs(free["alpha_deg"]) < 90.0:
        why.append(f"alpha {free['alpha_deg']:.1f} deg")
    for key, label in (("theta_deg", "theta"), ("theta_payload_deg", "the payload's theta")):
        if key in free and not abs(free[key]) <= 180.0:
            why.append(f"{label} {free[key]:.1f} deg")
    ratio = free["V"] / rigid_speed if rigid_speed > 0 else math.inf
    if not 1.0 / GLIDE_SPEED_RATIO <= ratio <= GLIDE_SPEED_RATIO:
        why.append(f"V {free['V']:.3g} m/s against the rigid glide's {rigid_speed:.3g} m/s")
    if why:
        raise NoFreeJointEquilibriumError(
            f"the free-joint solution is not a glide ({', '.join(why)}); check confluence and the joint's values",
            float(free.get("residual", 0.0)),
        )


def critical_damping(params: TwoBodyParachute, gravity: float | None = None) -> float:
    """Critical damping of the payload pendulum about the confluence [N m s/rad].

    Parameters
    ----------
    params : TwoBodyParachute
    gravity : float, optional
        g [m/s^2] (default ``params.gravity``).

    Returns
    -------
    float
        2 √(I_C (m_p g L2 + K_j)) with I_C = I_p + m_p L2², the canopy held still.
    """
    s = split(params)
    g = params.gravity if gravity is None else gravity
    ic = s.payload_inertia + s.payload_mass * s.hang**2
    return 2.0 * math.sqrt(ic * (s.payload_mass * g * s.hang + params.joint_stiffness))


class NoFreeJointEquilibriumError(NoEquilibriumError):
    """The free-joint glide was not found.

    Parameters
    ----------
    message : str
        Why.
    residual : float
        The largest absolute rate of the right-hand side where the search stopped.
    """

    def __init__(self, message: str, residual: float):
        super().__init__(f"{message} (residual {residual:.3g})", residual)


