"""Guard analysis with z3: overlapping guards (sismic's NonDeterminismError) and never-true guards.

Names get z3 constants of their declared sort: declarations (parameters fixed at their value unless
they declare a range, variables within their range if any), interface inputs per convention 3
(``u1`` flags ``Bool``, integers ``Int`` within their C type's bounds, accelerometer ``Real``),
navigation functions and ``math.<fn>`` as uninterpreted functions of the right sort, and sismic's
``after``/``idle``/``active`` as free Booleans (time and configuration are not modelled). Python's
``/`` is real division; ``//`` and ``%`` use z3's integer division (equal to Python's for positive
divisors). Floats are reals (no rounding), so a witness is exact, not IEEE.
"""

from __future__ import annotations

import ast
from collections.abc import Mapping
from itertools import combinations

import z3

from statecharts.expressions import MATH_FUNCTIONS
from statecharts.interface import INPUTS, OUTPUTS
from statecharts.model import ChartModel, Finding, TransitionModel, Value

_SORTS = {"int": z3.IntSort, "float": z3.RealSort, "bool": z3.BoolSort}
#: solver budget per query (ms); an undecided query yields no finding.
TIMEOUT_MS = 2000


class Untranslatable(Exception):
    """The guard uses something the translation does not cover (reported by the subset check)."""


class GuardEncoder:
    """Translates guard expressions of one chart into z3, sharing constants between guards."""

    def __init__(self, model: ChartModel, navigation: Mapping[str, object]) -> None:
        self.model, self.navigation = model, navigation
        self.consts: dict[str, z3.ExprRef] = {}
        self.domain: list[z3.BoolRef] = []
        self.functions: dict[str, z3.FuncDeclRef] = {}
        self.free = 0

    # -- names -------------------------------------------------------------------------------------
    def name(self, name: str) -> z3.ExprRef:
        if name in self.consts:
            return self.consts[name]
        decl = self.model.declarations.get(name)
        if decl is not None:
            const = z3.Const(name, _SORTS[decl.type]())
            if decl.range is not None:
                self.domain.append(z3.And(const >= decl.range[0], const <= decl.range[1]))
            elif decl.kind == "parameter":
                self.domain.append(const == _value(decl.value, decl.type))
        elif name in INPUTS or name in OUTPUTS:
            field = INPUTS.get(name) or OUTPUTS[name]
            const = z3.Const(name, _SORTS[field.type]())
            if field.type == "int" and field.lo is not None:
                self.domain.append(z3.And(const >= field.lo, const <= field.hi))
        else:
            raise Untranslatable(name)
        self.consts[name] = const
        return const

    def function(self, name: str, args: list[z3.ExprRef]) -> z3.ExprRef:
        if name.startswith("math."):
            arg_sorts, result = [z3.RealSort()] * len(args), z3.RealSort()
            args = [_real(a) for a in args]
        else:
            signature = self.navigation[name]
            declared = getattr(signature, "args", None)
            if not isinstance(declared, (tuple, list)) or len(declared) != len(args):
                arg_sorts = [a.sort() for a in args]
            else:
                arg_sorts = [_SORTS[_arg_type(d)]() for d in declared]
                args = [_cast(a, s) for a, s in zip(args, arg_sorts, strict=True)]
            result = _SORTS.get(str(getattr(signature, "returns", "float")), z3.RealSort)()
        key = f"{name}/{len(args)}"
        if key not in self.functions:
            self.functions[key] = z3.Function(name.replace(".", "_"), *arg_sorts, result)
        return self.functions[key](*args)

    # -- expressions ---------------------------------------------------------------------------------
    def guard(self, code: str) -> z3.BoolRef:
        try:
            tree = ast.parse(code.strip(), mode="eval")
        except SyntaxError as exc:
            raise Untranslatable(code) from exc
        return _truth(self.expr(tree.body))

    def expr(self, node: ast.expr) -> z3.ExprRef:  # noqa: C901 - one case per construct
        if isinstance(node, ast.Constant) and isinstance(node.value, (bool, int, float)):
            if isinstance(node.value, bool):
                return z3.BoolVal(node.value)
            return z3.IntVal(node.value) if isinstance(node.value, int) else z3.RealVal(node.value)
        if isinstance(node, ast.Name):
            return self.name(node.id)
        if isinstance(node, ast.BoolOp):
            parts = [_truth(self.expr(v)) for v in node.values]
            return z3.And(*parts) if isinstance(node.op, ast.And) else z3.Or(*parts)
        if isinstance(node, ast.UnaryOp):
            operand = self.expr(node.operand)
            if isinstance(node.op, ast.Not):
                return z3.Not(_truth(operand))
            operand = _number(operand)
            return -operand if isinstance(node.op, ast.USub) else operand
        if isinstance(node, ast.BinOp):
            return _arith(node.op, _number(self.expr(node.left)), _number(self.expr(node.right)))
        if isinstance(node, ast.Compare):
            parts, left = [], _number(self.expr(node.left))
            for op, comparator in zip(node.ops, node.comparators, strict=True):
                right = _number(self.expr(comparator))
                parts.append(_compare(op, left, right))
                left = right
            return z3.And(*parts) if len(parts) > 1 else parts[0]
        if isinstance(node, ast.IfExp):
            body, orelse = self.expr(node.body), self.expr(node.orelse)
            if body.sort() != orelse.sort():
                body, orelse = _number(body), _number(orelse)
                body, orelse = _unify(body, orelse)
            return z3.If(_truth(self.expr(node.test)), body, orelse)
        if isinstance(node, ast.Call):
            return self.call(node)
        raise Untranslatable(ast.unparse(node))

    def call(self, node: ast.Call) -> z3.ExprRef:
        func = node.func
        if isinstance(func, ast.Attribute) and isinstance(func.value, ast.Name) and func.value.id == "math":
            if func.attr not in MATH_FUNCTIONS:
                raise Untranslatable(ast.unparse(func))
            return self.function(f"math.{func.attr}", [_number(self.expr(a)) for a in node.args])
        if not isinstance(func, ast.Name):
            raise Untranslatable(ast.unparse(func))
        if func.id in ("after", "idle", "active"):
            self.free += 1
            return z3.Bool(f"{func.id}_{self.free}")  # time and configuration are not modelled
        args = [_number(self.expr(a)) for a in node.args]
        if func.id == "abs" and len(args) == 1:
            return z3.If(args[0] < 0, -args[0], args[0])
        if func.id in ("min", "max") and len(args) >= 2:
            best = args[0]
            for arg in args[1:]:
                best, arg = _unify(best, arg)
                best = z3.If(arg < best if func.id == "min" else arg > best, arg, best)
            return best
        if func.id in self.navigation:
            return self.function(func.id, args)
        raise Untranslatable(func.id)


def _arg_type(declared: object) -> str:
    return str(declared[1] if isinstance(declared, (tuple, list)) else declared)


def _value(value: Value, ctype: str) -> z3.ExprRef:
    if ctype == "bool":
        return z3.BoolVal(bool(value))
    return z3.IntVal(int(value)) if ctype == "int" else z3.RealVal(float(value))


def _truth(e: z3.ExprRef) -> z3.BoolRef:
    return e if z3.is_bool(e) else e != 0


def _number(e: z3.ExprRef) -> z3.ArithRef:
    return z3.If(e, 1, 0) if z3.is_bool(e) else e


def _real(e: z3.ExprRef) -> z3.ArithRef:
    e = _number(e)
    return z3.ToReal(e) if e.is_int() else e


def _cast(e: z3.ExprRef, sort: z3.SortRef) -> z3.ExprRef:
    if sort == z3.BoolSort():
        return _truth(e)
    e = _number(e)
    if sort == z3.RealSort():
        return _real(e)
    return z3.ToInt(e) if e.is_real() else e


def _unify(a: z3.ArithRef, b: z3.ArithRef) -> tuple[z3.ArithRef, z3.ArithRef]:
    return (_real(a), _real(b)) if a.is_real() or b.is_real() else (a, b)


def _arith(op: ast.operator, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    if isinstance(op, ast.Div):
        return _real(a) / _real(b)
    if isinstance(op, (ast.FloorDiv, ast.Mod)):
        if a.is_real() or b.is_real():
            quotient = z3.ToInt(_real(a) / _real(b))
            return quotient if isinstance(op, ast.FloorDiv) else _real(a) - _real(b) * quotient
        return a / b if isinstance(op, ast.FloorDiv) else a % b
    a, b = _unify(a, b)
    if isinstance(op, ast.Add):
        return a + b
    if isinstance(op, ast.Sub):
        return a - b
    if isinstance(op, ast.Mult):
        return a * b
    raise Untranslatable(type(op).__name__)


def _compare(op: ast.cmpop, a: z3.ArithRef, b: z3.ArithRef) -> z3.BoolRef:
    a, b = _unify(a, b)
    table = {
        ast.Eq: a == b,
        ast.NotEq: a != b,
        ast.Lt: a < b,
        ast.LtE: a <= b,
        ast.Gt: a > b,
        ast.GtE: a >= b,
    }
    for kind, result in table.items():
        if isinstance(op, kind):
            return result
    raise Untranslatable(type(op).__name__)


def _witness(model: z3.ModelRef, encoder: GuardEncoder) -> dict[str, object]:
    out: dict[str, object] = {}
    for name, const in sorted(encoder.consts.items()):
        value = model.eval(const, model_completion=True)
        if z3.is_true(value) or z3.is_false(value):
            out[name] = z3.is_true(value)
        elif z3.is_int_value(value):
            out[name] = value.as_long()
        elif z3.is_rational_value(value):
            out[name] = float(value.as_fraction())
        else:
            out[name] = str(value)
    return out


def _names(code: str | None) -> set[str]:
    if not code:
        return set()
    return {n.id for n in ast.walk(ast.parse(code.strip(), mode="eval")) if isinstance(n, ast.Name)}


def _solve(encoder: GuardEncoder, *claims: z3.BoolRef) -> z3.ModelRef | None | bool:
    """A model of ``claims`` under the domains; ``False`` if unsatisfiable, ``None`` if unknown."""
    solver = z3.Solver()
    solver.set("timeout", TIMEOUT_MS)
    solver.add(*encoder.domain, *claims)
    result = solver.check()
    if result == z3.sat:
        return solver.model()
    return False if result == z3.unsat else None


def guard_findings(model: ChartModel, *, navigation: Mapping[str, object]) -> list[Finding]:
    """Never-true guards and overlapping guards without priority between them (warnings: sismic raises
    NonDeterminismError when they meet, and the generated C reports the same)."""
    encoder = GuardEncoder(model, navigation)
    guards: dict[int, z3.BoolRef | None] = {}
    findings: list[Finding] = []
    for t in model.transitions:
        try:
            guards[t.index] = encoder.guard(t.guard) if t.guard else z3.BoolVal(True)
        except (Untranslatable, z3.Z3Exception):
            guards[t.index] = None
            continue
        if t.guard and _solve(encoder, guards[t.index]) is False:
            findings.append(
                Finding(
                    "never_true",
                    "warning",
                    f"{t.describe()} (guard)",
                    t.file,
                    t.code_lines.get("guard", t.line),
                    f"guard {t.guard!r} can never be true",
                )
            )
    for state in model.states:
        mine = model.transitions_from(state)
        for a, b in combinations(mine, 2):
            if a.event != b.event or a.priority != b.priority:
                continue
            ga, gb = guards[a.index], guards[b.index]
            if ga is None or gb is None:
                continue
            # sismic selects per source: eventless transitions first, then the highest priority class
            # with an enabled transition; a pair can only clash when none of those is enabled
            preempting = [
                guards[c.index]
                for c in mine
                if (c.event is None and a.event is not None)
                or (c.event == a.event and c.priority > a.priority)
            ]
            blocked = [z3.Not(g) for g in preempting if g is not None]
            result = _solve(encoder, ga, gb, *blocked)
            if isinstance(result, z3.ModelRef):
                names = _names(a.guard) | _names(b.guard)
                witness = {k: v for k, v in _witness(result, encoder).items() if k in names}
                findings.append(_overlap(a, b, witness))
    return findings


def _overlap(a: TransitionModel, b: TransitionModel, witness: dict[str, object]) -> Finding:
    shown = (
        "e.g. " + ", ".join(f"{k}={v}" for k, v in witness.items())
        if witness
        else "whatever the inputs (neither guard reads a variable)"
    )
    return Finding(
        "overlap",
        "warning",
        f"{a.describe()} and {b.describe()}",
        b.file,
        b.line,
        f"guards {a.guard or 'True'!r} (line {a.line}) and {b.guard or 'True'!r} can be true together "
        f"with no priority between them (sismic raises NonDeterminismError, the C reports it), {shown}",
        witness,
    )
