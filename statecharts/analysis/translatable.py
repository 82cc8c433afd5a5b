"""C-translatability: what the C generator refuses although sismic would run the chart (issue 10 item 1).

``hillclimb check`` reports these findings (as errors) and :func:`generator.codegen.build_context`
refuses the chart on the first of them, so ``check`` exit 0 ⇔ ``generate`` succeeds. The rules on single
pieces of code (an assignment that would change a variable's type, ``math.hypot``, operands evaluated
twice) are found by the code checker (:mod:`statecharts.expressions`, findings of kind ``c``); this
module adds the rules on the whole chart:

- a history state without ``memory:`` is accepted silently when a model check proves it is only
  entered after its parent was exited (then sismic always has a memory to restore); else it is
  accepted with a warning: where sismic 1.6.14 raises entering it (``_memory.get(name, [None])``), the
  C core sets ``HC_CORE_NO_MEMORY`` and takes no step (the differential test compares both);
- at most :data:`MAX_ACTIVE_LEAVES` leaf states active at once (the C outputs report that many);
- an event may not be named like a non-``bool`` interface input (only flags arrive as events);
- a declaration may not shadow an interface output;
- a chart that calls navigation functions declares the parameters the C grid is set up with.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import networkx as nx

from statecharts.analysis.structure import state_graph
from statecharts.expressions import check_chart_code
from statecharts.interface import INPUTS, OUTPUTS
from statecharts.loader import default_navigation
from statecharts.model import ChartModel, Finding, TransitionModel
from statecharts.semantics import lca

#: leaf states the generated C reports per step (``HC_MAX_ACTIVE`` of generator/c_layout.py).
MAX_ACTIVE_LEAVES = 4
#: ranges the C grid accepts for the navigation parameters (generator/c/navigation.h).
GRID_CELLS_MAX = 16384
#: largest RAY_MIN_FREE (HC_NAV_MAX_REACH: a ray has no more cells; runtime.navigation checks it too)
RAY_MIN_FREE_MAX = 1_000_000


def _bound_parameters() -> tuple[str, ...]:
    try:
        from runtime.navigation import BOUND_PARAMETERS
    except ImportError:
        return ()
    return tuple(BOUND_PARAMETERS)


def max_leaves(model: ChartModel, name: str) -> int:
    """Most leaf states that can be active at once inside ``name`` (one per orthogonal region)."""
    state = model.states[name]
    kids = [k for k in state.children if not model.states[k].is_history]
    if state.kind == "orthogonal":
        return sum(max_leaves(model, k) for k in kids)
    return max((max_leaves(model, k) for k in kids), default=1)


def exits(model: ChartModel, t: TransitionModel, state: str) -> bool:
    """Taking ``t`` certainly exits ``state``: ``state`` is active whenever ``t`` can fire (it is the
    source or encloses it) and lies below the transition's LCA."""
    if t.target is None or (t.source != state and state not in model.ancestors(t.source)):
        return False
    top = lca(model, t.source, t.target)
    return top is None or top in model.ancestors(state)


def history_entered_only_after_exit(model: ChartModel, history: str) -> bool:
    """Model check: every way into ``history`` goes through an exit of its parent.

    On the over-approximating entered/active graph (:func:`state_graph`, guards ignored), remove the
    transitions that certainly exit the parent; if the history's entry is then unreachable from the
    initial configuration, every run exits the parent (saving sismic's memory) before entering it.
    """
    parent = model.states[history].parent
    if parent is None:
        return False
    g = state_graph(model)
    for t in model.transitions:
        if t.target is not None and exits(model, t, parent):
            edge = (("at", t.source), ("in", t.target))
            # another transition may give the same edge without exiting the parent: keep it then
            same = [u for u in model.transitions_from(t.source) if u.target == t.target]
            if g.has_edge(*edge) and all(exits(model, u, parent) for u in same):
                g.remove_edge(*edge)
    return not nx.has_path(g, ("in", model.root), ("in", history))


def _navigation_findings(model: ChartModel, bound: Iterable[str]) -> list[Finding]:
    if not model.navigation_used:
        return []
    findings: list[Finding] = []
    values: dict[str, float] = {}
    missing = []
    for name in bound:
        decl = model.declarations.get(name)
        if decl is None or decl.kind != "parameter" or decl.type == "bool":
            missing.append(name)
        else:
            values[name] = float(decl.value)
    if missing:
        findings.append(
            Finding(
                "c",
                "error",
                "preamble",
                model.source,
                None,
                f"the navigation functions ({', '.join(sorted(model.navigation_used))}) need the number "
                f"parameter(s) {', '.join(missing)} declared in the preamble (they set up the C grid)",
            )
        )
    cells, size, directions = (values.get(n) for n in ("GRID_CELLS", "CELL_SIZE", "N_DIRECTIONS"))
    if cells is not None and size is not None and directions is not None and not (
        1 <= cells <= GRID_CELLS_MAX and size > 0 and directions >= 2
    ):
        findings.append(
            Finding(
                "c",
                "error",
                "preamble",
                model.source,
                None,
                f"navigation parameters out of range (GRID_CELLS {int(cells)} in [1, {GRID_CELLS_MAX}], "
                f"CELL_SIZE {size:g} > 0, N_DIRECTIONS {int(directions)} >= 2)",
            )
        )
    decl = model.declarations.get("RAY_MIN_FREE")  # optional (runtime.navigation.OPTIONAL_PARAMETERS)
    if decl is not None and (decl.kind != "parameter" or decl.type != "int"
                             or not 0 <= int(decl.value) <= RAY_MIN_FREE_MAX):
        findings.append(
            Finding("c", "error", "preamble", model.source, decl.line,
                    f"RAY_MIN_FREE must be an int parameter in [0, {RAY_MIN_FREE_MAX}] (it sets up the C "
                    f"grid's ray score), found {decl.type} {decl.value!r}")
        )
    return findings


def c_findings(model: ChartModel) -> list[Finding]:
    """The chart-level rules of the C translation (module docstring), as errors."""
    findings: list[Finding] = []
    for s in model.states.values():
        if s.is_history and s.memory is None and not history_entered_only_after_exit(model, s.name):
            findings.append(
                Finding(
                    "c",
                    "warning",
                    f"state {s.name}",
                    s.file,
                    s.line,
                    f"history state without 'memory:' can be entered before {s.parent} was ever "
                    "exited, where sismic 1.6.14 fails (no memory to restore) and the C core sets "
                    "HC_CORE_NO_MEMORY; give it 'memory: <state>'",
                )
            )
    leaves = max_leaves(model, model.root)
    root = model.states[model.root]
    if leaves > MAX_ACTIVE_LEAVES:
        findings.append(
            Finding(
                "c",
                "error",
                f"state {model.root}",
                root.file,
                root.line,
                f"up to {leaves} leaf states can be active at once; the generated C reports at most "
                f"{MAX_ACTIVE_LEAVES} (HC_MAX_ACTIVE)",
            )
        )
    for e in sorted(model.events):
        if e in INPUTS and INPUTS[e].type != "bool":
            first = next((t for t in model.transitions if t.event == e), None)
            findings.append(
                Finding(
                    "c",
                    "error",
                    f"event {e}",
                    first.file if first else model.source,
                    first.line if first else None,
                    f"event {e!r} is named like the {INPUTS[e].type} input {e}; only bool inputs "
                    "arrive as events",
                )
            )
    for d in model.declarations.values():
        if d.name in OUTPUTS:
            findings.append(
                Finding("c", "error", f"declaration {d.name}", d.file, d.line, "shadows an interface output")
            )
    return findings + _navigation_findings(model, _bound_parameters())


def translation_findings(
    model: ChartModel, *, navigation: Mapping[str, object] | None = None
) -> list[Finding]:
    """The C translation's findings on a loaded chart: the code rules of kind ``c`` and
    :func:`c_findings`, in chart order; ``generate`` refuses the errors among them."""
    navigation = default_navigation() if navigation is None else navigation
    code, _use = check_chart_code(model, navigation=navigation)
    return [f for f in code if f.kind == "c"] + c_findings(model)
