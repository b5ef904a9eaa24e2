"""The two-body state's quaternions, body axes, joint angles and the payload's trajectory columns.

Part of :mod:`parachute.systems.twobody` (its docstring describes the model and the split).
"""

from __future__ import annotations

import math

import numpy as np

from ...model.aero import DEG
from ...core import kernel, kernel9

from .parameters import TwoBodyParachute, split

__all__ = ["euler_to_quaternion", "joint_angles", "body_axes", "PAYLOAD_COLUMNS", "payload_columns"]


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

