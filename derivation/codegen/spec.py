"""Descriptions of models and generated functions, shared by every derivation.

Everything here is an ordered list, never a set: the order of symbols fixes the order
of vector components in the generated C++, and Python set order changes between runs.
"""

from dataclasses import dataclass, field
from typing import List, Optional, Sequence, Union

import sympy as sp


@dataclass(frozen=True)
class Variable:
    """One component of a state, input or exogenous vector."""
    name: str          # snake_case, used in C++ enums, logs and files
    unit: str          # SI unit string, "1" for dimensionless
    description: str
    symbol: str = ''   # the paper's or reference's symbol, for documentation

    def sym(self):
        return sp.Symbol(self.name, real=True)


@dataclass(frozen=True)
class Parameter(Variable):
    """A physical parameter with the range a parameter file must respect.

    `lower`/`upper` are None for unbounded; `lower_strict` makes the lower bound
    exclusive (a mass must be > 0, a hub stiffness may be 0).
    """
    lower: Optional[float] = None
    upper: Optional[float] = None
    lower_strict: bool = False


@dataclass
class Argument:
    """An input argument of a generated function: a vector of symbols, or one scalar.

    With `given`, the components are the values of these expressions of the other
    arguments, computed once by the caller and shared between calls (the attitude's
    sines and cosines across the inflow's Newton iterations): the function reads them
    where it would evaluate the expressions.  The terms and their order are those of the
    function without the argument, so the result is the same to the bit when the caller
    computes each given value as the printed expression would (`std::cos(x(6))`).
    `symbols` then only sizes the argument."""
    name: str
    symbols: List[sp.Symbol]
    description: str
    scalar: bool = False
    component_names: List[str] = field(default_factory=list)
    given: List[sp.Expr] = field(default_factory=list)

    @staticmethod
    def given_values(name, expressions, description, component_names):
        """An argument holding the values of `expressions` (see `given`)."""
        symbols = [sp.Symbol('_%s_%d' % (name, i), real=True) for i in range(len(expressions))]
        return Argument(name, symbols, description, component_names=list(component_names),
                        given=list(expressions))

    @property
    def size(self):
        return len(self.symbols)


@dataclass
class Output:
    """An output of a generated function: a matrix expression (scalar if 1x1 and scalar).

    `components` names the rows (a Variable each: name, unit, description); the
    generator writes an index enum and a name/unit table for them next to the function
    (or, when the list is one of the model's vectors, an alias to that vector's)."""
    name: str
    expr: sp.Matrix
    description: str
    scalar: bool = False
    components: List[Variable] = field(default_factory=list)

    @property
    def shape(self):
        return self.expr.shape


@dataclass
class FunctionSpec:
    """A function to generate.

    With `return_value` the function has a single output returned by value and every
    term is computed.  Otherwise each output is an optional pointer and only the
    intermediate terms that the requested outputs need are evaluated.
    """
    name: str
    description: str
    arguments: List[Argument]
    outputs: List[Output]
    return_value: bool = False
    use_cse: bool = True
    # Print products in the order of their factors instead of SymPy's sorted order, so
    # that a product built unevaluated (models.common.product_as_written) rounds in C++
    # as written.
    keep_product_order: bool = False


@dataclass(frozen=True)
class IntegerConstant:
    """An integer fact of a model (a size, a layout): `constexpr int` in model_info.h."""
    name: str                            # snake_case; C++ k<CamelCase>
    value: Union[int, Sequence[int]]     # a number, or a list for an array
    description: str


@dataclass
class ModelSpec:
    """A model: its variables and the functions generated from it."""
    name: str                 # directory and namespace under generated/
    source: str               # path of the derivation script, for banners
    description: str
    vectors: List[tuple]      # (vector name, [Variable]) in order: state, input, ...
    parameters: List[Parameter]
    functions: List[FunctionSpec]
    constants: List[tuple] = field(default_factory=list)  # (name, value, unit, description)
    integer_constants: List[IntegerConstant] = field(default_factory=list)
