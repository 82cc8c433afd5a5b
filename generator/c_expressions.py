"""Translate chart code (the Python subset of :mod:`statecharts.expressions`) into exact C99.

Exact means: for every input the C value equals the value sismic computes by ``eval``/``exec`` (within
the documented limits: Python ints are unbounded, C ints are ``int64_t``; where Python raises, C
continues with a defined value, see ``docs``/module notes below). The rules:

- types are inferred statically: ``bool`` (C ``int`` 0/1), ``int`` (``int64_t``), ``float`` (``double``);
  ``bool`` in arithmetic is ``int``, like Python; mixed ``int``/``float`` is ``float`` (Python converts
  the int, exactly for ``|i| < 2**53``);
- ``/`` is true division on doubles; ``//`` and ``%`` call helpers with Python's floor semantics
  (``hc_floordiv_i``/``hc_mod_i`` for ints, ``hc_floordiv_d``/``hc_mod_d`` port CPython's
  ``float_floor_div``/``float_rem``); integer division by zero gives 0 (sismic raises);
- ``and``/``or`` are C's ``&&``/``||`` where only the truth value matters or every operand is ``bool``;
  elsewhere they keep Python's value semantics (``a or b`` → ``a ? a : b``), which needs pure operands;
- chained comparisons evaluate the middle operand twice in C, so it must be pure;
- ``min``/``max`` keep Python's first-wins rule (also for NaN), ``abs`` of an int stays an int,
  ``math.floor``/``math.ceil`` return ints (Python 3), ``math.radians``/``degrees`` multiply by the same
  folded constant as CPython; ``math.hypot`` is rejected (CPython's own algorithm differs from libm's);
- an assignment may widen (``bool`` → ``int`` → ``float``) but never narrow: a ``float`` expression
  assigned to an ``int`` variable or output would change the variable's Python type, which C cannot do.

Anything else is a :class:`~hillclimb.errors.GenerationError` naming the element, the role and the
construct, with the YAML file and line.
"""

from __future__ import annotations

import ast
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Literal

from hillclimb.errors import GenerationError

CType = Literal["bool", "int", "float"]
_RANK = {"bool": 0, "int": 1, "float": 2}
#: C spelling of each chart type.
C_TYPES: Mapping[str, str] = {"bool": "int", "int": "int64_t", "float": "double"}
_ARITH = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*"}
_CMP = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">", ast.GtE: ">="}
#: libm functions with the same name, arity and double result in Python and C.
_LIBM = {"sqrt": 1, "sin": 1, "cos": 1, "tan": 1, "atan2": 2, "fabs": 1, "fmod": 2}
_INT64 = (-(2**63), 2**63 - 1)


def join(*types: CType) -> CType:
    """The type a value of any of ``types`` has after Python's numeric promotion (bool < int < float)."""
    return max(types, key=_RANK.__getitem__)


def arith(*types: CType) -> CType:
    """Result type of ``+ - * // %`` on ``types`` (bool arithmetic is int arithmetic)."""
    return "float" if "float" in types else "int"


@dataclass(frozen=True)
class CExpr:
    """A translated expression.

    :ivar code: C text, fully parenthesised where it matters.
    :ivar type: chart type of the value.
    :ivar wide: the C type is already ``int64_t``/``double`` (int literals and navigation results are not).
    :ivar pure: evaluating it twice is the same as once (no navigation side effects).
    """

    code: str
    type: CType
    wide: bool = True
    pure: bool = True


@dataclass(frozen=True)
class NameScope:
    """How names of the chart map to C (filled in by :mod:`generator.codegen`).

    :ivar names: chart name → (C lvalue or rvalue, type, assignable).
    :ivar states: state name → C state id.
    :ivar events: event name → C event id.
    :ivar navigation: navigation function → (C call prefix taking the arguments, result type, pure).
    :ivar event_params: ``(event, parameter)`` → (C member of an event record's ``args``, type)
        (:attr:`statecharts.model.ChartModel.event_parameters`).
    """

    names: Mapping[str, tuple[str, CType, bool]]
    states: Mapping[str, str]
    events: Mapping[str, str]
    navigation: Mapping[str, tuple[str, CType, bool]] = field(default_factory=dict)
    event_params: Mapping[tuple[str, str], tuple[str, CType]] = field(default_factory=dict)


def float_literal(value: float) -> str:
    """A C double literal that reads back as exactly ``value`` (Python's repr is shortest round-trip)."""
    if math.isinf(value):
        return "HUGE_VAL" if value > 0 else "(-HUGE_VAL)"
    if math.isnan(value):
        raise ValueError("NaN has no C literal")
    text = repr(float(value))
    return text if any(ch in text for ch in ".eE") else text + ".0"


def int_literal(value: int) -> CExpr:
    """An int literal; outside the ``int`` range of every target it is written ``INT64_C(n)``."""
    if not _INT64[0] <= value <= _INT64[1]:
        raise ValueError(f"integer {value} does not fit in int64_t")
    if -32767 <= value <= 32767:
        return CExpr(str(value), "int", wide=False)
    return CExpr(f"INT64_C({value})" if value >= 0 else f"(-INT64_C({-value}))", "int")


class Translator:
    """Translate one piece of code of one element.

    :param scope: the chart's names.
    :param element: e.g. ``transition Drive -> Turn``, for messages.
    :param role: ``guard``, ``action``, ``entry`` or ``exit``.
    :param source_state: C id of the transition's source state (``after``/``idle`` need it).
    :param trigger: the transition's event (``event.<parameter>`` reads its record).
    :param file: YAML file; :param line: YAML line of the code's first line.
    """

    def __init__(
        self,
        scope: NameScope,
        *,
        element: str,
        role: str,
        file: str,
        line: int,
        source_state: str | None = None,
        trigger: str | None = None,
    ) -> None:
        self.scope, self.element, self.role = scope, element, role
        self.file, self.line, self.source_state = file, line, source_state
        self.trigger = trigger

    def fail(self, node: ast.AST | None, message: str) -> GenerationError:
        line = self.line + (getattr(node, "lineno", 1) - 1 if node is not None else 0)
        return GenerationError(f"{self.element} ({self.role}): {message}", file=self.file, line=line)

    # -- entry points ------------------------------------------------------------------------------
    def guard(self, code: str) -> str:
        """C condition of a guard expression."""
        tree = self._parse(code, "eval")
        assert isinstance(tree, ast.Expression)
        return self.truth(tree.body).code

    def statements(self, code: str, *, indent: str = "    ") -> list[str]:
        """C statement lines of an action."""
        tree = self._parse(code, "exec")
        assert isinstance(tree, ast.Module)
        out: list[str] = []
        for stmt in tree.body:
            out += self.statement(stmt, indent)
        return out

    def _parse(self, code: str, mode: str) -> ast.mod:
        try:
            return ast.parse(code.strip(), mode=mode)
        except SyntaxError as exc:
            raise self.fail(None, f"invalid Python ({exc.msg})") from None

    # -- statements --------------------------------------------------------------------------------
    def statement(self, node: ast.stmt, indent: str) -> list[str]:
        if isinstance(node, ast.Assign) and len(node.targets) == 1 and isinstance(node.targets[0], ast.Name):
            return [indent + self.assign(node.targets[0], self.expr(node.value), node)]
        if isinstance(node, ast.AugAssign) and isinstance(node.target, ast.Name):
            value = self.binop(
                node.op, self.name(ast.Name(node.target.id, lineno=node.lineno)), self.expr(node.value), node
            )
            return [indent + self.assign(node.target, value, node)]
        if isinstance(node, ast.If):
            lines = [f"{indent}if ({self.truth(node.test).code}) {{"]
            for stmt in node.body:
                lines += self.statement(stmt, indent + "    ")
            orelse = node.orelse
            while len(orelse) == 1 and isinstance(orelse[0], ast.If):  # elif chain
                lines.append(f"{indent}}} else if ({self.truth(orelse[0].test).code}) {{")
                for stmt in orelse[0].body:
                    lines += self.statement(stmt, indent + "    ")
                orelse = orelse[0].orelse
            if orelse:
                lines.append(f"{indent}}} else {{")
                for stmt in orelse:
                    lines += self.statement(stmt, indent + "    ")
            return lines + [f"{indent}}}"]
        if isinstance(node, ast.Expr) and isinstance(node.value, ast.Call):
            call = node.value
            if isinstance(call.func, ast.Name) and call.func.id == "send":
                return self.send(call, indent)
            return [f"{indent}(void){self.expr(call).code};"]
        if isinstance(node, ast.Pass):
            return [f"{indent}/* pass */"]
        raise self.fail(node, f"statement {type(node).__name__} cannot be translated to C")

    def assign(self, target: ast.Name, value: CExpr, node: ast.AST) -> str:
        entry = self.scope.names.get(target.id)
        if entry is None or not entry[2]:
            raise self.fail(node, f"{target.id} cannot be assigned")
        lvalue, ttype, _ = entry
        if _RANK[value.type] > _RANK[ttype]:
            raise self.fail(
                node,
                f"assigns a {value.type} expression to {ttype} {target.id}: in Python the "
                f"variable would become a {value.type}, a typed C variable cannot "
                "(declare it float, or convert with math.floor/math.ceil)",
            )
        code = value.code if value.type == ttype else f"({C_TYPES[ttype]})({value.code})"
        return f"{lvalue} = {code};"

    def send(self, call: ast.Call, indent: str) -> list[str]:
        """``send('e', p=v)``: an event record, parameters in keyword order (Python evaluates them so)."""
        arg = call.args[0] if len(call.args) == 1 else None
        if (
            not (isinstance(arg, ast.Constant) and isinstance(arg.value, str))
            or arg.value not in self.scope.events
        ):
            raise self.fail(call, "send() needs one event name of the chart")
        lines = [
            f"{indent}{{",
            f"{indent}    hc_event_t sent;",
            f"{indent}    memset(&sent, 0, sizeof sent);",
            f"{indent}    sent.id = {self.scope.events[arg.value]};",
        ]
        for keyword in call.keywords:
            entry = self.scope.event_params.get((arg.value, keyword.arg or ""))
            if entry is None:
                raise self.fail(call, f"send({arg.value!r}): parameter {keyword.arg} has no C type")
            member, ptype = entry
            value = self.expr(keyword.value)
            if _RANK[value.type] > _RANK[ptype]:
                raise self.fail(
                    call, f"send({arg.value!r}): {keyword.arg} is a {ptype}, the value a {value.type}"
                )
            code = value.code if value.type == ptype else f"({C_TYPES[ptype]})({value.code})"
            lines.append(f"{indent}    sent.args.{member} = {code};")
        return [*lines, f"{indent}    hc_send(c, &sent);", f"{indent}}}"]

    def _Attribute(self, node: ast.Attribute) -> CExpr:  # noqa: N802
        """``event.p``: the parameter of the event the running step considers (sismic's ``event``)."""
        if not (isinstance(node.value, ast.Name) and node.value.id == "event") or self.trigger is None:
            raise self.fail(node, f"{ast.unparse(node)} cannot be translated to C")
        entry = self.scope.event_params.get((self.trigger, node.attr))
        if entry is None:
            raise self.fail(node, f"event.{node.attr} of {self.trigger!r} has no C type")
        return CExpr(f"c->current.args.{entry[0]}", entry[1])

    # -- expressions -------------------------------------------------------------------------------
    def truth(self, node: ast.expr) -> CExpr:
        """``node`` where only its truth value matters (C's non-zero test equals Python's ``bool``)."""
        if isinstance(node, ast.BoolOp):
            op = " && " if isinstance(node.op, ast.And) else " || "
            parts = [self.truth(v) for v in node.values]
            return CExpr("(" + op.join(p.code for p in parts) + ")", "bool", pure=all(p.pure for p in parts))
        return self.expr(node)

    def expr(self, node: ast.expr) -> CExpr:
        handler: Callable[[ast.expr], CExpr] | None = getattr(self, f"_{type(node).__name__}", None)
        if handler is None:
            raise self.fail(node, f"{type(node).__name__} cannot be translated to C")
        return handler(node)

    def _Constant(self, node: ast.Constant) -> CExpr:  # noqa: N802 - ast node names
        value = node.value
        if isinstance(value, bool):
            return CExpr("1" if value else "0", "bool", wide=False)
        if isinstance(value, int):
            try:
                return int_literal(value)
            except ValueError as exc:
                raise self.fail(node, str(exc)) from None
        if isinstance(value, float):
            return CExpr(float_literal(value), "float")
        raise self.fail(node, f"constant {value!r} cannot be translated to C")

    def _Name(self, node: ast.Name) -> CExpr:  # noqa: N802
        return self.name(node)

    def name(self, node: ast.Name) -> CExpr:
        entry = self.scope.names.get(node.id)
        if entry is None:
            raise self.fail(node, f"name {node.id!r} has no C equivalent")
        return CExpr(entry[0], entry[1])

    def _UnaryOp(self, node: ast.UnaryOp) -> CExpr:  # noqa: N802
        if isinstance(node.op, ast.Not):
            inner = self.truth(node.operand)
            return CExpr(f"(!{inner.code})", "bool", pure=inner.pure)
        inner = self.expr(node.operand)
        rtype: CType = "float" if inner.type == "float" else "int"
        if isinstance(node.op, ast.UAdd):
            code = inner.code if inner.type != "bool" else f"(int64_t){inner.code}"
            return CExpr(code, rtype, inner.wide or inner.type == "bool", inner.pure)
        if isinstance(node.op, ast.USub):
            return CExpr(f"(-{inner.code})", rtype, inner.wide, inner.pure)
        raise self.fail(node, f"unary {type(node.op).__name__} cannot be translated to C")

    def _BinOp(self, node: ast.BinOp) -> CExpr:  # noqa: N802
        return self.binop(node.op, self.expr(node.left), self.expr(node.right), node)

    def binop(self, op: ast.operator, left: CExpr, right: CExpr, node: ast.AST) -> CExpr:
        pure = left.pure and right.pure
        if isinstance(op, ast.Div):  # Python's true division: always double
            lcode = left.code if left.type == "float" else f"(double){left.code}"
            return CExpr(f"({lcode} / {right.code})", "float", pure=pure)
        rtype = arith(left.type, right.type)
        if isinstance(op, (ast.FloorDiv, ast.Mod)):
            helper = ("hc_floordiv_" if isinstance(op, ast.FloorDiv) else "hc_mod_") + (
                "d" if rtype == "float" else "i"
            )
            return CExpr(f"{helper}({left.code}, {right.code})", rtype, pure=pure)
        symbol = _ARITH.get(type(op))
        if symbol is None:
            raise self.fail(node, f"operator {type(op).__name__} cannot be translated to C")
        lcode = left.code
        if (
            rtype == "int"
            and not (left.wide and left.type == "int")
            and not (right.wide and right.type == "int")
        ):
            lcode = f"(int64_t){lcode}"  # 64-bit arithmetic like Python's unbounded ints
        return CExpr(f"({lcode} {symbol} {right.code})", rtype, pure=pure)

    def _BoolOp(self, node: ast.BoolOp) -> CExpr:  # noqa: N802
        parts = [self.expr(v) for v in node.values]
        if all(p.type == "bool" for p in parts):
            return self.truth(node)
        if not all(p.pure for p in parts[:-1]):
            raise self.fail(
                node,
                "and/or used as a value evaluates its operands twice in C; "
                "operands with navigation side effects are not allowed there",
            )
        rtype = join(*(p.type for p in parts))
        code = parts[-1].code
        for part in reversed(parts[:-1]):  # a and b -> b if a else a; a or b -> a if a else b
            code = (
                f"({part.code} ? {code} : {part.code})"
                if isinstance(node.op, ast.And)
                else f"({part.code} ? {part.code} : {code})"
            )
        return CExpr(code, rtype, pure=all(p.pure for p in parts))

    def _Compare(self, node: ast.Compare) -> CExpr:  # noqa: N802
        operands = [self.expr(node.left)] + [self.expr(c) for c in node.comparators]
        if len(operands) > 2 and not all(o.pure for o in operands[1:-1]):
            raise self.fail(
                node,
                "a chained comparison evaluates its middle operands twice in C; "
                "they must not call navigation functions with side effects",
            )
        parts = []
        for op, a, b in zip(node.ops, operands, operands[1:], strict=False):
            symbol = _CMP.get(type(op))
            if symbol is None:
                raise self.fail(node, f"comparison {type(op).__name__} cannot be translated to C")
            parts.append(f"({a.code} {symbol} {b.code})")
        code = parts[0] if len(parts) == 1 else "(" + " && ".join(parts) + ")"
        return CExpr(code, "bool", pure=all(o.pure for o in operands))

    def _IfExp(self, node: ast.IfExp) -> CExpr:  # noqa: N802
        test, body, orelse = self.truth(node.test), self.expr(node.body), self.expr(node.orelse)
        return CExpr(
            f"({test.code} ? {body.code} : {orelse.code})",
            join(body.type, orelse.type),
            body.wide and orelse.wide,
            test.pure and body.pure and orelse.pure,
        )

    def _Call(self, node: ast.Call) -> CExpr:  # noqa: N802
        func = node.func
        if node.keywords:
            raise self.fail(node, "keyword arguments cannot be translated to C")
        if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) and func.value.id == "math":
            return self.math_call(func.attr, node)
        if not isinstance(func, ast.Name):
            raise self.fail(node, "only named functions can be called")
        name = func.id
        if name == "active":
            arg = node.args[0] if len(node.args) == 1 else None
            named = isinstance(arg, ast.Constant) and isinstance(arg.value, str)
            if not (named and arg.value in self.scope.states):  # type: ignore[union-attr]
                raise self.fail(node, "active() needs one state name of the chart")
            return CExpr(f"c->active[{self.scope.states[arg.value]}]", "bool", wide=False)  # type: ignore[union-attr]
        if name in ("after", "idle"):
            if self.role != "guard" or self.source_state is None or len(node.args) != 1:
                raise self.fail(node, f"{name}(seconds) is only available in transition guards")
            seconds = self.expr(node.args[0])
            table = "entry_time" if name == "after" else "idle_time"
            # sismic: time - seconds >= entry_time[source] (the same double arithmetic)
            return CExpr(
                f"((c->time - {seconds.code}) >= c->{table}[{self.source_state}])",
                "bool",
                wide=False,
                pure=seconds.pure,
            )
        if name == "send":
            raise self.fail(node, "send() is a statement, its value (None) cannot be used")
        args = [self.expr(a) for a in node.args]
        pure = all(a.pure for a in args)
        if name == "abs" and len(args) == 1:
            if args[0].type == "float":
                return CExpr(f"fabs({args[0].code})", "float", pure=pure)
            return CExpr(f"hc_abs_i({args[0].code})", "int", pure=pure)
        if name in ("min", "max") and len(args) >= 2:
            rtype: CType = "float" if any(a.type == "float" for a in args) else "int"
            helper = f"hc_{name}_{'d' if rtype == 'float' else 'i'}"
            code = args[0].code
            for more in args[1:]:  # Python keeps the first extreme: min(a, b) = b if b < a else a
                code = f"{helper}({code}, {more.code})"
            return CExpr(code, rtype, pure=pure)
        if name in self.scope.navigation:
            prefix, rtype, nav_pure = self.scope.navigation[name]
            joined = ", ".join(["c", *(a.code for a in args)])  # the macro binds the instance
            return CExpr(f"{prefix}({joined})", rtype, wide=rtype != "int", pure=pure and nav_pure)
        raise self.fail(node, f"call of {name}() cannot be translated to C")

    def math_call(self, fn: str, node: ast.Call) -> CExpr:
        args = [self.expr(a) for a in node.args]
        pure = all(a.pure for a in args)
        joined = ", ".join(a.code for a in args)
        if fn in _LIBM and len(args) == _LIBM[fn]:
            return CExpr(f"{fn}({joined})", "float", pure=pure)
        if fn in ("floor", "ceil") and len(args) == 1:
            if args[0].type != "float":  # math.floor(int) is the int itself
                return CExpr(f"(int64_t){args[0].code}", "int", pure=pure)
            return CExpr(f"hc_{fn}_i({joined})", "int", pure=pure)
        if fn in ("radians", "degrees") and len(args) == 1:
            # CPython: x * degToRad with degToRad = Py_MATH_PI / 180.0 (and 180.0 / Py_MATH_PI)
            factor = "HC_DEG_TO_RAD" if fn == "radians" else "HC_RAD_TO_DEG"
            return CExpr(f"((double){args[0].code} * {factor})", "float", pure=pure)
        if fn == "hypot":
            raise self.fail(
                node,
                "math.hypot is computed by CPython's own algorithm, which differs from "
                "libm's hypot in the last bit; write math.sqrt(x * x + y * y)",
            )
        raise self.fail(node, f"math.{fn} with {len(args)} argument(s) cannot be translated to C")
