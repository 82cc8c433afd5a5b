"""Structural checks on the state graph (networkx): initials, reachability, traps, history, names.

The graph has two nodes per state: ``("in", S)`` (S is being entered) and ``("at", S)`` (S is active).
Entering S activates it and, for a compound state, enters its initial (all regions of an orthogonal
state; a history state's memory or its parent's initial). An active state lets its transitions fire
and keeps its parent active (an enclosing state's transitions fire from any descendant, sismic's
inner-first semantics, SPEC §2). A state is reachable when ``("at", S)`` is reachable from
``("in", root)``; a basic state is a trap when no final state is reachable from ``("at", S)``.
"""

from __future__ import annotations

import ast
from collections.abc import Iterable

import networkx as nx

import statecharts.code as nodes
from statecharts.model import ChartModel, Finding


def state_graph(model: ChartModel) -> nx.DiGraph:
    """The entered/active graph described in the module docstring."""
    g = nx.DiGraph()
    for s in model.states.values():
        g.add_edge(("in", s.name), ("at", s.name))
        if s.parent is not None:
            g.add_edge(("at", s.name), ("at", s.parent))
        if s.kind == "compound" and s.initial in model.states:
            g.add_edge(("in", s.name), ("in", s.initial))
        elif s.kind == "orthogonal":
            for child in s.children:
                g.add_edge(("in", s.name), ("in", child))
        elif s.is_history and s.parent is not None:
            parent = model.states[s.parent]
            default = s.memory or parent.initial
            if default in model.states:
                g.add_edge(("in", s.name), ("in", default))
    for t in model.transitions:
        if t.target is not None:
            g.add_edge(("at", t.source), ("in", t.target))
    return g


def structure_findings(model: ChartModel) -> list[Finding]:
    """Bad initials and history memories (errors: sismic refuses the chart), compound states entered
    with no initial, unreachable states, trap states, unused history states (warnings: sismic and the
    C run such charts)."""
    findings: list[Finding] = []
    g = state_graph(model)
    reached = nx.descendants(g, ("in", model.root)) | {("in", model.root)}
    for s in model.states.values():
        if s.kind == "compound" and s.initial is None:
            if ("in", s.name) in reached:
                # sismic's stabilisation enters nothing then: the compound stays a leaf of the configuration
                findings.append(
                    Finding(
                        "initial",
                        "warning",
                        f"state {s.name}",
                        s.file,
                        s.line,
                        "compound state has no 'initial' but can be entered as a whole; sismic then "
                        f"stays in it with none of its children ({', '.join(s.children)}) active",
                    )
                )
        elif s.kind == "compound" and s.initial not in s.children:
            findings.append(
                Finding(
                    "initial",
                    "error",
                    f"state {s.name}",
                    s.file,
                    s.line,
                    f"initial {s.initial!r} is not one of its children ({', '.join(s.children)})",
                )
            )
        if s.is_history and s.memory is not None and s.parent is not None:
            siblings = model.states[s.parent].children
            if s.memory not in siblings:
                findings.append(
                    Finding(
                        "initial",
                        "error",
                        f"state {s.name}",
                        s.file,
                        s.line,
                        f"memory {s.memory!r} is not a state of {s.parent}",
                    )
                )
    for s in model.states.values():
        if ("at", s.name) not in reached and not s.is_history:
            findings.append(
                Finding(
                    "unreachable",
                    "warning",
                    f"state {s.name}",
                    s.file,
                    s.line,
                    "unreachable from the initial configuration",
                )
            )
    finals = {("at", s.name) for s in model.states.values() if s.kind == "final"}
    if not finals:
        # a reactive chart (no final state) runs forever by design: one note for the chart, not per state
        root = model.states[model.root]
        findings.append(
            Finding(
                "trap",
                "warning",
                f"state {root.name}",
                root.file,
                root.line,
                "no final state can be reached (the chart has no final state: it is reactive)",
            )
        )
    else:
        for s in model.states.values():
            if s.kind != "basic" or ("at", s.name) not in reached:
                continue
            if not finals & nx.descendants(g, ("at", s.name)):
                findings.append(
                    Finding(
                        "trap",
                        "warning",
                        f"state {s.name}",
                        s.file,
                        s.line,
                        "trap state: no final state can be reached from it",
                    )
                )
    targets = {t.target for t in model.transitions}
    for s in model.states.values():
        if s.is_history and s.name not in targets:
            findings.append(
                Finding(
                    "history",
                    "warning",
                    f"state {s.name}",
                    s.file,
                    s.line,
                    "history state is never re-entered (no transition targets it)",
                )
            )
    return findings


def _rejected_names(code: str, role: str) -> set[str]:
    """Names in code the checker rejected (no tree): an error is reported for it already; its names
    still count as used, so no misleading 'unused' warning follows."""
    try:
        parsed = ast.parse(code.strip(), mode="exec" if role in ("action", "entry", "exit") else "eval")
    except SyntaxError:
        return set()
    return {n.id for n in ast.walk(parsed) if isinstance(n, ast.Name)}


def usage_findings(model: ChartModel, *, bound: Iterable[str] = ()) -> list[Finding]:
    """Declared names that no code reads or assigns (warnings); assigned-but-never-read variables.

    Reads the typed trees of the chart's code (:attr:`ChartModel.code`), contracts included.

    :param bound: parameters used implicitly (bound into the navigation functions).
    """
    read: set[str] = set()
    assigned: set[str] = set()
    for tree in model.code.values():
        for node in nodes.walk(tree):
            if isinstance(node, (nodes.Name, nodes.Old)):
                read.add(node.id)
            elif isinstance(node, nodes.Assign):
                assigned.add(node.target)
                if node.op is not None:
                    read.add(node.target)
    pieces = zip(model.code_keys(), model.iter_code(), strict=True)
    contracts = zip(model.contract_keys(), model.iter_contracts(), strict=True)
    for key, (_element, role, code, _line, _file) in (*pieces, *contracts):
        if key not in model.code:
            read |= _rejected_names(code, role)
    bound = set(bound) if model.navigation_used else set()
    findings = []
    for d in model.declarations.values():
        if d.name in read or d.name in bound:
            continue
        if d.name in assigned:
            findings.append(
                Finding(
                    "unused",
                    "warning",
                    f"declaration {d.name}",
                    d.file,
                    d.line,
                    f"{d.kind} {d.name} is assigned but never read",
                )
            )
        else:
            findings.append(
                Finding(
                    "unused",
                    "warning",
                    f"declaration {d.name}",
                    d.file,
                    d.line,
                    f"{d.kind} {d.name} is declared but never used",
                )
            )
    return findings
