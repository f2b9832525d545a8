"""C++ printer whose output instantiates with both `double` and `ceres::Jet`.

The second of three steps (plan, print, render).  SymPy's stock C/C++ printers emit
`std::pow`, `std::fabs`, bare integer literals and `M_PI`; none of those compile for
`ceres::Jet` (qualified calls bypass ADL, there is no `int * Jet`, no `fabs` for Jet in
Ceres 2.1).  This printer:

  * prints every number as `Scalar(..)` (rationals as `Scalar(p)/Scalar(q)`),
  * prints math functions unqualified (the generated function body brings `std::sin`
    etc. into scope with using-declarations, so ADL finds `ceres::sin` for Jets),
  * expands small integer powers into products (GCC 12 keeps `pow(x, 3)` as a call),
    and half-integer powers into `sqrt`,
  * refuses constructs that are not Jet-safe or not smooth (Abs, sign, Min/Max,
    Piecewise) so that a model change cannot silently produce code that breaks
    automatic differentiation.

`statement()` prints one statement and hoists sub-expressions into temporaries that
the renderer declares just before it:

  * the base of an expanded power, so that `(a + b)^2` evaluates `a + b` once
    (`_base0*_base0`, not `(a + b)*(a + b)`),
  * with `part_limit`, a parenthesised sub-expression or function argument longer than
    that many characters (statements without CSE run to 23 000 characters otherwise).

A temporary holds exactly the text that stood in parentheses, so the operations and their
order, and therefore every bit of the result, are the same (test_printer.py checks it).
"""

import itertools
from dataclasses import dataclass
from typing import List, Tuple

import sympy as sp
from sympy.core.function import _coeff_isneg
from sympy.core.operations import LatticeOp
from sympy.printing.c import C99CodePrinter
from sympy.simplify.radsimp import fraction
from sympy.printing.precedence import precedence, PRECEDENCE

# Integer powers up to this exponent are printed as repeated products.
MAX_EXPANDED_POWER = 6

# Functions printed as unqualified calls (the generated body has `using std::name;`).
MATH_FUNCTIONS = ['atan2', 'cos', 'exp', 'log', 'pow', 'sin', 'sqrt', 'tan']


@dataclass
class Statement:
    """A printed expression and the temporaries (name, expression) it uses, in order."""
    prelude: List[Tuple[str, str]]
    text: str


class ScalarCxxPrinter(C99CodePrinter):
    """Prints SymPy expressions as C++ templated on `Scalar`."""

    _ns = ''  # unqualified calls: ADL picks std:: for double, ceres:: for Jet

    def __init__(self, symbol_names=None, part_limit=None, keep_product_order=False):
        # keep_product_order: products print in the order of their arguments (an
        # unevaluated product keeps the order it was written in) rather than sorted.
        super().__init__({'order': 'none'} if keep_product_order else {})
        # Maps input symbols to C++ expressions such as `x(3)`, and the expressions of
        # given arguments (math calls such as cos(roll)) to the component holding them.
        self._symbol_names = dict(symbol_names or {})
        self._part_limit = part_limit
        self._hoisted = None  # the current statement's temporaries (statement() only)
        self._counter = itertools.count()
        self._ordered_terms = {}
        self._printed = ({}, {})  # text of sub-expressions that hoisted nothing, per mode

    def statement(self, expr, hoist=True):
        """Prints `expr`, hoisting as the module docstring says; returns a Statement.
        Without `hoist`, the whole expression is printed inline (for tests)."""
        if not hoist:
            return Statement([], self.doprint(expr))
        self._hoisted = []
        try:
            return Statement(self._hoisted, self.doprint(expr))
        finally:
            self._hoisted = None

    def _print(self, expr, **kwargs):
        # A sub-expression shared by many statements (no CSE) is printed once.  Text that
        # hoisted a temporary is not reused: each use gets its own temporaries.
        if kwargs or not isinstance(expr, sp.Basic):
            return super()._print(expr, **kwargs)
        printed = self._printed[self._hoisted is not None]
        entry = printed.get(id(expr))
        if entry is not None:
            return entry[1]
        hoisted = len(self._hoisted) if self._hoisted is not None else 0
        text = super()._print(expr)
        if self._hoisted is None or len(self._hoisted) == hoisted:
            printed[id(expr)] = (expr, text)
        return text

    def _print_not_supported(self, expr):
        raise ValueError('%s is not a function the C++ printer knows (derivation/codegen/printer.py)'
                         % type(expr).__name__)

    def _hoist(self, text, kind):
        name = '_%s%d' % (kind, next(self._counter))
        self._hoisted.append((name, text))
        return name

    def _as_ordered_terms(self, expr, order=None):
        # Sorting the terms of a sum is the costly part of printing; a sum shared by many
        # statements (no CSE) is sorted once.
        key = (id(expr), order)
        if key not in self._ordered_terms:
            self._ordered_terms[key] = (expr, super()._as_ordered_terms(expr, order=order))
        return self._ordered_terms[key][1]

    def _print_Add(self, expr, order=None):
        # StrPrinter._print_Add, except that a long sum is split: C++ adds left to right,
        # so `t0 + t1 - t2 + t3` is `_part0 + t3` with `_part0 = t0 + t1 - t2`.
        pieces = []
        for term in self._as_ordered_terms(expr, order=order):
            text = self._print(term)
            sign = '+'
            if text.startswith('-') and not term.is_Add:
                sign, text = '-', text[1:]
            if precedence(term) < precedence(expr) or term.is_Add:
                text = '(%s)' % text
            pieces.append((sign, text))
        text = ('-' if pieces[0][0] == '-' else '') + pieces[0][1]
        for sign, term in pieces[1:]:
            if self._long(text + term):
                text = self._hoist(text, 'part')
            text += ' %s %s' % (sign, term)
        return text

    def _long(self, text):
        return self._hoisted is not None and self._part_limit and len(text) > self._part_limit

    def parenthesize(self, item, level, strict=False):
        if precedence(item) < level or (not strict and precedence(item) <= level):
            return self._group(self._print(item))
        return self._print(item)

    def _group(self, text):
        """`(text)`, or the name of a temporary holding it if it is too long."""
        return self._hoist(text, 'part') if self._long(text) else '(%s)' % text

    def _argument(self, expr):
        text = self._print(expr)
        return self._hoist(text, 'part') if self._long(text) else text

    # Numbers ---------------------------------------------------------------
    def _print_Integer(self, expr):
        return 'Scalar(%d)' % int(expr)

    def _print_Rational(self, expr):
        return 'Scalar(%d)/Scalar(%d)' % (expr.p, expr.q)

    def _print_Float(self, expr):
        # repr() of a Python float is the shortest string that round-trips, and it is
        # the same on every run and machine.
        return 'Scalar(%s)' % repr(float(expr))

    def _print_Pi(self, expr):
        return 'Scalar(%s)' % repr(float(sp.pi))

    def _print_Exp1(self, expr):
        return 'Scalar(%s)' % repr(float(sp.E))

    def _print_Half(self, expr):
        return self._print_Rational(expr)

    def _print_One(self, expr):
        return 'Scalar(1)'

    def _print_NegativeOne(self, expr):
        return 'Scalar(-1)'

    def _print_Zero(self, expr):
        return 'Scalar(0)'

    # Symbols and functions ---------------------------------------------------
    def _print_Symbol(self, expr):
        if expr in self._symbol_names:
            return self._symbol_names[expr]
        return super()._print_Symbol(expr)

    def _print_math_call(self, expr):
        if expr in self._symbol_names:  # a value the caller passes (spec.Argument.given)
            return self._symbol_names[expr]
        if expr in self.math_macros or self.known_functions.get(type(expr).__name__) != expr.func.__name__:
            return getattr(C99CodePrinter, '_print_%s' % type(expr).__name__)(self, expr)
        return '%s(%s)' % (expr.func.__name__, ', '.join(self._argument(a) for a in expr.args))

    _print_atan2 = _print_cos = _print_exp = _print_log = _print_math_call
    _print_sin = _print_tan = _print_math_call

    # Powers ------------------------------------------------------------------
    def _print_Pow(self, expr):
        base, exponent = expr.base, expr.exp
        if exponent.is_Integer:
            n = int(exponent)
            if n == 0:
                return 'Scalar(1)'
            magnitude = abs(n)
            if magnitude == 1:
                product = self._power_base(base)
            elif magnitude <= MAX_EXPANDED_POWER:
                # Parenthesised: SymPy prints a/b**2 as "a/" + print(b**2).
                product = '(%s)' % '*'.join([self._repeated_base(base)] * magnitude)
            else:
                product = 'pow(%s, Scalar(%d))' % (self._argument(base), magnitude)
            if n > 0:
                return product
            return 'Scalar(1)/%s' % (product if product.startswith('(') else '(%s)' % product)
        if exponent.is_Rational and exponent.q == 2:
            magnitude = abs(exponent.p)
            if magnitude == 1:
                product = 'sqrt(%s)' % self._argument(base)
            else:
                repeated = self._repeated_base(base)
                root = repeated if self._is_hoisted(repeated) else self._argument(base)
                factors = ['sqrt(%s)' % root] + [repeated] * (magnitude // 2)
                product = '(%s)' % '*'.join(factors)
            if exponent.p > 0:
                return product
            return 'Scalar(1)/%s' % (product if product.startswith('(') else '(%s)' % product)
        return 'pow(%s, %s)' % (self._argument(base), self._argument(exponent))

    def _power_base(self, base):
        return self.parenthesize(base, PRECEDENCE['Mul'], strict=True)

    def _repeated_base(self, base):
        """A base that appears more than once in the printed power: evaluated once."""
        if self._hoisted is None or base.is_Symbol or base.is_Number:
            return self._power_base(base)
        return self._hoist(self._print(base), 'base')

    def _is_hoisted(self, text):
        return self._hoisted is not None and any(name == text for name, _ in self._hoisted)

    # Constructs that must not appear ----------------------------------------
    def _refuse(self, expr):
        raise ValueError(
            'expression %s is not smooth or not ceres::Jet-safe; rewrite the model '
            'with a smooth form (see derivation/codegen/printer.py)' % type(expr).__name__)

    _print_Abs = _refuse
    _print_sign = _refuse
    _print_Max = _refuse
    _print_Min = _refuse
    _print_Piecewise = _refuse
    _print_Heaviside = _refuse  # every type in REFUSED


REFUSED = (sp.Abs, sp.sign, sp.Max, sp.Min, sp.Piecewise, sp.Heaviside)


def check_printable(expr):
    """Raises ValueError if `expr` contains a construct the printer refuses.

    Walks each shared sub-expression once: derived expressions are DAGs whose unshared
    trees are exponentially larger."""
    seen = set()
    pending = [expr]
    while pending:
        node = pending.pop()
        if id(node) in seen:
            continue
        seen.add(id(node))
        if isinstance(node, REFUSED):
            raise ValueError('%s in expression is not smooth or not Jet-safe' % node.func)
        pending.extend(node.args)


_OPS = {}  # id -> (expression, count): the count of each shared sub-expression, once


def count_ops(expr):
    """Operation count of one expression: SymPy's count_ops(expr, visual=False), as
    SymForce reports it, computed once per shared sub-expression.

    SymPy's count_ops walks the unshared tree (45 000 operations for the Jacobians without
    CSE); this is its loop written as a recursion over the nodes it visits, each node's
    count remembered.  The counts are those SymPy gives: the manifest records them and
    test_symbolic.py compares the two."""
    entry = _OPS.get(id(expr))
    if entry is None:
        entry = (expr, _count_node(expr))
        _OPS[id(expr)] = entry
    return entry[1]


def _count_node(a):
    if a.is_Rational:
        return int(a.p < 0) + int(a.q != 1) if a is not sp.S.One else 0
    if a.is_Mul:
        total = 0
        if _coeff_isneg(a):
            total += 1  # NEG
            a = a.as_two_terms()[1] if a.args[0] is sp.S.NegativeOne else -a
        n, d = fraction(a)
        if n.is_Integer:
            return total + 1 + int(bool(n.is_negative)) + count_ops(d)  # DIV (and NEG)
        if d is not sp.S.One:
            return total + (0 if d.is_Integer else count_ops(d)) + 1 + count_ops(n)
        return total + _count_generic(a)
    if a.is_Add:
        total, negatives = 0, 0
        for i, term in enumerate(a.args):
            if _coeff_isneg(term):
                negatives += 1
                term = -term
            total += count_ops(term) + int(i > 0)  # SUB or ADD
        # -x - y is NEG + SUB; -x + y counts SUB - ADD more, which is no operation more.
        return total + int(negatives == len(a.args))
    return _count_generic(a)


def _count_generic(a):
    if a.is_Pow and a.exp is sp.S.NegativeOne:
        return 1 + count_ops(a.base)  # DIV
    if a == sp.S.Exp1:
        return 1
    if a.is_Pow and a.base == sp.S.Exp1:
        return 1 + count_ops(a.exp)
    total = 0
    if a.is_Mul or isinstance(a, LatticeOp):
        total += len(a.args) - 1
    elif a.args and (a.is_Pow or a.is_Function or isinstance(a, (sp.Derivative, sp.Integral, sp.Sum))):
        total += 1
    if not a.is_Symbol:
        total += sum(count_ops(arg) for arg in a.args)
    return total


__all__ = ['MATH_FUNCTIONS', 'ScalarCxxPrinter', 'Statement', 'check_printable', 'count_ops',
           'precedence']
