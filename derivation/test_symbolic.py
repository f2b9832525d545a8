#!/usr/bin/python3
"""Unit test of the shared symbolic pieces (CTest: codegen_symbolic).

models/common.py: the rotation is a rotation, the two forms of the Euler kinematics
agree, the smooth guards are smooth versions of max and norm.  codegen/sympy_speedups.py:
the memoized walks return what SymPy's own return, on random DAG-shaped expressions.
"""

import os
import random
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import sympy as sp  # noqa: E402

from codegen import sympy_speedups  # noqa: E402
from models import common  # noqa: E402

PHI, THETA, PSI, P, Q, R = sp.symbols('phi theta psi p q r', real=True)


class CommonTest(unittest.TestCase):
    def test_rotation_is_yaw_pitch_roll(self):
        def axis(angle, i):
            c, s = sp.cos(angle), sp.sin(angle)
            j, k = (i + 1) % 3, (i + 2) % 3
            m = sp.eye(3)
            m[j, j], m[j, k], m[k, j], m[k, k] = c, -s, s, c
            return m
        expected = axis(PSI, 2) * axis(THETA, 1) * axis(PHI, 0)
        self.assertEqual(sp.simplify(common.rotation_body_to_ned(PHI, THETA, PSI) - expected),
                         sp.zeros(3, 3))

    def test_euler_rates_are_the_euler_rate_matrix_times_the_body_rates(self):
        matrix_form = common.euler_rate_matrix(PHI, THETA) * sp.Matrix([P, Q, R])
        self.assertEqual(sp.simplify(common.euler_rates(PHI, THETA, P, Q, R) - matrix_form),
                         sp.zeros(3, 1))

    def test_euler_rate_matrix_inverts_the_rotation_kinematics(self):
        # R_dot = R [omega]x: the body rates of a motion, mapped by H, give its Euler rates.
        rotation = common.rotation_body_to_ned(PHI, THETA, PSI)
        rng = random.Random(3)
        for _ in range(5):
            point = {PHI: rng.uniform(-1, 1), THETA: rng.uniform(-1, 1), PSI: rng.uniform(-3, 3)}
            angle_rates = sp.Matrix([rng.uniform(-2, 2) for _ in range(3)])
            rotation_dot = sum((rotation.diff(a) * w for a, w in zip((PHI, THETA, PSI), angle_rates)),
                               sp.zeros(3, 3))
            skew = (rotation.T * rotation_dot).subs(point).evalf()
            body = sp.Matrix([skew[2, 1], skew[0, 2], skew[1, 0]])
            rates = common.euler_rate_matrix(PHI, THETA).subs(point).evalf() * body
            for got, expected in zip(rates, angle_rates):
                self.assertAlmostEqual(float(got), expected, places=12)

    def test_smooth_guards(self):
        x = sp.Symbol('x', real=True)
        smooth = common.smooth_max(x, 1, sp.Rational(1, 100))
        self.assertAlmostEqual(float(smooth.subs(x, 5)), 5.0, places=4)
        self.assertAlmostEqual(float(smooth.subs(x, -5)), 1.0, places=4)
        self.assertGreater(float(smooth.subs(x, 1)), 1.0)
        norm = common.smooth_norm([x, 2 * x], sp.Rational(1, 1000))
        self.assertAlmostEqual(float(norm.subs(x, 1)), 5 ** 0.5, places=6)
        self.assertAlmostEqual(float(norm.subs(x, 0)), 1e-3, places=12)
        self.assertTrue(norm.diff(x).subs(x, 0).is_zero)

    def test_product_as_written_keeps_its_order_and_flattens_in_expressions(self):
        a, b, c = sp.symbols('c b a', real=True)
        product = common.product_as_written(a, b, b, c, sp.Rational(1, 4))
        self.assertEqual(product.args, (a, b, b, c, sp.Rational(1, 4)))
        self.assertEqual(product * (a + 1), a * b**2 * c * (a + 1) / 4)


def random_dag(rng, symbols, size):
    """A random expression built from shared pieces (a DAG, as derivations make)."""
    pool = list(symbols)
    for _ in range(size):
        a, b = rng.choice(pool), rng.choice(pool)
        kind = rng.randrange(6)
        if kind == 0:
            node = a + b
        elif kind == 1:
            node = a * b
        elif kind == 2:
            node = a / (b**2 + 1)
        elif kind == 3:
            node = sp.sin(a) * b
        elif kind == 4:
            node = (a - b)**3
        else:
            node = sp.exp(a / 7) - sp.Float(0.5) * b
        pool.append(node)
    return pool[-1]


class SpeedupsTest(unittest.TestCase):
    """The memoized walks against SymPy's own, before installing them."""

    @classmethod
    def setUpClass(cls):
        rng = random.Random(5)
        symbols = sp.symbols('u v w', real=True)
        cls.symbols = symbols
        cls.expressions = [random_dag(rng, symbols, 16) for _ in range(10)]
        u, v, _ = symbols
        cls.reference = [(e.free_symbols, e.diff(u), e.xreplace({v: u + 1}),
                          e.replace(lambda x: isinstance(x, sp.sin), lambda x: sp.cos(x.args[0])),
                          sp.core.sorting._node_count(e), sp.cse([e, e.diff(v)], order='canonical'))
                         for e in cls.expressions]
        sympy_speedups.install()

    def test_memoized_walks_return_what_sympy_returns(self):
        u, v, _ = self.symbols
        for e, (free, derivative, replaced_x, replaced, nodes, cse) in zip(self.expressions, self.reference):
            self.assertEqual(e.free_symbols, free)
            self.assertEqual(e.diff(u), derivative)
            self.assertEqual(e.xreplace({v: u + 1}), replaced_x)
            self.assertEqual(e.replace(lambda x: isinstance(x, sp.sin), lambda x: sp.cos(x.args[0])),
                             replaced)
            self.assertEqual(sp.core.sorting._node_count(e), nodes)
            self.assertEqual(sp.cse([e, e.diff(v)], order='canonical'), cse)

    def test_free_symbols_are_a_copy(self):
        e = self.expressions[0]
        e.free_symbols.add(sp.Symbol('intruder'))
        self.assertNotIn(sp.Symbol('intruder'), e.free_symbols)


if __name__ == '__main__':
    unittest.main()
