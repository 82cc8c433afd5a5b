"""The C-translatable expression subset, checked with :mod:`ast` (chart conventions 3 and 4).

Guards are expressions, actions (``on entry``, ``on exit``, transition ``action``) are statements.
Allowed: int/float/bool literals; arithmetic ``+ - * / // %`` and unary ``- +``; comparisons (chains
allowed); ``and``/``or``/``not``; conditional expressions; in actions, (augmented) assignment to a
declared variable or an output, ``if``/``elif``/``else`` and ``pass``; calls of ``abs``/``min``/``max``,
``math.<fn>`` (:data:`MATH_FUNCTIONS`), navigation functions, and sismic's ``active('State')``,
``after(s)``/``idle(s)`` (guards) and ``send('event')`` (actions). Everything else is rejected:
comprehensions (their scope differs between Python 3.11 and 3.12 under sismic's ``eval``), lambdas,
imports, loops, subscripts, strings except the argument of ``active``/``send``, attribute access
other than ``math.<fn>``.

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
_ROLE_TEXT = {"guard": "guard", "action": "action", "entry": "on entry", "exit": "on exit"}
_STATEMENT_ROLES = ("action", "entry", "exit")


def _construct(node: ast.AST) -> str:
    return _CONSTRUCTS.get(type(node).__name__, type(node).__name__)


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
    uses_math: bool = False
    #: the typed tree of the code (:mod:`statecharts.code`); ``None`` when it is outside the subset.
    tree: nodes.Code | None = None
    #: trees of a whole chart by owner and role (:attr:`statecharts.model.ChartModel.code`).
    trees: dict[tuple[str, object, str], nodes.Code] = field(default_factory=dict)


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

    def __init__(self, *, role: str, element: str, file: str | None, line: int, scope: CodeScope) -> None:
        self.role, self.scope, self.file, self.line = role, scope, file, line
        self.element = f"{element} ({_ROLE_TEXT.get(role, 'contract ' + role)})"
        self.contract = role in CONTRACT_ROLES
        self.use = CodeUse()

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
        if isinstance(node, ast.Attribute) and self.contract:
            return self.old(node)
        self.forbid(node)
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
        plain = not (node.keywords or any(isinstance(a, ast.Starred) for a in node.args))
        if not plain:
            self.report(node, "subset", "calls take positional arguments only")

        def made(
            name: str, args: list[Typed], rtype: ValueType, pure: bool, text: str | None = None
        ) -> Typed:
            ok = plain and _built(*args)
            tree = (
                nodes.Call(name, tuple(a.node for a in args), rtype, text, pure, line=node.lineno)  # type: ignore[misc]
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
                f"call of {ast.unparse(func)} is outside the C-translatable subset "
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
            if name == "send" and not statement:
                self.report(node, "subset", "send() is a statement, its value (None) cannot be used")
                return Typed(None)
            rtype = None if name == "send" else "bool"
            return made(name, [], rtype, name == "active", text) if text is not None else Typed(rtype)
        if name in ("after", "idle"):
            if self.role not in ("guard", *CONTRACT_ROLES):
                self.report(node, "subset", f"{name}() is only available in guards")
            self.arity(node, name, 1)
            args = self.args(node)
            return made(name, args, "bool", all(a.pure for a in args))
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
                self.report(
                    node,
                    "event",
                    f"send({arg.value!r}): no transition of the chart handles event {arg.value!r}",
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
    code: str, *, role: Role, element: str, file: str | None, line: int, scope: CodeScope
) -> CodeUse:
    """Check one guard (``role="guard"``), action or contract condition (``before``/``after``/``always``)
    against the subset and the Moore rule.

    :param element: the state or transition, e.g. ``transition Drive -> Test for Hill``; findings name
        ``element (role)``.
    :param line: YAML line of the code's first line; findings point at the offending code line.
    :returns: the findings (empty when the code is fine) and the names it reads, assigns, calls, sends.
    """
    # leading blank lines would shift every finding's line
    line += len(code) - len(code.lstrip("\n")) if code.strip() else 0
    checker = _Checker(role=role, element=element, file=file, line=line, scope=scope)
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


def check_chart_code(model: ChartModel, *, navigation: Mapping[str, object]) -> tuple[list[Finding], CodeUse]:
    """Check every guard, action and contract condition of ``model``; returns all findings and the
    merged name use (contracts only read: they add nothing to it)."""
    scope = CodeScope(
        declarations=model.declarations,
        navigation=navigation,
        states=frozenset(model.states),
        # the events transitions handle (model.events also holds the sent ones, once loaded)
        events=frozenset(t.event for t in model.transitions if t.event),
    )
    total = CodeUse()
    for key, (element, role, code, line, file) in zip(model.code_keys(), model.iter_code(), strict=True):
        use = check_code(code, role=role, element=element, file=file, line=line, scope=scope)  # type: ignore[arg-type]
        if use.tree is not None:
            total.trees[key] = use.tree
        total.findings += use.findings
        total.read |= use.read
        total.assigned |= use.assigned
        total.called |= use.called
        total.sent |= use.sent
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
    return total.findings, total


def contract_findings(findings: list[Finding]) -> list[Finding]:
    """The findings of contract conditions among ``findings`` (their element ends in ``(contract …)``)."""
    return [f for f in findings if " (contract " in f.element]
