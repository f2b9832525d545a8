"""Memoized tree walks for SymPy 1.11.1, installed by the generator.

The derived expressions are DAGs: a law reuses the same sub-expressions many times, and
differentiation multiplies the sharing.  Four of SymPy 1.11.1's tree walks do not
remember shared sub-trees, so each costs the size of the *unshared* tree, which is
exponentially larger.  `Derivative.__new__` runs two of them on every sub-expression it
differentiates (`free_symbols` and `replace`), which made the backstepping derivation
take about 150 s.  `install()` replaces them with the same computations, memoized on
the (immutable) expression:

  * `Basic.free_symbols` (the base implementation; subclasses that define their own
    are untouched),
  * `Basic.replace` for a callable query and value (the form SymPy's own
    `Derivative.__new__` uses; every other form goes to the original),
  * `Basic.xreplace`,
  * `sympy.core.sorting._node_count` (the sort key CSE uses).

Every replacement computes what the original computes (same rebuilds, same order), so
the derived expressions, and the generated code, are the same to the byte; the
`codegen_up_to_date` check compares them with the committed files.  The functions are
copies of SymPy 1.11.1's, so they are installed for that version only.
"""

import sympy
from sympy.core import basic, expr, sorting

SYMPY_VERSION = '1.11.1'

_ORIGINAL = {}


# Memos are keyed by object identity (equal objects of different types, such as
# Integer(1) and Float(1.0), must not share an entry) and hold the object, so that its
# id is not reused.
_FREE_SYMBOLS = {}
_NODE_COUNT = {}


def _free_symbols(self):
    entry = _FREE_SYMBOLS.get(id(self))
    if entry is None:
        entry = (self, frozenset().union(*(a.free_symbols for a in self.args)))
        _FREE_SYMBOLS[id(self)] = entry
    return set(entry[1])  # a copy: callers may modify the set they get


def _node_count(e):
    entry = _NODE_COUNT.get(id(e))
    if entry is None:
        entry = (e, 0.5 if e.is_Float else 1 + sum(map(_node_count, e.args)))
        _NODE_COUNT[id(e)] = entry
    return entry[1]


_DIFF = {}
_REPLACE = {}


def _diff(self, *symbols, **assumptions):
    """Expr.diff, each (expression, symbols, options) differentiated once."""
    key = (id(self), symbols, tuple(sorted(assumptions.items())))
    entry = _DIFF.get(key)
    if entry is None:
        entry = (self, _ORIGINAL['diff'](self, *symbols, **assumptions))
        _DIFF[key] = entry
    return entry[1]


def _pure(function):
    """True for a function whose result depends on its argument only (no closure)."""
    return (getattr(function, '__closure__', True) is None and not function.__defaults__
            and not function.__kwdefaults__)


def _replace(self, query, value, map=False, simultaneous=True, exact=None):
    """Basic.replace with a callable query and value, walking shared sub-trees once."""
    if isinstance(query, (type, basic.Basic)) or not callable(query) or not callable(value):
        return _ORIGINAL['replace'](self, query, value, map=map, simultaneous=simultaneous,
                                    exact=exact)
    mapping = {}  # changes that took place
    walked = {}
    if not map and _pure(query) and _pure(value):
        # Functions of their argument alone (such as Derivative.__new__'s canonical
        # form): their walk of a sub-tree is the same in every call.
        walked = _REPLACE.setdefault((query.__code__, value.__code__, simultaneous), {})

    def rec_replace(expr):
        result = query(expr)
        if result or result == {}:
            v = value(expr)
            if v is not None and v != expr:
                if map:
                    mapping[expr] = v
                expr = v
        return expr

    def walk(rv):
        done = walked.get(id(rv))
        if done is not None:
            return done[1]
        original = rv
        args = getattr(rv, 'args', None)
        if args is not None:
            if args:
                newargs = tuple([walk(a) for a in args])
                if args != newargs:
                    rv = rv.func(*newargs)
                    if simultaneous:
                        for i, e in enumerate(args):
                            if rv == e and e != newargs[i]:
                                walked[id(original)] = (original, rv)
                                return rv
            rv = rec_replace(rv)
        walked[id(original)] = (original, rv)
        return rv

    rv = walk(self)
    return (rv, mapping) if map else rv


def _xreplace(self, rule):
    """Basic.xreplace, rebuilding each shared sub-tree once."""
    if not rule:
        return self
    done = {}

    def walk(node):
        cached = done.get(id(node))
        if cached is not None:
            return cached[1]
        if node in rule:
            result = (rule[node], True)
        else:
            args, changed = [], False
            for a in node.args:
                if isinstance(a, basic.Basic):
                    new, a_changed = walk(a)
                    args.append(new)
                    changed |= a_changed
                elif getattr(a, '_xreplace', None) is not None:
                    new, a_changed = a._xreplace(rule)
                    args.append(new)
                    changed |= a_changed
                else:
                    args.append(a)
            result = (node.func(*args), True) if changed else (node, False)
        done[id(node)] = (node, result)
        return result

    return walk(self)[0]


def install():
    """Installs the memoized walks (once); returns False for another SymPy version."""
    if sympy.__version__ != SYMPY_VERSION:
        return False
    if _ORIGINAL:
        return True
    _ORIGINAL['free_symbols'] = basic.Basic.free_symbols
    _ORIGINAL['replace'] = basic.Basic.replace
    _ORIGINAL['xreplace'] = basic.Basic.xreplace
    _ORIGINAL['node_count'] = sorting._node_count
    _ORIGINAL['diff'] = expr.Expr.diff
    expr.Expr.diff = _diff
    basic.Basic.free_symbols = property(_free_symbols)
    basic.Basic.replace = _replace
    basic.Basic.xreplace = _xreplace
    sorting._node_count = _node_count
    return True
