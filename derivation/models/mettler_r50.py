"""Mettler/Tischler/Kanade hybrid hover model of the Yamaha R-50 (13 states, 40 parameters).

A physically structured *linear* model of small-helicopter hover dynamics: rigid-body
perturbations coupled to first-order main-rotor tip-path-plane flapping (a, b), the
Bell-Hiller stabilizer bar (c, d) and a yaw-damper (rate gyro) state r_fb.  Structure:
Mettler, Tischler, Kanade, JAHS 47(1) 2002, as coded in `State_Space_SA_40.m` of the
public repository dronefreak/system-identification-helicopter and written out in
../shared/data/README.md:

    u' = Xu u - g theta + Xa a              v' = Yv v + g phi + Yb b + Yped d_ped
    p' = Lu u + Lv v + Lb b + Lw w          q' = Mu u + Mv v + Ma a + Mw w + Mcol d_col
    phi' = p                                theta' = q
    tau_f a' = -a - tau_f q + Ab b + Ac c + Alat d_lat + Alon d_lon
    tau_f b' = -b - tau_f p + Ba a + Bd d + Blat d_lat + Blon d_lon
    w' = Za a + Zb b + Zw w + Zr r + Zcol d_col
    r' = Nv v + Np p + Nw w + Nr r + Nrfb r_fb + Nped d_ped + Ncol d_col
    r_fb' = Kr r + Krfb r_fb
    tau_s c' = -c - tau_s q + Clon d_lon    tau_s d' = -d - tau_s p + Dlat d_lat

Yped and Mcol are the two published entries that the README's structure leaves out; they
are zero in the published set and kept here so that all 40 published values have a place.

Units: SI.  The published values (../shared/data/mettler_r50_hover_params.csv) are in
feet, seconds and radians with normalised inputs; params/mettler_r50_hover.yaml holds them
converted (1 ft = 0.3048 m exactly), and every parameter's unit below says which power of
length it carries.  Gravity is a parameter, 32.2 ft/s^2 = 9.81456 m/s^2 for the published
set, so that Xa = -g holds in SI as it does in feet (the original code's g = 9.8 with
feet-valued derivatives is the units bug the reference warns about).

States are perturbations from hover trim; inputs are perturbations of the normalised
sticks.  Names that mean the same as the helicopter model's (roll_rate, flap_lat, ...) are
spelled the same, so that one log mapping serves both models.
"""

import sympy as sp

from codegen.spec import Argument, FunctionSpec, ModelSpec, Output, Parameter, Variable
from models.common import NONNEGATIVE, POS

SOURCE = 'derivation/models/mettler_r50.py'

# --------------------------------------------------------------------------------------
# Variables (explicit, ordered lists: their order is the component order in C++)
# --------------------------------------------------------------------------------------

# The published state order [u v p q phi theta a b w r r_fb c d].
STATES = [
    Variable('u_body', 'm/s', 'forward velocity, body x axis (perturbation)', 'u'),
    Variable('v_body', 'm/s', 'lateral velocity, body y axis (perturbation)', 'v'),
    Variable('roll_rate', 'rad/s', 'body roll rate', 'p'),
    Variable('pitch_rate', 'rad/s', 'body pitch rate', 'q'),
    Variable('roll', 'rad', 'roll angle (perturbation)', 'phi'),
    Variable('pitch', 'rad', 'pitch angle (perturbation)', 'theta'),
    Variable('flap_lon', 'rad', 'main-rotor longitudinal tip-path-plane flapping, tilt back positive', 'a'),
    Variable('flap_lat', 'rad', 'main-rotor lateral tip-path-plane flapping, tilt right positive', 'b'),
    Variable('w_body', 'm/s', 'vertical velocity, body z axis, down positive (perturbation)', 'w'),
    Variable('yaw_rate', 'rad/s', 'body yaw rate', 'r'),
    Variable('yaw_rate_feedback', 'rad/s', 'state of the yaw-damper (rate gyro) feedback', 'r_fb'),
    Variable('flybar_lon', 'rad', 'stabilizer-bar longitudinal flapping, tilt back positive', 'c'),
    Variable('flybar_lat', 'rad', 'stabilizer-bar lateral flapping, tilt right positive', 'd'),
]

INPUTS = [
    Variable('delta_lat', '1', 'lateral cyclic perturbation, normalised', 'delta_lat'),
    Variable('delta_lon', '1', 'longitudinal cyclic perturbation, normalised', 'delta_lon'),
    Variable('delta_col', '1', 'collective perturbation, normalised', 'delta_col'),
    Variable('delta_ped', '1', 'pedal perturbation, normalised', 'delta_ped'),
]

# Units say the power of length each value carries: m^1 values were multiplied by
# 0.3048 from feet, 1/m values divided by it, the rest are unchanged.
PARAMETERS = [
    Parameter('x_u', '1/s', 'speed damping of u', 'Xu'),
    Parameter('x_a', 'm/(s^2*rad)', 'longitudinal force from flap_lon (-g for a thrust-vector tilt)', 'Xa'),
    Parameter('y_v', '1/s', 'speed damping of v', 'Yv'),
    Parameter('y_b', 'm/(s^2*rad)', 'lateral force from flap_lat (+g for a thrust-vector tilt)', 'Yb'),
    Parameter('l_u', 'rad/(m*s)', 'roll acceleration per forward speed', 'Lu'),
    Parameter('l_v', 'rad/(m*s)', 'roll acceleration per lateral speed', 'Lv'),
    Parameter('l_b', '1/s^2', 'roll acceleration per lateral flapping (hub stiffness and thrust offset)', 'Lb'),
    Parameter('l_w', 'rad/(m*s)', 'roll acceleration per vertical speed', 'Lw'),
    Parameter('m_u', 'rad/(m*s)', 'pitch acceleration per forward speed', 'Mu'),
    Parameter('m_v', 'rad/(m*s)', 'pitch acceleration per lateral speed', 'Mv'),
    Parameter('m_a', '1/s^2', 'pitch acceleration per longitudinal flapping', 'Ma'),
    Parameter('m_w', 'rad/(m*s)', 'pitch acceleration per vertical speed', 'Mw'),
    Parameter('tau_f', 's', 'main-rotor flapping time constant', 'tau_f', **POS),
    Parameter('a_b', '1', 'longitudinal flapping from lateral flapping (cross-coupling)', 'Ab'),
    Parameter('a_c', '1', 'longitudinal flapping from stabilizer-bar flapping c', 'Ac'),
    Parameter('b_a', '1', 'lateral flapping from longitudinal flapping (cross-coupling)', 'Ba'),
    Parameter('b_d', '1', 'lateral flapping from stabilizer-bar flapping d', 'Bd'),
    Parameter('z_a', 'm/(s^2*rad)', 'vertical acceleration per longitudinal flapping', 'Za'),
    Parameter('z_b', 'm/(s^2*rad)', 'vertical acceleration per lateral flapping', 'Zb'),
    Parameter('z_w', '1/s', 'heave damping', 'Zw'),
    Parameter('z_r', 'm/rad', 'vertical acceleration per yaw rate', 'Zr'),
    Parameter('n_v', 'rad/(m*s)', 'yaw acceleration per lateral speed', 'Nv'),
    Parameter('n_p', '1/s', 'yaw acceleration per roll rate', 'Np'),
    Parameter('n_w', 'rad/(m*s)', 'yaw acceleration per vertical speed', 'Nw'),
    Parameter('n_r', '1/s', 'yaw damping', 'Nr'),
    Parameter('n_rfb', '1/s', 'yaw acceleration per yaw-damper feedback state', 'Nrfb'),
    Parameter('k_r', '1/s', 'yaw-damper feedback gain on yaw rate', 'Kr'),
    Parameter('k_rfb', '1/s', 'yaw-damper feedback pole', 'Krfb'),
    Parameter('tau_s', 's', 'stabilizer-bar flapping time constant', 'tau_s', **POS),
    Parameter('y_ped', 'm/s^2', 'lateral acceleration per unit pedal', 'Yped'),
    Parameter('m_col', 'rad/s^2', 'pitch acceleration per unit collective', 'Mcol'),
    Parameter('a_lat', 'rad', 'longitudinal flapping per unit lateral cyclic', 'Alat'),
    Parameter('a_lon', 'rad', 'longitudinal flapping per unit longitudinal cyclic', 'Alon'),
    Parameter('b_lat', 'rad', 'lateral flapping per unit lateral cyclic', 'Blat'),
    Parameter('b_lon', 'rad', 'lateral flapping per unit longitudinal cyclic', 'Blon'),
    Parameter('z_col', 'm/s^2', 'vertical acceleration per unit collective', 'Zcol'),
    Parameter('n_ped', 'rad/s^2', 'yaw acceleration per unit pedal', 'Nped'),
    Parameter('n_col', 'rad/s^2', 'yaw acceleration per unit collective', 'Ncol'),
    Parameter('c_lon', 'rad', 'stabilizer-bar flapping per unit longitudinal cyclic', 'Clon'),
    Parameter('d_lat', 'rad', 'stabilizer-bar flapping per unit lateral cyclic', 'Dlat'),
    Parameter('gravity', 'm/s^2', 'gravitational acceleration (32.2 ft/s^2 in the published set)', 'g', **NONNEGATIVE),
]

x = sp.Matrix([v.sym() for v in STATES])
u = sp.Matrix([v.sym() for v in INPUTS])
params = sp.Matrix([p.sym() for p in PARAMETERS])

P = {p.symbol: s for p, s in zip(PARAMETERS, params)}


# --------------------------------------------------------------------------------------
# Model equations
# --------------------------------------------------------------------------------------

def dynamics(state, inputs):
    """x_dot = A(p) x + B(p) u, written row by row as published."""
    (u_b, v_b, p_r, q_r, phi, theta, a, b, w_b, r_r, r_fb, c, d) = state
    d_lat, d_lon, d_col, d_ped = inputs
    g = P['g']
    tau_f, tau_s = P['tau_f'], P['tau_s']

    u_dot = P['Xu'] * u_b - g * theta + P['Xa'] * a
    v_dot = P['Yv'] * v_b + g * phi + P['Yb'] * b + P['Yped'] * d_ped
    p_dot = P['Lu'] * u_b + P['Lv'] * v_b + P['Lb'] * b + P['Lw'] * w_b
    q_dot = P['Mu'] * u_b + P['Mv'] * v_b + P['Ma'] * a + P['Mw'] * w_b + P['Mcol'] * d_col
    phi_dot = p_r
    theta_dot = q_r
    a_dot = (-a - tau_f * q_r + P['Ab'] * b + P['Ac'] * c
             + P['Alat'] * d_lat + P['Alon'] * d_lon) / tau_f
    b_dot = (-b - tau_f * p_r + P['Ba'] * a + P['Bd'] * d
             + P['Blat'] * d_lat + P['Blon'] * d_lon) / tau_f
    w_dot = P['Za'] * a + P['Zb'] * b + P['Zw'] * w_b + P['Zr'] * r_r + P['Zcol'] * d_col
    r_dot = (P['Nv'] * v_b + P['Np'] * p_r + P['Nw'] * w_b + P['Nr'] * r_r + P['Nrfb'] * r_fb
             + P['Nped'] * d_ped + P['Ncol'] * d_col)
    r_fb_dot = P['Kr'] * r_r + P['Krfb'] * r_fb
    c_dot = (-c - tau_s * q_r + P['Clon'] * d_lon) / tau_s
    d_dot = (-d - tau_s * p_r + P['Dlat'] * d_lat) / tau_s

    return sp.Matrix([u_dot, v_dot, p_dot, q_dot, phi_dot, theta_dot, a_dot, b_dot,
                      w_dot, r_dot, r_fb_dot, c_dot, d_dot])


# --------------------------------------------------------------------------------------
# Generated functions
# --------------------------------------------------------------------------------------

def _arguments():
    return [
        Argument('x', list(x), 'state (perturbations from hover trim)',
                 component_names=[v.name for v in STATES]),
        Argument('u', list(u), 'input (stick perturbations)',
                 component_names=[v.name for v in INPUTS]),
        Argument('p', list(params), 'parameters', component_names=[p.name for p in PARAMETERS]),
    ]


def build():
    f = dynamics(x, u)
    functions = [
        FunctionSpec(
            'Dynamics',
            'State derivative x_dot = A(p) x + B(p) u of the Mettler R-50 hover model.',
            _arguments(), [Output('f', f, 'state derivative, SI units per state per second')],
            return_value=True),
        FunctionSpec(
            'DynamicsJacobians',
            'State derivative and its partial derivatives; df_dx is the system matrix A,\n'
            'df_du the input matrix B, df_dp the parameter sensitivities.',
            _arguments(),
            [Output('f', f, 'state derivative'),
             Output('df_dx', f.jacobian(x), 'system matrix A = df/dx'),
             Output('df_du', f.jacobian(u), 'input matrix B = df/du'),
             Output('df_dp', f.jacobian(params), 'partial of f w.r.t. the parameters')]),
    ]
    return ModelSpec(
        name='mettler_r50',
        source=SOURCE,
        description='Mettler hybrid hover model of the Yamaha R-50 (linear, 13 states, SI units).',
        vectors=[('state', STATES), ('input', INPUTS)],
        parameters=PARAMETERS,
        functions=functions,
    )
