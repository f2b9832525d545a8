"""Plan of one generated function: its terms after CSE and when each must be computed.

The first of three steps (plan, print, render; emit.py runs them).  Every intermediate
term is tagged with the set of outputs that need it, and terms are grouped by that set:
a group is computed only when one of its outputs is requested, so asking for `f` alone
costs what `f` costs, even in the function that can also return every Jacobian.
"""

from dataclasses import dataclass
from typing import FrozenSet, List, Optional

import sympy as sp

from .printer import check_printable, count_ops


@dataclass
class Entry:
    """One non-zero component of an output: out[row, col] = expr (after CSE)."""
    output: int
    row: int
    col: int
    expr: sp.Expr


@dataclass
class Term:
    """An intermediate term `symbol = expr` and the outputs that need it."""
    symbol: sp.Symbol
    expr: sp.Expr
    users: FrozenSet[int]


@dataclass
class Block:
    """Consecutive terms needed by the same outputs; `users` None: always computed."""
    users: Optional[FrozenSet[int]]
    terms: List[Term]


@dataclass
class OutputPlan:
    index: int
    entries: List[Entry]
    ops: int  # operations this output needs on its own (its terms and theirs)


@dataclass
class FunctionPlan:
    blocks: List[Block]
    outputs: List[OutputPlan]
    total_ops: int
    temporaries: int
    unused_arguments: List[str]


def plan_function(spec):
    """Returns the FunctionPlan of a FunctionSpec."""
    if spec.return_value and len(spec.outputs) != 1:
        raise ValueError('%s: return_value needs exactly one output' % spec.name)
    entries = _nonzero_entries(spec)
    exprs = [e.expr for e in entries]
    if spec.use_cse:
        replacements, reduced = sp.cse(
            exprs, symbols=sp.numbered_symbols('_tmp'), optimizations=None, order='canonical')
    else:
        replacements, reduced = [], exprs
    for entry, expr in zip(entries, reduced):
        entry.expr = expr
    users = _users(replacements, entries)
    terms = [Term(sym, expr, frozenset(u)) for (sym, expr), u in zip(replacements, users)]

    term_ops = [count_ops(t.expr) for t in terms]
    entry_ops = [count_ops(e.expr) for e in entries]
    outputs = []
    for k in range(len(spec.outputs)):
        ops = sum(o for o, t in zip(term_ops, terms) if k in t.users)
        ops += sum(o for o, e in zip(entry_ops, entries) if e.output == k)
        outputs.append(OutputPlan(k, [e for e in entries if e.output == k], ops))

    used = set()
    everything = [t.expr for t in terms] + [e.expr for e in entries]
    for expr in everything:
        used |= expr.free_symbols
    unused = [a.name for a in spec.arguments
              if not (any(e.has(g) for g in a.given for e in everything) if a.given
                      else any(s in used for s in a.symbols))]

    return FunctionPlan(blocks=_blocks(spec, terms), outputs=outputs,
                        total_ops=sum(term_ops) + sum(entry_ops), temporaries=len(terms),
                        unused_arguments=unused)


def _nonzero_entries(spec):
    """The outputs' non-zero components in output, row, column order (zeros: setZero)."""
    entries = []
    for k, out in enumerate(spec.outputs):
        if out.components and len(out.components) != out.shape[0]:
            raise ValueError('%s: output %s has %d rows and %d component names' % (
                spec.name, out.name, out.shape[0], len(out.components)))
        rows, cols = out.shape
        for i in range(rows):
            for j in range(cols):
                expr = out.expr[i, j]
                check_printable(expr)
                if expr != 0:
                    entries.append(Entry(k, i, j, expr))
    return entries


def _users(replacements, entries):
    """For each CSE term, the set of outputs that need it (directly or through others)."""
    position = {sym: n for n, (sym, _) in enumerate(replacements)}
    users = [set() for _ in replacements]

    def terms_in(expr):
        return [position[s] for s in expr.free_symbols if s in position]

    for entry in entries:
        for n in terms_in(entry.expr):
            users[n].add(entry.output)
    for n in range(len(replacements) - 1, -1, -1):
        for m in terms_in(replacements[n][1]):
            users[m] |= users[n]
    return users


def _blocks(spec, terms):
    """Groups terms into blocks by their users.

    A term's dependencies are needed by a superset of its outputs, so sorting supersets
    first (larger sets first, then a fixed order, then CSE order) keeps every term after
    the terms it uses.  A term every output needs is computed unconditionally."""
    everyone = frozenset(range(len(spec.outputs)))
    if not spec.return_value:
        order = sorted(range(len(terms)),
                       key=lambda n: (-len(terms[n].users), sorted(terms[n].users), n))
        terms = [terms[n] for n in order]
    blocks = []
    for term in terms:
        users = None if spec.return_value or term.users == everyone else term.users
        if blocks and blocks[-1].users == users:
            blocks[-1].terms.append(term)
        else:
            blocks.append(Block(users, [term]))
    return blocks
