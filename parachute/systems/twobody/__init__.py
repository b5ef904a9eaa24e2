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

The parts: :mod:`.parameters`, :mod:`.kinematics`, :mod:`.model`.
"""

from ...model.params import TWO_BODY_FIELD_DOCS
from .parameters import (
    TwoBodyParachute, Split, split, payload_sphere, pack_params9, critical_damping, joint_time_scales, check_physical,
    check_glide, MIN_JOINT_TIME_SCALE, GLIDE_SPEED_RATIO, NoFreeJointEquilibriumError,
)  # fmt: skip
from .kinematics import euler_to_quaternion, joint_angles, body_axes, PAYLOAD_COLUMNS, payload_columns
from .model import TwoBodyModel, FreeJointEquilibrium, free_joint_equilibrium

# The data of the parts, bound here again with their doc-comments so that the API page
# documents them under this package's name (autodoc reads doc-comments of assignments only).

#: Columns a two-body (19-state, :mod:`parachute.core.kernel9`) run adds to a trajectory's table
#: after :data:`parachute.integrate.simulate.OUTPUT_COLUMNS`, in order: the payload's angular velocity
#: ``p2 q2 r2`` [rad/s] in payload axes; its payload-to-NED quaternion ``e0 e1 e2 e3`` (scalar
#: first, as integrated); the swing ``joint_deg`` of the payload off the canopy axis [deg]
#: (:func:`joint_angles`); and the two ends of the riser, the confluence C = O + R1 (0, 0, l_c)
#: and the payload's centre P = C + R2 (0, 0, L2), as ``north east`` [m] and altitude ``h`` [m]
#: like O's own columns.  A file with them needs no parameter set to draw canopy, riser and payload.
PAYLOAD_COLUMNS = PAYLOAD_COLUMNS  # noqa: PLW0127 - from .kinematics

#: Shortest joint time scale [s] a two-body run may have: a joint that settles in less than a
#: microsecond is a lock (fly the rigid preset); below it explicit steps number in the tens of
#: millions per minute flown, and a value such as 1e308 overflows the joint's torque.
MIN_JOINT_TIME_SCALE = MIN_JOINT_TIME_SCALE  # noqa: PLW0127 - from .parameters

#: Largest ratio between the free-joint glide speed and the rigid glide's (either way): the joint
#: changes the attitude of the glide, not its drag balance by an order of magnitude.
GLIDE_SPEED_RATIO = GLIDE_SPEED_RATIO  # noqa: PLW0127 - from .parameters

__all__ = [
    "TwoBodyParachute", "Split", "split", "payload_sphere", "pack_params9", "TwoBodyModel", "critical_damping",
    "FreeJointEquilibrium", "NoFreeJointEquilibriumError", "free_joint_equilibrium",
    "euler_to_quaternion", "joint_angles", "body_axes", "TWO_BODY_FIELD_DOCS",
    "joint_time_scales", "check_physical", "check_glide", "MIN_JOINT_TIME_SCALE", "GLIDE_SPEED_RATIO",
    "PAYLOAD_COLUMNS", "payload_columns",
]  # fmt: skip
