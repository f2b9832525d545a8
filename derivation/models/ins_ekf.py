"""Strapdown INS/GNSS extended Kalman filter: prediction and measurement models.

In the style of PX4's EKF2 derivation: one script states the nominal-state prediction
and every measurement model, and the Jacobians the filter needs are obtained from them
by differentiation, not by hand.  docs/estimator.md gives the filter around them.

Formulation: error-state ("multiplicative") EKF.  The nominal state holds the attitude
as a unit quaternion q (body to NED, Hamilton, [w, x, y, z]); the covariance is over a
16-component error state in which the attitude error is a rotation vector d_theta in NED
axes (a global, left perturbation):

    q_true = dq(d_theta) (x) q,   dq(d_theta) = [1, d_theta / 2] to first order,

and every other component is additive (p_true = p + d_p, ...).  The global form keeps
heading and tilt errors on separate components whatever the attitude, so an initial
heading uncertainty is diagonal and the heading measurement reads mainly d_theta_down.

Input: the IMU's body rate and specific force [rad/s, m/s^2], each the mean of the two
samples that bound the prediction interval dt (the runtime forms the mean), with the
gyro and accelerometer biases subtracted.  Prediction over dt:

    theta = (omega_m - b_g - n_g) dt,            the rotation over the step
    q'    = q (x) dq_exact(theta)                  (4th-order series of the exponential)
    a     = f_m - b_a - n_a
    v'    = v + (R(q) + R(q')) a dt / 2 + g e_z dt (trapezoid in the attitude)
    p'    = p + (v + v') dt / 2
    b_g'  = b_g + w_g,  b_a' = b_a + w_a,  b_baro' = b_baro + w_baro (random walks)

The transition Jacobian F = d(dx')/d(dx) and the noise Jacobian G = d(dx')/d(n) are the
derivatives, at zero error and zero noise, of the error after one step,
dx' = Predict(x (+) dx, n) (-) Predict(x, 0), with (-) the inverse of (+) to first order
(d_theta' = 2 vec(q_true' (x) conj(q'))).  Measurement Jacobians are H = dh(x (+) dx)/d(dx).

Frames as in the helicopter model (derivation/models/helicopter.py): NED, FRD body axes,
Z-Y-X Euler angles; the accelerometer reads f = R^T (v_dot - g e_z), about (0, 0, -g) at
rest, as in derivation/models/kinematics.py.
"""

import sympy as sp

from codegen.spec import Argument, FunctionSpec, ModelSpec, Output, Parameter, Variable
# The same Z-Y-X convention as the plant, from the same code.
from models.common import rotation_body_to_ned

SOURCE = 'derivation/models/ins_ekf.py'

# --------------------------------------------------------------------------------------
# Variables (explicit, ordered lists: their order is the component order in C++)
# --------------------------------------------------------------------------------------

AXES = ('x', 'y', 'z')
NED = ('north', 'east', 'down')

STATES = (
    [Variable(a, 'm', 'position %s (NED)' % a, 'p_%s' % a[0]) for a in NED]
    + [Variable('v_%s' % a, 'm/s', 'velocity %s (NED)' % a, 'v_%s' % a[0]) for a in NED]
    + [Variable('q_w', '1', 'attitude quaternion body to NED, scalar part', 'q_0'),
       Variable('q_x', '1', 'attitude quaternion, x component', 'q_1'),
       Variable('q_y', '1', 'attitude quaternion, y component', 'q_2'),
       Variable('q_z', '1', 'attitude quaternion, z component', 'q_3')]
    + [Variable('gyro_bias_%s' % a, 'rad/s', 'gyro bias, body %s' % a, 'b_g%s' % a) for a in AXES]
    + [Variable('accel_bias_%s' % a, 'm/s^2', 'accelerometer bias, body %s' % a, 'b_a%s' % a)
       for a in AXES]
    + [Variable('baro_bias', 'm', 'barometric altitude bias (measured minus true altitude)', 'b_baro')]
)

ERROR_STATES = (
    [Variable('d_%s' % a, 'm', 'position error %s' % a, 'dp_%s' % a[0]) for a in NED]
    + [Variable('d_v_%s' % a, 'm/s', 'velocity error %s' % a, 'dv_%s' % a[0]) for a in NED]
    + [Variable('d_angle_%s' % a, 'rad', 'attitude error, rotation about NED %s' % a,
                'dtheta_%s' % a[0]) for a in NED]
    + [Variable('d_gyro_bias_%s' % a, 'rad/s', 'gyro bias error, body %s' % a, 'db_g%s' % a)
       for a in AXES]
    + [Variable('d_accel_bias_%s' % a, 'm/s^2', 'accelerometer bias error, body %s' % a,
                'db_a%s' % a) for a in AXES]
    + [Variable('d_baro_bias', 'm', 'barometric bias error', 'db_baro')]
)

IMU = (
    [Variable('gyro_%s' % a, 'rad/s', 'measured body rate about %s, mean over the step' % a,
              'omega_m%s' % a) for a in AXES]
    + [Variable('accel_%s' % a, 'm/s^2', 'measured specific force along %s, mean over the step' % a,
                'f_m%s' % a) for a in AXES]
)

# Process noise: white noise on the IMU samples, and the random-walk increments of the
# biases over one step.  Their covariance is built by the runtime from the densities.
NOISE = (
    [Variable('gyro_noise_%s' % a, 'rad/s', 'white noise of the mean body rate, %s' % a, 'n_g%s' % a)
     for a in AXES]
    + [Variable('accel_noise_%s' % a, 'm/s^2', 'white noise of the mean specific force, %s' % a,
                'n_a%s' % a) for a in AXES]
    + [Variable('gyro_bias_walk_%s' % a, 'rad/s', 'gyro bias increment over the step, %s' % a,
                'w_g%s' % a) for a in AXES]
    + [Variable('accel_bias_walk_%s' % a, 'm/s^2', 'accelerometer bias increment over the step, %s' % a,
                'w_a%s' % a) for a in AXES]
    + [Variable('baro_bias_walk', 'm', 'barometric bias increment over the step', 'w_baro')]
)

EULER = [
    Variable('roll', 'rad', 'roll angle (Z-Y-X Euler)', 'phi'),
    Variable('pitch', 'rad', 'pitch angle (Z-Y-X Euler)', 'theta'),
    Variable('yaw', 'rad', 'yaw angle (Z-Y-X Euler)', 'psi'),
]

PARAMETERS = [Parameter('gravity', 'm/s^2', 'gravitational acceleration', 'g', lower=0.0)]

x = sp.Matrix([v.sym() for v in STATES])
dx = sp.Matrix([v.sym() for v in ERROR_STATES])
u = sp.Matrix([v.sym() for v in IMU])
n = sp.Matrix([v.sym() for v in NOISE])
euler = sp.Matrix([v.sym() for v in EULER])
params = sp.Matrix([p.sym() for p in PARAMETERS])
dt = sp.Symbol('dt', real=True)

P = {p.name: s for p, s in zip(PARAMETERS, params)}

# Slices of the nominal state and of the error state.
POS, VEL, QUAT, GYRO_BIAS, ACCEL_BIAS, BARO_BIAS = (
    slice(0, 3), slice(3, 6), slice(6, 10), slice(10, 13), slice(13, 16), 16)
D_POS, D_VEL, D_ANGLE, D_GYRO_BIAS, D_ACCEL_BIAS, D_BARO_BIAS = (
    slice(0, 3), slice(3, 6), slice(6, 9), slice(9, 12), slice(12, 15), 15)


# --------------------------------------------------------------------------------------
# Quaternion algebra (Hamilton product, [w, x, y, z])
# --------------------------------------------------------------------------------------

def quat_multiply(a, b):
    """a (x) b."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return sp.Matrix([
        aw * bw - ax * bx - ay * by - az * bz,
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
    ])


def quat_conjugate(q):
    return sp.Matrix([q[0], -q[1], -q[2], -q[3]])


def rotation_from_quaternion(q):
    """R(q), body to NED.  The homogeneous quadratic form: |q|^2 times a rotation, so it
    is exact for the unit quaternions the runtime keeps, and R(a (x) b) = R(a) R(b)."""
    w, qx, qy, qz = q
    return sp.Matrix([
        [w * w + qx * qx - qy * qy - qz * qz, 2 * (qx * qy - w * qz), 2 * (qx * qz + w * qy)],
        [2 * (qx * qy + w * qz), w * w - qx * qx + qy * qy - qz * qz, 2 * (qy * qz - w * qx)],
        [2 * (qx * qz - w * qy), 2 * (qy * qz + w * qx), w * w - qx * qx - qy * qy + qz * qz],
    ])


def rotation_quaternion(theta):
    """exp(theta / 2): the unit quaternion of rotation vector theta, as its Taylor series
    to 4th order in |theta| (smooth at zero, unlike sin(|theta|/2)/|theta|).  Truncation
    error below |theta|^6 / 46080: 3e-13 at 0.05 rad, a 10 ms step at 5 rad/s."""
    s = theta.dot(theta)
    scalar = 1 - s / 8 + s**2 / 384
    vector = theta * (sp.Rational(1, 2) - s / 48 + s**2 / 3840)
    return sp.Matrix([scalar, vector[0], vector[1], vector[2]])


def small_rotation_quaternion(d_theta):
    """dq(d_theta) = [1, d_theta / 2]: exp to first order, all a Jacobian at zero needs."""
    return sp.Matrix([1, d_theta[0] / 2, d_theta[1] / 2, d_theta[2] / 2])


def euler_from_quaternion(q):
    """Z-Y-X Euler angles of R(q) (the plant's convention), from ratios of the entries of
    R so that they hold for the homogeneous form too; singular only at pitch = +-90 deg."""
    R = rotation_from_quaternion(q)
    roll = sp.atan2(R[2, 1], R[2, 2])
    pitch = sp.atan2(-R[2, 0], sp.sqrt(R[0, 0]**2 + R[1, 0]**2))
    yaw = sp.atan2(R[1, 0], R[0, 0])
    return sp.Matrix([roll, pitch, yaw])


def quaternion_from_euler(angles):
    """q = q_z(yaw) (x) q_y(pitch) (x) q_x(roll), i.e. R = Rz Ry Rx of the plant."""
    half = [a / 2 for a in angles]
    qx = sp.Matrix([sp.cos(half[0]), sp.sin(half[0]), 0, 0])
    qy = sp.Matrix([sp.cos(half[1]), 0, sp.sin(half[1]), 0])
    qz = sp.Matrix([sp.cos(half[2]), 0, 0, sp.sin(half[2])])
    return quat_multiply(qz, quat_multiply(qy, qx))


# --------------------------------------------------------------------------------------
# Model equations
# --------------------------------------------------------------------------------------

class Stages:
    """A computation written as named intermediate quantities, each a shallow expression
    of the inputs and of earlier quantities.  Differentiating the fully substituted
    expressions is slow in SymPy (every level of a deep tree recomputes its free
    symbols); the chain rule over the stages gives the same derivatives quickly."""

    def __init__(self):
        self.symbols = []      # stage symbols in definition order
        self.definitions = {}  # symbol -> expression

    def define(self, name, expr):
        symbols = sp.Matrix([sp.Symbol('_%s_%d' % (name, i), real=True) for i in range(expr.shape[0])])
        for symbol, value in zip(symbols, expr):
            self.symbols.append(symbol)
            self.definitions[symbol] = value
        return symbols

    def substitute(self, expr, values=None):
        """`expr` in terms of the inputs alone, with `values` ({input symbol: value})
        put in; one pass over `expr`."""
        full = dict(values or {})
        for symbol in self.symbols:
            full[symbol] = self.definitions[symbol].xreplace(full)
        return expr.xreplace(full)

    def jacobian(self, expr, wrt):
        """Total d(expr)/d(wrt), still in terms of the stage symbols."""
        total = {}
        for symbol in self.symbols:
            value = sp.Matrix([self.definitions[symbol]])
            row = value.jacobian(wrt)
            for earlier in self.symbols:
                if earlier in total and value[0].has(earlier):
                    row += value.diff(earlier) * total[earlier]
            total[symbol] = row
        result = expr.jacobian(wrt)
        for symbol in self.symbols:
            if expr.has(symbol):
                result += expr.diff(symbol) * total[symbol]
        return result


def predict(state, imu, noise):
    """Nominal state after one step of dt (module docstring), as stages and the next
    state in terms of them."""
    stages = Stages()
    q = state[QUAT, 0]
    theta = stages.define('theta', (imu[0:3, 0] - state[GYRO_BIAS, 0] - noise[0:3, 0]) * dt)
    rotation_step = stages.define('dq', rotation_quaternion(theta))
    q_next = stages.define('q_next', quat_multiply(q, rotation_step))
    accel = stages.define('accel', imu[3:6, 0] - state[ACCEL_BIAS, 0] - noise[3:6, 0])
    mean_rotation = (rotation_from_quaternion(q) + rotation_from_quaternion(q_next)) / 2
    v = state[VEL, 0]
    v_next = stages.define(
        'v_next', v + mean_rotation * accel * dt + sp.Matrix([0, 0, P['gravity']]) * dt)
    p_next = state[POS, 0] + (v + v_next) * dt / 2
    next_state = sp.Matrix([
        p_next,
        v_next,
        q_next,
        state[GYRO_BIAS, 0] + noise[6:9, 0],
        state[ACCEL_BIAS, 0] + noise[9:12, 0],
        sp.Matrix([state[BARO_BIAS] + noise[12]]),
    ])
    return stages, next_state


def inject(state, error):
    """x (+) dx: the true state that a nominal state and an error state describe."""
    q_true = quat_multiply(small_rotation_quaternion(error[D_ANGLE, 0]), state[QUAT, 0])
    return sp.Matrix([
        state[POS, 0] + error[D_POS, 0],
        state[VEL, 0] + error[D_VEL, 0],
        q_true,
        state[GYRO_BIAS, 0] + error[D_GYRO_BIAS, 0],
        state[ACCEL_BIAS, 0] + error[D_ACCEL_BIAS, 0],
        sp.Matrix([state[BARO_BIAS] + error[D_BARO_BIAS]]),
    ])


def difference(true_state, nominal):
    """true (-) nominal to first order: the error state between two states."""
    q_error = quat_multiply(true_state[QUAT, 0], quat_conjugate(nominal[QUAT, 0]))
    return sp.Matrix([
        true_state[POS, 0] - nominal[POS, 0],
        true_state[VEL, 0] - nominal[VEL, 0],
        2 * q_error[1:4, 0],
        true_state[GYRO_BIAS, 0] - nominal[GYRO_BIAS, 0],
        true_state[ACCEL_BIAS, 0] - nominal[ACCEL_BIAS, 0],
        sp.Matrix([true_state[BARO_BIAS] - nominal[BARO_BIAS]]),
    ])


def at_zero(expr, symbols):
    return expr.xreplace({s: 0 for s in symbols})


def error_jacobian(measurement):
    """dh(x (+) dx)/d(dx) at dx = 0 for a measurement function h of the state."""
    return at_zero(measurement(inject(x, dx)).jacobian(dx), list(dx))


def error_transition():
    """x', F and G.  By the chain rule at zero error and zero noise,
        d(dx')/d(dx) = D(-) dPredict/dx D(+),   d(dx')/dn = D(-) dPredict/dn,
    with D(+) = d(x (+) dx)/d(dx) at dx = 0 and D(-) = d(y (-) x')/dy at y = x': the
    derivative of the composition Predict(x (+) dx, n) (-) Predict(x, 0), formed in parts."""
    stages, next_state = predict(x, u, n)
    d_inject = at_zero(inject(x, dx).jacobian(dx), list(dx))
    # y (-) x' is linear in y, so its Jacobian depends on x' alone.
    y = sp.Matrix([sp.Symbol('%s_true_next' % v.name, real=True) for v in STATES])
    d_difference = difference(y, next_state).jacobian(y)
    F = d_difference * stages.jacobian(next_state, x) * d_inject
    G = d_difference * stages.jacobian(next_state, n)

    def finish(expr):
        return stages.substitute(expr, {s: 0 for s in n})

    return finish(next_state), finish(F), finish(G)


def check_position_rows(F, G):
    """p' = p + (v + v') dt / 2, so the position rows of F and G are the velocity rows'
    scaled by dt / 2, with the identity and dt / 2 on the velocity added:
        F_p = [I, dt/2 I, 0, ...] + dt/2 F_v,   G_p = dt/2 G_v.
    Checked numerically at a fixed random point (simplifying the trees would be slow)."""
    values = {s: sp.Rational(k % 17 - 8, 11) for k, s in enumerate(sorted(
        (F.free_symbols | G.free_symbols) - {dt}, key=lambda s: s.name))}
    values[dt] = sp.Rational(1, 100)
    Fn, Gn = F.xreplace(values).evalf(), G.xreplace(values).evalf()
    half = values[dt] / 2
    for i, v in zip(range(F.shape[0])[D_POS], range(F.shape[0])[D_VEL]):
        for j in range(F.shape[1]):
            identity = (1 if j == i else 0) + (half if j == v else 0)
            assert abs(Fn[i, j] - identity - half * Fn[v, j]) < 1e-12, (i, j)
        for k in range(G.shape[1]):
            assert abs(Gn[i, k] - half * Gn[v, k]) < 1e-12, (i, k)


def covariance_propagation(F, G):
    """P' = F P F^T + G diag(q) G^T written with the structure of F and G: their entries
    are inputs, except those that are structurally zero (not read) or constant (folded),
    and P is symmetric (its upper triangle is read).  The position rows are the velocity
    rows' (check_position_rows): their sums are shared and F's and G's position rows are
    not read.  Formed as (F P) F^T so that the partial sums are shared; PX4's EKF2
    generates its covariance prediction the same way.  Returns (F, G, P, q) as input
    symbol lists (column-major) and P'."""
    check_position_rows(F, G)
    rows, noise = F.shape[0], G.shape[1]
    position = list(range(rows)[D_POS])
    velocity_of = dict(zip(position, range(rows)[D_VEL]))
    half = dt / 2

    def inputs(name, pattern, symmetric=False):
        """Symbols for the entries of `pattern` (None: a full symmetric matrix); the
        position rows of a pattern are left zero (not read)."""
        shape = pattern.shape if pattern is not None else (rows, rows)
        matrix, vector = sp.zeros(*shape), []
        for j in range(shape[1]):
            for i in range(shape[0]):
                a, b = (min(i, j), max(i, j)) if symmetric else (i, j)
                symbol = sp.Symbol('%s_%d_%d' % (name, a, b), real=True)
                vector.append(symbol)
                if pattern is not None and i in velocity_of:
                    continue
                constant = pattern is not None and pattern[i, j].is_Number
                matrix[i, j] = pattern[i, j] if constant else symbol
        return matrix, vector

    F_in, F_symbols = inputs('F', F)
    G_in, G_symbols = inputs('G', G)
    P_in, P_symbols = inputs('P', None, symmetric=True)
    q = sp.Matrix([sp.Symbol('q_%d' % k, real=True) for k in range(noise)])

    def along_row(i, column):
        """F's row i (a velocity row: without its identity entry) times `column`."""
        velocity = i in velocity_of.values()
        return sum((F_in[i, k] * column[k] for k in range(rows)
                    if F_in[i, k] != 0 and not (velocity and k == i)), sp.S(0))

    FP = sp.zeros(rows, rows)
    for j in range(rows):
        column = P_in[:, j]
        for i in range(rows):
            if i not in velocity_of and i not in velocity_of.values():
                FP[i, j] = along_row(i, column)
        for i, v in velocity_of.items():
            part = along_row(v, column)
            FP[v, j] = P_in[v, j] + part
            FP[i, j] = P_in[i, j] + dt * P_in[v, j] + half * part

    def noise_term(i, j):
        a, b = velocity_of.get(i, i), velocity_of.get(j, j)
        value = sum((G_in[a, k] * G_in[b, k] * q[k] for k in range(noise)), sp.S(0))
        scale = (half if i in velocity_of else 1) * (half if j in velocity_of else 1)
        return scale * value

    P_next = sp.zeros(rows, rows)
    for i in range(rows):
        row = FP[i, :]
        for j in range(i, rows):
            if j in velocity_of:
                continue  # with its velocity column below
            if j in velocity_of.values():
                part = along_row(j, row)
                P_next[i, j] = FP[i, j] + part
                p = [k for k, v in velocity_of.items() if v == j][0]
                if p >= i:
                    P_next[i, p] = FP[i, p] + dt * FP[i, j] + half * part
            else:
                P_next[i, j] = along_row(j, row)
    for i in range(rows):
        for j in range(i, rows):
            P_next[i, j] = P_next[j, i] = P_next[i, j] + noise_term(i, j)
    return F_symbols, G_symbols, P_symbols, list(q), P_next


def gnss_position(state):
    return state[POS, 0]


def gnss_velocity(state):
    return state[VEL, 0]


def baro_altitude(state):
    """Altitude above the NED origin plus the barometer's bias."""
    return sp.Matrix([-state[2] + state[BARO_BIAS]])


def heading(state):
    """Yaw angle of the attitude (a magnetometer heading, declination removed)."""
    return sp.Matrix([euler_from_quaternion(state[QUAT, 0])[2]])


def check_conventions():
    """The quaternion of Z-Y-X Euler angles rotates as the plant's R(phi, theta, psi), and
    its Euler angles are those angles: checked numerically at fixed attitudes, so that
    the estimator and the plant cannot drift apart."""
    for angles in [(0.3, -0.2, 2.5), (-1.0, 0.7, -2.9), (0.05, 1.2, 0.0)]:
        q = quaternion_from_euler(sp.Matrix(angles))
        plant = rotation_body_to_ned(*angles)
        assert (rotation_from_quaternion(q) - plant).evalf().norm() < 1e-12, angles
        assert (euler_from_quaternion(q) - sp.Matrix(angles)).evalf().norm() < 1e-12, angles


# --------------------------------------------------------------------------------------
# Generated functions
# --------------------------------------------------------------------------------------

def _state_argument():
    return Argument('x', list(x), 'nominal state', component_names=[v.name for v in STATES])


def build():
    check_conventions()
    nominal_next, F, G = error_transition()

    q = x[QUAT, 0]
    q_argument = Argument('q', list(q), 'attitude quaternion body to NED [w, x, y, z]',
                          component_names=[v.name for v in STATES[6:10]])
    euler_of_perturbed = euler_from_quaternion(
        quat_multiply(small_rotation_quaternion(dx[D_ANGLE, 0]), q))
    d_euler = at_zero(euler_of_perturbed.jacobian(dx[D_ANGLE, 0]), list(dx[D_ANGLE, 0]))

    measurement_functions = []
    for name, model, what in [
            ('GnssPosition', gnss_position, 'GNSS position north, east, down [m]'),
            ('GnssVelocity', gnss_velocity, 'GNSS velocity north, east, down [m/s]'),
            ('BaroAltitude', baro_altitude, 'barometric altitude [m], positive up'),
            ('Heading', heading, 'heading (yaw) [rad], in (-pi, pi]')]:
        h = model(x)
        scalar = h.shape[0] == 1
        measurement_functions.append(FunctionSpec(
            name,
            'Predicted %s and its Jacobian with respect to the error state.' % what,
            [_state_argument()],
            [Output('h', h, 'predicted measurement', scalar=scalar),
             Output('H', error_jacobian(model), 'dh/d(error state) at zero error')]))

    functions = [
        FunctionSpec(
            'Predict',
            'One prediction step of dt seconds with the mean IMU sample u: the nominal\n'
            'state after the step (quaternion not renormalised), the error-state\n'
            'transition F and the process-noise Jacobian G.',
            [_state_argument(),
             Argument('u', list(u), 'mean body rate [rad/s] and specific force [m/s^2] over the step',
                      component_names=[v.name for v in IMU]),
             Argument('dt', [dt], 'step [s]', scalar=True),
             Argument('p', list(params), 'parameters', component_names=[p.name for p in PARAMETERS])],
            [Output('x_next', nominal_next, 'nominal state after the step'),
             Output('F', F, 'd(error state after) / d(error state before)'),
             Output('G', G, 'd(error state after) / d(process noise)')]),
    ]
    F_symbols, G_symbols, P_symbols, q_symbols, P_next = covariance_propagation(F, G)
    functions.append(FunctionSpec(
        'PropagateCovariance',
        'Error-state covariance after a prediction step of dt, F P F^T + G diag(q) G^T,\n'
        'with the sparsity and the constant entries of Predict\'s F and G and their position\n'
        'rows formed from the velocity rows (valid for those only).',
        [Argument('F', F_symbols, 'Predict\'s F, column-major (structural non-zeros of the '
                  'velocity and later rows read)'),
         Argument('G', G_symbols, 'Predict\'s G, column-major (structural non-zeros of the '
                  'velocity and later rows read)'),
         Argument('P', P_symbols, 'covariance before the step, column-major (upper triangle read)'),
         Argument('q', q_symbols, 'variances of the process noise over the step',
                  component_names=[v.name for v in NOISE]),
         Argument('dt', [dt], 'step [s]', scalar=True)],
        [Output('P_next', P_next, 'covariance after the step (symmetric)')],
        return_value=True))
    functions += measurement_functions + [
        FunctionSpec(
            'EulerAngles',
            'Z-Y-X Euler angles of the attitude and their Jacobian with respect to the\n'
            'attitude error (rotation vector in NED axes), for the Euler-angle covariance.',
            [q_argument],
            [Output('euler', euler_from_quaternion(q), 'roll, pitch, yaw [rad]'),
             Output('d_euler_d_angle', d_euler, 'd(euler) / d(attitude error)')]),
        FunctionSpec(
            'QuaternionFromEuler',
            'Attitude quaternion body to NED of Z-Y-X Euler angles (R = Rz(yaw) Ry(pitch) Rx(roll)).',
            [Argument('euler', list(euler), 'roll, pitch, yaw [rad]',
                      component_names=[v.name for v in EULER])],
            [Output('q', quaternion_from_euler(euler), 'unit quaternion [w, x, y, z]')],
            return_value=True),
    ]

    return ModelSpec(
        name='ins_ekf',
        source=SOURCE,
        description='Strapdown INS/GNSS error-state EKF: 17 nominal states, 16 error states.',
        vectors=[('state', STATES), ('error_state', ERROR_STATES), ('imu', IMU),
                 ('noise', NOISE), ('euler', EULER)],
        parameters=PARAMETERS,
        functions=functions,
    )
