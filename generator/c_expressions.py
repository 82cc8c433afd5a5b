"""Translate chart code into exact C99, from its checked typed tree (:mod:`statecharts.code`, built
once by :mod:`statecharts.expressions`; issue 10 item 2: no second walk of the Python syntax).

Exact means: for every input the C value equals the value sismic computes by ``eval``/``exec`` (within
the documented limits: Python ints are unbounded, C ints are ``int64_t``; where Python raises, C
continues with a defined value, see ``docs``/module notes below). The rules:

- types are inferred statically: ``bool`` (C ``int`` 0/1), ``int`` (``int64_t``), ``float`` (``double``);
  an ``int`` stored narrower (an input's record type, a variable whose declared range
  :mod:`statecharts.analysis.ranges` proves) is read as it is and widened to ``int64_t`` for arithmetic;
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

The checker has already refused what C cannot have (kind ``c`` findings, which ``generate`` refuses
first); the :class:`~hillclimb.errors.GenerationError` raised here names the element, the role and the
construct, with the YAML file and line, for a tree the checks did not build (defence in depth).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal

import statecharts.code as nodes
from hillclimb.errors import GenerationError

CType = Literal["bool", "int", "float"]
_RANK = {"bool": 0, "int": 1, "float": 2}
#: C spelling of each chart type.
C_TYPES: Mapping[str, str] = {"bool": "int", "int": "int64_t", "float": "double"}
_ARITH = ("+", "-", "*")
_CMP = ("==", "!=", "<", "<=", ">", ">=")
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
    :ivar narrow: ``int`` names whose C type is narrower than ``int64_t`` (the inputs' record types,
        variables with a proven range) → that C type: read as they are, arithmetic on them is widened to
        ``int64_t`` where it could overflow (:meth:`Translator.binop`, :meth:`Translator.unary`).
    """

    names: Mapping[str, tuple[str, CType, bool]]
    states: Mapping[str, str]
    events: Mapping[str, str]
    navigation: Mapping[str, tuple[str, CType, bool]] = field(default_factory=dict)
    event_params: Mapping[tuple[str, str], tuple[str, CType]] = field(default_factory=dict)
    narrow: Mapping[str, str] = field(default_factory=dict)


def float_literal(value: float) -> str:
    """A C double literal that reads back as exactly ``value`` (Python's repr is shortest round-trip)."""
    if math.isinf(value):
        return "HUGE_VAL" if value > 0 else "(-HUGE_VAL)"
    if math.isnan(value):
        raise ValueError("NaN has no C literal")
    text = repr(float(value))
    return text if any(ch in text for ch in ".eE") else text + ".0"


def c_int64(value: int) -> str:
    """The C text of an ``int64_t`` constant; INT64_MIN has no literal of its own (its magnitude is not an
    int64_t), so it is written as INT64_MIN's usual expression."""
    if value == _INT64[0]:
        return "(-INT64_C(9223372036854775807) - 1)"
    return f"INT64_C({value})" if value >= 0 else f"(-INT64_C({-value}))"


def int_literal(value: int) -> CExpr:
    """An int literal; outside the ``int`` range of every target it is written ``INT64_C(n)``."""
    if not _INT64[0] <= value <= _INT64[1]:
        raise ValueError(f"integer {value} does not fit in int64_t")
    if -32767 <= value <= 32767:
        return CExpr(str(value), "int", wide=False)
    return CExpr(c_int64(value), "int")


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

    def fail(self, node: nodes.Expr | nodes.Stmt | None, message: str) -> GenerationError:
        line = self.line + (node.line - 1 if node is not None else 0)
        return GenerationError(f"{self.element} ({self.role}): {message}", file=self.file, line=line)

    # -- entry points ------------------------------------------------------------------------------
    def guard(self, tree: nodes.Code | None) -> str:
        """C condition of a checked guard."""
        if tree is None or tree.expression is None:
            raise self.fail(None, "the guard has no checked tree (it is outside the C-translatable subset)")
        return self.truth(tree.expression).code

    def statements(self, tree: nodes.Code | None, *, indent: str = "    ") -> list[str]:
        """C statement lines of a checked action (entry/exit code, transition action)."""
        if tree is None or tree.expression is not None:
            raise self.fail(None, "the code has no checked tree (it is outside the C-translatable subset)")
        out: list[str] = []
        for stmt in tree.statements:
            out += self.statement(stmt, indent)
        return out

    # -- statements --------------------------------------------------------------------------------
    def statement(self, node: nodes.Stmt, indent: str) -> list[str]:
        if isinstance(node, nodes.Assign):
            value = self.expr(node.value)
            if node.op is not None:
                current = self.name(nodes.Name(node.target, None, "declaration", node.line))
                value = self.binop(node.op, current, value, node)
            return [indent + self.assign(node.target, value, node)]
        if isinstance(node, nodes.If):
            lines = [f"{indent}if ({self.truth(node.test).code}) {{"]
            for stmt in node.body:
                lines += self.statement(stmt, indent + "    ")
            orelse = node.orelse
            while len(orelse) == 1 and isinstance(orelse[0], nodes.If):  # elif chain
                lines.append(f"{indent}}} else if ({self.truth(orelse[0].test).code}) {{")
                for stmt in orelse[0].body:
                    lines += self.statement(stmt, indent + "    ")
                orelse = orelse[0].orelse
            if orelse:
                lines.append(f"{indent}}} else {{")
                for stmt in orelse:
                    lines += self.statement(stmt, indent + "    ")
            return lines + [f"{indent}}}"]
        if isinstance(node, nodes.Do):
            if node.call.func == "send":
                return self.send(node.call, indent)
            return [f"{indent}(void){self.expr(node.call).code};"]
        return [f"{indent}/* pass */"]

    def assign(self, target: str, value: CExpr, node: nodes.Stmt) -> str:
        entry = self.scope.names.get(target)
        if entry is None or not entry[2]:
            raise self.fail(node, f"{target} cannot be assigned")
        lvalue, ttype, _ = entry
        ctype = self.scope.narrow.get(target, C_TYPES[ttype])
        if _RANK[value.type] > _RANK[ttype]:
            raise self.fail(
                node,
                f"assigns a {value.type} expression to {ttype} {target}: in Python the "
                f"variable would become a {value.type}, a typed C variable cannot "
                "(declare it float, or convert with math.floor/math.ceil)",
            )
        # into a narrow variable: the value is in its proven range (statecharts/analysis/ranges.py), so
        # the implicit conversion keeps it
        same = value.type == ttype or target in self.scope.narrow
        code = value.code if same else f"({ctype})({value.code})"
        return f"{lvalue} = {code};"

    def send(self, call: nodes.Call, indent: str) -> list[str]:
        """``send('e', p=v)``: an event record, parameters in keyword order (Python evaluates them so)."""
        if call.text is None or call.text not in self.scope.events:
            raise self.fail(call, "send() needs one event name of the chart")
        lines = [
            f"{indent}{{",
            f"{indent}    hc_event_t sent;",
            f"{indent}    memset(&sent, 0, sizeof sent);",
            f"{indent}    sent.id = {self.scope.events[call.text]};",
        ]
        for name, tree in call.keywords:
            entry = self.scope.event_params.get((call.text, name))
            if entry is None:
                raise self.fail(call, f"send({call.text!r}): parameter {name} has no C type")
            member, ptype = entry
            value = self.expr(tree)
            if _RANK[value.type] > _RANK[ptype]:
                raise self.fail(call, f"send({call.text!r}): {name} is a {ptype}, the value a {value.type}")
            code = value.code if value.type == ptype else f"({C_TYPES[ptype]})({value.code})"
            lines.append(f"{indent}    sent.args.{member} = {code};")
        return [*lines, f"{indent}    hc_send(c, &sent);", f"{indent}}}"]

    # -- expressions -------------------------------------------------------------------------------
    def truth(self, node: nodes.Expr) -> CExpr:
        """``node`` where only its truth value matters (C's non-zero test equals Python's ``bool``)."""
        if isinstance(node, nodes.BoolOp):
            op = " && " if node.op == "and" else " || "
            parts = [self.truth(v) for v in node.values]
            return CExpr("(" + op.join(p.code for p in parts) + ")", "bool", pure=all(p.pure for p in parts))
        return self.expr(node)

    def expr(self, node: nodes.Expr) -> CExpr:  # noqa: C901 - one case per node kind
        if isinstance(node, nodes.Const):
            return self.constant(node)
        if isinstance(node, nodes.Name):
            return self.name(node)
        if isinstance(node, nodes.EventParam):
            return self.event_parameter(node)
        if isinstance(node, nodes.Unary):
            return self.unary(node)
        if isinstance(node, nodes.Binary):
            return self.binop(node.op, self.expr(node.left), self.expr(node.right), node)
        if isinstance(node, nodes.BoolOp):
            return self.boolop(node)
        if isinstance(node, nodes.Compare):
            return self.compare(node)
        if isinstance(node, nodes.IfExp):
            test, body, orelse = self.truth(node.test), self.expr(node.body), self.expr(node.orelse)
            return CExpr(
                f"({test.code} ? {body.code} : {orelse.code})",
                join(body.type, orelse.type),
                body.wide and orelse.wide,
                test.pure and body.pure and orelse.pure,
            )
        if isinstance(node, nodes.Call):
            return self.call(node)
        raise self.fail(node, f"{type(node).__name__} cannot be translated to C")  # __old__: contracts only

    def constant(self, node: nodes.Const) -> CExpr:
        value = node.value
        if isinstance(value, bool):
            return CExpr("1" if value else "0", "bool", wide=False)
        if isinstance(value, int):
            try:
                return int_literal(value)
            except ValueError as exc:
                raise self.fail(node, str(exc)) from None
        return CExpr(float_literal(value), "float")

    def name(self, node: nodes.Name) -> CExpr:
        entry = self.scope.names.get(node.id)
        if entry is None:
            raise self.fail(node, f"name {node.id!r} has no C equivalent")
        return CExpr(entry[0], entry[1], wide=entry[1] != "int" or node.id not in self.scope.narrow)

    def event_parameter(self, node: nodes.EventParam) -> CExpr:
        """``event.p``: the parameter of the event the running step considers (sismic's ``event``)."""
        entry = self.scope.event_params.get((node.event, node.name))
        if entry is None or node.event != self.trigger:
            raise self.fail(node, f"event.{node.name} of {node.event!r} has no C type")
        return CExpr(f"c->current.args.{entry[0]}", entry[1])

    def unary(self, node: nodes.Unary) -> CExpr:
        if node.op == "not":
            inner = self.truth(node.operand)
            return CExpr(f"(!{inner.code})", "bool", pure=inner.pure)
        inner = self.expr(node.operand)
        rtype: CType = "float" if inner.type == "float" else "int"
        if node.op == "+":
            code = inner.code if inner.type != "bool" else f"(int64_t){inner.code}"
            return CExpr(code, rtype, inner.wide or inner.type == "bool", inner.pure)
        if rtype == "int" and not inner.wide and not inner.code.isdigit():
            # -x of an int32_t x can overflow (INT32_MIN); Python's ints cannot: negate in 64 bits
            return CExpr(f"(-(int64_t){inner.code})", rtype, True, inner.pure)
        return CExpr(f"(-{inner.code})", rtype, inner.wide, inner.pure)

    def binop(self, op: str, left: CExpr, right: CExpr, node: nodes.Expr | nodes.Stmt) -> CExpr:
        pure = left.pure and right.pure
        if op == "/":  # Python's true division: always double
            lcode = left.code if left.type == "float" else f"(double){left.code}"
            return CExpr(f"({lcode} / {right.code})", "float", pure=pure)
        rtype = arith(left.type, right.type)
        if op in ("//", "%"):
            helper = ("hc_floordiv_" if op == "//" else "hc_mod_") + ("d" if rtype == "float" else "i")
            return CExpr(f"{helper}({left.code}, {right.code})", rtype, pure=pure)
        if op not in _ARITH:
            raise self.fail(node, f"operator {op} cannot be translated to C")
        lcode = left.code
        if (
            rtype == "int"
            and not (left.wide and left.type == "int")
            and not (right.wide and right.type == "int")
        ):
            lcode = f"(int64_t){lcode}"  # 64-bit arithmetic like Python's unbounded ints
        return CExpr(f"({lcode} {op} {right.code})", rtype, pure=pure)

    def boolop(self, node: nodes.BoolOp) -> CExpr:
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
                if node.op == "and"
                else f"({part.code} ? {part.code} : {code})"
            )
        return CExpr(code, rtype, wide=all(p.wide for p in parts), pure=all(p.pure for p in parts))

    def compare(self, node: nodes.Compare) -> CExpr:
        operands = [self.expr(o) for o in node.operands]
        if len(operands) > 2 and not all(o.pure for o in operands[1:-1]):
            raise self.fail(
                node,
                "a chained comparison evaluates its middle operands twice in C; "
                "they must not call navigation functions with side effects",
            )
        parts = []
        for op, a, b in zip(node.ops, operands, operands[1:], strict=False):
            if op not in _CMP:
                raise self.fail(node, f"comparison {op} cannot be translated to C")
            parts.append(f"({a.code} {op} {b.code})")
        code = parts[0] if len(parts) == 1 else "(" + " && ".join(parts) + ")"
        return CExpr(code, "bool", pure=all(o.pure for o in operands))

    def call(self, node: nodes.Call) -> CExpr:  # noqa: C901 - one case per function
        name = node.func
        if name.startswith("math."):
            return self.math_call(name.removeprefix("math."), node)
        if name == "active":
            if node.text is None or node.text not in self.scope.states:
                raise self.fail(node, "active() needs one state name of the chart")
            return CExpr(f"c->active[{self.scope.states[node.text]}]", "bool", wide=False)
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

    def math_call(self, fn: str, node: nodes.Call) -> CExpr:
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
