"""State layout, kinematics and Kirchhoff's equations of motion with apparent inertia.

Frames and conventions (stated once for the whole package)
----------------------------------------------------------
* Body frame: origin O at the canopy centre of pressure, z down the parachute axis
  towards the payload, x and y across it (paper, Fig. 1).  u, v, w are the velocity
  of O and p, q, r the angular velocity, both in body axes.
* Inertial frame: local north-east-down (NED), flat.  Altitude h is up (h = -z_NED).
* Attitude: Euler angles ψ (yaw about z), then θ (pitch about the new y), then φ
  (roll about the body x): the aerospace z-y-x ("3-2-1") sequence.  This is the one
  sequence whose kinematics linearize to the paper's Eqs. (38)-(40),
  φ̇' = p' + r' tan θ0, θ̇' = q', ψ̇' = r' sec θ0; the paper calls it "x-y-z" after
  the axes the three angles turn about.
* State vector (12): ``u v w p q r phi theta psi north east h``; see :data:`STATE`.

Equations of motion
-------------------
With ν = (v, ω) and the generalized mass matrix M = B + A about O, the body's and
fluid's impulse is (P, H) = M ν and Kirchhoff's equations read

    dP/dt + ω × P = F,    dH/dt + ω × H + v × P = M_O,

i.e. M ν̇ = f(ν, forces).  For the axisymmetric tensor of Section I.A these
reduce to Eqs. (7)-(8) of the paper, with two sign errata in the ``u r`` terms and a
missing third moment equation (see ``book/assumptions.md`` and
``tests/test_dynamics.py``).
"""

from __future__ import annotations

import numpy as np

from .aero import AeroModel, PolynomialAero
from .environment import ConstantDensity, ConstantGravity, Environment
from .inertia import apparent_inertia, mass_matrix, rigid_body_inertia
from .params import Parachute

__all__ = ["STATE", "IDX", "N_STATE", "Model", "euler_to_dcm", "atan2_cs"]

#: Names of the state components, in order.
STATE: tuple[str, ...] = (
    "u", "v", "w", "p", "q", "r", "phi", "theta", "psi", "north", "east", "h",
)  # fmt: skip
#: Index of each state by name.
IDX: dict[str, int] = {n: i for i, n in enumerate(STATE)}
N_STATE = len(STATE)


def atan2_cs(y, x):
    """``arctan2`` that also carries a complex-step perturbation.

    For real input this is ``numpy.arctan2``.  For complex input the real part is
    ``arctan2`` of the real parts and the imaginary part is its first-order change,
    (x dy − y dx) / (x² + y²), which is what the complex step needs.
    """
    if np.iscomplexobj(y) or np.iscomplexobj(x):
        yr, xr = np.real(y), np.real(x)
        return np.arctan2(yr, xr) + 1j * (xr * np.imag(y) - yr * np.imag(x)) / (xr**2 + yr**2)
    return np.arctan2(y, x)


def euler_to_dcm(phi: float, theta: float, psi: float) -> np.ndarray:
    """Direction-cosine matrix from body to NED axes for 3-2-1 Euler angles [rad].

    Returns
    -------
    numpy.ndarray, shape (3, 3)
        R with v_NED = R @ v_body; equals
        ``scipy.spatial.transform.Rotation.from_euler("ZYX", [psi, theta, phi])``.
    """
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    return np.array(
        [
            [ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
            [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
            [-st, sf * ct, cf * ct],
        ]
    )


class Model:
    """Eaton's 6-DoF parachute model: parameters, aerodynamics and environment.

    Parameters
    ----------
    params : Parachute
        Mass, inertia, apparent-inertia and aerodynamic parameters.
    aero : AeroModel, optional
        Canopy aerodynamics; defaults to Eqs. (9)-(10) from ``params``.
    environment : Environment, optional
        Atmosphere and gravity along the path; defaults to the constant
        ``params.density`` and ``params.gravity``.

    Notes
    -----
    The aerodynamic force acts at O (the centre of pressure), so it has no moment
    about O; the normal force C_N q S opposes the cross-flow velocity (u, v) and
    the tangential force C_T q S opposes w (Eqs. 14-15).  Gravity acts at the
    centre of mass (0, 0, z_CG).  The payload's own drag and Eaton's empirical
    damping moment are left out, as in the paper's stability study.
    """

    def __init__(
        self,
        params: Parachute,
        aero: AeroModel | None = None,
        environment: Environment | None = None,
    ):
        self.params = params
        self.aero = PolynomialAero.from_params(params) if aero is None else aero
        self.environment = (
            Environment.constant(params.density, params.gravity)
            if environment is None
            else environment
        )
        self.rigid = rigid_body_inertia(params)
        self.apparent_per_density = apparent_inertia(params, density=1.0)
        mass_matrix(params)  # raises early if not positive definite
        self._const = isinstance(self.environment.atmosphere, ConstantDensity) and isinstance(
            self.environment.gravity, ConstantGravity
        )
        if self._const:
            rho, g = self.environment.at(0.0)
            self._rho_g = (rho, g)
            self._minv = np.linalg.inv(self.mass_matrix(rho))

    # ------------------------------------------------------------------ pieces
    def mass_matrix(self, density: float) -> np.ndarray:
        """Generalized 6x6 mass matrix B + A(ρ) about O."""
        return self.rigid + density * self.apparent_per_density

    def loads(self, x, rho: float, g: float):
        """External force and moment about O in body axes.

        Parameters
        ----------
        x : array_like, shape (12,)
            State (see :data:`STATE`); may be complex (complex step).
        rho, g : float
            Density [kg/m^3] and gravity [m/s^2] at the canopy.

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Force [N] and moment about O [N m], each shape (3,).
        """
        p = self.params
        u, v, w = x[0], x[1], x[2]
        phi, theta = x[6], x[7]
        # gravity at the centre of mass
        mg = p.mass * g
        fgx = -mg * np.sin(theta)
        fgy = mg * np.sin(phi) * np.cos(theta)
        fgz = mg * np.cos(phi) * np.cos(theta)
        # aerodynamics at O
        s = np.sqrt(u * u + v * v)
        alpha = atan2_cs(s, w)
        cn, ct = self.aero.coefficients(alpha)
        qs = 0.5 * rho * (u * u + v * v + w * w) * p.area
        s_safe = s if np.real(s) > 1e-300 else 1e-300
        fax = -cn * qs * u / s_safe
        fay = -cn * qs * v / s_safe
        faz = -ct * qs
        force = np.array([fgx + fax, fgy + fay, fgz + faz])
        zc = p.z_cg
        moment = np.array([-zc * fgy, zc * fgx, 0.0 * fgx])
        return force, moment

    def rhs(self, t: float, x) -> np.ndarray:
        """Time derivative of the 12-state vector (scipy ``fun(t, y)`` order).

        Parameters
        ----------
        t : float
            Time [s] (the model is autonomous; kept for ``solve_ivp``).
        x : array_like, shape (12,)
            State (see :data:`STATE`).

        Returns
        -------
        numpy.ndarray, shape (12,)
        """
        if self._const:
            rho, g = self._rho_g
            minv = self._minv
        else:
            rho, g = self.environment.at(float(np.real(x[11])))
            minv = None
        m = self.mass_matrix(rho)
        force, moment = self.loads(x, rho, g)
        nu = np.asarray(x[:6])
        imp = m @ nu
        vel, om = nu[:3], nu[3:]
        pp, hh = imp[:3], imp[3:]
        rhs6 = np.concatenate(
            [force - _cross(om, pp), moment - _cross(om, hh) - _cross(vel, pp)]
        )
        nudot = minv @ rhs6 if minv is not None else np.linalg.solve(m, rhs6)
        out = np.empty(N_STATE, dtype=np.result_type(nudot, x))
        out[:6] = nudot
        out[6:9] = euler_rates(x[3], x[4], x[5], x[6], x[7])
        u, v, w = x[0], x[1], x[2]
        r = euler_to_dcm(x[6], x[7], x[8])
        vn = r @ np.array([u, v, w])
        out[9] = vn[0]
        out[10] = vn[1]
        out[11] = -vn[2]
        return out

    def energy(self, x) -> float:
        """Kinetic energy of body and fluid, ½ νᵀ M ν [J]."""
        rho, _ = self.environment.at(float(x[11]))
        nu = np.asarray(x[:6], dtype=float)
        return 0.5 * nu @ self.mass_matrix(rho) @ nu

    def impulse_ned(self, x) -> np.ndarray:
        """Linear impulse of body and fluid, P = (M ν)[:3], in NED axes [kg m/s]."""
        rho, _ = self.environment.at(float(x[11]))
        nu = np.asarray(x[:6], dtype=float)
        return euler_to_dcm(x[6], x[7], x[8]) @ (self.mass_matrix(rho) @ nu)[:3]


def euler_rates(p, q, r, phi, theta):
    """(φ̇, θ̇, ψ̇) from body rates for 3-2-1 Euler angles [rad/s].

    Notes
    -----
    φ̇ = p + (q sin φ + r cos φ) tan θ, θ̇ = q cos φ − r sin φ,
    ψ̇ = (q sin φ + r cos φ) / cos θ; at φ = 0 these linearize to Eqs. (38)-(40).
    Singular at θ = ±90° (gimbal lock).
    """
    sf, cf = np.sin(phi), np.cos(phi)
    ct = np.cos(theta)
    a = q * sf + r * cf
    return np.array([p + a * np.sin(theta) / ct, q * cf - r * sf, a / ct])


def _cross(a, b):
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )

