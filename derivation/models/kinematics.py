"""Flight-path reconstruction model for the data-compatibility check of flight logs.

Before any aerodynamic parameter is fitted, the logged signals must agree with each other
kinematically (Jategaonkar, Flight Vehicle System Identification, ch. 10): Euler angles
must be the integral of the body rates, and NED velocities the integral of the measured
specific force rotated into NED plus gravity.  Here the measured rates and specific forces
are the model's *inputs*, corrected by a scale factor and a bias per channel (a per-channel
time shift is the identification's per-input delay), and the integrated attitude and
velocity are compared with the logged ones.  `heli check-log` fits this model with the
same output-error machinery as `heli identify`.

Sensor model per channel:  measured = scale * true + bias,  so  true = (measured - bias) / scale.

Frames as in the helicopter model: NED, forward-right-down body axes, Z-Y-X Euler angles,
R maps body to NED.  The specific force is what an accelerometer at the centre of gravity
reads: f = R^T (v_dot - g e_z), i.e. about (0, 0, -g) when level and at rest.
"""

import sympy as sp

from codegen.spec import Argument, FunctionSpec, ModelSpec, Output, Parameter, Variable
# The same frames and Euler angles as every model, from the same code.
from models.common import NONNEGATIVE, euler_rate_matrix, rotation_body_to_ned

SOURCE = 'derivation/models/kinematics.py'

# --------------------------------------------------------------------------------------
# Variables (explicit, ordered lists: their order is the component order in C++)
# --------------------------------------------------------------------------------------

STATES = [
    Variable('roll', 'rad', 'roll angle (Z-Y-X Euler)', 'phi'),
    Variable('pitch', 'rad', 'pitch angle (Z-Y-X Euler)', 'theta'),
    Variable('yaw', 'rad', 'yaw angle (Z-Y-X Euler)', 'psi'),
    Variable('v_north', 'm/s', 'velocity north (NED)', 'v_x'),
    Variable('v_east', 'm/s', 'velocity east (NED)', 'v_y'),
    Variable('v_down', 'm/s', 'velocity down (NED)', 'v_z'),
]

# Inputs are the logged sensor signals, named as log signals are.
INPUTS = [
    Variable('roll_rate', 'rad/s', 'measured body roll rate', 'p_m'),
    Variable('pitch_rate', 'rad/s', 'measured body pitch rate', 'q_m'),
    Variable('yaw_rate', 'rad/s', 'measured body yaw rate', 'r_m'),
    Variable('accel_x', 'm/s^2', 'measured specific force along body x', 'f_x,m'),
    Variable('accel_y', 'm/s^2', 'measured specific force along body y', 'f_y,m'),
    Variable('accel_z', 'm/s^2', 'measured specific force along body z (about -g at rest)', 'f_z,m'),
]

# One scale factor and one bias per input channel, in input order, then gravity.
PARAMETERS = []
for _channel in INPUTS:
    PARAMETERS.append(Parameter('%s_scale' % _channel.name, '1',
                                'scale factor of %s (1 for an ideal sensor)' % _channel.name,
                                'k_%s' % _channel.symbol))
    PARAMETERS.append(Parameter('%s_bias' % _channel.name, _channel.unit,
                                'bias of %s (0 for an ideal sensor)' % _channel.name,
                                'b_%s' % _channel.symbol))
PARAMETERS.append(Parameter('gravity', 'm/s^2', 'gravitational acceleration', 'g', **NONNEGATIVE))

x = sp.Matrix([v.sym() for v in STATES])
u = sp.Matrix([v.sym() for v in INPUTS])
params = sp.Matrix([p.sym() for p in PARAMETERS])

P = {p.name: s for p, s in zip(PARAMETERS, params)}


# --------------------------------------------------------------------------------------
# Model equations
# --------------------------------------------------------------------------------------

def corrected(inputs, index):
    """The true signal of input channel `index` from its sensor model."""
    name = INPUTS[index].name
    return (inputs[index] - P['%s_bias' % name]) / P['%s_scale' % name]


def dynamics(state, inputs):
    """Euler-angle kinematics driven by the corrected rates; NED velocity driven by the
    corrected specific force rotated to NED plus gravity."""
    phi, theta, psi = state[0], state[1], state[2]
    rates = sp.Matrix([corrected(inputs, i) for i in range(3)])
    force = sp.Matrix([corrected(inputs, i) for i in range(3, 6)])
    euler_rates = euler_rate_matrix(phi, theta) * rates
    velocity_dot = rotation_body_to_ned(phi, theta, psi) * force + sp.Matrix([0, 0, P['gravity']])
    return sp.Matrix([euler_rates, velocity_dot])


# --------------------------------------------------------------------------------------
# Generated functions
# --------------------------------------------------------------------------------------

def _arguments():
    return [
        Argument('x', list(x), 'state', component_names=[v.name for v in STATES]),
        Argument('u', list(u), 'measured rates and specific forces',
                 component_names=[v.name for v in INPUTS]),
        Argument('p', list(params), 'sensor parameters',
                 component_names=[p.name for p in PARAMETERS]),
    ]


def build():
    f = dynamics(x, u)
    functions = [
        FunctionSpec(
            'Dynamics',
            'Kinematic state derivative from the corrected rate and specific-force signals.',
            _arguments(), [Output('f', f, 'state derivative')], return_value=True),
        FunctionSpec(
            'DynamicsJacobians',
            'Kinematic state derivative and its partial derivatives.',
            _arguments(),
            [Output('f', f, 'state derivative'),
             Output('df_dx', f.jacobian(x), 'partial of f w.r.t. the state'),
             Output('df_du', f.jacobian(u), 'partial of f w.r.t. the measured signals'),
             Output('df_dp', f.jacobian(params), 'partial of f w.r.t. the sensor parameters')]),
    ]
    return ModelSpec(
        name='kinematics',
        source=SOURCE,
        description='Flight-path reconstruction (attitude and NED velocity kinematics) for log checks.',
        vectors=[('state', STATES), ('input', INPUTS)],
        parameters=PARAMETERS,
        functions=functions,
    )
