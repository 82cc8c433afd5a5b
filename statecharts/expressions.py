"""The C-translatable expression subset, checked with :mod:`ast` (chart conventions 3 and 4).

Guards are expressions, actions (``on entry``, ``on exit``, transition ``action``) are statements.
Allowed: int/float/bool literals; arithmetic ``+ - * / // %`` and unary ``- +``; comparisons (chains
allowed); ``and``/``or``/``not``; conditional expressions; in actions, (augmented) assignment to a
declared variable or an output, ``if``/``elif``/``else`` and ``pass``; calls of ``abs``/``min``/``max``,
``math.<fn>`` (:data:`MATH_FUNCTIONS`), navigation functions, and sismic's ``active('State')``,
``after(s)``/``idle(s)`` (guards) and ``send('event', name=value, ...)`` (actions); in the guard and
action of a transition with an event, ``event.<parameter>`` (the parameters of that event, typed by
:mod:`generator.c_events`). Everything else is rejected:
comprehensions (their scope differs between Python 3.11 and 3.12 under sismic's ``eval``), lambdas,
imports, loops, subscripts, strings except the argument of ``active``/``send``, attribute access
other than ``math.<fn>`` and ``event.<parameter>``.

The **Moore check** (thesis 3.1): outputs are assigned only in ``on entry``.

:func:`check_code` returns :class:`~statecharts.model.Finding` values (``hillclimb check`` lists them)
and the names the code uses; the loader raises the first error as a :class:`ChartError`.
"""

from __future__ import annotations

import ast
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Literal, cast

from statecharts.interface import INPUTS, OUTPUTS
from statecharts.model import ChartModel, Declaration, Finding

Role = Literal["guard", "action", "entry", "exit"]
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
    uses_math: bool = False


class _Checker:
    def __init__(
        self, *, role: Role, element: str, file: str | None, line: int, scope: CodeScope, trigger: str | None
    ) -> None:
        self.role, self.scope, self.file, self.line = role, scope, file, line
        self.trigger = trigger
        self.element = f"{element} ({_ROLE_TEXT[role]})"
        self.use = CodeUse()

    def report(self, node: ast.AST | None, kind: str, message: str, severity: str = "error") -> None:
        line = self.line + getattr(node, "lineno", 1) - 1
        self.use.findings.append(Finding(kind, severity, self.element, self.file, line, message))  # type: ignore[arg-type]

    def forbid(self, node: ast.AST) -> None:
        self.report(node, "subset", f"{_construct(node)} is outside the C-translatable subset")

    # -- statements ----------------------------------------------------------------------------
    def statement(self, node: ast.stmt) -> None:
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
            else:
                self.target(node.targets[0])
            self.expr(node.value)
        elif isinstance(node, ast.AugAssign):
            if not isinstance(node.op, _BIN_OPS):
                self.forbid(node.op)
            if isinstance(node.target, ast.Name):
                self.target(node.target)
                self.name(node.target)
            else:
                self.forbid(node.target)
            self.expr(node.value)
        elif isinstance(node, ast.If):
            self.expr(node.test)
            for stmt in (*node.body, *node.orelse):
                self.statement(stmt)
        elif isinstance(node, ast.Expr):
            if isinstance(node.value, ast.Call):
                self.expr(node.value)
            else:
                self.report(node, "subset", "an expression statement other than a call has no effect")
        elif not isinstance(node, ast.Pass):
            self.forbid(node)

    def target(self, node: ast.Name) -> None:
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
        elif decl is not None:
            self.use.assigned.add(name)
            if decl.kind == "parameter":
                self.report(
                    node,
                    "assign",
                    f"assigns parameter {name}, which is read-only (a lower_case name declares a variable)",
                )
        elif name in INPUTS:
            self.report(node, "assign", f"assigns interface input {name}, which is read-only")
        else:
            self.report(
                node,
                "undeclared",
                f"assigns undeclared variable {name!r} (declare it in the "
                "preamble as 'name: int|float|bool = literal')",
            )

    # -- expressions ---------------------------------------------------------------------------
    def name(self, node: ast.Name) -> None:
        name = node.id
        if name in self.scope.declarations or name in INPUTS or name in OUTPUTS:
            self.use.read.add(name)
        elif name in self.scope.navigation or name in (
            "abs",
            "min",
            "max",
            "math",
            "active",
            "after",
            "idle",
            "send",
        ):
            self.report(node, "subset", f"{name} can only be called, not used as a value")
        else:
            self.report(
                node,
                "undeclared",
                f"name {name!r} is not declared (preamble declarations, "
                "interface inputs/outputs and navigation functions are)",
            )

    def expr(self, node: ast.expr) -> None:
        if isinstance(node, ast.Constant):
            if isinstance(node.value, str):
                self.report(
                    node,
                    "subset",
                    f"string {node.value!r} outside active()/send() is outside the C-translatable subset",
                )
            elif not isinstance(node.value, (int, float, bool)):
                self.report(node, "subset", f"constant {node.value!r} is outside the C-translatable subset")
        elif isinstance(node, ast.Name):
            self.name(node)
        elif isinstance(node, ast.BinOp):
            if not isinstance(node.op, _BIN_OPS):
                self.report(node, "subset", f"{_construct(node.op)} is outside the C-translatable subset")
            self.expr(node.left)
            self.expr(node.right)
        elif isinstance(node, ast.UnaryOp):
            if isinstance(node.op, ast.Invert):
                self.report(node, "subset", "the ~ operator is outside the C-translatable subset")
            self.expr(node.operand)
        elif isinstance(node, ast.BoolOp):
            for value in node.values:
                self.expr(value)
        elif isinstance(node, ast.Compare):
            for op in node.ops:
                if not isinstance(op, _CMP_OPS):
                    self.report(
                        node,
                        "subset",
                        f"comparison with {_construct(op)} is outside the C-translatable subset",
                    )
            self.expr(node.left)
            for comparator in node.comparators:
                self.expr(comparator)
        elif isinstance(node, ast.IfExp):
            for part in (node.test, node.body, node.orelse):
                self.expr(part)
        elif isinstance(node, ast.Call):
            self.call(node)
        elif (
            isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "event"
        ):
            self.event_parameter(node)
        elif isinstance(node, ast.Attribute) and _base_name(node) == "event":
            self.report(
                node,
                "subset",
                f"reads {ast.unparse(node)}: the meta-events a sismic property statechart receives "
                "(event.event, event.state) are Python objects of another interpreter; C events carry "
                "int, float or bool parameters only",
            )
        else:
            self.forbid(node)

    def event_parameter(self, node: ast.Attribute) -> None:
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

    def call(self, node: ast.Call) -> None:
        func = node.func
        is_send = isinstance(func, ast.Name) and func.id == "send"
        if (node.keywords and not is_send) or any(isinstance(a, ast.Starred) for a in node.args):
            self.report(node, "subset", "calls take positional arguments only (send() also event parameters)")
        if isinstance(func, ast.Attribute):
            if isinstance(func.value, ast.Name) and func.value.id == "math" and func.attr in MATH_FUNCTIONS:
                self.use.uses_math = True
                self.arity(node, f"math.{func.attr}", MATH_FUNCTIONS[func.attr])
            else:
                self.report(
                    node,
                    "subset",
                    f"call of {ast.unparse(func)} is outside the C-translatable subset: a method of a "
                    "Python object in sismic's context, which a C controller does not have "
                    f"(math functions: {', '.join(MATH_FUNCTIONS)})",
                )
            return self.args(node)
        if not isinstance(func, ast.Name):
            self.report(node, "subset", f"call of {_construct(func)} is outside the C-translatable subset")
            return self.args(node)
        name = func.id
        if name in ("active", "send"):
            self.sismic_call(node, name)
            for keyword in node.keywords if name == "send" else ():
                if keyword.arg is None or keyword.arg in ("delay", "name") or keyword.arg.startswith("_"):
                    self.report(
                        node, "subset", "send() parameters are 'name=value' (not **, delay= or name=)"
                    )
                else:
                    self.expr(keyword.value)
            return None
        if name in ("after", "idle"):
            if self.role != "guard":
                self.report(node, "subset", f"{name}() is only available in guards")
            self.arity(node, name, 1)
        elif name == "abs":
            self.arity(node, name, 1)
        elif name in ("min", "max"):
            if len(node.args) < 2:
                self.report(node, "subset", f"{name}() needs at least 2 arguments")
        elif name in self.scope.navigation:
            self.use.called.add(name)
            arity = signature_arity(self.scope.navigation[name])
            if arity is not None:
                self.arity(node, name, arity)
        elif name == "print":
            self.report(
                node,
                "subset",
                "print() writes to Python's console, which a C controller does not have "
                "(send() an event for the host instead)",
            )
        else:
            known = ", ".join(sorted(self.scope.navigation)) or "(none registered)"
            self.report(
                node,
                "undeclared",
                f"call of unknown function {name!r} (allowed: abs, min, max, "
                f"math.<fn>, active, after, idle, send, navigation functions: {known})",
            )
        return self.args(node)

    def sismic_call(self, node: ast.Call, name: str) -> None:
        if name == "send" and self.role == "guard":
            self.report(node, "subset", "send() is only available in actions")
        arg = node.args[0] if len(node.args) == 1 else None
        if not (isinstance(arg, ast.Constant) and isinstance(arg.value, str)):
            self.report(node, "subset", f"{name}() takes exactly one string literal")
            return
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

    def arity(self, node: ast.Call, name: str, n: int) -> None:
        if len(node.args) != n:
            self.report(
                node, "call", f"{name}() takes {n} argument{'s' if n != 1 else ''}, got {len(node.args)}"
            )

    def args(self, node: ast.Call) -> None:
        for arg in node.args:
            self.expr(arg.value if isinstance(arg, ast.Starred) else arg)


def check_code(
    code: str,
    *,
    role: Role,
    element: str,
    file: str | None,
    line: int,
    scope: CodeScope,
    trigger: str | None = None,
) -> CodeUse:
    """Check one guard (``role="guard"``) or action against the subset and the Moore rule.

    :param element: the state or transition, e.g. ``transition Drive -> Test for Hill``; findings name
        ``element (role)``.
    :param line: YAML line of the code's first line; findings point at the offending code line.
    :param trigger: the event of the transition the code belongs to (``event.<parameter>`` needs one).
    :returns: the findings (empty when the code is fine) and the names it reads, assigns, calls, sends.
    """
    # leading blank lines would shift every finding's line
    line += len(code) - len(code.lstrip("\n")) if code.strip() else 0
    checker = _Checker(role=role, element=element, file=file, line=line, scope=scope, trigger=trigger)
    try:
        tree = ast.parse(code.strip(), mode="eval" if role == "guard" else "exec")
    except SyntaxError as exc:
        what = "an expression" if role == "guard" else "statements"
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
        checker.expr(tree.body)
    else:
        for stmt in cast(ast.Module, tree).body:  # mode="exec" parses to a Module
            checker.statement(stmt)
    return checker.use


def check_chart_code(model: ChartModel, *, navigation: Mapping[str, object]) -> tuple[list[Finding], CodeUse]:
    """Check every guard and action of ``model``; returns all findings and the merged name use."""
    scope = CodeScope(
        declarations=model.declarations,
        navigation=navigation,
        states=frozenset(model.states),
        events=model.events,
    )
    total = CodeUse()
    triggers = {
        (t.describe(), t.file, t.code_lines.get(r, t.line)): t.event
        for t in model.transitions
        for r in ("guard", "action")
    }
    for element, role, code, line, file in model.iter_code():
        trigger = triggers.get((element, file, line)) if role in ("guard", "action") else None
        use = check_code(
            code,
            role=role,  # type: ignore[arg-type]
            element=element,
            file=file,
            line=line,
            scope=scope,
            trigger=trigger,
        )
        total.findings += use.findings
        total.read |= use.read
        total.assigned |= use.assigned
        total.called |= use.called
        total.sent |= use.sent
        total.event_params |= use.event_params
        total.uses_math |= use.uses_math
    return total.findings, total
