"""Chart model → the context of the C core templates (``generator/templates/*.j2``).

Every ordering the C engine relies on is sismic 1.6.14's, computed from the model by
:mod:`statecharts.semantics` (pinned to sismic's own functions by ``tests/test_semantics_orders.py``),
so the generated code evaluates, exits and enters in exactly sismic's order
(``sismic/interpreter/default.py``):

- transition selection: eventless first, then the event's transitions; source states by depth
  (deepest first), then by name; per source, priority classes from high to low, guards in document
  order; an enabled transition ignores its source's ancestors (inner-first);
- exits of a transition: the active descendants of the child of the LCA, in reversed
  ``descendants_for`` order (sismic stores children in *reversed* document order), then that child;
- stabilisation: the active leaves by (-depth, name), the first unstable one is handled (final child
  of the root, history, orthogonal → children by name, compound → initial);
- deep history restores its memory sorted by (depth, name).

**Events** (documented mapping): an event named like a ``bool`` field of the inputs record arrives
when that field is non-zero in a tick: it is queued (input-record order) before the tick's macro step,
as sismic's ``queue(name)`` before ``execute_once()``; :func:`tick_events` gives the same list for a
Python driver. Any event can also be queued by the host with its typed parameters
(``hc_queue_<event>(c, ...)``, sismic's ``queue(name, **parameters)``; types inferred by
:mod:`statecharts.expressions`). ``send()`` events go to the internal queue, which is served first, and to
the step's outbox / the bound callback (sismic's ``bind()``).
"""

from __future__ import annotations

import math
import os
import re
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import statecharts.code as nodes
from generator.c_expressions import C_TYPES, CType, NameScope, Translator, c_int64, float_literal
from generator.c_layout import HC_MAX_ACTIVE, HC_MAX_FIRED
from generator.c_names import MAX_IDENTIFIER, c_string, comment, identifier
from hillclimb.errors import GenerationError
from statecharts import semantics
from statecharts.analysis.ranges import proven_ranges
from statecharts.analysis.translatable import translation_findings
from statecharts.interface import INPUTS, OUTPUTS
from statecharts.model import ChartModel, EventParameter, StateModel, TransitionModel
from statecharts.to_sismic import to_sismic

#: sismic evaluates after()/idle() on this clock: time = tick index × control period (SPEC §4: 15 ms).
DEFAULT_CONTROL_PERIOD = 0.015
#: capacity of each event queue (internal, external); an overflow drops the event and sets an error bit.
EVENT_QUEUE_SIZE = 16
#: events one macro step can send to the outbox; more set HC_CORE_OUTBOX_FULL (the callback sees all).
OUTBOX_SIZE = 16
#: conventional state names of the referee's phases (chart convention 6).
CLIMB_STATE, DONE_STATE, SEARCH_STATE = "Climb", "Done", "Search"
_KINDS = {
    "basic": "HC_BASIC",
    "compound": "HC_COMPOUND",
    "orthogonal": "HC_ORTHOGONAL",
    "final": "HC_FINAL",
    "shallow_history": "HC_SHALLOW_HISTORY",
    "deep_history": "HC_DEEP_HISTORY",
}
#: navigation function → (C function, extra leading arguments) of generator/c/navigation.h.
NAVIGATION_C: Mapping[str, tuple[str, str]] = {
    "mark_track": ("hc_nav_mark_track", "&(c)->nav, (c)->grid"),
    "mark_obstacle": ("hc_nav_mark_obstacle", "&(c)->nav, (c)->grid"),
    "choose_heading": ("hc_nav_choose_heading", "&(c)->nav, (c)->grid"),
    "hill_detected": ("hc_nav_hill_detected", "&(c)->nav"),
    "advance_x": ("hc_nav_advance_x", "&(c)->nav"),
    "advance_y": ("hc_nav_advance_y", "&(c)->nav"),
    "wrap180": ("hc_nav_wrap180", ""),
    "turn_direction": ("hc_nav_turn_direction", ""),
    "is_grid_heading": ("hc_nav_is_grid_heading", "&(c)->nav"),
}
_IMPURE_NAVIGATION = frozenset({"mark_track", "mark_obstacle"})
#: chart parameters hc_nav_setup() is bound to (runtime.navigation.BOUND_PARAMETERS), in its order.
NAVIGATION_PARAMETERS = (
    "GRID_CELLS",
    "CELL_SIZE",
    "N_DIRECTIONS",
    "SEARCH_DISTANCE",
    "OBSTACLE_DISTANCE",
    "HILL_THRESHOLD",
)


def tick_events(model: ChartModel, record: Mapping[str, Any]) -> list[str]:
    """Events of one tick for a Python driver: the chart's events named like a bool input that is
    non-zero in ``record``, in input-record order (what the C core queues before its macro step)."""
    return [name for name in INPUTS if name in model.events and INPUTS[name].type == "bool" and record[name]]


def _where(model: ChartModel, file: str, line: int) -> str:
    try:
        rel = os.path.relpath(file, start=Path(model.source).parent)
    except ValueError:
        rel = Path(file).name
    return comment(f"{rel}:{line}")


def _value_literal(value: object, ctype: CType, *, name: str, model: ChartModel) -> str:
    if ctype == "bool":
        return "1" if value else "0"
    if ctype == "int":
        return c_int64(int(value))  # type: ignore[call-overload]
    if isinstance(value, float) and math.isnan(value):
        raise GenerationError(f"declaration {name}: NaN has no C literal", file=model.source, field=name)
    return float_literal(float(value))  # type: ignore[arg-type]


def _max_leaves(model: ChartModel, name: str) -> int:
    """Most leaf states that can be active at once inside ``name`` (one per orthogonal region)."""
    state = model.states[name]
    kids = [k for k in state.children if not model.states[k].is_history]
    if state.kind == "orthogonal":
        return sum(_max_leaves(model, k) for k in kids)
    return max((_max_leaves(model, k) for k in kids), default=1)


def build_context(model: ChartModel, *, control_period: float = DEFAULT_CONTROL_PERIOD) -> dict[str, Any]:
    """Everything the templates need to write the core of ``model``.

    :raises GenerationError: a construct the generator cannot translate exactly (naming the element).
    """
    if not control_period > 0:
        raise GenerationError(f"control period must be > 0 s, got {control_period}", field="control_period")
    to_sismic(model)  # sismic validates the chart (initials, memories) as it will run it
    names = list(model.states)
    ids = {n: i for i, n in enumerate(names)}
    taken: set[str] = set()
    enum = {n: identifier(n, taken, prefix="HC_S_") for n in names}
    depth = {n: semantics.depth(model, n) for n in names}
    for finding in translation_findings(model):  # the rules `hillclimb check` reports (issue 10 item 1)
        if finding.severity == "error":
            message = f"{finding.element}: {finding.message}"
            raise GenerationError(message, file=finding.file, line=finding.line)
    # a history state without 'memory:' that the model check cannot prove is entered only after its
    # parent was exited: where sismic 1.6.14 raises (its memory is [None]), the C core sets
    # HC_CORE_NO_MEMORY and takes no step, like the other places where sismic raises.
    leaves = _max_leaves(model, model.root)
    if leaves > HC_MAX_ACTIVE:
        raise GenerationError(
            f"up to {leaves} leaf states can be active at once; hc_outputs_t reports at most "
            f"{HC_MAX_ACTIVE} (HC_MAX_ACTIVE)",
            file=model.source,
        )
    if leaves > HC_MAX_FIRED:
        raise GenerationError(
            f"up to {leaves} transitions can fire at once; at most {HC_MAX_FIRED}", file=model.source
        )

    events = sorted(model.events)
    ev_taken: set[str] = set()
    event_ids = {e: identifier(e, ev_taken, prefix="HC_EV_") for e in events}
    for e in events:
        if e in INPUTS and INPUTS[e].type != "bool":
            raise GenerationError(
                f"event {e!r} is named like the {INPUTS[e].type} input {e}; only bool inputs "
                "arrive as events",
                file=model.source,
                field=e,
            )

    scope, variables, parameters = _names(model, enum, event_ids)
    var_taken: set[str] = set()
    for v in variables:
        v["enum"] = identifier(v["member"], var_taken, prefix="HC_V_")
    navigation = _navigation(model, {n: e[0] for n, e in scope.names.items()})
    params, scope = _event_parameters(model, scope)
    records = _event_records(events, event_ids, params, scope)

    def translator(
        element: str, role: str, file: str, line: int, source: str | None = None, trigger: str | None = None
    ) -> Translator:
        return Translator(
            scope,
            element=element,
            role=role,
            file=file,
            line=line,
            source_state=None if source is None else enum[source],
            trigger=trigger,
        )

    has_targets = any(t.target is not None for t in model.transitions)
    # states are exited by transitions with a target, by history and by a final child of the root;
    # else exit code never runs and gets no function (no dead code)
    has_exits = has_targets or any(
        s.is_history or (s.kind == "final" and s.parent == model.root) for s in model.states.values()
    )
    fn_taken = {*enum.values(), *event_ids.values(), *(p["macro"] for p in parameters), *ENGINE_NAMES}
    states = []
    for n in names:
        s = model.states[n]
        entry_line, exit_line = s.code_lines.get("entry", s.line), s.code_lines.get("exit", s.line)
        entry = _code(translator(f"state {n}", "on entry", s.file, entry_line), s.on_entry,
                      model.tree("state", n, "entry"))
        exit_ = _code(translator(f"state {n}", "on exit", s.file, exit_line), s.on_exit,
                      model.tree("state", n, "exit"))
        code, fns = [], {}
        pieces = (("entry", entry, entry_line, s.on_entry), ("exit", exit_, exit_line, s.on_exit))
        for role, body, line, text in pieces:
            if body and (role == "entry" or has_exits):
                fns[role] = identifier(f"{enum[n][5:]}_{role}", fn_taken)
                code.append(_function(fns[role], comment(f"{n}, on {role}"), _where(model, s.file, line),
                                      text, body=body))
        states.append(
            dict(
                name=n,
                enum=enum[n],
                id=ids[n],
                string=c_string(n),
                kind=_KINDS[s.kind],
                where=_where(model, s.file, s.line),
                parent=enum[s.parent] if s.parent else "-1",
                depth=depth[n],
                children=[enum[k] for k in s.children],
                initial=enum[s.initial] if s.initial else None,
                memory=enum[s.memory] if s.memory else None,
                history=[
                    dict(id=enum[k], deep=model.states[k].kind == "deep_history")
                    for k in s.children
                    if model.states[k].is_history
                ],
                descendants=[enum[d] for d in model.descendants(n)],
                parallel=[enum[k] for k in sorted(s.children)] if s.kind == "orthogonal" else [],
                code=code,
                entry_fn=fns.get("entry"),
                exit_fn=fns.get("exit"),
                history_kind={"deep_history": "deep", "shallow_history": "shallow"}.get(s.kind),
                final_root=s.kind == "final" and s.parent == model.root,
            )
        )
    transitions = [_transition(model, t, enum, event_ids, translator, fn_taken) for t in model.transitions]
    by_source: dict[str, list[dict[str, Any]]] = {}
    for t, ctx in zip(model.transitions, transitions, strict=True):
        by_source.setdefault(t.source, []).append(ctx)
    selectors = [
        _selector(model, model.states[n], by_source[n], enum, fn_taken) for n in names if n in by_source
    ]
    calls = {
        node.func
        for key in model.code_keys()
        if (tree := model.code.get(key)) is not None
        for node in nodes.walk(tree)
        if isinstance(node, nodes.Call)
    }
    has_history = any(s.is_history for s in model.states.values())
    has_orthogonal = any(s.kind == "orthogonal" for s in model.states.values())

    return dict(
        chart=comment(model.name),
        source=comment(Path(model.source).name),
        description=comment(model.description),
        control_period=float_literal(control_period),
        queue_size=EVENT_QUEUE_SIZE,
        states=states,
        root=enum[model.root],
        transitions=transitions,
        selectors=selectors,
        select_order=[enum[n] for n in sorted(by_source, key=lambda n: (-depth[n], n))],
        stabilize_order=[enum[n] for n in sorted(names, key=lambda n: (-depth[n], n))],
        entry_order=[enum[n] for n in sorted(names, key=lambda n: (depth[n], n))],
        name_order=[enum[n] for n in sorted(names) if not model.states[n].is_history],
        events=records,
        event_params=[
            dict(
                event=event_ids[p.event],
                name=p.name,
                string=c_string(p.name),
                type=p.type,
                ctype=C_TYPES[p.type],
                member=scope.event_params[(p.event, p.name)][0],
                index=p.index,
                enum=_param_enum(scope, p),
            )
            for p in params
        ],
        sends=_sends(model),
        outbox_size=OUTBOX_SIZE,
        has_targets=has_targets,
        history_without_memory=any(s.is_history and s.memory is None for s in model.states.values()),
        input_events=[dict(field=e, id=event_ids[e]) for e in INPUTS if e in model.events],
        variables=variables,
        parameters=parameters,
        navigation=navigation,
        left=variables[0]["member"],
        right=variables[1]["member"],
        climb=enum.get(CLIMB_STATE),
        done=enum.get(DONE_STATE),
        search=enum.get(SEARCH_STATE),
        has_history=has_history,
        has_deep_history=any(s.kind == "deep_history" for s in model.states.values()),
        has_orthogonal=has_orthogonal,
        has_final_root=any(s["final_root"] for s in states),
        has_state_code=any(s["code"] for s in states),
        has_entry_code=any(s["entry_fn"] for s in states),
        has_exit_code=any(s["exit_fn"] for s in states),
        # states are exited by transitions with a target, by history and by a final child of the root
        has_exits=has_exits,
        has_actions=any(t["action_fn"] for t in transitions),
        uses_after="after" in calls,
        uses_idle="idle" in calls,
        uses_kind=has_orthogonal,
        uses_source="idle" in calls or has_orthogonal,
    )


def _names(
    model: ChartModel, enum: Mapping[str, str], event_ids: Mapping[str, str]
) -> tuple[NameScope, list, list]:
    """Name scope of the chart's code, the variables (struct members) and parameters (macros)."""
    names: dict[str, tuple[str, CType, bool]] = {}
    narrow: dict[str, str] = {}
    proven = proven_ranges(model)
    member_taken: set[str] = set()
    macro_taken: set[str] = set()
    variables: list[dict[str, Any]] = []
    parameters: list[dict[str, Any]] = []
    for out in OUTPUTS.values():  # outputs are context variables of sismic, 0 until an entry sets them
        member = identifier(out.name, member_taken)
        names[out.name] = (f"c->v.{member}", out.type, True)
        variables.append(
            dict(
                name=comment(out.name),
                string=c_string(out.name),
                member=member,
                ctype=C_TYPES[out.type],
                type=out.type,
                init="INT64_C(0)",
                comment="output, mm/s (Moore: set on entry)",
            )
        )
    for decl in model.declarations.values():
        if decl.name in OUTPUTS:
            raise GenerationError(
                f"declaration {decl.name} shadows an output", file=decl.file, line=decl.line
            )
        init = _value_literal(decl.value, decl.type, name=decl.name, model=model)
        if decl.kind == "parameter":
            macro = identifier(decl.name, macro_taken, prefix="PARAM_")
            names[decl.name] = (macro, decl.type, False)
            parameters.append(
                dict(
                    name=comment(decl.name),
                    macro=macro,
                    value=f"({init})",
                    type=decl.type,
                    comment=comment(f"{decl.type} {decl.comment}".strip()),
                )
            )
        else:
            member = identifier(decl.name, member_taken)
            names[decl.name] = (f"c->v.{member}", decl.type, True)
            ctype = C_TYPES[decl.type]
            if decl.name in proven and _int_type(*proven[decl.name]) != ctype:
                # an int whose declared range no assignment can leave (statecharts/analysis/ranges.py)
                ctype = narrow[decl.name] = _int_type(*proven[decl.name])
                init = str(int(decl.value))
            variables.append(
                dict(
                    name=comment(decl.name),
                    string=c_string(decl.name),
                    member=member,
                    ctype=ctype,
                    type=decl.type,
                    init=init,
                    comment=comment(decl.comment),
                )
            )
    for name, spec in INPUTS.items():
        if name in names:
            continue
        if spec.type == "bool":
            # the value as written (0/1 from the simulator and the stream parser), as the sismic adapter
            # copies it into the context: a flag is an int there
            names[name] = (f"in->{name}", "bool", False)
        elif spec.type == "int":
            # read as stored (int8_t .. int32_t, uint8_t, uint16_t: all promote to int exactly); the
            # translator widens arithmetic on it to int64_t
            names[name] = (f"in->{name}", "int", False)
            narrow[name] = "input"
        else:
            names[name] = (f"in->{name}", "float", False)
    from runtime.navigation import NAVIGATION_FUNCTIONS

    nav: dict[str, tuple[str, CType, bool]] = {}
    for fn in model.navigation_used:
        if fn not in NAVIGATION_C or fn not in NAVIGATION_FUNCTIONS:
            raise GenerationError(
                f"navigation function {fn}() has no C port in generator/c/navigation.h",
                file=model.source,
                field=fn,
            )
        sig = NAVIGATION_FUNCTIONS[fn]
        nav[fn] = (f"HC_CHART_{fn}", sig.returns, fn not in _IMPURE_NAVIGATION)  # type: ignore[assignment]
    scope = NameScope(names=names, states=dict(enum), events=dict(event_ids), navigation=nav, narrow=narrow)
    return scope, variables, parameters


#: the fixed-width C types a proven int range may be stored in, smallest first
_NARROW_TYPES = (("int8_t", 8), ("int16_t", 16), ("int32_t", 32))


def _int_type(lo: int, hi: int) -> str:
    """The smallest signed fixed-width type holding ``[lo, hi]`` (``int64_t`` when none of 8/16/32 bits
    does)."""
    for name, bits in _NARROW_TYPES:
        if -(2 ** (bits - 1)) <= lo and hi < 2 ** (bits - 1):
            return name
    return "int64_t"


def _navigation(model: ChartModel, macros: Mapping[str, str]) -> dict[str, Any] | None:
    """Bound parameters and call macros of the navigation functions the chart calls, or ``None``."""
    if not model.navigation_used:
        return None
    bound = {}
    for name in NAVIGATION_PARAMETERS:
        decl = model.declarations.get(name)
        if decl is None or decl.kind != "parameter" or decl.type == "bool":
            raise GenerationError(
                f"the navigation functions need parameter {name} declared in the preamble",
                file=model.source,
                field=name,
            )
        bound[name] = decl.value
    cells = int(bound["GRID_CELLS"])
    if not 1 <= cells <= 16384 or not float(bound["CELL_SIZE"]) > 0 or int(bound["N_DIRECTIONS"]) < 2:
        raise GenerationError(
            f"navigation parameters out of range (GRID_CELLS {cells} in [1, 16384], CELL_SIZE "
            "> 0, N_DIRECTIONS >= 2)",
            file=model.source,
            field="GRID_CELLS",
        )
    from runtime.navigation import NAVIGATION_FUNCTIONS

    calls = []
    for fn in sorted(model.navigation_used):
        cfn, lead = NAVIGATION_C[fn]
        args = [a for a, _t in NAVIGATION_FUNCTIONS[fn].args]
        params = ", ".join(["c", *args])
        inner = ", ".join([lead, *(f"({a})" for a in args)] if lead else [f"({a})" for a in args])
        calls.append(
            dict(
                name=fn,
                macro=f"HC_CHART_{fn}({params})",
                body=f"{cfn}({inner})",
                doc=comment(NAVIGATION_FUNCTIONS[fn].doc),
            )
        )
    casts = ("int32_t", "double", "int32_t", "double", "double", "double")  # hc_nav_setup's parameter types
    setup = ", ".join(f"({t}){macros[n]}" for t, n in zip(casts, NAVIGATION_PARAMETERS, strict=True))
    # optional RAY_MIN_FREE (runtime.navigation.OPTIONAL_PARAMETERS; its type and range are checked by
    # translation_findings before generation): absent, the thesis's ray score
    ray_min_free = f"(int32_t){macros['RAY_MIN_FREE']}" if "RAY_MIN_FREE" in model.declarations else None
    return dict(cells=cells, calls=calls, setup=setup, ray_min_free=ray_min_free)


def _code(translator: Translator, code: str | None, tree: nodes.Code | None) -> list[str]:
    """C lines of a piece of code, from its checked tree (``[]`` when the chart has no such code)."""
    return translator.statements(tree) if code else []


def _transition(
    model: ChartModel,
    t: TransitionModel,
    enum: Mapping[str, str],
    event_ids: Mapping[str, str],
    translator: Any,
    fn_taken: set[str],
) -> dict[str, Any]:
    exits: list[str] = []
    enters: list[str] = []
    if t.target is not None:  # sismic's _create_steps (statecharts/semantics.py, pinned to sismic)
        exits = [enum[d] for d in semantics.exited_by(model, t)]
        enters = [enum[e] for e in semantics.entered_by(model, t)]
    what = t.describe()
    guard_line = t.code_lines.get("guard", t.line)
    action_line = t.code_lines.get("action", t.line)
    guard = (
        _condition(
            translator(what, "guard", t.file, guard_line, t.source, t.event).guard(
                model.tree("transition", t.index, "guard")
            )
        )
        if t.guard
        else None
    )
    action = _code(
        translator(what, "action", t.file, action_line, t.source, t.event),
        t.action,
        model.tree("transition", t.index, "action"),
    )
    # StateSmith-like names: <source>__to__<target>, <source>__on_<event>__to__<target>, <source>__internal
    base = enum[t.source][5:] + (f"__on_{event_ids[t.event][6:]}" if t.event else "")
    base += f"__to__{enum[t.target][5:]}" if t.target else "__internal"
    name = _unique(base, fn_taken)
    title = comment(what)
    code = []
    if guard is not None:
        code.append(_function(f"{name}_guard", f"{title}, guard", _where(model, t.file, guard_line), t.guard,
                              expression=guard))
    if action:
        code.append(_function(f"{name}_action", f"{title}, action", _where(model, t.file, action_line),
                              t.action, body=action))
    return dict(
        id=t.index,
        enum=f"HC_T_{name}",
        code=code,
        guard_fn=f"{name}_guard" if guard is not None else None,
        action_fn=f"{name}_action" if action else None,
        label=comment(f"{t.label}" + (f" on {t.event}" if t.event else "")),
        string=c_string(t.label),
        where=_where(model, t.file, t.line),
        source=enum[t.source],
        target=enum[t.target] if t.target else "-1",
        event=event_ids[t.event] if t.event else "HC_NO_EVENT",
        priority=t.priority,
        guard=guard,
        action=action,
        exits=exits,
        enters=enters,
    )


def _selector(
    model: ChartModel,
    state: StateModel,
    transitions: list[dict[str, Any]],
    enum: Mapping[str, str],
    fn_taken: set[str],
) -> dict[str, Any]:
    """Per-state selection function: groups by event (eventless first), then priority classes (high first)."""
    groups = []
    for event in ["HC_NO_EVENT", *sorted({t["event"] for t in transitions} - {"HC_NO_EVENT"})]:
        members = [t for t in transitions if t["event"] == event]
        if not members:
            continue
        classes = [
            [t for t in members if t["priority"] == p]
            for p in sorted({t["priority"] for t in members}, reverse=True)
        ]
        groups.append(dict(event=event, classes=classes))
    guarded = any(t["guard"] for t in transitions)
    return dict(
        state=comment(state.name),
        where=_where(model, state.file, state.line),
        enum=enum[state.name],
        function=identifier(f"transitions_{enum[state.name][5:]}", fn_taken),
        groups=groups,
        unused=[] if guarded else ["(void)c;", "(void)in;"],
    )


#: functions and macros of hc_engine.h / hc_python_ops.h / the fixed part of hc_statechart.c that a
#: chart-derived name must not take (chart names get suffixes, so only a same-named state could clash)
ENGINE_NAMES = frozenset(
    (  # noqa: SIM905 - one word per C name reads better as text
        "hc_queue_push hc_peek_event hc_consume_event hc_send hc_is_ancestor hc_any_active "
        "hc_check_selection hc_remember_shallow hc_remember_deep hc_wheel hc_code_fn hc_select_fn "
        "hc_on_entry hc_on_exit hc_action hc_transitions_of hc_select_transitions hc_exit hc_enter "
        "hc_apply_transition hc_stabilization_step hc_stabilize hc_update_phase HC_T_NONE HC_NO_EVENT"
    ).split()
)


def _unique(base: str, taken: set[str]) -> str:
    """``base`` (joined from identifiers, so valid C; its ``__`` separators kept, which
    :func:`~generator.c_names.identifier` would squeeze) made unique in ``taken`` together with its
    ``_guard``/``_action`` functions; a long one is shortened by ``identifier``."""
    if base[0].isdigit():  # a state named "1st"
        base = "n" + base
    if len(base) > MAX_IDENTIFIER - 10:  # room for HC_T_ / _action and a clash suffix
        base = identifier(base, set(), prefix="")[: MAX_IDENTIFIER - 10]
    name, k = base, 2
    while {name, f"{name}_guard", f"{name}_action", f"HC_T_{name}"} & taken:
        name, k = f"{base}_{k}", k + 1
    taken |= {name, f"{name}_guard", f"{name}_action", f"HC_T_{name}"}
    return name


def _function(
    name: str, title: str, where: str, source: str | None, *, body: list[str] | None = None,
    expression: str | None = None,
) -> dict[str, Any]:
    """A named C function of the chart's code: the YAML line and the code as written (every line through
    :func:`~generator.c_names.comment`), its translation, and ``(void)`` for the parameters it does not
    read (``-Wunused-parameter``)."""
    text = "\n".join(body or []) + (expression or "")
    # navigation functions without a bound instance take ``c`` in the macro only
    text = re.sub(r"HC_CHART_(?:wrap180|turn_direction)\(c\b", "(", text)
    unused = [f"(void){p};" for p in ("c", "in") if not re.search(rf"\b{p}\b", text)]
    impure = any(f"HC_CHART_{fn}" in text for fn in _IMPURE_NAVIGATION)
    return dict(
        function=name,
        title=title,
        where=where,
        doc=[comment(line.rstrip()) for line in (source or "").strip("\n").splitlines() if line.strip()],
        kind="guard" if expression is not None else "code",
        expression=expression,
        body=body or [],
        unused=unused,
        const=expression is not None and not impure,
    )


def _condition(code: str) -> str:
    """A guard's C text for ``if (...)``: one pair of outer parentheses less (clang's -Wparentheses-equality
    rejects ``if ((a == b))`` under -Werror)."""
    if not (code.startswith("(") and code.endswith(")")):
        return code
    depth = 0
    for i, ch in enumerate(code):
        depth += {"(": 1, ")": -1}.get(ch, 0)
        if depth == 0 and i < len(code) - 1:
            return code  # the first parenthesis closes before the end: not an outer pair
    return code[1:-1]


def _sends(model: ChartModel) -> bool:
    """Whether any code of the chart calls ``send()`` (else the core has no hc_send: -Werror)."""
    return any(
        isinstance(node, nodes.Call) and node.func == "send"
        for key in model.code_keys()
        if (tree := model.code.get(key)) is not None
        for node in nodes.walk(tree)
    )


def _event_parameters(model: ChartModel, scope: NameScope) -> tuple[list[EventParameter], NameScope]:
    """The typed event parameters (inferred by the code checks, :attr:`ChartModel.event_parameters`;
    an untypable or conflicting one is a ``check`` error that :func:`build_context` has refused) and the
    scope that can read them."""
    params = list(model.event_parameters)
    taken: dict[str, set[str]] = {}
    members: dict[str, str] = {}
    event_taken: set[str] = set()
    mapping: dict[tuple[str, str], tuple[str, CType]] = {}
    for p in params:
        if p.event not in members:
            members[p.event] = identifier(p.event, event_taken)
        field = identifier(p.name, taken.setdefault(p.event, {"hc_queued"}))  # the local of hc_queue_<event>
        mapping[(p.event, p.name)] = (f"{members[p.event]}.{field}", p.type)
    return params, NameScope(
        names=scope.names,
        states=scope.states,
        events=scope.events,
        navigation=scope.navigation,
        event_params=mapping,
        narrow=scope.narrow,
    )


def _param_enum(scope: NameScope, p: EventParameter) -> str:
    """C id of an event parameter: ``HC_P_<event>_<parameter>`` (the record member's names, unique)."""
    return "HC_P_" + scope.event_params[(p.event, p.name)][0].replace(".", "__")


def _event_records(
    events: list[str], event_ids: Mapping[str, str], params: list[EventParameter], scope: NameScope
) -> list[dict[str, Any]]:
    """Per event: its C id, name, queue function and typed parameters (the record's union member)."""
    taken: set[str] = {"hc_queue_values", "hc_queue_push"}  # the fixed API
    out = []
    for e in events:
        own = [p for p in params if p.event == e]
        member = scope.event_params[(e, own[0].name)][0].split(".")[0] if own else None
        out.append(
            dict(
                name=e,
                id=event_ids[e],
                string=c_string(e),
                comment=comment(e),
                function=identifier(e, taken, prefix="hc_queue_"),
                member=member,
                params=[
                    dict(
                        name=p.name,
                        field=scope.event_params[(e, p.name)][0].split(".")[1],
                        ctype=C_TYPES[p.type],
                        type=p.type,
                        index=p.index,
                        enum=_param_enum(scope, p),
                    )
                    for p in own
                ],
            )
        )
    return out
