"""Frames and Euler angles shared by every model, generated for the C++ that needs them.

NED inertial, forward-right-down body axes, Z-Y-X Euler angles (models/common.py, one
source for the derivations).  The runtime takes the rotation from here instead of
writing it again (Eigen's AngleAxis products compute the same matrix, rounded
differently).
"""

import sympy as sp

from codegen.spec import Argument, FunctionSpec, ModelSpec, Output, Variable
from models.common import euler_rate_matrix, rotation_body_to_ned

SOURCE = 'derivation/models/frames.py'

EULER = [
    Variable('roll', 'rad', 'roll angle (Z-Y-X Euler)', 'phi'),
    Variable('pitch', 'rad', 'pitch angle (Z-Y-X Euler)', 'theta'),
    Variable('yaw', 'rad', 'yaw angle (Z-Y-X Euler)', 'psi'),
]

euler = [v.sym() for v in EULER]


def build():
    argument = [Argument('euler', euler, 'Z-Y-X Euler angles [rad]', component_names=[v.name for v in EULER])]
    functions = [
        FunctionSpec(
            'RotationBodyToNed',
            'R(Theta): maps body-axis vectors to NED, v_ned = R v_body (Z-Y-X Euler angles).',
            argument, [Output('rotation', rotation_body_to_ned(*euler), 'R(Theta), body to NED')],
            return_value=True),
        FunctionSpec(
            'EulerRateMatrix',
            'H(Theta): Euler-angle rates from body rates, Theta_dot = H(Theta) omega.',
            argument, [Output('euler_rate_matrix', euler_rate_matrix(euler[0], euler[1]), 'H(Theta)')],
            return_value=True),
    ]
    return ModelSpec(
        name='frames',
        source=SOURCE,
        description='Frames: NED inertial, forward-right-down body, Z-Y-X Euler angles.',
        vectors=[('euler', EULER)],
        parameters=[],
        functions=functions,
    )
