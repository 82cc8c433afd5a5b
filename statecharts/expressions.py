"""The C-translatable expression subset, checked with :mod:`ast` (chart conventions 3 and 4).

Guards are expressions, actions (``on entry``, ``on exit``, transition ``action``) are statements.
Allowed: int/float/bool literals; arithmetic ``+ - * / // %`` and unary ``- +``; comparisons (chains
allowed); ``and``/``or``/``not``; conditional expressions; in actions, (augmented) assignment to a
declared variable or an output, ``if``/``elif``/``else`` and ``pass``; calls of ``abs``/``min``/``max``,
``math.<fn>`` (:data:`MATH_FUNCTIONS`), navigation functions, and sismic's ``active('State')``,
``after(s)``/``idle(s)`` (guards) and ``send('event', name=value, ...)`` (actions); in the guard and
action of a transition with an event, ``event.<parameter>`` (the parameters of that event, typed by
inference: :func:`check_chart_code`). Everything else is rejected:
comprehensions (their scope differs between Python 3.11 and 3.12 under sismic's ``eval``), lambdas,
imports, loops, subscripts, strings except the argument of ``active``/``send``, attribute access
other than ``math.<fn>`` and ``event.<parameter>``.

**Event parameters** (issue 10 item 3). A sismic event carries any Python keyword parameters; a C event
carries a fixed, typed record. A chart does not declare the parameter types: they are inferred from
the chart's code, to a fixpoint:

1. ``send('E', p=value)`` anywhere in the chart gives ``E.p`` the type of ``value`` (any expression of
   the subset, another event's parameter included);
2. ``name = event.p`` (a plain assignment to a declared variable or output) in the action of a
   transition on ``E`` gives ``E.p`` the type of ``name`` (these come first).

Every ``event.p`` read must get a type this way, two rules giving different types are refused (a C
field has one type), and every ``send('E', ...)`` passes the same parameter names (else C would
deliver a zero where sismic raises ``AttributeError``): findings of kind ``c``, which ``check`` reports
and ``generate`` refuses. The result is :attr:`statecharts.model.ChartModel.event_parameters`.

The **Moore check** (thesis 3.1): outputs are assigned only in ``on entry``.

Contract conditions (``before``/``after``/``always``) are expressions of the same subset, plus
sismic's ``__old__.name`` (``after``/``always``) and ``sent('e')``/``received('e')``: sismic evaluates
them, so they pass the same check (issue 12 item 1). Also refused: integer literals outside 64 bits
and literal zero divisors (sismic raises, the C cannot have them). Findings of kind ``c`` are rules of
the C translation only (an assignment that would change a variable's type, ``math.hypot``, operands
the C evaluates twice with navigation side effects): sismic runs such code, ``generate`` and ``check``
refuse it (:mod:`statecharts.analysis.translatable`).

:func:`check_code` returns :class:`~statecharts.model.Finding` values (``hillclimb check`` lists them),
the names the code uses and its typed tree (:mod:`statecharts.code`, ``None`` when it is outside the
subset); the loader raises the first error as a :class:`ChartError` and keeps the trees on the model.
"""

from __future__ import annotations

import ast
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, cast

import statecharts.code as nodes
from statecharts.code import ValueType
from statecharts.interface import INPUTS, OUTPUTS
from statecharts.model import ChartModel, Declaration, Finding

Role = Literal["guard", "action", "entry", "exit", "before", "after", "always"]
#: ``math`` functions a chart may call, with their arity (convention 4; all exist in C99 <math.h>
#: except radians/degrees, which the generator writes out).
MATH_FUNCTIONS: Mapping[str, int] = {
    "sqrt": 1,
    "sin": 1,
    "cos": 1,
    "tan": 1,
    "atan2": 2,
    "fabs": 1,
    "floor": 1,
    "ceil": 1,
    "fmod": 2,
    "radians": 1,
    "degrees": 1,
    "hypot": 2,
}
_BIN_OPS = (ast.Add, ast.Sub, ast.Mult, ast.Div, ast.FloorDiv, ast.Mod)
_CMP_OPS = (ast.Eq, ast.NotEq, ast.Lt, ast.LtE, ast.Gt, ast.GtE)
_CONSTRUCTS = {
    "ListComp": "a list comprehension",
    "SetComp": "a set comprehension",
    "DictComp": "a dict comprehension",
    "GeneratorExp": "a generator expression",
    "Lambda": "a lambda",
    "Import": "an import",
    "ImportFrom": "an import",
    "For": "a for loop",
    "While": "a while loop",
    "Subscript": "a subscript",
    "Attribute": "attribute access",
    "FunctionDef": "a function definition",
    "ClassDef": "a class definition",
    "List": "a list",
    "Tuple": "a tuple",
    "Dict": "a dict",
    "Set": "a set",
    "JoinedStr": "an f-string",
    "NamedExpr": "an assignment expression (:=)",
    "Starred": "unpacking",
    "Pow": "the ** operator",
    "BitAnd": "the & operator",
    "BitOr": "the | operator",
    "BitXor": "the ^ operator",
    "LShift": "the << operator",
    "RShift": "the >> operator",
    "Invert": "the ~ operator",
    "MatMult": "the @ operator",
    "Is": "'is'",
    "IsNot": "'is not'",
    "In": "'in'",
    "NotIn": "'not in'",
    "Return": "return",
    "Delete": "del",
    "Global": "global",
    "Nonlocal": "nonlocal",
    "Try": "try",
    "With": "with",
    "Raise": "raise",
    "Assert": "assert",
    "AnnAssign": "an annotated assignment",
    "Await": "await",
    "Yield": "yield",
}
#: events sismic raises itself to property statecharts (sismic.model.MetaEvent names)
SISMIC_META_EVENTS = frozenset(
    {
        "step started",
        "step ended",
        "event consumed",
        "event sent",
        "state entered",
        "state exited",
        "delayed event sent",
        "transition processed",
        "execution started",
        "execution stopped",
    }
)
_ROLE_TEXT = {"guard": "guard", "action": "action", "entry": "on entry", "exit": "on exit"}
_STATEMENT_ROLES = ("action", "entry", "exit")


def _construct(node: ast.AST) -> str:
    return _CONSTRUCTS.get(type(node).__name__, type(node).__name__)


def _base_name(node: ast.Attribute) -> str | None:
    """``a`` of ``a.b.c``, when it is a name."""
    base: ast.expr = node
    while isinstance(base, ast.Attribute):
        base = base.value
    return base.id if isinstance(base, ast.Name) else None


def signature_arity(signature: object) -> int | None:
    """Number of arguments of a navigation function signature, if the signature says."""
    for attr in ("args", "arg_types", "argument_types", "params", "parameters"):
        value = getattr(signature, attr, None)
        if isinstance(value, (tuple, list, Mapping)):
            return len(value)
    return None


@dataclass(frozen=True)
class CodeScope:
    """What code may refer to: declarations, navigation functions, states and events of the chart."""

    declarations: Mapping[str, Declaration]
    navigation: Mapping[str, object]
    states: frozenset[str] = frozenset()
    events: frozenset[str] = frozenset()


@dataclass
class CodeUse:
    """Findings and names used by one piece of code."""

    findings: list[Finding] = field(default_factory=list)
    read: set[str] = field(default_factory=set)
    assigned: set[str] = field(default_factory=set)
    called: set[str] = field(default_factory=set)
    sent: set[str] = field(default_factory=set)
    #: ``(event, parameter)`` of every ``event.<parameter>`` read
    event_params: set[tuple[str, str]] = field(default_factory=set)
    #: what the event parameter inference learns from this code (:class:`_EventFact`)
    event_facts: list[_EventFact] = field(default_factory=list)
    #: the inferred type of each ``(event, parameter)`` and where it was inferred from (a whole chart)
    event_types: dict[tuple[str, str], ValueType] = field(default_factory=dict)
    event_origins: dict[tuple[str, str], tuple[str | None, int]] = field(default_factory=dict)
    uses_math: bool = False
    #: the typed tree of the code (:mod:`statecharts.code`); ``None`` when it is outside the subset.
    tree: nodes.Code | None = None
    #: trees of a whole chart by owner and role (:attr:`statecharts.model.ChartModel.code`).
    trees: dict[tuple[str, object, str], nodes.Code] = field(default_factory=dict)


@dataclass(frozen=True)
class _EventFact:
    """One piece of evidence about event parameters, in code order.

    ``rule`` is ``"assign"`` (``name = event.p``: ``type`` is the variable's), ``"send"``
    (``send('E', p=value)``: ``type`` is the value's, ``None`` while it reads a parameter of unknown
    type), ``"names"`` (the parameter names one ``send('E', ...)`` passes, in ``names``) or ``"read"``
    (an ``event.p`` read, which must end up typed)."""

    rule: str
    event: str
    name: str
    type: ValueType
    element: str
    file: str | None
    line: int
    names: frozenset[str] = frozenset()


_RANK = {"bool": 0, "int": 1, "float": 2}
#: C's int64_t, the widest integer the generated code has (every chart int is 64-bit there).
INT64_RANGE = (-(2**63), 2**63 - 1)
#: contract roles (sismic's ``before``/``after``/``always``); ``__old__`` exists in the last two.
CONTRACT_ROLES = ("before", "after", "always")


@dataclass(frozen=True)
class Typed:
    """What the checker knows of an expression: its chart type and whether evaluating it twice is the
    same as once (no navigation side effects; the C translator duplicates some operands)."""

    type: ValueType
    pure: bool = True
    #: the typed tree of the expression; ``None`` where it is outside the subset (nothing to build).
    node: nodes.Expr | None = None


_UNKNOWN = Typed("int")


def _built(*parts: Typed) -> bool:
    return all(p.node is not None for p in parts)


_OPS: Mapping[type, str] = {
    ast.Add: "+",
    ast.Sub: "-",
    ast.Mult: "*",
    ast.Div: "/",
    ast.FloorDiv: "//",
    ast.Mod: "%",
    ast.USub: "-",
    ast.UAdd: "+",
    ast.Not: "not",
    ast.And: "and",
    ast.Or: "or",
    ast.Eq: "==",
    ast.NotEq: "!=",
    ast.Lt: "<",
    ast.LtE: "<=",
    ast.Gt: ">",
    ast.GtE: ">=",
}


def _join(*types: ValueType) -> ValueType:
    """Python's numeric promotion (bool < int < float), as :func:`generator.c_expressions.join`."""
    best: ValueType = None
    for t in types:
        if t is not None and (best is None or _RANK[t] > _RANK[best]):
            best = t
    return best


def _arith(*types: ValueType) -> ValueType:
    return "float" if "float" in types else "int"


def _is_zero(node: ast.expr) -> bool:
    """``node`` is a literal zero (``0``, ``0.0``, ``-0``, ``False``)."""
    while isinstance(node, ast.UnaryOp) and isinstance(node.op, (ast.USub, ast.UAdd)):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) and node.value == 0


class _Checker:
    """One walk over one piece of code: subset, Moore rule, names, and the rules of the C translation
    (findings of kind ``c``: what ``generate`` refuses although sismic would run it)."""

    def __init__(
        self,
        *,
        role: str,
        element: str,
        file: str | None,
        line: int,
        scope: CodeScope,
        trigger: str | None = None,
        event_types: Mapping[tuple[str, str], ValueType] | None = None,
    ) -> None:
        self.role, self.scope, self.file, self.line = role, scope, file, line
        self.bare = element
        self.element = f"{element} ({_ROLE_TEXT.get(role, 'contract ' + role)})"
        self.contract = role in CONTRACT_ROLES
        self.trigger = trigger
        self.event_types = event_types or {}
        #: an event parameter of still unknown type was read (inference: the value is not typed yet)
        self.pending = False
        self.use = CodeUse()

    def fact(self, node: ast.AST, rule: str, event: str, name: str, ctype: ValueType, **kw: object) -> None:
        line = self.line + getattr(node, "lineno", 1) - 1
        self.use.event_facts.append(_EventFact(rule, event, name, ctype, self.bare, self.file, line, **kw))  # type: ignore[arg-type]

    def report(self, node: ast.AST | None, kind: str, message: str, severity: str = "error") -> None:
        line = self.line + getattr(node, "lineno", 1) - 1
        self.use.findings.append(Finding(kind, severity, self.element, self.file, line, message))  # type: ignore[arg-type]

    def forbid(self, node: ast.AST) -> None:
        self.report(node, "subset", f"{_construct(node)} is outside the C-translatable subset")

    # -- statements ----------------------------------------------------------------------------
    def statement(self, node: ast.stmt) -> nodes.Stmt | None:  # noqa: C901 - one case per construct
        """Check one statement; returns its tree (``None`` when it is outside the subset)."""
        line = node.lineno
        if isinstance(node, ast.Assign):
            if len(node.targets) != 1 or not isinstance(node.targets[0], ast.Name):
                target = node.targets[0] if len(node.targets) == 1 else node
                self.report(
                    target,
                    "subset",
                    "only single assignments 'name = expression' are allowed"
                    if len(node.targets) != 1
                    else f"assignment to {_construct(target)} is outside the C-translatable subset",
                )
                self.expr(node.value)
                return None
            declared = self.target(node.targets[0])
            value = self.expr(node.value)
            if isinstance(value.node, nodes.EventParam) and declared is not None:
                self.fact(node, "assign", value.node.event, value.node.name, declared)
            self.narrowing(node, node.targets[0].id, value.type, declared)
            if declared is None or value.node is None:
                return None
            return nodes.Assign(node.targets[0].id, value.node, line=line)
        if isinstance(node, ast.AugAssign):
            if not isinstance(node.op, _BIN_OPS):
                self.forbid(node.op)
            if isinstance(node.target, ast.Name):
                declared = self.target(node.target)
                current = self.name(node.target)
                value = self.expr(node.value)
                self.division(node.op, node.value, node)
                result = "float" if isinstance(node.op, ast.Div) else _arith(current.type, value.type)
                self.narrowing(node, node.target.id, result, declared)
                op = _OPS.get(type(node.op))
                if declared is None or value.node is None or op is None:
                    return None
                return nodes.Assign(node.target.id, value.node, op=op, line=line)
            self.forbid(node.target)
            self.expr(node.value)
            return None
        if isinstance(node, ast.If):
            test = self.truth(node.test)
            body = [self.statement(stmt) for stmt in node.body]
            orelse = [self.statement(stmt) for stmt in node.orelse]
            if test.node is None or None in body or None in orelse:
                return None
            return nodes.If(test.node, tuple(body), tuple(orelse), line=line)  # type: ignore[arg-type]
        if isinstance(node, ast.Expr):
            if isinstance(node.value, ast.Call):
                call = self.call(node.value, statement=True)
                return nodes.Do(call.node, line=line) if isinstance(call.node, nodes.Call) else None
            self.report(node, "subset", "an expression statement other than a call has no effect")
            return None
        if isinstance(node, ast.Pass):
            return nodes.Pass(line=line)
        self.forbid(node)
        return None

    def narrowing(self, node: ast.AST, name: str, value: ValueType, declared: ValueType) -> None:
        """C variables keep their type; in Python an assignment can change it (generator rule)."""
        if value is None or declared is None or _RANK[value] <= _RANK[declared]:
            return
        self.report(
            node,
            "c",
            f"assigns a {value} expression to {declared} {name}: in Python the variable would become "
            f"a {value}, a typed C variable cannot (declare it {value}, or convert with "
            "math.floor/math.ceil)",
        )

    def target(self, node: ast.Name) -> ValueType:
        """Check an assignment target; returns its declared type (``None`` if it has none)."""
        name = node.id
        decl = self.scope.declarations.get(name)
        if name in OUTPUTS:
            self.use.assigned.add(name)
            if self.role != "entry":
                self.report(
                    node,
                    "moore",
                    f"assigns output {name} outside 'on entry' (outputs depend only on "
                    "the active state: Moore machine, thesis 3.1)",
                )
            return OUTPUTS[name].type
        if decl is not None:
            self.use.assigned.add(name)
            if decl.kind == "parameter":
                self.report(
                    node,
                    "assign",
                    f"assigns parameter {name}, which is read-only (a lower_case name declares a variable)",
                )
            return decl.type
        if name in INPUTS:
            self.report(node, "assign", f"assigns interface input {name}, which is read-only")
        else:
            self.report(
                node,
                "undeclared",
                f"assigns undeclared variable {name!r} (declare it in the "
                "preamble as 'name: int|float|bool = literal')",
            )
        return None

    # -- expressions ---------------------------------------------------------------------------
    def name(self, node: ast.Name) -> Typed:
        name = node.id
        decl = self.scope.declarations.get(name)
        if decl is not None or name in INPUTS or name in OUTPUTS:
            self.use.read.add(name)
            if decl is not None:
                origin: nodes.Origin = "declaration"
                ctype: ValueType = decl.type
            else:
                origin = "input" if name in INPUTS else "output"
                ctype = (INPUTS.get(name) or OUTPUTS[name]).type
            return Typed(ctype, node=nodes.Name(name, ctype, origin, line=getattr(node, "lineno", 1)))
        if name in self.scope.navigation or name in (
            "abs",
            "min",
            "max",
            "math",
            "active",
            "after",
            "idle",
            "send",
            "sent",
            "received",
        ):
            self.report(node, "subset", f"{name} can only be called, not used as a value")
        elif name == "__old__":
            self.report(node, "subset", "__old__ is only read as __old__.<name>")
        else:
            self.report(
                node,
                "undeclared",
                f"name {name!r} is not declared (preamble declarations, "
                "interface inputs/outputs and navigation functions are)",
            )
        return _UNKNOWN

    def truth(self, node: ast.expr) -> Typed:
        """``node`` where only its truth value matters (``and``/``or`` become C's ``&&``/``||``)."""
        if isinstance(node, ast.BoolOp):
            parts = [self.truth(v) for v in node.values]
            tree = (
                nodes.BoolOp(_OPS[type(node.op)], tuple(p.node for p in parts), "bool", line=node.lineno)  # type: ignore[arg-type, misc]
                if _built(*parts)
                else None
            )
            return Typed("bool", all(p.pure for p in parts), tree)
        return self.expr(node)

    def expr(self, node: ast.expr) -> Typed:  # noqa: C901 - one case per construct
        tree: nodes.Expr | None
        if isinstance(node, ast.Constant):
            return self.constant(node)
        if isinstance(node, ast.Name):
            return self.name(node)
        if isinstance(node, ast.BinOp):
            if not isinstance(node.op, _BIN_OPS):
                self.report(node, "subset", f"{_construct(node.op)} is outside the C-translatable subset")
            left, right = self.expr(node.left), self.expr(node.right)
            self.division(node.op, node.right, node)
            rtype = "float" if isinstance(node.op, ast.Div) else _arith(left.type, right.type)
            op = _OPS.get(type(node.op))
            tree = (
                nodes.Binary(op, left.node, right.node, rtype, line=node.lineno)  # type: ignore[arg-type]
                if op is not None and _built(left, right)
                else None
            )
            return Typed(rtype, left.pure and right.pure, tree)
        if isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.Invert):
                self.report(node, "subset", "the ~ operator is outside the C-translatable subset")
            if isinstance(node.op, ast.Not):
                inner = self.truth(node.operand)
                tree = nodes.Unary("not", inner.node, "bool", line=node.lineno) if _built(inner) else None  # type: ignore[arg-type]
                return Typed("bool", inner.pure, tree)
            inner = self.expr(node.operand)
            rtype = "float" if inner.type == "float" else "int"
            op = _OPS.get(type(node.op))
            tree = nodes.Unary(op, inner.node, rtype, line=node.lineno) if op and _built(inner) else None  # type: ignore[arg-type]
            return Typed(rtype, inner.pure, tree)
        if isinstance(node, ast.BoolOp):
            parts = [self.expr(v) for v in node.values]
            rtype = "bool" if all(p.type == "bool" for p in parts) else _join(*(p.type for p in parts))
            tree = (
                nodes.BoolOp(_OPS[type(node.op)], tuple(p.node for p in parts), rtype, line=node.lineno)  # type: ignore[arg-type, misc]
                if _built(*parts)
                else None
            )
            if rtype == "bool":
                return Typed("bool", all(p.pure for p in parts), tree)
            if not all(p.pure for p in parts[:-1]):
                self.report(
                    node,
                    "c",
                    "and/or used as a value evaluates its operands twice in C; "
                    "operands with navigation side effects are not allowed there",
                )
            return Typed(rtype, all(p.pure for p in parts), tree)
        if isinstance(node, ast.Compare):
            for cmp in node.ops:
                if not isinstance(cmp, _CMP_OPS):
                    self.report(
                        node,
                        "subset",
                        f"comparison with {_construct(cmp)} is outside the C-translatable subset",
                    )
            operands = [self.expr(node.left), *(self.expr(c) for c in node.comparators)]
            ops = [_OPS.get(type(cmp)) for cmp in node.ops]
            if len(operands) > 2 and not all(o.pure for o in operands[1:-1]):
                self.report(
                    node,
                    "c",
                    "a chained comparison evaluates its middle operands twice in C; "
                    "they must not call navigation functions with side effects",
                )
            tree = (
                nodes.Compare(tuple(ops), tuple(o.node for o in operands), line=node.lineno)  # type: ignore[arg-type, misc]
                if None not in ops and _built(*operands)
                else None
            )
            return Typed("bool", all(o.pure for o in operands), tree)
        if isinstance(node, ast.IfExp):
            test, body, orelse = self.truth(node.test), self.expr(node.body), self.expr(node.orelse)
            rtype = _join(body.type, orelse.type)
            tree = (
                nodes.IfExp(test.node, body.node, orelse.node, rtype, line=node.lineno)  # type: ignore[arg-type]
                if _built(test, body, orelse)
                else None
            )
            return Typed(rtype, test.pure and body.pure and orelse.pure, tree)
        if isinstance(node, ast.Call):
            return self.call(node)
        if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "event":
            return self.event_parameter(node)
        if isinstance(node, ast.Attribute) and _base_name(node) == "event":
            self.report(
                node,
                "subset",
                f"reads {ast.unparse(node)}: the meta-events a sismic property statechart receives "
                "(event.event, event.state) are Python objects of another interpreter; C events carry "
                "int, float or bool parameters only",
            )
            return _UNKNOWN
        if isinstance(node, ast.Attribute) and self.contract:
            return self.old(node)
        self.forbid(node)
        return _UNKNOWN

    def event_parameter(self, node: ast.Attribute) -> Typed:
        """``event.<parameter>``: sismic's current event, defined in a transition triggered by one."""
        if self.role not in ("guard", "action") or self.trigger is None:
            self.report(
                node,
                "subset",
                f"event.{node.attr} is only defined in the guard or action of a transition with an "
                "event (sismic's 'event' is None elsewhere)",
            )
        elif self.trigger in SISMIC_META_EVENTS:
            self.report(
                node,
                "subset",
                f"event.{node.attr} of sismic's meta-event {self.trigger!r} (a property statechart "
                "watching another interpreter) is a Python object; C events carry int, float or bool "
                "parameters only",
            )
        elif node.attr == "name" or node.attr.startswith("_"):
            self.report(
                node,
                "subset",
                f"event.{node.attr} is not a parameter: C events are enum values, their name is not data",
            )
        else:
            self.use.event_params.add((self.trigger, node.attr))
            ctype = self.event_types.get((self.trigger, node.attr))
            self.pending |= ctype is None
            self.fact(node, "read", self.trigger, node.attr, ctype)
            tree = nodes.EventParam(self.trigger, node.attr, ctype, line=node.lineno)
            return Typed(ctype, node=tree)
        return _UNKNOWN

    def constant(self, node: ast.Constant) -> Typed:
        value = node.value
        if isinstance(value, bool):
            return Typed("bool", node=nodes.Const(value, "bool", line=node.lineno))
        if isinstance(value, int):
            if not INT64_RANGE[0] <= value <= INT64_RANGE[1]:
                self.report(
                    node,
                    "range",
                    f"integer literal {value} does not fit in 64 bits (C int64_t: "
                    f"{INT64_RANGE[0]}..{INT64_RANGE[1]})",
                )
            return Typed("int", node=nodes.Const(value, "int", line=node.lineno))
        if isinstance(value, float):
            return Typed("float", node=nodes.Const(value, "float", line=node.lineno))
        if isinstance(value, str):
            self.report(
                node,
                "subset",
                f"string {value!r} outside active()/send() is outside the C-translatable subset",
            )
        else:
            self.report(node, "subset", f"constant {value!r} is outside the C-translatable subset")
        return _UNKNOWN

    def division(self, op: ast.operator, divisor: ast.expr, node: ast.AST) -> None:
        """A literal zero divisor: sismic raises ZeroDivisionError, the C would divide by zero."""
        if isinstance(op, (ast.Div, ast.FloorDiv, ast.Mod)) and _is_zero(divisor):
            self.report(node, "zero", "divides by a literal zero (sismic raises ZeroDivisionError)")

    def old(self, node: ast.Attribute) -> Typed:
        """``__old__.name`` in a postcondition or invariant: the value when the state was entered or the
        transition started (sismic's contract context)."""
        if not (isinstance(node.value, ast.Name) and node.value.id == "__old__"):
            self.forbid(node)
            return _UNKNOWN
        if self.role == "before":
            self.report(node, "subset", "__old__ exists only in 'after' and 'always' contracts")
            return _UNKNOWN
        inner = self.name(ast.Name(id=node.attr, ctx=ast.Load(), lineno=node.lineno))
        tree = nodes.Old(node.attr, inner.type, line=node.lineno) if _built(inner) else None
        return Typed(inner.type, node=tree)

    def call(self, node: ast.Call, *, statement: bool = False) -> Typed:  # noqa: C901
        func = node.func
        is_send = isinstance(func, ast.Name) and func.id == "send"
        plain = not ((node.keywords and not is_send) or any(isinstance(a, ast.Starred) for a in node.args))
        if not plain:
            self.report(node, "subset", "calls take positional arguments only (send() also event parameters)")

        def made(
            name: str,
            args: list[Typed],
            rtype: ValueType,
            pure: bool,
            text: str | None = None,
            keywords: tuple[tuple[str, Typed], ...] = (),
        ) -> Typed:
            ok = plain and _built(*args, *(k for _n, k in keywords))
            tree = (
                nodes.Call(
                    name,
                    tuple(a.node for a in args),  # type: ignore[misc]
                    rtype,
                    text,
                    pure,
                    line=node.lineno,
                    keywords=tuple((n, k.node) for n, k in keywords),  # type: ignore[misc]
                )
                if ok
                else None
            )
            return Typed(rtype, pure, tree)

        if isinstance(func, ast.Attribute):
            if isinstance(func.value, ast.Name) and func.value.id == "math" and func.attr in MATH_FUNCTIONS:
                self.use.uses_math = True
                self.arity(node, f"math.{func.attr}", MATH_FUNCTIONS[func.attr])
                if func.attr == "hypot":
                    self.report(
                        node,
                        "c",
                        "math.hypot is computed by CPython's own algorithm, which differs from "
                        "libm's hypot in the last bit; write math.sqrt(x * x + y * y)",
                    )
                args = self.args(node)
                rtype: ValueType = "int" if func.attr in ("floor", "ceil") else "float"
                return made(f"math.{func.attr}", args, rtype, all(a.pure for a in args))
            self.report(
                node,
                "subset",
                f"call of {ast.unparse(func)} is outside the C-translatable subset: a method of a "
                "Python object in sismic's context, which a C controller does not have "
                f"(math functions: {', '.join(MATH_FUNCTIONS)})",
            )
            self.args(node)
            return _UNKNOWN
        if not isinstance(func, ast.Name):
            self.report(node, "subset", f"call of {_construct(func)} is outside the C-translatable subset")
            self.args(node)
            return _UNKNOWN
        name = func.id
        if name in ("sent", "received") and self.contract:
            text = self.event_name(node, name)
            return made(name, [], "bool", True, text) if text is not None else Typed("bool")
        if name in ("active", "send"):
            text = self.sismic_call(node, name)
            keywords = self.send_parameters(node, text) if name == "send" else ()
            if name == "send" and not statement:
                self.report(node, "subset", "send() is a statement, its value (None) cannot be used")
                return Typed(None)
            rtype = None if name == "send" else "bool"
            if text is None:
                return Typed(rtype)
            return made(name, [], rtype, name == "active", text, keywords)
        if name in ("after", "idle"):
            if self.role not in ("guard", *CONTRACT_ROLES):
                self.report(node, "subset", f"{name}() is only available in guards")
            self.arity(node, name, 1)
            args = self.args(node)
            return made(name, args, "bool", all(a.pure for a in args))
        if name == "print":
            self.report(
                node,
                "subset",
                "print() writes to Python's console, which a C controller does not have "
                "(send() an event for the host instead)",
            )
            return _UNKNOWN
        args = self.args(node)
        pure = all(a.pure for a in args)
        if name == "abs":
            self.arity(node, name, 1)
            return made(name, args, "float" if args and args[0].type == "float" else "int", pure)
        if name in ("min", "max"):
            if len(node.args) < 2:
                self.report(node, "subset", f"{name}() needs at least 2 arguments")
            return made(name, args, _arith(*(a.type for a in args)), pure)
        if name in self.scope.navigation:
            self.use.called.add(name)
            signature = self.scope.navigation[name]
            arity = signature_arity(signature)
            if arity is not None:
                self.arity(node, name, arity)
            returns = str(getattr(signature, "returns", "float"))
            rtype = returns if returns in _RANK else "float"  # type: ignore[assignment]
            return made(name, args, rtype, pure and bool(getattr(signature, "pure", True)))
        known = ", ".join(sorted(self.scope.navigation)) or "(none registered)"
        self.report(
            node,
            "undeclared",
            f"call of unknown function {name!r} (allowed: abs, min, max, "
            f"math.<fn>, active, after, idle, send, navigation functions: {known})",
        )
        return _UNKNOWN

    def send_parameters(self, node: ast.Call, event: str | None) -> tuple[tuple[str, Typed], ...]:
        """The ``name=value`` event parameters of ``send(event, ...)``, typed; records what they
        teach the inference (rule 1)."""
        out: list[tuple[str, Typed]] = []
        for keyword in node.keywords:
            if keyword.arg is None or keyword.arg in ("delay", "name") or keyword.arg.startswith("_"):
                self.report(node, "subset", "send() parameters are 'name=value' (not **, delay= or name=)")
                continue
            pending, self.pending = self.pending, False
            value = self.expr(keyword.value)
            if event is not None:
                known = None if self.pending or value.node is None else value.type
                self.fact(node, "send", event, keyword.arg, known)
            self.pending |= pending
            out.append((keyword.arg, value))
        if event is not None:
            self.fact(node, "names", event, "", None, names=frozenset(k.arg for k in node.keywords if k.arg))
        return tuple(out)

    def event_name(self, node: ast.Call, name: str) -> str | None:
        arg = node.args[0] if len(node.args) == 1 else None
        if not (isinstance(arg, ast.Constant) and isinstance(arg.value, str)) or node.keywords:
            self.report(node, "subset", f"{name}() takes exactly one string literal")
            return None
        return arg.value

    def sismic_call(self, node: ast.Call, name: str) -> str | None:
        """Check ``active('S')``/``send('e')``; returns the string argument (``None`` if malformed)."""
        if name == "send" and self.role not in ("action", "entry", "exit"):
            self.report(node, "subset", "send() is only available in actions")
        arg = node.args[0] if len(node.args) == 1 else None
        if not (isinstance(arg, ast.Constant) and isinstance(arg.value, str)):
            self.report(node, "subset", f"{name}() takes exactly one string literal")
            return None
        if name == "active":
            if self.scope.states and arg.value not in self.scope.states:
                self.report(node, "state", f"active({arg.value!r}) names no state of the chart")
        else:
            self.use.sent.add(arg.value)
            if arg.value not in self.scope.events:
                # legal: it goes to the bound interpreters (sismic's bind(); the C outbox) and is consumed
                self.report(
                    node,
                    "event",
                    f"send({arg.value!r}): no transition of the chart handles event {arg.value!r}; it only "
                    "reaches bound listeners (sismic bind(), the C outbox)",
                    severity="warning",
                )
        return arg.value

    def arity(self, node: ast.Call, name: str, n: int) -> None:
        if len(node.args) != n:
            self.report(
                node, "call", f"{name}() takes {n} argument{'s' if n != 1 else ''}, got {len(node.args)}"
            )

    def args(self, node: ast.Call) -> list[Typed]:
        return [self.expr(arg.value if isinstance(arg, ast.Starred) else arg) for arg in node.args]


def check_code(
    code: str,
    *,
    role: Role,
    element: str,
    file: str | None,
    line: int,
    scope: CodeScope,
    trigger: str | None = None,
    event_types: Mapping[tuple[str, str], ValueType] | None = None,
) -> CodeUse:
    """Check one guard (``role="guard"``), action or contract condition (``before``/``after``/``always``)
    against the subset and the Moore rule.

    :param element: the state or transition, e.g. ``transition Drive -> Test for Hill``; findings name
        ``element (role)``.
    :param line: YAML line of the code's first line; findings point at the offending code line.
    :param trigger: the event of the transition the code belongs to (``event.<parameter>`` needs one).
    :param event_types: the event parameter types known so far (:func:`check_chart_code` infers them).
    :returns: the findings (empty when the code is fine) and the names it reads, assigns, calls, sends.
    """
    # leading blank lines would shift every finding's line
    line += len(code) - len(code.lstrip("\n")) if code.strip() else 0
    checker = _Checker(
        role=role, element=element, file=file, line=line, scope=scope, trigger=trigger,
        event_types=event_types,
    )
    try:
        tree = ast.parse(code.strip(), mode="exec" if role in _STATEMENT_ROLES else "eval")
    except SyntaxError as exc:
        what = "statements" if role in _STATEMENT_ROLES else "an expression"
        checker.report(None, "syntax", f"invalid Python ({exc.msg}); expected {what}")
        checker.use.findings[-1] = Finding(
            "syntax",
            "error",
            checker.element,
            file,
            line + (exc.lineno or 1) - 1,
            checker.use.findings[-1].message,
        )
        return checker.use
    if isinstance(tree, ast.Expression):
        body = checker.truth(tree.body).node
        checker.use.tree = None if body is None else nodes.Code(role, expression=body)
    else:
        statements = [checker.statement(stmt) for stmt in cast(ast.Module, tree).body]
        if None not in statements:
            checker.use.tree = nodes.Code(role, statements=tuple(statements))  # type: ignore[arg-type]
    return checker.use


def _triggers(model: ChartModel) -> dict[object, str | None]:
    return {t.index: t.event for t in model.transitions}


def _check_pieces(
    model: ChartModel, scope: CodeScope, event_types: Mapping[tuple[str, str], ValueType]
) -> CodeUse:
    """One pass of the code checks over every piece of code, with the event parameter types known."""
    triggers = _triggers(model)
    total = CodeUse()
    for key, (element, role, code, line, file) in zip(model.code_keys(), model.iter_code(), strict=True):
        trigger = triggers.get(key[1]) if key[0] == "transition" else None
        use = check_code(
            code,
            role=role,  # type: ignore[arg-type]
            element=element,
            file=file,
            line=line,
            scope=scope,
            trigger=trigger,
            event_types=event_types,
        )
        if use.tree is not None:
            total.trees[key] = use.tree
        total.findings += use.findings
        total.read |= use.read
        total.assigned |= use.assigned
        total.called |= use.called
        total.sent |= use.sent
        total.event_params |= use.event_params
        total.event_facts += use.event_facts
        total.uses_math |= use.uses_math
    for key, (element, role, code, line, file) in zip(
        model.contract_keys(), model.iter_contracts(), strict=True
    ):
        use = check_code(code, role=role, element=element, file=file, line=line, scope=scope)  # type: ignore[arg-type]
        if use.tree is not None:
            total.trees[key] = use.tree
        # a contract is never translated to C: only the subset and names matter (issue 12 item 1)
        total.findings += [f for f in use.findings if f.kind != "c"]
        total.uses_math |= use.uses_math
    return total


def _infer(
    facts: list[_EventFact],
) -> tuple[dict[tuple[str, str], tuple[ValueType, _EventFact]], list[Finding]]:
    """Fold the facts of one pass (rule 2 first, then rule 1, first one wins) into parameter types,
    with a finding for every conflict and every send of an event with other parameter names."""
    known: dict[tuple[str, str], tuple[ValueType, _EventFact]] = {}
    findings: list[Finding] = []

    def refuse(f: _EventFact, message: str) -> None:
        findings.append(Finding("c", "error", f.element, f.file, f.line, message))

    for f in [f for f in facts if f.rule == "assign"] + [f for f in facts if f.rule == "send"]:
        if f.type is None:
            continue
        have = known.setdefault((f.event, f.name), (f.type, f))
        if have[0] != f.type:
            refuse(
                f,
                f"event parameter {f.event}.{f.name} is a {f.type} here but a {have[0]} at "
                f"{have[1].file}:{have[1].line}; a C event field has one type",
            )
    first_names: dict[str, _EventFact] = {}
    for f in facts:
        if f.rule == "names":
            first = first_names.setdefault(f.event, f)
            if first.names != f.names:
                refuse(
                    f,
                    f"send({f.event!r}) passes {sorted(f.names) or 'no parameters'} but "
                    f"{first.file}:{first.line} passes {sorted(first.names) or 'none'}; C events of one "
                    "name have one record",
                )
    return known, findings


def check_chart_code(model: ChartModel, *, navigation: Mapping[str, object]) -> tuple[list[Finding], CodeUse]:
    """Check every guard, action and contract condition of ``model``; returns all findings and the
    merged name use (contracts only read: they add nothing to it).

    The event parameter types (module docstring) are inferred by re-checking to a fixpoint: each pass
    types the sent values with the parameter types the previous pass learnt (a sent value may be
    another event's parameter); :attr:`CodeUse.event_types` holds the result.
    """
    scope = CodeScope(
        declarations=model.declarations,
        navigation=navigation,
        states=frozenset(model.states),
        # the events transitions handle (model.events also holds the sent ones, once loaded)
        events=frozenset(t.event for t in model.transitions if t.event),
    )
    types: dict[tuple[str, str], ValueType] = {}
    while True:  # each pass types at least one more parameter, or stops
        total = _check_pieces(model, scope, types)
        known, inference = _infer(total.event_facts)
        learnt = {k: t for k, (t, _f) in known.items()}
        if learnt == types or len(learnt) <= len(types):
            break
        types = learnt
    reported: set[tuple[str, str]] = set()
    for f in total.event_facts:
        key = (f.event, f.name)
        if f.rule in ("send", "read") and key not in known and key not in reported:
            reported.add(key)
            message = (
                f"the type of parameter {f.name} of send({f.event!r}) cannot be inferred (it must be an "
                "int, float or bool expression of the chart)"
                if f.rule == "send"
                else f"reads event.{f.name}, whose C type cannot be inferred: assign it to a declared "
                f"variable ('name = event.{f.name}') or send {f.event!r} with {f.name}=<int|float|bool "
                "value> somewhere in the chart"
            )
            inference.append(Finding("c", "error", f.element, f.file, f.line, message))
    total.findings += inference
    total.event_types = {k: t for k, (t, _f) in known.items()}
    total.event_origins = {k: (f.file, f.line) for k, (_t, f) in known.items()}
    return total.findings, total


def contract_findings(findings: list[Finding]) -> list[Finding]:
    """The findings of contract conditions among ``findings`` (their element ends in ``(contract …)``)."""
    return [f for f in findings if " (contract " in f.element]
