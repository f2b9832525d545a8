"""C++ printer whose output instantiates with both `double` and `ceres::Jet`.

SymPy's stock C/C++ printers emit `std::pow`, `std::fabs`, bare integer literals and
`M_PI`; none of those compile for `ceres::Jet` (qualified calls bypass ADL, there is no
`int * Jet`, no `fabs` for Jet in Ceres 2.1).  This printer:

  * prints every number as `Scalar(..)` (rationals as `Scalar(p)/Scalar(q)`),
  * prints math functions unqualified (the generated function body brings `std::sin`
    etc. into scope with using-declarations, so ADL finds `ceres::sin` for Jets),
  * expands small integer powers into products (GCC 12 keeps `pow(x, 3)` as a call),
    and half-integer powers into `sqrt`,
  * refuses constructs that are not Jet-safe or not smooth (Abs, sign, Min/Max,
    Piecewise) so that a model change cannot silently produce code that breaks
    automatic differentiation.
"""

import sympy as sp
from sympy.printing.c import C99CodePrinter
from sympy.printing.precedence import precedence, PRECEDENCE

# Integer powers up to this exponent are printed as repeated products.
MAX_EXPANDED_POWER = 6


class ScalarCxxPrinter(C99CodePrinter):
    """Prints SymPy expressions as C++ templated on `Scalar`."""

    _ns = ''  # unqualified calls: ADL picks std:: for double, ceres:: for Jet

    def __init__(self, symbol_names=None):
        super().__init__()
        # Maps input symbols to C++ expressions such as `x(3)`.
        self._symbol_names = dict(symbol_names or {})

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

    # Symbols -----------------------------------------------------------------
    def _print_Symbol(self, expr):
        if expr in self._symbol_names:
            return self._symbol_names[expr]
        return super()._print_Symbol(expr)

    # Powers ------------------------------------------------------------------
    def _print_Pow(self, expr):
        base, exponent = expr.base, expr.exp
        base_str = self.parenthesize(base, PRECEDENCE['Mul'], strict=True)
        if exponent.is_Integer:
            n = int(exponent)
            if n == 0:
                return 'Scalar(1)'
            magnitude = abs(n)
            if magnitude == 1:
                product = base_str
            elif magnitude <= MAX_EXPANDED_POWER:
                # Parenthesised: SymPy prints a/b**2 as "a/" + print(b**2).
                product = '(%s)' % '*'.join([base_str] * magnitude)
            else:
                product = 'pow(%s, Scalar(%d))' % (self._print(base), magnitude)
            if n > 0:
                return product
            return 'Scalar(1)/%s' % (product if product.startswith('(') else '(%s)' % product)
        if exponent.is_Rational and exponent.q == 2:
            root = 'sqrt(%s)' % self._print(base)
            magnitude = abs(exponent.p)
            factors = [root] + [base_str] * (magnitude // 2)
            product = factors[0] if len(factors) == 1 else '(%s)' % '*'.join(factors)
            if exponent.p > 0:
                return product
            return 'Scalar(1)/%s' % (product if product.startswith('(') else '(%s)' % product)
        return 'pow(%s, %s)' % (self._print(base), self._print(exponent))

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


def count_ops(expr):
    """Operation count of one expression (SymPy's count_ops, as SymForce reports it)."""
    return int(sp.count_ops(expr, visual=False))


__all__ = ['ScalarCxxPrinter', 'check_printable', 'count_ops', 'precedence']
