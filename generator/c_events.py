"""Typed event parameters for the C core: sismic's ``send('floorSelected', floor=4)`` and ``event.floor``.

A sismic event carries any Python keyword parameters; a C event carries a fixed, typed record. A chart
does not declare the parameter types: they are **inferred** (documented in docs and the README):

1. ``send('E', p=value)`` anywhere in the chart gives ``E.p`` the type of ``value`` (a literal, a declared
   variable or parameter, an input, any expression of the subset, or another event's parameter);
2. ``name = event.p`` (a plain assignment to a declared variable or output) in the action of a
   transition on ``E`` gives ``E.p`` the type of ``name``.

Every ``event.p`` a guard or action reads must get a type this way (else :class:`GenerationError`: the
C record would have a field of unknown type); two rules giving different types are refused (C cannot
hold both); every ``send('E', ...)`` must pass the same parameter names, so that C never delivers a
zero where sismic would raise ``AttributeError``. Parameters a chart never sends are queued by the host
(:c:func:`hc_queue_<event>`), the way sismic's ``Interpreter.queue(name, **parameters)`` is called.
"""

from __future__ import annotations

import ast
from collections.abc import Callable, Iterator
from dataclasses import dataclass

from generator.c_expressions import CType
from hillclimb.errors import GenerationError
from statecharts.model import ChartModel


@dataclass(frozen=True)
class EventParameter:
    """One typed parameter of one event.

    :ivar event: the event's name; :ivar name: the parameter's name (a Python identifier).
    :ivar type: its chart type; :ivar index: its id in the C tables (sorted by event, then name).
    :ivar file, line: where its type was inferred from.
    """

    event: str
    name: str
    type: CType
    index: int
    file: str
    line: int


@dataclass(frozen=True)
class _Use:
    """One ``send`` call or ``event.p`` read in the chart's code."""

    node: ast.AST
    trigger: str | None
    file: str
    line: int
    element: str


def _walk(model: ChartModel) -> Iterator[tuple[ast.AST, str | None, str, int, str]]:
    """Every node of every piece of code with the triggering event of its transition (if any)."""
    triggers = {
        (t.describe(), t.file, t.code_lines.get(r, t.line)): t.event
        for t in model.transitions
        for r in ("guard", "action")
    }
    for element, role, code, line, file in model.iter_code():
        trigger = triggers.get((element, file, line)) if role in ("guard", "action") else None
        first = line + len(code) - len(code.lstrip("\n")) if code.strip() else line
        try:
            tree = ast.parse(code.strip(), mode="eval" if role == "guard" else "exec")
        except SyntaxError:
            continue  # the loader has reported it
        for node in ast.walk(tree):
            yield node, trigger, file, first + getattr(node, "lineno", 1) - 1, element


def _is_event_read(node: ast.AST) -> bool:
    return isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id == "event"


def _sent_values(sends: list[_Use]) -> Iterator[tuple[_Use, str, ast.keyword]]:
    """``(use, event, keyword)`` of every ``name=value`` of every ``send('event', ...)``."""
    for use in sends:
        call = use.node
        assert isinstance(call, ast.Call)
        arg = call.args[0] if call.args else None
        if isinstance(arg, ast.Constant) and isinstance(arg.value, str):
            for keyword in call.keywords:
                if keyword.arg is not None:
                    yield use, arg.value, keyword


def event_parameters(
    model: ChartModel,
    *,
    name_type: Callable[[str], CType | None],
    expr_type: Callable[[ast.expr, str | None, dict[tuple[str, str], CType]], CType | None],
) -> list[EventParameter]:
    """The typed parameters of every event of ``model``, sorted by (event, name).

    :param name_type: chart type of an assignable name (variable or output), ``None`` if not one.
    :param expr_type: type of an expression in a transition on an event (``None`` while it reads an
        event parameter whose type is not known yet), given the types known so far.
    :raises GenerationError: a parameter whose type cannot be inferred, conflicting types, or sends of
        one event with different parameter names.
    """
    sends: list[_Use] = []
    reads: list[_Use] = []
    assigned: list[tuple[_Use, str]] = []
    for node, trigger, file, line, element in _walk(model):
        use = _Use(node, trigger, file, line, element)
        if isinstance(node, ast.Call) and isinstance(node.func, ast.Name) and node.func.id == "send":
            sends.append(use)
        elif _is_event_read(node) and trigger is not None:
            reads.append(use)
        elif (
            isinstance(node, ast.Assign)
            and len(node.targets) == 1
            and isinstance(node.targets[0], ast.Name)
            and _is_event_read(node.value)
            and trigger is not None
        ):
            assigned.append((use, node.targets[0].id))

    known: dict[tuple[str, str], tuple[CType, str, int]] = {}

    def learn(key: tuple[str, str], ctype: CType, use: _Use) -> bool:
        have = known.get(key)
        if have is None:
            known[key] = (ctype, use.file, use.line)
            return True
        if have[0] != ctype:
            raise GenerationError(
                f"{use.element}: event parameter {key[0]}.{key[1]} is a {ctype} here but a {have[0]} at "
                f"{have[1]}:{have[2]}; a C event field has one type",
                file=use.file,
                line=use.line,
            )
        return False

    names: dict[str, tuple[frozenset[str], _Use]] = {}
    for use in sends:
        call = use.node
        assert isinstance(call, ast.Call)
        arg = call.args[0] if call.args else None
        if not (isinstance(arg, ast.Constant) and isinstance(arg.value, str)):
            continue  # the loader has reported it
        given = frozenset(k.arg for k in call.keywords if k.arg)
        first = names.setdefault(arg.value, (given, use))
        if first[0] != given:
            raise GenerationError(
                f"{use.element}: send({arg.value!r}) passes {sorted(given) or 'no parameters'} but "
                f"{first[1].file}:{first[1].line} passes {sorted(first[0]) or 'none'}; C events of one "
                "name have one record",
                file=use.file,
                line=use.line,
            )

    for use, target in assigned:  # rule 2
        value = use.node.value  # type: ignore[attr-defined]
        ctype = name_type(target)
        if ctype is not None:
            learn((use.trigger, value.attr), ctype, use)  # type: ignore[arg-type]

    changed = True
    while changed:  # rule 1, to a fixpoint (a sent value may be another event's parameter)
        changed = False
        for use, event, keyword in _sent_values(sends):
            ctype = expr_type(keyword.value, use.trigger, {k: v[0] for k, v in known.items()})
            if ctype is not None:
                changed |= learn((event, keyword.arg), ctype, use)  # type: ignore[arg-type]
    for use, event, keyword in _sent_values(sends):
        if (event, keyword.arg) not in known:
            raise GenerationError(
                f"{use.element}: the type of parameter {keyword.arg} of send({event!r}) cannot be "
                "inferred (it must be an int, float or bool expression of the chart)",
                file=use.file,
                line=use.line,
            )
    for use in reads:
        node = use.node
        assert isinstance(node, ast.Attribute)
        if (use.trigger, node.attr) not in known:
            raise GenerationError(
                f"{use.element}: reads event.{node.attr}, whose C type cannot be inferred: assign it to a "
                f"declared variable ('name = event.{node.attr}') or send {use.trigger!r} with "
                f"{node.attr}=<int|float|bool value> somewhere in the chart",
                file=use.file,
                line=use.line,
            )
    keys = sorted(known)
    return [
        EventParameter(
            event=e, name=p, type=known[(e, p)][0], index=i, file=known[(e, p)][1], line=known[(e, p)][2]
        )
        for i, (e, p) in enumerate(keys)
    ]
