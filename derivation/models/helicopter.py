"""Nonlinear model of a small flybarred unmanned helicopter.

The plant of Zhou et al., "Nonlinear adaptive tracking control for a small-scale
unmanned helicopter using a learning algorithm with the least parameters", Nonlinear
Dynamics 89 (2017), Sect. 3, as reconstructed in
../shared/reference/plant-model-reconstruction.md.  Equation numbers (8)...(31) below
are that reconstruction's; docs/model.md gives the provenance of every term.

Frames: NED inertial, forward-right-down body, Z-Y-X Euler angles, R maps body to NED.

The main-rotor induced velocity v_im is implicit (thrust and inflow depend on each
other).  It is therefore an *argument* of the dynamics, and the inflow equation is a
separate residual g(x, u, p, wind, v_im) = 0 whose partial derivatives let the runtime
build total Jacobians with the implicit-function theorem.

Read top to bottom: symbols, then the model equations, then the list of functions that
are generated from them.
"""

import sympy as sp

from codegen.spec import Argument, FunctionSpec, ModelSpec, Output, Parameter, Variable
# Frames, Euler kinematics and bound presets shared by every model (re-exported: other
# models import them from here too).
from models.common import (NONNEG, POS, euler_rate_matrix, product_as_written,  # noqa: F401
                           rotation_body_to_ned)
from models.common import smooth_norm as _smooth_norm

SOURCE = 'derivation/models/helicopter.py'

# --------------------------------------------------------------------------------------
# Variables (explicit, ordered lists: their order is the component order in C++)
# --------------------------------------------------------------------------------------

STATES = [
    Variable('north', 'm', 'position north (NED)', 'x'),
    Variable('east', 'm', 'position east (NED)', 'y'),
    Variable('down', 'm', 'position down (NED)', 'z'),
    Variable('v_north', 'm/s', 'velocity north (NED)', 'v_x'),
    Variable('v_east', 'm/s', 'velocity east (NED)', 'v_y'),
    Variable('v_down', 'm/s', 'velocity down (NED)', 'v_z'),
    Variable('roll', 'rad', 'roll angle (Z-Y-X Euler)', 'phi'),
    Variable('pitch', 'rad', 'pitch angle (Z-Y-X Euler)', 'theta'),
    Variable('yaw', 'rad', 'yaw angle (Z-Y-X Euler)', 'psi'),
    Variable('roll_rate', 'rad/s', 'body roll rate', 'p'),
    Variable('pitch_rate', 'rad/s', 'body pitch rate', 'q'),
    Variable('yaw_rate', 'rad/s', 'body yaw rate', 'r'),
    Variable('flap_lon', 'rad', 'main-rotor longitudinal tip-path-plane flapping, tilt back positive', 'a'),
    Variable('flap_lat', 'rad', 'main-rotor lateral tip-path-plane flapping, tilt right positive', 'b'),
    Variable('flybar_lon', 'rad', 'stabilizer-bar longitudinal flapping, tilt back positive', 'c'),
    Variable('flybar_lat', 'rad', 'stabilizer-bar lateral flapping, tilt right positive', 'd'),
    Variable('yaw_gyro_integral', 's', 'integrator state of the AVCS heading-hold gyro (normalised input x s)', 'delta_ped_int'),
]

INPUTS = [
    Variable('delta_lat', '1', 'lateral cyclic, normalised to [-1, 1], positive rolls right', 'delta_lat'),
    Variable('delta_lon', '1', 'longitudinal cyclic, normalised to [-1, 1], positive pitches up', 'delta_lon'),
    Variable('delta_col', '1', 'collective, normalised to [-1, 1], positive raises thrust', 'delta_col'),
    Variable('delta_ped', '1', 'pedal: yaw-rate command into the AVCS gyro, normalised to [-1, 1]', 'delta_ped'),
]

# Wind enters only through the air-relative velocity.  Both frames are arguments so that
# NED winds (turbulence) and body-axis gusts (the paper's) both have exact Jacobians.
WIND = [
    Variable('wind_north', 'm/s', 'wind velocity north, NED axes', 'V_w,N'),
    Variable('wind_east', 'm/s', 'wind velocity east, NED axes', 'V_w,E'),
    Variable('wind_down', 'm/s', 'wind velocity down, NED axes', 'V_w,D'),
    Variable('wind_body_x', 'm/s', 'wind velocity along body x', 'u_w'),
    Variable('wind_body_y', 'm/s', 'wind velocity along body y', 'v_w'),
    Variable('wind_body_z', 'm/s', 'wind velocity along body z', 'w_w'),
]

# Where a parameter has a range of validity beyond its sign, it is given: the model is of a
# small unmanned helicopter (a 0.1 kg micro helicopter to a 1 t unmanned one) flying in the
# atmosphere (air density from about 12 km altitude to a cold day at sea level), so that a
# value typed wrong by orders of magnitude is an input error, not a run that fails later.
PARAMETERS = [
    Parameter('mass', 'kg', 'total mass', 'm', lower=0.1, upper=1000.0),
    Parameter('inertia_xx', 'kg*m^2', 'roll moment of inertia', 'I_x', **POS),
    Parameter('inertia_yy', 'kg*m^2', 'pitch moment of inertia', 'I_y', **POS),
    Parameter('inertia_zz', 'kg*m^2', 'yaw moment of inertia', 'I_z', **POS),
    Parameter('gravity', 'm/s^2', 'gravitational acceleration', 'g', **NONNEG),
    Parameter('air_density', 'kg/m^3', 'air density', 'rho', lower=0.3, upper=1.6),
    Parameter('rotor_radius', 'm', 'main-rotor radius', 'R', **POS),
    Parameter('rotor_speed', 'rad/s', 'main-rotor speed (governed)', 'Omega', **NONNEG),
    Parameter('blade_count', '1', 'number of main-rotor blades', 'b_m', **POS),
    Parameter('blade_chord', 'm', 'main-rotor blade chord', 'c_m', **POS),
    Parameter('lift_curve_slope', '1/rad', 'main-rotor blade lift-curve slope', 'C_la', **POS),
    Parameter('servo_gain', 'rad', 'actuator output angle per unit normalised input', 'K_a', **POS),
    Parameter('collective_linkage_gain', '1', 'linkage ratio collective actuator to blade pitch', 'K_col'),
    Parameter('lon_linkage_gain', '1', 'linkage ratio elevator actuator to swash-plate tilt', 'K_lon'),
    Parameter('lat_linkage_gain', '1', 'linkage ratio aileron actuator to swash-plate tilt', 'K_lat'),
    Parameter('collective_offset', 'rad', 'blade pitch at zero collective input', 'theta_col0', lower=-0.5, upper=0.5),
    Parameter('lon_cyclic_offset', 'rad', 'swash-plate longitudinal tilt at zero input', 'theta_lon0', lower=-0.5, upper=0.5),
    Parameter('lat_cyclic_offset', 'rad', 'swash-plate lateral tilt at zero input', 'theta_lat0', lower=-0.5, upper=0.5),
    Parameter('bell_mixing_gain', '1', 'Bell gain: swash plate to main-blade cyclic', 'K_bel'),
    Parameter('hiller_mixing_gain', '1', 'Hiller gain: stabilizer-bar flapping to main-blade cyclic', 'K_sb'),
    Parameter('rotor_time_constant', 's', 'main-rotor tip-path-plane time constant', 'tau_m', **POS),
    Parameter('flybar_time_constant', 's', 'stabilizer-bar flapping time constant', 'tau_s', **POS),
    Parameter('flap_coupling_lon_lat', '1/s', 'lateral-to-longitudinal flapping cross-coupling', 'A_bs'),
    Parameter('flap_coupling_lat_lon', '1/s', 'longitudinal-to-lateral flapping cross-coupling', 'B_as'),
    Parameter('hub_stiffness', 'N*m/rad', 'main-rotor hub spring constant', 'k_beta', **NONNEG),
    Parameter('hub_height', 'm', 'height of the main-rotor hub above the centre of gravity', 'H_mr'),
    Parameter('fuselage_area_x', 'm^2', 'longitudinal effective fuselage drag area', 'S_fux', **NONNEG),
    Parameter('fuselage_area_y', 'm^2', 'lateral effective fuselage drag area', 'S_fuy', **NONNEG),
    Parameter('fuselage_area_z', 'm^2', 'vertical effective fuselage drag area', 'S_fuz', **NONNEG),
    Parameter('fin_area', 'm^2', 'vertical-fin area', 'S_vt', **NONNEG),
    Parameter('fin_lift_slope', '1/rad', 'vertical-fin lift-curve slope', 'C_lvt', **NONNEG),
    Parameter('fin_arm', 'm', 'distance of the vertical fin behind the centre of gravity', 'D_vt'),
    Parameter('fin_height', 'm', 'height of the vertical fin above the centre of gravity', 'H_vt'),
    Parameter('tail_induced_velocity', 'm/s', 'tail-rotor induced velocity seen by the fin', 'v_it'),
    Parameter('yaw_damping', '1/s', 'identified yaw damping', 'N_r'),
    Parameter('yaw_gyro_proportional', '1/s', 'AVCS proportional gain N_1 = N_ped k_P', 'N_1'),
    Parameter('yaw_gyro_integral_gain', '1/s^2', 'AVCS integral gain N_2 = N_ped k_I', 'N_2'),
    Parameter('yaw_rate_command_gain', 'rad/s', 'yaw-rate command per unit pedal input', 'K_r'),
]

# Smoothing speed that keeps square roots of squared airspeeds differentiable at zero
# airspeed (stopped rotor, calm air).  It shifts the hover inflow by about 3e-8 relative.
AIRSPEED_SMOOTHING = sp.Float(1e-3)
CONSTANTS = [('airspeed_smoothing', 1e-3, 'm/s',
              'speed added in quadrature inside airspeed magnitudes so they stay smooth at zero')]

x = sp.Matrix([v.sym() for v in STATES])
u = sp.Matrix([v.sym() for v in INPUTS])
wind = sp.Matrix([v.sym() for v in WIND])
params = sp.Matrix([p.sym() for p in PARAMETERS])
v_im = sp.Symbol('v_im', real=True)  # main-rotor induced velocity, positive down [m/s]

P = {p.name: s for p, s in zip(PARAMETERS, params)}


def smooth_norm(*components):
    """An airspeed magnitude that is differentiable at zero (models.common.smooth_norm)."""
    return _smooth_norm(components, AIRSPEED_SMOOTHING)


# --------------------------------------------------------------------------------------
# Model equations
# --------------------------------------------------------------------------------------

def air_relative_velocity(state, wind_vector):
    """(7) Body-axis velocity relative to the air: R^T (v - V_w,NED) - V_w,body."""
    R = rotation_body_to_ned(state[6], state[7], state[8])
    v_ned = state[3:6, 0]
    return R.T * (v_ned - wind_vector[0:3, 0]) - wind_vector[3:6, 0]


def collective_pitch(delta_col):
    """(8) collective blade pitch theta_col [rad] (theta_col0: offset, default 0)."""
    return P['collective_linkage_gain'] * P['servo_gain'] * delta_col + P['collective_offset']


def thrust_gain():
    """(11) k1 = rho Omega R^2 C_la b_m c_m / 4 [N*s/m] of the blade-element thrust
    T = k1 (w_b - v_im), as a product in the written order (the runtime's collective
    inversion uses it through the generated DesignModelFromPlant)."""
    return product_as_written(P['air_density'], P['rotor_speed'], P['rotor_radius'], P['rotor_radius'],
                              P['lift_curve_slope'], P['blade_count'], P['blade_chord'], sp.Rational(1, 4))


def rotor_state(state, inputs, wind_vector):
    """Quantities of the main rotor shared by the inflow residual and the dynamics."""
    a, b = state[12], state[13]
    u_bar, v_bar, w_bar = air_relative_velocity(state, wind_vector)
    theta_col = collective_pitch(inputs[2])
    # (9) air velocity normal to the tip-path plane, positive down through the disk
    w_r = w_bar + a * u_bar - b * v_bar
    # (10) effective blade velocity (untwisted blades)
    w_b = w_r + sp.Rational(2, 3) * P['rotor_speed'] * P['rotor_radius'] * theta_col
    # (11) blade-element thrust, positive up
    thrust = thrust_gain() * (w_b - v_im)
    return dict(u_bar=u_bar, v_bar=v_bar, w_bar=w_bar, w_r=w_r, w_b=w_b, thrust=thrust)


def inflow_residual(state, inputs, wind_vector):
    """(11)-(13) as one residual in newtons, zero at the induced velocity v_im.

    Momentum theory gives T = 2 rho pi R^2 v_im sqrt(u^2 + v^2 + (w_r - v_im)^2); squaring
    it gives the reference's form (13).  This unsquared form keeps the sign of v_im for
    negative thrust, and blade-element thrust makes it strictly increasing in v_im
    outside the vortex-ring state.
    """
    rotor = rotor_state(state, inputs, wind_vector)
    disk_area = sp.pi * P['rotor_radius']**2
    through_disk = smooth_norm(rotor['u_bar'], rotor['v_bar'], rotor['w_r'] - v_im)
    momentum_thrust = 2 * P['air_density'] * disk_area * v_im * through_disk
    return momentum_thrust - rotor['thrust']


def dynamics(state, inputs, wind_vector):
    """State derivative x_dot = f(x, u, p, wind, v_im), eqs. (1)-(31)."""
    phi, theta, psi = state[6], state[7], state[8]
    p_rate, q_rate, r_rate = state[9], state[10], state[11]
    a, b = state[12], state[13]
    rho = P['air_density']

    rotor = rotor_state(state, inputs, wind_vector)
    u_bar, v_bar, w_bar = rotor['u_bar'], rotor['v_bar'], rotor['w_bar']
    thrust = rotor['thrust']

    # (14) main-rotor forces, body axes (thrust tilted with the tip-path plane)
    X_mr = -thrust * sp.sin(a)
    Y_mr = thrust * sp.sin(b)
    Z_mr = -thrust * sp.cos(a) * sp.cos(b)
    # (15) hub-spring and thrust-offset moments
    hub_moment = P['hub_stiffness'] + thrust * P['hub_height']
    L_mr = hub_moment * sp.sin(b)
    M_mr = hub_moment * sp.sin(a)

    # (16)-(17) fuselage drag in the rotor downwash
    V_f = smooth_norm(u_bar, v_bar, w_bar - v_im)
    X_fus = -rho / 2 * P['fuselage_area_x'] * u_bar * V_f
    Y_fus = -rho / 2 * P['fuselage_area_y'] * v_bar * V_f
    Z_fus = -rho / 2 * P['fuselage_area_z'] * (w_bar - v_im) * V_f

    # (18)-(20) vertical fin (Zhou's side velocity; the |v_vt| cross-flow term smoothed)
    v_vt = v_bar - P['tail_induced_velocity'] - r_rate * P['fin_arm']
    V_vt = smooth_norm(u_bar, w_bar + q_rate * P['fin_arm'])
    Y_vt = -rho / 2 * P['fin_area'] * (P['fin_lift_slope'] * V_vt + smooth_norm(v_vt)) * v_vt
    L_vt = Y_vt * P['fin_height']

    # (21)-(22) force and moment assembly (yaw moment: identified channel below)
    force_body = sp.Matrix([X_mr + X_fus, Y_mr + Y_fus + Y_vt, Z_mr + Z_fus])
    L = L_mr + L_vt
    M = M_mr

    # (1)-(2) translational kinematics and dynamics, NED
    R = rotation_body_to_ned(phi, theta, psi)
    position_dot = state[3:6, 0]
    velocity_dot = sp.Matrix([0, 0, P['gravity']]) + R * force_body / P['mass']
    # (3) Euler-angle kinematics
    euler_dot = euler_rate_matrix(phi, theta) * sp.Matrix([p_rate, q_rate, r_rate])
    # (4) roll and pitch rows of Euler's equation, diagonal inertia
    p_dot = ((P['inertia_yy'] - P['inertia_zz']) * q_rate * r_rate + L) / P['inertia_xx']
    q_dot = ((P['inertia_zz'] - P['inertia_xx']) * p_rate * r_rate + M) / P['inertia_yy']
    # (29)-(31) yaw row replaced by the identified yaw channel with the AVCS PI gyro
    r_dot, yaw_int_dot = yaw_channel(state, inputs)

    return sp.Matrix([
        position_dot,
        velocity_dot,
        euler_dot,
        sp.Matrix([p_dot, q_dot, r_dot]),
        flapping_rates(state, inputs),
        sp.Matrix([yaw_int_dot]),
    ])


def yaw_channel(state, inputs):
    """(29)-(31) d/dt [r, delta_ped_int]: the identified yaw channel with the AVCS PI gyro."""
    r_rate, yaw_int, d_ped = state[11], state[16], inputs[3]
    yaw_rate_error = P['yaw_rate_command_gain'] * d_ped - r_rate
    r_dot = (P['yaw_damping'] * r_rate + P['yaw_gyro_proportional'] * yaw_rate_error
             + P['yaw_gyro_integral_gain'] * yaw_int)
    return r_dot, yaw_rate_error


def flapping_rates(state, inputs):
    """(23)-(27) d/dt [a, b, c, d]: swash plate, Bell-Hiller mixing, main-rotor and
    stabilizer-bar flapping."""
    p_rate, q_rate = state[9], state[10]
    a, b, c, d = state[12], state[13], state[14], state[15]
    d_lat, d_lon = inputs[0], inputs[1]
    # (23) swash plate; (24) Bell-Hiller mixing; (25) flybar paddle cyclic
    A1 = P['lon_linkage_gain'] * P['servo_gain'] * d_lon + P['lon_cyclic_offset']
    B1 = P['lat_linkage_gain'] * P['servo_gain'] * d_lat + P['lat_cyclic_offset']
    A1_main = P['bell_mixing_gain'] * A1 + P['hiller_mixing_gain'] * c
    B1_main = P['bell_mixing_gain'] * B1 + P['hiller_mixing_gain'] * d
    A1_bar, B1_bar = A1, B1
    # (26) main-rotor tip-path-plane flapping, first order, with cross-couplings
    tau_m, tau_s = P['rotor_time_constant'], P['flybar_time_constant']
    a_dot = -q_rate - a / tau_m + A1_main / tau_m + P['flap_coupling_lon_lat'] * b
    b_dot = -p_rate - b / tau_m + B1_main / tau_m + P['flap_coupling_lat_lon'] * a
    # (27) stabilizer-bar flapping
    c_dot = -q_rate - c / tau_s + A1_bar / tau_s
    d_dot = -p_rate - d / tau_s + B1_bar / tau_s
    return sp.Matrix([a_dot, b_dot, c_dot, d_dot])


ROTOR_OUTPUTS = [
    Variable('thrust', 'N', 'main-rotor thrust T, positive up along the shaft', 'T'),
    Variable('blade_velocity', 'm/s', 'effective blade velocity w_b, eq. (10)', 'w_b'),
    Variable('normal_air_velocity', 'm/s', 'air velocity normal to the tip-path plane w_r, eq. (9)', 'w_r'),
]


def rotor_outputs(state, inputs, wind_vector):
    """Thrust [N] and blade-velocity terms that trim reports and tests compare."""
    rotor = rotor_state(state, inputs, wind_vector)
    return sp.Matrix([rotor['thrust'], rotor['w_b'], rotor['w_r']])


# --------------------------------------------------------------------------------------
# Generated functions
# --------------------------------------------------------------------------------------

def _arguments():
    return [
        Argument('x', list(x), 'state', component_names=[v.name for v in STATES]),
        Argument('u', list(u), 'input', component_names=[v.name for v in INPUTS]),
        Argument('p', list(params), 'parameters', component_names=[p.name for p in PARAMETERS]),
        Argument('wind', list(wind), 'wind velocity [m/s], NED then body axes',
                 component_names=[v.name for v in WIND]),
        Argument('v_im', [v_im], 'main-rotor induced velocity [m/s], positive down', scalar=True),
    ]


# The attitude's trigonometry, which the inflow's Newton iterations and the dynamics at the
# solved inflow share: the *Hoisted functions read it from the caller (computed once per
# state) instead of evaluating it at every call.
ATTITUDE_TRIG = [sp.cos(x[6]), sp.sin(x[6]), sp.cos(x[7]), sp.sin(x[7]), sp.cos(x[8]), sp.sin(x[8])]


def _hoisted_arguments():
    return _arguments() + [Argument.given_values(
        'attitude_trig', ATTITUDE_TRIG, 'cos and sin of roll, pitch and yaw: '
        'cos(x(6)), sin(x(6)), cos(x(7)), sin(x(7)), cos(x(8)), sin(x(8))',
        ['cos_roll', 'sin_roll', 'cos_pitch', 'sin_pitch', 'cos_yaw', 'sin_yaw'])]


def build():
    f = dynamics(x, u, wind)
    g = sp.Matrix([inflow_residual(x, u, wind)])
    rotor = rotor_outputs(x, u, wind)
    vim = sp.Matrix([v_im])

    functions = [
        FunctionSpec(
            'Dynamics',
            'State derivative x_dot = f(x, u, p, wind, v_im) of the helicopter.\n'
            'v_im must solve InflowResidual(...) = 0 (the runtime does this).',
            _arguments(), [Output('f', f, 'state derivative, SI units per state per second')],
            return_value=True),
        FunctionSpec(
            'DynamicsJacobians',
            'State derivative and its partial derivatives at fixed induced velocity v_im.\n'
            'Total derivatives through the inflow follow from InflowResidualJacobians by the\n'
            'implicit-function theorem (runtime/model/plant_model.h).',
            _arguments(),
            [Output('f', f, 'state derivative'),
             Output('df_dx', f.jacobian(x), 'partial of f w.r.t. the state'),
             Output('df_du', f.jacobian(u), 'partial of f w.r.t. the input'),
             Output('df_dp', f.jacobian(params), 'partial of f w.r.t. the parameters'),
             Output('df_dwind', f.jacobian(wind), 'partial of f w.r.t. the wind'),
             Output('df_dv_im', f.jacobian(vim), 'partial of f w.r.t. v_im')]),
        FunctionSpec(
            'InflowResidual',
            'Main-rotor inflow residual g [N] (momentum minus blade-element thrust) and its\n'
            'derivative in v_im, for the Newton solve of g = 0.',
            _arguments(),
            [Output('g', g, 'inflow residual [N]', scalar=True),
             Output('dg_dv_im', g.jacobian(vim), 'derivative of g w.r.t. v_im [N*s/m]', scalar=True)]),
        FunctionSpec(
            'InflowResidualJacobians',
            'Partial derivatives of the inflow residual, for the implicit-function theorem:\n'
            'dv_im/dz = -(dg/dz) / (dg/dv_im).',
            _arguments(),
            [Output('dg_dv_im', g.jacobian(vim), 'partial of g w.r.t. v_im', scalar=True),
             Output('dg_dx', g.jacobian(x), 'partial of g w.r.t. the state'),
             Output('dg_du', g.jacobian(u), 'partial of g w.r.t. the input'),
             Output('dg_dp', g.jacobian(params), 'partial of g w.r.t. the parameters'),
             Output('dg_dwind', g.jacobian(wind), 'partial of g w.r.t. the wind')]),
        # The hot path of every plant evaluation: the same terms in the same order as
        # Dynamics and InflowResidual, the attitude's sines and cosines given.
        FunctionSpec(
            'DynamicsHoisted',
            'As Dynamics, with the attitude trigonometry given (computed once per state and\n'
            'shared with InflowResidualHoisted): the same value to the bit.',
            _hoisted_arguments(), [Output('f', f, 'state derivative, SI units per state per second')],
            return_value=True),
        FunctionSpec(
            'InflowResidualHoisted',
            'As InflowResidual, with the attitude trigonometry given (computed once per state\n'
            'and shared by the Newton iterations): the same values to the bit.',
            _hoisted_arguments(),
            [Output('g', g, 'inflow residual [N]', scalar=True),
             Output('dg_dv_im', g.jacobian(vim), 'derivative of g w.r.t. v_im [N*s/m]', scalar=True)]),
        FunctionSpec(
            'RotorOutputs',
            'Main-rotor thrust and blade velocities, for reporting.',
            _arguments(),
            [Output('rotor', rotor, 'thrust [N], effective blade velocity w_b [m/s], '
                    'velocity normal to the tip-path plane w_r [m/s]', components=ROTOR_OUTPUTS)],
            return_value=True),
        # Benchmark reference only: the same Jacobians without common-subexpression
        # elimination, to show what CSE buys (bench/model_jacobian_benchmark.cc).
        FunctionSpec(
            'DynamicsJacobiansNoCse',
            'As DynamicsJacobians (f, df_dx, df_du, df_dv_im) but printed without CSE.\n'
            'For benchmarking only.',
            _arguments(),
            [Output('f', f, 'state derivative'),
             Output('df_dx', f.jacobian(x), 'partial of f w.r.t. the state'),
             Output('df_du', f.jacobian(u), 'partial of f w.r.t. the input'),
             Output('df_dv_im', f.jacobian(vim), 'partial of f w.r.t. v_im')],
            use_cse=False),
        FunctionSpec(
            'InflowResidualJacobiansNoCse',
            'As InflowResidualJacobians (dg_dv_im, dg_dx, dg_du) but printed without CSE.\n'
            'For benchmarking only.',
            _arguments(),
            [Output('dg_dv_im', g.jacobian(vim), 'partial of g w.r.t. v_im', scalar=True),
             Output('dg_dx', g.jacobian(x), 'partial of g w.r.t. the state'),
             Output('dg_du', g.jacobian(u), 'partial of g w.r.t. the input')],
            use_cse=False),
    ]

    return ModelSpec(
        name='helicopter',
        source=SOURCE,
        description='Small flybarred helicopter of Zhou et al. 2017 (reconstructed), 17 states.',
        vectors=[('state', STATES), ('input', INPUTS), ('wind', WIND)],
        parameters=PARAMETERS,
        functions=functions,
        constants=CONSTANTS,
    )
