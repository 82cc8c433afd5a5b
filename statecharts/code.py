"""The typed expression tree of chart code: guards, actions, entry/exit code and contract conditions
(issue 10 item 2).

:mod:`statecharts.expressions` checks each piece of code once and builds this tree with every
expression's chart type (``bool``/``int``/``float``, Python's promotion rules) and purity; the loader
stores it on the model (:attr:`statecharts.model.ChartModel.code`). The z3 encoder
(:mod:`statecharts.analysis.guards`) and the usage checks read the tree, never the text, so what they
reason about is exactly what was checked. :func:`unparse` writes a tree back as Python, which a test
compares with the original text (``ast.unparse``) on every chart.

Operators are Python's spelling (``"+"``, ``"//"``, ``"not"``, ``"<="`` …); a call names its function
as written (``"abs"``, ``"math.sqrt"``, a navigation function, ``"active"``); the string argument of
``active``/``send``/``sent``/``received`` is :attr:`Call.text`; the ``name=value`` parameters of
``send('E', name=value)`` are :attr:`Call.keywords`, and ``event.name`` (a parameter of the event that
triggered the transition) is an :class:`EventParam` whose type the checker inferred
(:func:`statecharts.expressions.check_chart_code`).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Literal, Union

ValueType = Literal["bool", "int", "float"] | None
Origin = Literal["declaration", "input", "output"]


@dataclass(frozen=True)
class Const:
    value: bool | int | float
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class Name:
    """A declaration, an interface input or output (:attr:`origin`)."""

    id: str
    type: ValueType
    origin: Origin
    line: int = 1


@dataclass(frozen=True)
class Old:
    """``__old__.id`` in an ``after``/``always`` contract: the value when the state was entered or the
    transition started."""

    id: str
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class EventParam:
    """``event.name`` in the guard or action of a transition on :attr:`event`: a parameter of that
    event, typed by inference (``send('E', name=value)`` or ``variable = event.name``)."""

    event: str
    name: str
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class Unary:
    op: Literal["-", "+", "not"]
    operand: Expr
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class Binary:
    op: Literal["+", "-", "*", "/", "//", "%"]
    left: Expr
    right: Expr
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class BoolOp:
    op: Literal["and", "or"]
    values: tuple[Expr, ...]
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class Compare:
    """``operands[0] ops[0] operands[1] ops[1] …`` (a chain is the conjunction of its links)."""

    ops: tuple[str, ...]
    operands: tuple[Expr, ...]
    type: ValueType = "bool"
    line: int = 1


@dataclass(frozen=True)
class IfExp:
    test: Expr
    body: Expr
    orelse: Expr
    type: ValueType
    line: int = 1


@dataclass(frozen=True)
class Call:
    func: str
    args: tuple[Expr, ...]
    type: ValueType
    #: the string literal of ``active``/``send``/``sent``/``received``.
    text: str | None = None
    pure: bool = True
    line: int = 1
    #: the event parameters of ``send('E', name=value, ...)``, in the order written.
    keywords: tuple[tuple[str, Expr], ...] = ()


Expr = Union[Const, Name, Old, EventParam, Unary, Binary, BoolOp, Compare, IfExp, Call]  # noqa: UP007 - runtime alias


@dataclass(frozen=True)
class Assign:
    """``target = value``, or ``target op= value`` when :attr:`op` is set."""

    target: str
    value: Expr
    op: str | None = None
    line: int = 1


@dataclass(frozen=True)
class If:
    test: Expr
    body: tuple[Stmt, ...]
    orelse: tuple[Stmt, ...] = ()
    line: int = 1


@dataclass(frozen=True)
class Do:
    """A call statement (``send('e')``, a navigation function)."""

    call: Call
    line: int = 1


@dataclass(frozen=True)
class Pass:
    line: int = 1


Stmt = Union[Assign, If, Do, Pass]  # noqa: UP007


@dataclass(frozen=True)
class Code:
    """One checked piece of code: an expression (guards, contracts) or statements (actions)."""

    role: str
    expression: Expr | None = None
    statements: tuple[Stmt, ...] = ()


def children(node: Expr | Stmt) -> tuple[Expr | Stmt, ...]:
    """Direct sub-nodes of ``node``, in evaluation order."""
    if isinstance(node, Unary):
        return (node.operand,)
    if isinstance(node, Binary):
        return (node.left, node.right)
    if isinstance(node, BoolOp):
        return node.values
    if isinstance(node, Compare):
        return node.operands
    if isinstance(node, IfExp):
        return (node.test, node.body, node.orelse)
    if isinstance(node, Call):
        return (*node.args, *(value for _name, value in node.keywords))
    if isinstance(node, Assign):
        return (node.value,)
    if isinstance(node, If):
        return (node.test, *node.body, *node.orelse)
    if isinstance(node, Do):
        return (node.call,)
    return ()


def walk(code: Code) -> Iterator[Expr | Stmt]:
    """Every node of ``code``, depth-first in evaluation order."""
    stack: list[Expr | Stmt] = [code.expression] if code.expression is not None else []
    stack += reversed(code.statements)
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(children(node)))


_PRECEDENCE = {"or": 1, "and": 2, "not": 3, "compare": 4, "+": 5, "-": 5, "*": 6, "/": 6, "//": 6, "%": 6}


def _expr(node: Expr) -> str:
    """Python text of ``node``, fully parenthesised below the top (exactness over beauty)."""
    if isinstance(node, Const):
        return repr(node.value)
    if isinstance(node, Name):
        return node.id
    if isinstance(node, Old):
        return f"__old__.{node.id}"
    if isinstance(node, EventParam):
        return f"event.{node.name}"
    if isinstance(node, Unary):
        return f"(not {_expr(node.operand)})" if node.op == "not" else f"({node.op}{_expr(node.operand)})"
    if isinstance(node, Binary):
        return f"({_expr(node.left)} {node.op} {_expr(node.right)})"
    if isinstance(node, BoolOp):
        return "(" + f" {node.op} ".join(_expr(v) for v in node.values) + ")"
    if isinstance(node, Compare):
        parts = [_expr(node.operands[0])]
        for op, operand in zip(node.ops, node.operands[1:], strict=True):
            parts += [op, _expr(operand)]
        return "(" + " ".join(parts) + ")"
    if isinstance(node, IfExp):
        return f"({_expr(node.body)} if {_expr(node.test)} else {_expr(node.orelse)})"
    args = [repr(node.text)] if node.text is not None else [_expr(a) for a in node.args]
    args += [f"{name}={_expr(value)}" for name, value in node.keywords]
    return f"{node.func}({', '.join(args)})"


def _stmt(node: Stmt, indent: str) -> list[str]:
    if isinstance(node, Assign):
        return [f"{indent}{node.target} {node.op or ''}= {_expr(node.value)}"]
    if isinstance(node, Do):
        return [indent + _expr(node.call)]
    if isinstance(node, Pass):
        return [indent + "pass"]
    lines = [f"{indent}if {_expr(node.test)}:"]
    for s in node.body:
        lines += _stmt(s, indent + "    ")
    if node.orelse:
        lines.append(f"{indent}else:")
        for s in node.orelse:
            lines += _stmt(s, indent + "    ")
    return lines


def unparse(code: Code) -> str:
    """Python text equivalent to ``code`` (same evaluation: every sub-expression parenthesised)."""
    if code.expression is not None:
        return _expr(code.expression)
    return "\n".join(line for s in code.statements for line in _stmt(s, ""))
