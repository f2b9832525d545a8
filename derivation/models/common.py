"""Symbolic pieces shared by every model: frames, Euler kinematics, smooth guards, bounds.

Frames: NED inertial, forward-right-down body axes, Z-Y-X Euler angles (roll phi, pitch
theta, yaw psi); R maps body-axis vectors to NED (plant-model-reconstruction.md (3), (5)).
Each fact is written once here; the models import it, and generated/frames/ carries it to
C++ for the runtime.
"""

import sympy as sp

# Bounds of a Parameter: `Parameter(..., **POSITIVE)`.
POSITIVE = dict(lower=0.0, lower_strict=True)  # strictly positive (a mass, a time constant)
NONNEGATIVE = dict(lower=0.0)                  # zero allowed (a stiffness, a gain that may be off)
POS, NONNEG = POSITIVE, NONNEGATIVE            # the short names the model files use


def rotation_body_to_ned(phi, theta, psi):
    """(5) R(Theta) for Z-Y-X Euler angles; maps body-axis vectors to NED."""
    cph, sph = sp.cos(phi), sp.sin(phi)
    cth, sth = sp.cos(theta), sp.sin(theta)
    cps, sps = sp.cos(psi), sp.sin(psi)
    return sp.Matrix([
        [cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps],
        [cth * sps, sph * sth * sps + cph * cps, cph * sth * sps - sph * cps],
        [-sth, sph * cth, cph * cth],
    ])


def euler_rate_matrix(phi, theta):
    """(3) H(Theta): Euler-angle rates from body rates, Theta_dot = H(Theta) omega."""
    return sp.Matrix([
        [1, sp.sin(phi) * sp.tan(theta), sp.cos(phi) * sp.tan(theta)],
        [0, sp.cos(phi), -sp.sin(phi)],
        [0, sp.sin(phi) / sp.cos(theta), sp.cos(phi) / sp.cos(theta)],
    ])


def euler_rates(phi, theta, p, q, r):
    """(3) H(Theta) omega written out, the yaw row over one denominator:
    psi_dot = (sin(phi) q + cos(phi) r) / cos(theta).

    The same quantity as euler_rate_matrix(phi, theta) * [p, q, r] (test_symbolic.py
    checks it), in the form the controller derivation was generated from: SymPy keeps
    the two forms apart, and they round differently in C++."""
    return sp.Matrix([
        p + sp.sin(phi) * sp.tan(theta) * q + sp.cos(phi) * sp.tan(theta) * r,
        sp.cos(phi) * q - sp.sin(phi) * r,
        (sp.sin(phi) * q + sp.cos(phi) * r) / sp.cos(theta)])


def smooth_max(x, lower, smoothing):
    """A differentiable max(x, lower): lower + ((x - lower) + sqrt((x - lower)^2 + s^2)) / 2."""
    d = x - lower
    return lower + (d + sp.sqrt(d**2 + smoothing**2)) / 2


def smooth_norm(components, smoothing):
    """sqrt(sum of squares + smoothing^2): a magnitude that is differentiable at zero."""
    return sp.sqrt(sum(c**2 for c in components) + smoothing**2)


def product_as_written(*factors):
    """The product of `factors`, kept unevaluated so that it prints, and rounds in C++,
    in the order written (FunctionSpec.keep_product_order).  As a factor of an ordinary
    expression it is flattened into SymPy's canonical product like any other."""
    return sp.Mul(*factors, evaluate=False)
