"""A small, safe arithmetic language for derived parameters, metric formulas and references.

``evaluate("0.5 * rho_p * d**2 / (18 * mu)", {"rho_p": 2500, ...})``. Only numbers, strings,
names from the given namespace (``q.response_time`` reads a nested mapping), the operators
``+ - * / // % **``, comparisons, ``and``/``or``/``not``, ``a if c else b``, list literals
(vectors) and the functions in :data:`FUNCTIONS` are allowed. Nothing is imported, no attribute
of a Python object is reachable and nothing is executed: the expression is walked as an AST.
"""

from __future__ import annotations

import ast
import math
import operator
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
MAX_LENGTH = 500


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
    for node in ast.walk(tree):
        ok = isinstance(
            node,
            ast.Expression
            | ast.BinOp
            | ast.UnaryOp
            | ast.BoolOp
            | ast.Compare
            | ast.IfExp
            | ast.Constant
            | ast.Name
            | ast.Load
            | ast.Call
            | ast.List
            | ast.Tuple
            | ast.Attribute
            | ast.operator
            | ast.unaryop
            | ast.boolop
            | ast.cmpop,
        )
        if not ok:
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
    called = {n.func.id for n in ast.walk(tree) if isinstance(n, ast.Call)}  # type: ignore[union-attr]
    found = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)}
    return found - called - set(CONSTANTS)


def evaluate(text: str, namespace: Mapping[str, Any]) -> Any:
    """Evaluate ``text`` with the names in ``namespace`` (plus :data:`CONSTANTS`)."""
    tree = parse(text)
    try:
        value = _eval(tree.body, namespace, text)
    except ExprError:
        raise
    except (ArithmeticError, ValueError, TypeError) as exc:
        raise ExprError(f"{text!r}: {exc}") from None
    if isinstance(value, float) and not math.isfinite(value):
        raise ExprError(f"{text!r} gives {value}")
    return value


def _eval(node: ast.AST, ns: Mapping[str, Any], text: str) -> Any:
    if isinstance(node, ast.Constant):
        return node.value
    if isinstance(node, ast.Name):
        if node.id in ns:
            return ns[node.id]
        if node.id in CONSTANTS:
            return CONSTANTS[node.id]
        known = ", ".join(sorted(ns)) or "(none)"
        raise ExprError(f"{text!r}: unknown name {node.id!r} (known: {known})")
    if isinstance(node, ast.Attribute):
        base = _eval(node.value, ns, text)
        if not isinstance(base, Mapping) or node.attr not in base:
            raise ExprError(f"{text!r}: no {node.attr!r} in {ast.unparse(node.value)}")
        return base[node.attr]
    if isinstance(node, ast.UnaryOp):
        v = _eval(node.operand, ns, text)
        if isinstance(node.op, ast.USub):
            return -v
        if isinstance(node.op, ast.UAdd):
            return +v
        return not v
    if isinstance(node, ast.BinOp):
        a, b = _eval(node.left, ns, text), _eval(node.right, ns, text)
        if isinstance(node.op, ast.Pow) and isinstance(b, int | float) and abs(b) > 1000:
            raise ExprError(f"{text!r}: exponent {b} too large")
        if isinstance(a, list | tuple) or isinstance(b, list | tuple):
            return _vector_op(node.op, a, b, text)
        return _BIN[type(node.op)](a, b)
    if isinstance(node, ast.BoolOp):
        vals = [_eval(v, ns, text) for v in node.values]
        return all(vals) if isinstance(node.op, ast.And) else any(vals)
    if isinstance(node, ast.Compare):
        left = _eval(node.left, ns, text)
        for op, comp in zip(node.ops, node.comparators, strict=True):
            right = _eval(comp, ns, text)
            if not _CMP[type(op)](left, right):
                return False
            left = right
        return True
    if isinstance(node, ast.IfExp):
        return _eval(node.body if _eval(node.test, ns, text) else node.orelse, ns, text)
    if isinstance(node, ast.List | ast.Tuple):
        return [_eval(e, ns, text) for e in node.elts]
    if isinstance(node, ast.Call):
        args = [_eval(a, ns, text) for a in node.args]
        return FUNCTIONS[node.func.id](*args)  # type: ignore[union-attr]
    raise ExprError(f"{type(node).__name__} is not allowed in {text!r}")  # pragma: no cover


def _vector_op(op: ast.operator, a: Any, b: Any, text: str) -> list[Any]:
    """Element-wise + - * / of a vector with a vector of the same length or with a scalar."""
    f = _BIN[type(op)]
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        if len(a) != len(b):
            raise ExprError(f"{text!r}: vectors of length {len(a)} and {len(b)}")
        return [f(x, y) for x, y in zip(a, b, strict=True)]
    if isinstance(a, list | tuple):
        return [f(x, b) for x in a]
    return [f(a, y) for y in b]
