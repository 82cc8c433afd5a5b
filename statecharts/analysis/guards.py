"""Guard analysis with z3: overlapping guards (sismic's NonDeterminismError) and never-true guards.

The encoder reads each guard's typed tree (:mod:`statecharts.code`, built once by the loader's
checks), so it reasons about exactly the code that was checked and that sismic and the C run.

Names get z3 constants of their declared sort: declarations (parameters fixed at their value unless
they declare a range — a ``bool`` parameter is a switch and takes both values, so an option that is off
by default does not make its transitions "never true" — variables within their range if any),
interface inputs per convention 3 (``u1`` flags ``Bool``, integers ``Int`` within their C type's bounds,
accelerometer ``Real``),
navigation functions and ``math.<fn>`` as uninterpreted functions of the right sort, and sismic's
``after``/``idle``/``active`` as free Booleans (time and configuration are not modelled). Python's
``/`` is real division; ``//`` and ``%`` use z3's integer division (equal to Python's for positive
divisors). Floats are reals (no rounding), so a witness is exact, not IEEE.
"""

from __future__ import annotations

from collections.abc import Mapping
from itertools import combinations

import z3

import statecharts.code as nodes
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
            elif decl.kind == "parameter" and decl.type != "bool":  # a bool parameter: both values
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
    def guard(self, tree: nodes.Code | None) -> z3.BoolRef:
        """The z3 formula of a checked guard (its typed tree, :mod:`statecharts.code`)."""
        if tree is None or tree.expression is None:
            raise Untranslatable("guard outside the subset")
        return _truth(self.expr(tree.expression))

    def expr(self, node: nodes.Expr) -> z3.ExprRef:  # noqa: C901 - one case per construct
        if isinstance(node, nodes.Const):
            if isinstance(node.value, bool):
                return z3.BoolVal(node.value)
            return z3.IntVal(node.value) if isinstance(node.value, int) else z3.RealVal(node.value)
        if isinstance(node, nodes.Name):
            return self.name(node.id)
        if isinstance(node, nodes.BoolOp):
            parts = [_truth(self.expr(v)) for v in node.values]
            return z3.And(*parts) if node.op == "and" else z3.Or(*parts)
        if isinstance(node, nodes.Unary):
            operand = self.expr(node.operand)
            if node.op == "not":
                return z3.Not(_truth(operand))
            operand = _number(operand)
            return -operand if node.op == "-" else operand
        if isinstance(node, nodes.Binary):
            return _arith(node.op, _number(self.expr(node.left)), _number(self.expr(node.right)))
        if isinstance(node, nodes.Compare):
            parts, left = [], _number(self.expr(node.operands[0]))
            for op, operand in zip(node.ops, node.operands[1:], strict=True):
                right = _number(self.expr(operand))
                parts.append(_compare(op, left, right))
                left = right
            return z3.And(*parts) if len(parts) > 1 else parts[0]
        if isinstance(node, nodes.IfExp):
            body, orelse = self.expr(node.body), self.expr(node.orelse)
            if body.sort() != orelse.sort():
                body, orelse = _number(body), _number(orelse)
                body, orelse = _unify(body, orelse)
            return z3.If(_truth(self.expr(node.test)), body, orelse)
        if isinstance(node, nodes.EventParam):
            # the event's parameter is whatever the sender passed: unconstrained, of its inferred type
            if node.type is None:
                raise Untranslatable(f"event.{node.name} of unknown type")
            key = f"event.{node.event}.{node.name}"
            if key not in self.consts:
                self.consts[key] = z3.Const(key, _SORTS[node.type]())
            return self.consts[key]
        if isinstance(node, nodes.Call):
            return self.call(node)
        raise Untranslatable(type(node).__name__)  # __old__ exists in contracts only

    def call(self, node: nodes.Call) -> z3.ExprRef:
        if node.func.startswith("math."):
            return self.function(node.func, [_number(self.expr(a)) for a in node.args])
        if node.func in ("after", "idle", "active"):
            self.free += 1
            return z3.Bool(f"{node.func}_{self.free}")  # time and configuration are not modelled
        args = [_number(self.expr(a)) for a in node.args]
        if node.func == "abs" and len(args) == 1:
            return z3.If(args[0] < 0, -args[0], args[0])
        if node.func in ("min", "max") and len(args) >= 2:
            best = args[0]
            for arg in args[1:]:
                best, arg = _unify(best, arg)
                best = z3.If(arg < best if node.func == "min" else arg > best, arg, best)
            return best
        if node.func in self.navigation:
            return self.function(node.func, args)
        raise Untranslatable(node.func)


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


def _arith(op: str, a: z3.ArithRef, b: z3.ArithRef) -> z3.ArithRef:
    if op == "/":
        return _real(a) / _real(b)
    if op in ("//", "%"):
        if a.is_real() or b.is_real():
            quotient = z3.ToInt(_real(a) / _real(b))
            return quotient if op == "//" else _real(a) - _real(b) * quotient
        return a / b if op == "//" else a % b
    a, b = _unify(a, b)
    if op == "+":
        return a + b
    if op == "-":
        return a - b
    if op == "*":
        return a * b
    raise Untranslatable(op)


def _compare(op: str, a: z3.ArithRef, b: z3.ArithRef) -> z3.BoolRef:
    a, b = _unify(a, b)
    table = {
        "==": lambda: a == b,
        "!=": lambda: a != b,
        "<": lambda: a < b,
        "<=": lambda: a <= b,
        ">": lambda: a > b,
        ">=": lambda: a >= b,
    }
    if op not in table:
        raise Untranslatable(op)
    return table[op]()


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


def _names(tree: nodes.Code | None) -> set[str]:
    return set() if tree is None else {n.id for n in nodes.walk(tree) if isinstance(n, nodes.Name)}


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
            tree = model.tree("transition", t.index, "guard")
            guards[t.index] = encoder.guard(tree) if t.guard else z3.BoolVal(True)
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
                names = _names(model.tree("transition", a.index, "guard"))
                names |= _names(model.tree("transition", b.index, "guard"))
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
