"""The 9-DoF canopy-payload model (the model contract on :mod:`parachute.core.kernel9`) and its free-joint glide.

Part of :mod:`parachute.systems.twobody` (its docstring describes the model and the split).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...model.aero import AeroModel, DEG, PolynomialAero
from ..contract import Capability
from ...model.environment import Environment
from ...model.dynamics import DYNAMIC_STATES, Model, cached_environment
from ...core import kernel, kernel9

from .parameters import NoFreeJointEquilibriumError, TwoBodyParachute, pack_params9, split
from .kinematics import PAYLOAD_COLUMNS, euler_to_quaternion, joint_angles, payload_columns

__all__ = ["TwoBodyModel", "FreeJointEquilibrium", "free_joint_equilibrium"]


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
        if self.environment.windy:
            raise ValueError("environment.wind: the two-body model carries no wind (its kernel, "
                             "parachute.core.kernel9, flies still air only); fly the 6-DoF model in a wind")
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
            if key not in DYNAMIC_STATES + ("h",):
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


