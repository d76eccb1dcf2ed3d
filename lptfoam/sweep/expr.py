"""A small, safe arithmetic language for derived parameters, metric formulas and references.

``evaluate("0.5 * rho_p * d**2 / (18 * mu)", {"rho_p": 2500, ...})``. Only numbers, strings,
names from the given namespace (``q.response_time`` reads a nested mapping), the operators
``+ - * / // % **``, comparisons, ``and``/``or``/``not``, ``a if c else b``, list literals
(vectors) and the functions in :data:`FUNCTIONS` are allowed. Nothing is imported, no attribute
of a Python object is reachable and nothing is executed: the expression is walked as an AST.

A sweep file may come from anyone, so every evaluation has a bounded cost: an operation that
would build an integer, a string or a ``%``-format beyond the limits below is refused before it
runs, each evaluation has a wall-time limit, and a result must fit a dictionary value (an
integer within 64 bits, a finite float). Every refusal names the expression.
"""

from __future__ import annotations

import ast
import math
import operator
import re
import time
from collections.abc import Callable, Mapping
from typing import Any


class ExprError(ValueError):
    """An expression that is malformed, uses something not allowed, or cannot be evaluated."""


FUNCTIONS: dict[str, Callable[..., Any]] = {
    "abs": abs,
    "min": min,
    "max": max,
    "round": round,
    "sqrt": math.sqrt,
    "exp": math.exp,
    "log": math.log,
    "log10": math.log10,
    "sin": math.sin,
    "cos": math.cos,
    "tan": math.tan,
    "atan": math.atan,
    "atan2": math.atan2,
    "tanh": math.tanh,
    "floor": math.floor,
    "ceil": math.ceil,
    "int": int,
    "float": float,
    "hypot": math.hypot,
}
CONSTANTS: dict[str, float] = {"pi": math.pi, "e": math.e, "g0": 9.80665}

_BIN: dict[type, Callable[[Any, Any], Any]] = {
    ast.Add: operator.add,
    ast.Sub: operator.sub,
    ast.Mult: operator.mul,
    ast.Div: operator.truediv,
    ast.FloorDiv: operator.floordiv,
    ast.Mod: operator.mod,
    ast.Pow: operator.pow,
}
_CMP: dict[type, Callable[[Any, Any], bool]] = {
    ast.Eq: operator.eq,
    ast.NotEq: operator.ne,
    ast.Lt: operator.lt,
    ast.LtE: operator.le,
    ast.Gt: operator.gt,
    ast.GtE: operator.ge,
}

MAX_LENGTH = 500  #: characters of an expression
MAX_EXPONENT = 1000  #: |b| in ``a ** b``
MAX_INT_BITS = 1024  #: bits of an integer while computing (about a float's range, 1.8e308)
MAX_STRING = 1000  #: characters of a string while computing
MAX_FORMAT_WIDTH = 100  #: width and precision of each ``%`` conversion
MAX_ROUND_DIGITS = 400  #: abs(ndigits) of ``round(x, ndigits)``
TIME_LIMIT = 0.5  #: seconds of wall time per evaluation
#: the largest integer a result may be: a 64-bit OpenFOAM label (Debian's v1912 reads 32-bit
#: ones); no dictionary value holds a larger integer exactly, and a double holds none past 1.8e308
MAX_INT = 2**63 - 1
_CONVERSION = re.compile(r"%(?:\([^)]*\))?[#0 +-]*(\*|\d+)?(?:\.(\*|\d*))?")
_ALLOWED_NODES = (
    ast.Expression, ast.BinOp, ast.UnaryOp, ast.BoolOp, ast.Compare, ast.IfExp, ast.Constant,
    ast.Name, ast.Load, ast.Call, ast.List, ast.Tuple, ast.Attribute, ast.operator, ast.unaryop,
    ast.boolop, ast.cmpop,
)  # fmt: skip


def parse(text: str) -> ast.Expression:
    """Parse and check ``text``; raises :class:`ExprError` naming what is not allowed."""
    if not isinstance(text, str) or not text.strip():
        raise ExprError("empty expression")
    if len(text) > MAX_LENGTH:
        raise ExprError(f"expression longer than {MAX_LENGTH} characters")
    try:
        tree = ast.parse(text.strip(), mode="eval")
    except SyntaxError as exc:
        raise ExprError(f"syntax error in {text!r}: {exc.msg}") from None
    except (ValueError, RecursionError, MemoryError) as exc:  # null bytes, deep nesting
        raise ExprError(f"cannot parse {text!r}: {type(exc).__name__}") from None
    for node in ast.walk(tree):
        if not isinstance(node, _ALLOWED_NODES):
            raise ExprError(f"{type(node).__name__} is not allowed in {text!r}")
        if isinstance(node, ast.BinOp | ast.UnaryOp) and not isinstance(
            node.op, tuple(_BIN) + (ast.USub, ast.UAdd, ast.Not)
        ):
            raise ExprError(f"operator {type(node.op).__name__} is not allowed in {text!r}")
        if isinstance(node, ast.Call):
            if not isinstance(node.func, ast.Name) or node.func.id not in FUNCTIONS:
                raise ExprError(
                    f"only these functions may be called: {', '.join(sorted(FUNCTIONS))} "
                    f"(in {text!r})"
                )
            if node.keywords:
                raise ExprError(f"keyword arguments are not allowed in {text!r}")
        if isinstance(node, ast.Attribute) and not isinstance(node.value, ast.Name | ast.Attribute):
            raise ExprError(f"'.' may only follow a name in {text!r}")
        if isinstance(node, ast.Constant) and not isinstance(node.value, int | float | str | bool):
            raise ExprError(f"constant {node.value!r} is not allowed in {text!r}")
    return tree


def names(text: str) -> set[str]:
    """Top-level names an expression reads (``q.response_time`` reads ``q``)."""
    tree = parse(text)
    called = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call)}  # type: ignore[attr-defined]
    found = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    return found - called - set(CONSTANTS)


def evaluate(text: str, namespace: Mapping[str, Any], *, time_limit: float = TIME_LIMIT) -> Any:
    """Evaluate ``text`` with the names in ``namespace`` (plus :data:`CONSTANTS`).

    Raises :class:`ExprError` for anything malformed, not allowed, too costly (see the limits
    above; ``time_limit`` is the wall time in seconds) or not a dictionary value.
    """
    tree = parse(text)
    run = _Evaluation(text, namespace, time.monotonic() + time_limit, time_limit)
    try:
        value = run.eval(tree.body)
    except ExprError:
        raise
    except (ArithmeticError, ValueError, TypeError) as exc:
        raise ExprError(f"{text!r}: {exc}") from None
    except (MemoryError, RecursionError) as exc:
        raise ExprError(f"{text!r}: too costly to evaluate ({type(exc).__name__})") from None
    run.check_result(value)
    return value


class _Evaluation:
    """One walk of an expression's tree, with its namespace and its deadline."""

    def __init__(self, text: str, ns: Mapping[str, Any], deadline: float, limit: float):
        self.text, self.ns, self.deadline, self.limit = text, ns, deadline, limit

    def refuse(self, why: str) -> ExprError:
        return ExprError(f"{self.text!r}: {why}")

    def eval(self, node: ast.AST) -> Any:
        if time.monotonic() > self.deadline:
            raise self.refuse(f"took longer than {self.limit:g} s to evaluate")
        if isinstance(node, ast.Constant):
            return self.bounded(node.value)
        if isinstance(node, ast.Name):
            if node.id in self.ns:
                return self.ns[node.id]
            if node.id in CONSTANTS:
                return CONSTANTS[node.id]
            known = ", ".join(sorted(self.ns)) or "(none)"
            raise self.refuse(f"unknown name {node.id!r} (known: {known})")
        if isinstance(node, ast.Attribute):
            base = self.eval(node.value)
            if not isinstance(base, Mapping) or node.attr not in base:
                raise self.refuse(f"no {node.attr!r} in {ast.unparse(node.value)}")
            return base[node.attr]
        if isinstance(node, ast.UnaryOp):
            v = self.eval(node.operand)
            if isinstance(node.op, ast.USub):
                return -v
            if isinstance(node.op, ast.UAdd):
                return +v
            return not v
        if isinstance(node, ast.BinOp):
            return self.binop(node.op, self.eval(node.left), self.eval(node.right))
        if isinstance(node, ast.BoolOp):
            vals = [self.eval(v) for v in node.values]
            return all(vals) if isinstance(node.op, ast.And) else any(vals)
        if isinstance(node, ast.Compare):
            left = self.eval(node.left)
            for op, comp in zip(node.ops, node.comparators, strict=True):
                right = self.eval(comp)
                if not _CMP[type(op)](left, right):
                    return False
                left = right
            return True
        if isinstance(node, ast.IfExp):
            return self.eval(node.body if self.eval(node.test) else node.orelse)
        if isinstance(node, ast.List | ast.Tuple):
            return [self.eval(e) for e in node.elts]
        if isinstance(node, ast.Call):
            name = node.func.id  # type: ignore[attr-defined]
            args = [self.eval(a) for a in node.args]
            if (
                name == "round"
                and len(args) > 1
                and _is_int(args[1])
                and abs(args[1]) > MAX_ROUND_DIGITS
            ):
                raise self.refuse(f"round to {args[1]} digits (at most {MAX_ROUND_DIGITS})")
            return self.bounded(FUNCTIONS[name](*args))
        raise self.refuse(f"{type(node).__name__} is not allowed")  # pragma: no cover

    def binop(self, op: ast.operator, a: Any, b: Any) -> Any:
        """``a op b``; element-wise for a vector with a vector of its length or a scalar."""
        if isinstance(a, list | tuple) and isinstance(b, list | tuple):
            if len(a) != len(b):
                raise self.refuse(f"vectors of length {len(a)} and {len(b)}")
            return [self.scalar_op(op, x, y) for x, y in zip(a, b, strict=True)]
        if isinstance(a, list | tuple):
            return [self.scalar_op(op, x, b) for x in a]
        if isinstance(b, list | tuple):
            return [self.scalar_op(op, a, y) for y in b]
        return self.scalar_op(op, a, b)

    def scalar_op(self, op: ast.operator, a: Any, b: Any) -> Any:
        """One operation, refused beforehand if its result would exceed the limits."""
        if isinstance(op, ast.Pow) and isinstance(b, int | float):
            if abs(b) > MAX_EXPONENT:
                raise self.refuse(f"exponent {b} too large (at most {MAX_EXPONENT})")
            if _is_int(a) and _is_int(b) and b > 0 and abs(a) > 1:
                bits = b * math.log2(abs(a))
                if bits > MAX_INT_BITS:
                    raise self.refuse(
                        f"{a} ** {b} would be an integer of about {bits:.0f} bits, too large "
                        f"for a dictionary value (64 bits) and for an expression (at most "
                        f"{MAX_INT_BITS} bits while computing)"
                    )
        if isinstance(op, ast.Mult):
            text, count = (a, b) if isinstance(a, str) else (b, a)
            if isinstance(text, str) and _is_int(count) and len(text) * count > MAX_STRING:
                raise self.refuse(
                    f"repeating a string {count} times gives {len(text) * count} characters "
                    f"(at most {MAX_STRING})"
                )
        if isinstance(op, ast.Mod) and isinstance(a, str):
            self.check_format(a)
        return self.bounded(_BIN[type(op)](a, b))

    def check_format(self, fmt: str) -> None:
        for m in _CONVERSION.finditer(fmt):
            for part in m.groups():
                if part == "*":
                    raise self.refuse("'*' widths are not allowed in a % format")
                if part and int(part) > MAX_FORMAT_WIDTH:
                    raise self.refuse(
                        f"% format width or precision {part} (at most {MAX_FORMAT_WIDTH})"
                    )

    def bounded(self, v: Any) -> Any:
        """``v``, if it is within the limits of a value while computing."""
        if _is_int(v) and v.bit_length() > MAX_INT_BITS:
            raise self.refuse(
                f"an integer of {v.bit_length()} bits (expressions compute with at most "
                f"{MAX_INT_BITS})"
            )
        if isinstance(v, str) and len(v) > MAX_STRING:
            raise self.refuse(f"a string of {len(v)} characters (at most {MAX_STRING})")
        return v

    def check_result(self, v: Any) -> None:
        """A result must be something a dictionary can hold: a finite float, a 64-bit integer."""
        if isinstance(v, list | tuple):
            for x in v:
                self.check_result(x)
        elif isinstance(v, float) and not math.isfinite(v):
            raise ExprError(f"{self.text!r} gives {v}")
        elif _is_int(v) and abs(v) > MAX_INT:
            raise self.refuse(
                f"gives an integer of {len(str(abs(v)))} digits, too large for a dictionary value "
                f"(integers up to {MAX_INT}, 64 bits; write a real number such as 1e20 for a "
                "large value)"
            )


def _is_int(v: Any) -> bool:
    return isinstance(v, int) and not isinstance(v, bool)
