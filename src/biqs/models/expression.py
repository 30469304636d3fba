"""A force law ``Q(u, du)`` from the text of an expression, parsed safely and generated as code.

The text is parsed with Python's :mod:`ast` and only a whitelist is accepted:
numbers, the names ``u`` (relative displacement, m), ``du`` (its rate, m/s),
the constant ``pi`` and the given parameter names, the operators ``+ - * / **``
and unary ``-`` / ``+``, and calls of the functions of :data:`FUNCTIONS` (each
one numba compiles for floats).  The sympy expression is built from that tree
here, node by node: the text is never evaluated (no ``eval``, no
``sympy.sympify`` or ``parse_expr``, which evaluate their input).

From the expression, sympy gives the exact partial derivatives, the total
polynomial degree in ``(u, du)`` (None when the force is not a polynomial), and
the Python source of ``force(p, u, du)`` and ``derivatives(p, u, du)``
(sympy's NumPy printer, common subexpressions shared), with ``p[i]`` the
``i``-th parameter in alphabetical order.  The source is executed in a
namespace that holds numpy only; each function keeps its text in
``__biqs_source__`` (:mod:`biqs._jit` puts it in the compiled kernels' cache key).
The :class:`~biqs.models.base.ForceLaw` is named ``custom-<hash>`` after the
normalised expression (sympy's canonical form), so that equal expressions,
however written, share one law and its compiled kernels.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import keyword
from dataclasses import dataclass
from typing import Iterable

import numpy as np

from ..errors import ParameterError
from .base import LAWS, ForceLaw

__all__ = ["FUNCTIONS", "STATE_NAMES", "RESERVED_NAMES", "ForceExpression", "force_expression",
           "check_parameter_name", "parse_force", "parameter_names", "numpy_function"]

#: The relative displacement and its rate, the state the force depends on.
STATE_NAMES = ("u", "du")


def _functions() -> dict:
    import sympy as sp
    return {"sqrt": (sp.sqrt, 1), "exp": (sp.exp, 1), "log": (sp.log, 1), "sin": (sp.sin, 1),
            "cos": (sp.cos, 1), "tan": (sp.tan, 1), "sinh": (sp.sinh, 1), "cosh": (sp.cosh, 1),
            "tanh": (sp.tanh, 1), "asin": (sp.asin, 1), "acos": (sp.acos, 1),
            "atan": (sp.atan, 1), "atan2": (sp.atan2, 2), "asinh": (sp.asinh, 1),
            "atanh": (sp.atanh, 1), "abs": (sp.Abs, 1), "sign": (sp.sign, 1)}


#: The functions a force expression may call (name: number of arguments), each compiled
#: by numba for floats (``abs``'s derivative is ``sign``; ``sign``'s is taken as 0).
FUNCTIONS = {"sqrt": 1, "exp": 1, "log": 1, "sin": 1, "cos": 1, "tan": 1, "sinh": 1, "cosh": 1,
             "tanh": 1, "asin": 1, "acos": 1, "atan": 1, "atan2": 2, "asinh": 1, "atanh": 1,
             "abs": 1, "sign": 1}
#: Names a parameter may not take (the state, constants, functions, the model's masses).
RESERVED_NAMES = frozenset(STATE_NAMES + ("pi", "p", "m1", "m2", "kb", "numpy") + tuple(FUNCTIONS))

_OPERATORS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.Pow: "**"}
_REFUSED_OPERATORS = {ast.BitXor: "'^' is not a power in Python: write u**3",
                      ast.FloorDiv: "'//' (floor division) is not allowed: write /",
                      ast.Mod: "'%' is not allowed", ast.MatMult: "'@' is not allowed",
                      ast.BitAnd: "'&' is not allowed", ast.BitOr: "'|' is not allowed",
                      ast.LShift: "'<<' is not allowed", ast.RShift: "'>>' is not allowed"}


def check_parameter_name(name: str) -> str:
    """``name`` if it can name a parameter of a force expression, else a ParameterError."""
    if not isinstance(name, str) or not name.isidentifier() or keyword.iskeyword(name) \
            or name.startswith("_"):
        raise ParameterError(f"parameter name {name!r} is not a valid name (letters, digits and "
                             "_, not starting with a digit or _)", field="parameters", value=name)
    if name in RESERVED_NAMES:
        raise ParameterError(f"parameter name {name!r} is reserved (the state u, du, the "
                             f"constant pi, the masses m1, m2, kb and the functions); choose "
                             "another", field="parameters", value=name)
    return name


class _Builder:
    """Builds the sympy expression of an ``ast`` tree, refusing whatever is not whitelisted."""

    def __init__(self, text: str, parameters: Iterable[str]) -> None:
        import sympy as sp
        self.sp = sp
        self.text = text
        self.parameters = tuple(sorted(parameters))
        self.symbols = {name: sp.Symbol(name, real=True)
                        for name in STATE_NAMES + self.parameters}
        self.functions = _functions()

    def refuse(self, node: ast.AST, what: str) -> ParameterError:
        column = getattr(node, "col_offset", None)
        at = "" if column is None else f" (column {column + 1})"
        return ParameterError(f"force expression {self.text!r}: {what}{at}", field="force",
                              value=self.text)

    def known(self) -> str:
        given = ", ".join(self.parameters) or "none"
        return f"u, du, pi and the given parameters ({given})"

    def build(self, node: ast.AST):
        sp = self.sp
        if isinstance(node, ast.Expression):
            return self.build(node.body)
        if isinstance(node, ast.Constant):
            if isinstance(node.value, bool) or not isinstance(node.value, (int, float)):
                raise self.refuse(node, f"{node.value!r} is not a real number")
            return sp.Integer(node.value) if isinstance(node.value, int) else sp.Float(node.value)
        if isinstance(node, ast.Name):
            if node.id in self.symbols:
                return self.symbols[node.id]
            if node.id == "pi":
                return sp.pi
            if node.id in self.functions:
                raise self.refuse(node, f"{node.id} is a function: call it, {node.id}(...)")
            raise self.refuse(node, f"unknown name {node.id!r}: it is neither the state nor a "
                                    f"given parameter; the known names are {self.known()}")
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.USub):
                return -self.build(node.operand)
            if isinstance(node.op, ast.UAdd):
                return self.build(node.operand)
            raise self.refuse(node, f"the operator {type(node.op).__name__} is not allowed "
                                    "(only + - * / ** and unary -)")
        if isinstance(node, ast.BinOp):
            if type(node.op) in _REFUSED_OPERATORS:
                raise self.refuse(node, _REFUSED_OPERATORS[type(node.op)])
            left, right = self.build(node.left), self.build(node.right)
            op = _OPERATORS[type(node.op)]
            return {"+": lambda: left + right, "-": lambda: left - right,
                    "*": lambda: left * right, "/": lambda: left / right,
                    "**": lambda: left ** right}[op]()
        if isinstance(node, ast.Call):
            return self.call(node)
        kinds = {ast.Compare: "a comparison", ast.BoolOp: "a logical operator",
                 ast.Attribute: "an attribute (write sqrt(u), not numpy.sqrt(u))",
                 ast.Subscript: "indexing", ast.IfExp: "a conditional expression",
                 ast.Lambda: "a lambda", ast.Tuple: "a tuple", ast.List: "a list"}
        what = next((text for kind, text in kinds.items() if isinstance(node, kind)),
                    f"a {type(node).__name__} expression")
        raise self.refuse(node, f"{what} is not allowed in a force expression")

    def call(self, node: ast.Call):
        allowed = ", ".join(FUNCTIONS)
        if not isinstance(node.func, ast.Name):
            raise self.refuse(node, f"only the functions {allowed} may be called")
        name = node.func.id
        if name not in self.functions:
            if name in self.symbols or name == "pi":
                raise self.refuse(node, f"{name} is not a function")
            raise self.refuse(node, f"function {name!r} is not allowed in a force expression; "
                                    f"the allowed functions (each compiled by numba) are {allowed}")
        function, arity = self.functions[name]
        if node.keywords or len(node.args) != arity or any(isinstance(a, ast.Starred)
                                                           for a in node.args):
            plural = "s" if arity > 1 else ""
            raise self.refuse(node, f"{name} takes {arity} positional argument{plural}, got "
                                    f"{len(node.args)}" + (" and keywords" if node.keywords
                                                           else ""))
        return function(*(self.build(a) for a in node.args))


def parse_force(text: str, parameters: Iterable[str]):
    """The sympy expression of ``text`` over the symbols ``u``, ``du`` and ``parameters``.

    Raises
    ------
    ParameterError
        A syntax error (with its column), or anything outside the whitelist
        (module docstring), named with its column.
    """
    return _Builder(text.strip(), parameters).build(_tree(text))


def _tree(text: str) -> ast.Expression:
    if not isinstance(text, str) or not text.strip():
        raise ParameterError(f"force must be an expression in u and du, got {text!r}",
                             field="force", value=text)
    try:
        return ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ParameterError(f"force expression {text!r} has a syntax error at column "
                             f"{exc.offset}: {exc.msg}", field="force", value=text) from None


def parameter_names(text: str) -> tuple[str, ...]:
    """The names in ``text`` besides ``u``, ``du``, ``pi`` and called functions, alphabetical:
    the parameters the expression needs (a syntax error raises the ParameterError)."""
    tree = _tree(text)
    called = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call)
              and isinstance(n.func, ast.Name)}
    names = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    return tuple(sorted(names - called - set(STATE_NAMES) - {"pi"}))


def _printer(symbols: dict):
    """sympy's NumPy printer writing parameters as ``p[i]`` and large integers as floats
    (numba's integers are 64 bits)."""
    from sympy.printing.numpy import NumPyPrinter

    class Printer(NumPyPrinter):
        def _print_Symbol(self, expr):
            return symbols.get(expr.name, expr.name)

        def _print_Integer(self, expr):
            return str(expr.p) if abs(expr.p) < 2**31 else repr(float(expr))

        def _print_Rational(self, expr):
            if abs(expr.p) < 2**31 and abs(expr.q) < 2**31:
                return super()._print_Rational(expr)
            return repr(float(expr))

        def _print_Abs(self, expr):
            return f"numpy.abs({self._print(expr.args[0])})"

    return Printer({"fully_qualified_modules": True, "strict": True})


def _source(name: str, outputs, parameters: tuple[str, ...]) -> str:
    """``def name(p, u, du): ...`` returning ``outputs`` (one expression or a tuple)."""
    import sympy as sp
    symbols = {p: f"p[{i}]" for i, p in enumerate(parameters)}
    printer = _printer(symbols)
    single = not isinstance(outputs, tuple)
    exprs = [outputs] if single else list(outputs)
    shared, reduced = sp.cse(exprs, symbols=sp.numbered_symbols("_t"), optimizations=None)
    lines = [f"def {name}(p, u, du):"]
    lines += [f"    {s} = {printer.doprint(e)}" for s, e in shared]
    texts = []
    for e, full in zip(reduced, exprs):
        text = printer.doprint(e)
        if not {s.name for s in full.free_symbols} & {"u"}:
            text = f"{text} + 0.0 * u"              # the shape of u, as numpy's laws give
        texts.append(text)
    lines.append(f"    return {texts[0]}" if single else
                 f"    return ({', '.join(texts)}{',' if len(texts) == 1 else ''})")
    return "\n".join(lines) + "\n"


@dataclass(frozen=True)
class ForceExpression:
    """A parsed force expression with its derivatives, degree and generated law.

    Attributes
    ----------
    text : str
        The expression as given.
    expression : sympy.Expr
        ``Q(u, du)`` over real symbols.
    derivatives : (sympy.Expr, sympy.Expr)
        ``dQ/du`` and ``dQ/ddu`` (exact; ``sign``'s derivative taken as 0).
    parameters : tuple of str
        The parameter names it uses, alphabetical: ``p[i]`` is ``parameters[i]``.
    polynomial_degree : int or None
        Total degree in ``(u, du)``, None when ``Q`` is not a polynomial in them.
    at_rest : sympy.Expr
        ``Q(0, 0)`` in the parameters (0 for most laws, whatever the values).
    key : str
        Hash of the normalised expression.
    law : ForceLaw
        ``custom-<key>``: the generated ``force`` and ``derivatives``.
    """

    text: str
    expression: object
    derivatives: tuple
    parameters: tuple[str, ...]
    polynomial_degree: int | None
    at_rest: object
    key: str
    law: ForceLaw


@functools.lru_cache(maxsize=256)
def force_expression(text: str, parameters: tuple[str, ...]) -> ForceExpression:
    """Parse ``text`` with the given parameter names and generate its law (cached).

    Parameters
    ----------
    text : str
        ``Q`` in ``u``, ``du`` and the parameters, e.g. ``"k*u + k3*u**3 + c*du"``.
    parameters : tuple of str
        The names of the given parameters (each must be used).

    Raises
    ------
    ParameterError
        A bad name, a syntax error, anything outside the whitelist, a given
        parameter that the expression does not use.
    """
    import sympy as sp
    for name in parameters:
        check_parameter_name(name)
    q = parse_force(text, parameters)
    used = tuple(sorted(s.name for s in q.free_symbols if s.name not in STATE_NAMES))
    unused = sorted(set(parameters) - set(used))
    if unused:
        raise ParameterError(f"parameter(s) {', '.join(map(repr, unused))} given but not used by "
                             f"the force expression {text.strip()!r}", field="parameters",
                             value=unused[0])
    u, du = sp.Symbol("u", real=True), sp.Symbol("du", real=True)
    dq = tuple(sp.diff(q, x).replace(sp.DiracDelta, lambda *args: sp.Integer(0)) for x in (u, du))
    degree = sp.Poly(q, u, du).total_degree() if q.is_polynomial(u, du) else None
    key = hashlib.sha256(sp.srepr(q).encode()).hexdigest()[:12]
    name = f"custom-{key}"
    law = LAWS.get(name)
    if law is None:
        law = ForceLaw(name, *_generate(name, key, q, dq, used), sizes=(max(len(used), 1),))
    return ForceExpression(text=text.strip(), expression=q, derivatives=dq, parameters=used,
                           polynomial_degree=degree, at_rest=q.subs({u: 0, du: 0}), key=key,
                           law=law)


def numpy_function(name: str, outputs, parameters: tuple[str, ...], label: str = "biqs"):
    """``name(p, u, du)`` returning ``outputs`` (sympy expressions over ``u``, ``du`` and
    ``parameters``; one or a tuple), generated as source and executed in a namespace that
    holds numpy only; the source is kept in its ``__biqs_source__``."""
    source = _source(name, outputs, parameters)
    namespace = {"__builtins__": {}, "__name__": f"biqs.models.expression.{label}", "numpy": np}
    exec(compile(source, f"<{label} {name}>", "exec"), namespace)   # noqa: S102 (our own code)
    function = namespace[name]
    function.__biqs_source__ = source
    return function


def _generate(name: str, key: str, q, dq, parameters: tuple[str, ...]):
    """The law's two functions ``force_<key>`` and ``derivatives_<key>``."""
    functions = []
    for function_name, outputs in (("force", q), ("derivatives", dq)):
        function = numpy_function(function_name, outputs, parameters, label=name)
        function.__qualname__ = function.__name__ = f"{function_name}_{key}"
        functions.append(function)
    return functions
