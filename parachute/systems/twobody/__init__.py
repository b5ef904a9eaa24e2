"""The 9-DoF two-body model: canopy and payload joined at the riser confluence.

The paper treats canopy and payload as one rigid body.  Here the payload hangs
from a spherical joint at the confluence C, ``confluence`` metres below O on the
canopy axis, with a torsional spring ``joint_stiffness`` [N m/rad] and damper
``joint_damping`` [N m s/rad] about it.  The equations are in
:mod:`parachute.core.kernel9`; this module holds the parameters, the split of a rigid
system into canopy shell and payload sphere, the model and the free-joint glide.

The split
---------
The canopy is a thin spherical shell of radius R = D_P/2 with its centre of mass
at O (own inertia (2/3) m_c R² about every axis); the payload is a homogeneous
sphere of radius r_p (inertia (2/5) m_p r_p²) whose centre lies at the distance
d = l_c + L2 below O when the joint is straight.  Matching the rigid system's
mass m, first moment K_1, I_yy (= I_xx) and I_zz about O,

    m_c + m_p = m,   m_p d = K_1,   m_p d² = I_yy − I_zz,
    (2/3) m_c R² + (2/5) m_p r_p² = I_zz,

gives d = (I_yy − I_zz)/K_1, m_p = K_1/d, m_c = m − m_p and r_p from the last
line; L2 = d − l_c.  The split is exact: the locked joint reproduces the rigid
mass matrix (:meth:`TwoBodyModel.projected_mass_matrix`).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...core import kernel, kernel9
from ...model.aero import DEG, AeroModel, PolynomialAero
from ...model.dynamics import Model, cached_environment
from ...model.environment import Environment
from ...analysis.equilibrium import NoEquilibriumError
from ...model.inertia import apparent_terms
from ...model.params import TWO_BODY_FIELD_DOCS, Parachute
from ..contract import Capability

__all__ = [
    "TwoBodyParachute", "Split", "split", "pack_params9", "TwoBodyModel", "critical_damping",
    "FreeJointEquilibrium", "NoFreeJointEquilibriumError", "free_joint_equilibrium",
    "euler_to_quaternion", "joint_angles", "body_axes", "TWO_BODY_FIELD_DOCS",
    "joint_time_scales", "check_physical", "check_glide", "MIN_JOINT_TIME_SCALE", "GLIDE_SPEED_RATIO",
    "PAYLOAD_COLUMNS", "payload_columns",
]  # fmt: skip

#: Columns a two-body (19-state, :mod:`parachute.core.kernel9`) run adds to a trajectory's table
#: after :data:`parachute.integrate.simulate.OUTPUT_COLUMNS`, in order: the payload's angular velocity
#: ``p2 q2 r2`` [rad/s] in payload axes; its payload-to-NED quaternion ``e0 e1 e2 e3`` (scalar
#: first, as integrated); the swing ``joint_deg`` of the payload off the canopy axis [deg]
#: (:func:`joint_angles`); and the two ends of the riser, the confluence C = O + R1 (0, 0, l_c)
#: and the payload's centre P = C + R2 (0, 0, L2), as ``north east`` [m] and altitude ``h`` [m]
#: like O's own columns.  A file with them needs no parameter set to draw canopy, riser and payload.
PAYLOAD_COLUMNS = (
    "p2", "q2", "r2", "e0", "e1", "e2", "e3", "joint_deg",
    "confluence_north", "confluence_east", "confluence_h", "payload_north", "payload_east", "payload_h",
)  # fmt: skip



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


def euler_to_quaternion(phi: float, theta: float, psi: float) -> np.ndarray:
    """Quaternion (scalar first) of the 3-2-1 Euler angles [rad].

    Parameters
    ----------
    phi, theta, psi : float
        Roll, pitch and yaw [rad].

    Returns
    -------
    numpy.ndarray, shape (4,)
        ``e0 e1 e2 e3`` with the rotation matrix :func:`parachute.core.kernel9.euler_dcm`.
    """
    cf, sf = math.cos(phi / 2), math.sin(phi / 2)
    ct, st = math.cos(theta / 2), math.sin(theta / 2)
    cp, sp = math.cos(psi / 2), math.sin(psi / 2)
    return np.array([
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    ])  # fmt: skip


def body_axes(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The canopy's and the payload's z axes in NED at each sampled state.

    Parameters
    ----------
    x : numpy.ndarray, shape (n, 19)
        States (:data:`parachute.core.kernel9.STATE9`).

    Returns
    -------
    (numpy.ndarray, numpy.ndarray), each shape (n, 3)
        The third columns of R1 (3-2-1 Euler angles, :func:`parachute.core.kernel9.euler_dcm`)
        and R2 (the quaternion, normalized, :func:`parachute.core.kernel9.quaternion_dcm`),
        by scipy's rotations.
    """
    from scipy.spatial.transform import Rotation

    x = np.atleast_2d(np.asarray(x, dtype=float))
    r1 = Rotation.from_euler("ZYX", x[:, [kernel.I_PSI, kernel.I_THETA, kernel.I_PHI]])
    r2 = Rotation.from_quat(x[:, kernel9.I_E0 : kernel9.I_E3 + 1], scalar_first=True)
    return r1.apply([0.0, 0.0, 1.0]), r2.apply([0.0, 0.0, 1.0])


def joint_angles(x: np.ndarray) -> np.ndarray:
    """Swing of the payload off the canopy axis at each sampled state [rad].

    Parameters
    ----------
    x : numpy.ndarray, shape (n, 19)
        States (:data:`parachute.core.kernel9.STATE9`).

    Returns
    -------
    numpy.ndarray, shape (n,)

    Notes
    -----
    :func:`parachute.core.kernel9.joint_angle` on every row, vectorized: the angle between
    the two :func:`body_axes`, as atan2 of their cross and dot products.
    """
    z1, z2 = body_axes(x)
    return np.arctan2(np.linalg.norm(np.cross(z1, z2), axis=1), np.einsum("ij,ij->i", z1, z2))


def payload_columns(x: np.ndarray, params: TwoBodyParachute) -> dict[str, np.ndarray]:
    """:data:`PAYLOAD_COLUMNS` of 19-state samples ``x`` (the riser from ``params``' split).

    Parameters
    ----------
    x : numpy.ndarray, shape (n, 19)
        States (:data:`parachute.core.kernel9.STATE9`).
    params : TwoBodyParachute
        Their parameters (the riser's geometry).

    Returns
    -------
    dict
        ``{column: numpy.ndarray (n,)}``.

    Raises
    ------
    ValueError
        If ``params`` is not a :class:`TwoBodyParachute`.
    """
    if not isinstance(params, TwoBodyParachute):
        raise ValueError(
            f"a {x.shape[1]}-state (two-body) trajectory needs TwoBodyParachute params for the riser, "
            f"got {type(params).__name__}"
        )
    lc, hang = params.confluence, split(params).hang
    z1, z2 = body_axes(x)  # canopy and payload z axes in NED
    o = np.column_stack([x[:, kernel.I_NORTH], x[:, kernel.I_EAST], -x[:, kernel.I_H]])
    conf = o + lc * z1
    centre = conf + hang * z2
    out = {n: x[:, kernel9.STATE9.index(n)] for n in PAYLOAD_COLUMNS[:7]}
    out["joint_deg"] = joint_angles(x) / DEG
    for name, pt in (("confluence", conf), ("payload", centre)):
        out[f"{name}_north"], out[f"{name}_east"], out[f"{name}_h"] = pt[:, 0], pt[:, 1], -pt[:, 2]
    return out


class TwoBodyModel:
    """The 9-DoF canopy-payload model (:mod:`parachute.core.kernel9`).

    Parameters
    ----------
    params : TwoBodyParachute
        Parameters, including the joint's.
    aero : AeroModel, optional
        Canopy aerodynamics; defaults to Eqs. (9)-(10) from ``params``.
    environment : Environment, optional
        Defaults to the constant ``params.density`` and ``params.gravity``.
    locked : bool
        Lock the joint straight: the payload turns with the canopy (ω2 = R21 ω1)
        and the motion is that of the projected 6-DoF system.

    Notes
    -----
    Works with :func:`parachute.integrate.simulate.simulate` and
    :func:`parachute.analysis.linear.jacobian` like the 6-DoF :class:`~parachute.model.dynamics.Model`.
    """

    #: Names of the state components (:data:`parachute.core.kernel9.STATE9`).
    state_names: tuple[str, ...] = kernel9.STATE9
    #: The states that enter the dynamics (all but the position of O).
    dynamic_states: tuple[str, ...] = kernel9.DYNAMIC9
    #: A joint between canopy and payload, whose damper the compiled path can take implicitly
    #: (:mod:`parachute.systems.contract`).
    capabilities: Capability = Capability.JOINTED | Capability.STIFF_DAMPER
    #: The kernel's id, which :meth:`pack` puts in ``p[0]`` (:mod:`parachute.core.kernel9`'s).
    kernel_id: int = kernel9.KERNEL_ID
    #: Columns :meth:`frame_columns` adds to a trajectory's table.
    extra_columns: tuple[str, ...] = PAYLOAD_COLUMNS
    #: Right-hand-side evaluations one command-line run may use: ten times the most a preset
    #: needs (baseline-9dof from 1 km, DOP853: 20,663; Radau: 21,086 with its Jacobians).  The
    #: 9-DoF right-hand side is plain Python on the reference path (about 3.5 ms an evaluation
    #: on a loaded 2-core machine), so the 6-DoF budget (``simulate.MAX_EVALUATIONS``) would
    #: run for hours.
    evaluation_budget: int | None = 200_000

    def __init__(self, params: TwoBodyParachute, aero: AeroModel | None = None,
                 environment: Environment | None = None, locked: bool = False):  # fmt: skip
        if not isinstance(params, TwoBodyParachute):
            raise ValueError(f"params must be a TwoBodyParachute, got {type(params).__name__}")
        self.params = params
        self.aero = PolynomialAero.from_params(params) if aero is None else aero
        self.environment = (
            Environment.constant(params.density, params.gravity) if environment is None else environment
        )
        self.locked = bool(locked)
        self.split = split(params)
        self._p = pack_params9(params)
        self._rho_g = cached_environment(self.environment)

    _env = Model._env  # the environment at the canopy, cached when constant

    # ------------------------------------------------------------------ the model contract
    def pack(self, density_scale: float = 1.0) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The compiled path's vectors: ``p[0]`` the 9-DoF kernel's id, then :func:`pack_params9`.

        Parameters
        ----------
        density_scale : float
            Multiplies the environment's density everywhere.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray, numpy.ndarray)
            Parameters, aerodynamics and environment vectors (:meth:`parachute.model.dynamics.Model.pack`).

        Raises
        ------
        ValueError
            If the aerodynamics has no compiled form, or for a locked model (fly it on
            the reference path: it is the 6-DoF).
        """
        if self.locked:
            raise ValueError("the compiled path flies the free joint only; fly a locked model on the reference path")
        return Model.pack(self, density_scale)

    def equilibrium(self) -> "FreeJointEquilibrium":
        """The glide with the joint free (:func:`free_joint_equilibrium`).

        Returns
        -------
        FreeJointEquilibrium

        Raises
        ------
        NoFreeJointEquilibriumError
            If the root search fails.
        """
        return free_joint_equilibrium(self.params, self.aero)

    def modes(self) -> np.ndarray:
        """Eigenvalues of the Jacobian over the 16 dynamic states at the free-joint glide [1/s].

        Returns
        -------
        numpy.ndarray, complex, shape (16,)
            Of :func:`parachute.analysis.linear.jacobian` at :meth:`equilibrium` (h = 0).
        """
        from ...analysis.linear import jacobian

        return np.linalg.eigvals(jacobian(self, self.equilibrium().state(h=0.0)))

    @classmethod
    def summary(cls, traj) -> dict:
        """The 6-DoF summary of a run (:meth:`parachute.model.dynamics.Model.summary`) and the payload's.

        Parameters
        ----------
        traj : parachute.integrate.simulate.Trajectory
            A two-body run.

        Returns
        -------
        dict
            Adds ``joint_deg_max`` and ``joint_deg_median`` [deg], the payload's swing off
            the canopy axis, and ``t_ground_payload`` [s] and ``V_ground_payload`` [m/s]:
            when the payload's centre, the system's lowest point, reaches h = 0 (linear
            between samples; absent if it does not within the run) and its speed then
            (from the sampled positions).  ``t_end`` and ``ground`` stay those of O.
        """
        row = Model.summary.__func__(cls, traj)
        joint = joint_angles(traj.x) / DEG
        row.update(joint_deg_max=float(joint.max()), joint_deg_median=float(np.median(joint)))
        pay = payload_columns(traj.x, traj.params)
        h, t = pay["payload_h"], traj.t
        below = np.nonzero(h <= 0.0)[0]
        if len(t) >= 2 and len(below):  # absent (not NaN: the CLI prints only finite results) when it does not
            pos = np.column_stack([pay["payload_north"], pay["payload_east"], h])
            speed = np.linalg.norm(np.gradient(pos, t, axis=0), axis=1)
            i = int(below[0])
            f = 0.0 if i == 0 else h[i - 1] / (h[i - 1] - h[i])
            j = max(i - 1, 0)
            row.update(t_ground_payload=float(t[j] + f * (t[i] - t[j])),
                       V_ground_payload=float(speed[j] + f * (speed[i] - speed[j])))  # fmt: skip
        return row

    @classmethod
    def frame_columns(cls, x: np.ndarray, params: TwoBodyParachute) -> dict[str, np.ndarray]:
        """:data:`PAYLOAD_COLUMNS` of the samples ``x`` (:func:`payload_columns`).

        Parameters
        ----------
        x : numpy.ndarray, shape (n, 19)
            Sampled states.
        params : TwoBodyParachute
            The run's parameters.

        Returns
        -------
        dict
        """
        return payload_columns(x, params)

    @staticmethod
    def stiff_parameters(p: np.ndarray) -> dict[str, float]:
        """The joint's spring [N m/rad] and damper [N m s/rad] of a packed ``p``: what can make a run stiff.

        Parameters
        ----------
        p : numpy.ndarray
            :meth:`pack`'s parameter vector (the kernel id, then :func:`pack_params9`).

        Returns
        -------
        dict
            ``{"joint_stiffness": K_j, "joint_damping": D_j}``.
        """
        # pack_params9: K_j and D_j after the id
        return {"joint_stiffness": float(p[1 + kernel9.I_JOINT_STIFFNESS]),
                "joint_damping": float(p[1 + kernel9.I_JOINT_DAMPING])}  # fmt: skip

    def _coefficients(self, x):
        return self.aero.coefficients(kernel.total_alpha(x[kernel.I_U], x[kernel.I_V], x[kernel.I_W]))

    def system(self, x) -> tuple[np.ndarray, np.ndarray]:
        """M9 and f9 at the state ``x`` (:func:`parachute.core.kernel9.system`).

        Parameters
        ----------
        x : array_like, shape (19,)
            State.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            The 9x9 mass matrix and the 9 forcing terms.
        """
        rho, g = self._env(x)
        cn, ct = self._coefficients(x)
        dtype = np.result_type(x, cn, ct)
        mm = np.zeros((9, 9), dtype=dtype)
        f = np.zeros(9, dtype=dtype)
        kernel9.system(x, self._p, rho, g, cn, ct, mm, f)
        return mm, f

    def projection(self, x) -> np.ndarray:
        """T (9x6) with ν9 = T ν6 for a locked joint: v, ω1 kept, ω2 = R21 ω1.

        Parameters
        ----------
        x : array_like, shape (19,)
            State (the attitudes give R21).

        Returns
        -------
        numpy.ndarray, shape (9, 6)
        """
        r1, r2, r12 = (np.zeros((3, 3), dtype=np.result_type(x)) for _ in range(3))
        kernel9.relative_dcm(x, r1, r2, r12)
        t = np.zeros((9, 6), dtype=r12.dtype)
        t[:6, :6] = np.eye(6)
        t[6:, 3:] = r12.T
        return t

    def projected_mass_matrix(self, x) -> np.ndarray:
        """Tᵀ M9 T, the locked system's 6x6 mass matrix about O.

        Parameters
        ----------
        x : array_like, shape (19,)
            State.

        Returns
        -------
        numpy.ndarray, shape (6, 6)
        """
        mm, _ = self.system(x)
        t = self.projection(x)
        return t.T @ mm @ t

    def rhs(self, t: float, x) -> np.ndarray:
        """Time derivative of the 19-state vector (scipy ``fun(t, y)`` order).

        Parameters
        ----------
        t : float
            Time [s] (autonomous).
        x : array_like, shape (19,)
            State (:data:`parachute.core.kernel9.STATE9`).

        Returns
        -------
        numpy.ndarray, shape (19,)
        """
        rho, g = self._env(x)
        cn, ct = self._coefficients(x)
        out = np.empty(kernel9.N_STATE9, dtype=np.result_type(x, cn, ct))
        kernel9.rhs(x, self._p, rho, g, cn, ct, out)
        if self.locked:
            mm, f = self.system(x)
            tt = self.projection(x)
            acc = tt @ np.linalg.solve(tt.T @ mm @ tt, tt.T @ f)
            out[:6] = acc[:6]
            out[kernel9.I_P2 : kernel9.I_R2 + 1] = acc[6:]
        return out

    def energy(self, x) -> float:
        """Kinetic energy of bodies and fluid plus the joint spring's [J] (``kernel9.energy``).

        Parameters
        ----------
        x : array_like, shape (19,)
            State.

        Returns
        -------
        float
        """
        rho, _ = self.environment.at(float(x[kernel.I_H]))
        return float(kernel9.energy(np.asarray(x, dtype=float), self._p, rho))

    def impulse_ned(self, x) -> np.ndarray:
        """Linear impulse of bodies and fluid in NED axes [kg m/s].

        Parameters
        ----------
        x : array_like, shape (19,)
            State.

        Returns
        -------
        numpy.ndarray, shape (3,)
        """
        rho, _ = self.environment.at(float(x[kernel.I_H]))
        out = np.zeros(3)
        kernel9.impulse_ned(np.asarray(x, dtype=float), self._p, rho, out)
        return out

    def start(self, x6) -> np.ndarray:
        """The 19-state of a 6-DoF state with the joint straight and not turning.

        Parameters
        ----------
        x6 : array_like, shape (12,)
            6-DoF state (:data:`parachute.core.kernel.STATE`).

        Returns
        -------
        numpy.ndarray, shape (19,)
            The payload's attitude is the canopy's and ω2 = ω1.
        """
        x6 = np.asarray(x6, dtype=float)
        x = np.zeros(kernel9.N_STATE9)
        x[: kernel.N_STATE] = x6
        x[kernel9.I_P2 : kernel9.I_R2 + 1] = x6[kernel.I_P : kernel.I_R + 1]
        x[kernel9.I_E0 :] = euler_to_quaternion(x6[kernel.I_PHI], x6[kernel.I_THETA], x6[kernel.I_PSI])
        return x

    def initial_state(self, initial: dict, disturb: dict[str, float] | None = None) -> np.ndarray:
        """A preset's start: the free-joint glide or explicit values, plus disturbances.

        Parameters
        ----------
        initial : dict
            ``{"equilibrium": True, "h": ...}`` starts on :func:`free_joint_equilibrium`;
            otherwise values by name (``u, v, w`` [m/s], ``p, q, r`` [rad/s],
            ``phi_deg, theta_deg, psi_deg`` [deg], ``h`` [m]) with the joint straight.
        disturb : dict, optional
            Added to the canopy's state by the same names before the payload is set.

        Returns
        -------
        numpy.ndarray, shape (19,)

        Raises
        ------
        ValueError
            For an unknown name.
        """
        init = dict(initial)
        x6 = np.zeros(kernel.N_STATE)
        base = None
        if init.pop("equilibrium", False):
            base = free_joint_equilibrium(self.params, self.aero).state(h=init.pop("h", 0.0))
            x6 = base[: kernel.N_STATE].copy()
        items = list(init.items()) + list((disturb or {}).items())
        for name, val in items:
            key = name[:-4] if name.endswith("_deg") else name
            if key not in kernel.STATE[: kernel.N_DYNAMIC] + ("h",):
                raise ValueError(f"unknown start or disturbance {name!r}; known: u, v, w, p, q, r, "
                                 "phi_deg, theta_deg, psi_deg, h")  # fmt: skip
            x6[kernel.STATE.index(key)] += val * DEG if name.endswith("_deg") else val
        if base is not None and not (disturb or init):
            return base
        x = self.start(x6)
        if base is not None:  # keep the hanging payload, disturb the canopy
            x[kernel9.I_E0 :] = base[kernel9.I_E0 :]
            x[kernel9.I_P2 : kernel9.I_R2 + 1] = base[kernel9.I_P2 : kernel9.I_R2 + 1]
        return x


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


@dataclass(frozen=True)
class FreeJointEquilibrium:
    """The steady glide of the two-body system.

    Attributes
    ----------
    u, w : float
        Canopy body velocity of O [m/s].
    theta : float
        Canopy pitch [rad].
    theta_payload : float
        Payload pitch [rad] (0: hanging vertically).
    residual : float
        Largest absolute rate of the dynamic states there.
    params : TwoBodyParachute
    solution : object
        The raw ``scipy.optimize.root`` result.
    """

    u: float
    w: float
    theta: float
    theta_payload: float
    residual: float
    params: TwoBodyParachute = dataclasses.field(repr=False)
    solution: object = dataclasses.field(repr=False, default=None)

    @property
    def V(self) -> float:  # noqa: N802
        """Speed of O [m/s]."""
        return math.hypot(self.u, self.w)

    @property
    def alpha(self) -> float:
        """Angle of attack atan(u/w) [rad], Eq. (17)."""
        return math.atan2(self.u, self.w)

    def state(self, h: float = 0.0) -> np.ndarray:
        """The 19-state at this glide, altitude ``h`` [m].

        Parameters
        ----------
        h : float
            Altitude [m].

        Returns
        -------
        numpy.ndarray, shape (19,)
        """
        return _glide_state(self.u, self.w, self.theta, self.theta_payload, h)

    def to_dict(self) -> dict[str, float]:
        """``u, w, V`` [m/s], ``alpha_deg, theta_deg, theta_payload_deg`` and ``residual``."""
        return {
            "u": self.u, "w": self.w, "V": self.V, "alpha_deg": self.alpha / DEG,
            "theta_deg": self.theta / DEG, "theta_payload_deg": self.theta_payload / DEG,
            "residual": self.residual,
        }  # fmt: skip


def _glide_state(u, w, theta, theta2, h=0.0):
    x = np.zeros(kernel9.N_STATE9, dtype=np.result_type(u, w, theta, theta2))
    x[kernel.I_U], x[kernel.I_W], x[kernel.I_THETA], x[kernel.I_H] = u, w, theta, h
    x[kernel9.I_E0] = np.cos(theta2 / 2)
    x[kernel9.I_E2] = np.sin(theta2 / 2)
    return x


def free_joint_equilibrium(params: TwoBodyParachute, aero: AeroModel | None = None,
                           *, tol: float = 1e-10) -> FreeJointEquilibrium:  # fmt: skip
    """The glide with the joint free to turn: canopy tilted, payload hanging.

    Parameters
    ----------
    params : TwoBodyParachute
        At its ``density`` and ``gravity``.
    aero : AeroModel, optional
        Canopy aerodynamics (default Eqs. 9-10).
    tol : float
        Largest accepted absolute rate of a dynamic state, relative to g.

    Returns
    -------
    FreeJointEquilibrium

    Raises
    ------
    NoFreeJointEquilibriumError
        If the root search fails.

    Notes
    -----
    Unknowns u, w, θ (canopy) and θ2 (payload pitch); equations u̇ = ẇ = q̇ = q̇2 = 0
    of :func:`parachute.core.kernel9.rhs` with v = p = q = r = 0 (the planar glide of
    Eqs. 14-17).  Started from the White-Wolf glide, Eqs. (11)-(13).  With K_j = 0
    the payload hangs vertically (θ2 = 0): its weight must pass through C.
    """
    from scipy.optimize import root

    model = TwoBodyModel(params, aero)
    idx = [kernel.I_U, kernel.I_W, kernel.I_Q, kernel9.I_Q2]
    at = params.alpha_trim_deg * DEG
    v0 = math.sqrt(2 * params.mass * params.gravity / (params.density * params.area * params.ct_trim))
    guess = np.array([v0 * math.sin(at), v0 * math.cos(at), 0.0, 0.0])
    scale = np.array([params.gravity, params.gravity, 1.0, 1.0])

    def resid(z):
        return model.rhs(0.0, _glide_state(*z))[idx] / scale

    sol = root(resid, guess, method="hybr", options={"xtol": 1e-14})
    x = _glide_state(*sol.x)
    d = model.rhs(0.0, x)
    dyn = [model.state_names.index(n) for n in model.dynamic_states]
    res = float(np.max(np.abs(d[dyn])))
    if not (sol.success or res < tol * params.gravity) or res > tol * params.gravity:
        raise NoFreeJointEquilibriumError(f"no free-joint glide found: {sol.message}", res)
    return FreeJointEquilibrium(*(float(v) for v in sol.x), residual=res, params=params, solution=sol)


