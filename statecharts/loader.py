"""Load a sismic YAML statechart into a :class:`~statecharts.model.ChartModel`.

:func:`load_chart` parses with ruamel.yaml (keeping line numbers), validates the structure of sismic's
format (unknown keys are errors naming the line; the project's ``include`` is the one addition,
chart convention 5), composes includes, parses the typed preamble (convention 2), applies ``--param``
overrides and checks every guard/action against the C-translatable subset and the Moore rule
(:mod:`statecharts.expressions`). Every problem is one :class:`~hillclimb.errors.ChartError` (or
:class:`~hillclimb.errors.ParameterError`) naming file and line.

sismic is pinned ``>= 1.6.14``. Note that sismic 1.6.14 reports ``sismic.__version__ == "1.6.11"``:
read the version with ``importlib.metadata.version("sismic")``. Its BDD step patterns changed in
1.6.12+ (steps written for older releases may not match).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

from ruamel.yaml.comments import CommentedMap

from hillclimb.errors import ChartError
from statecharts.declarations import apply_params, merge_declarations, parse_preamble
from statecharts.expressions import check_chart_code, contract_findings
from statecharts.interface import INPUTS, OUTPUTS
from statecharts.model import (
    ChartModel,
    Contracts,
    Declaration,
    EventParameter,
    Finding,
    StateKind,
    StateModel,
    TransitionModel,
)
from statecharts.yaml_source import (
    check_name,
    check_state_limits,
    checked_mapping,
    code_line,
    include_path,
    read_contracts,
    read_yaml,
    scalar_text,
    sequence,
    yaml_line,
)

CHART_KEYS = ("name", "description", "preamble", "root state")
STATE_KEYS = (
    "name",
    "type",
    "on entry",
    "on exit",
    "transitions",
    "contract",
    "initial",
    "states",
    "parallel states",
    "memory",
    "include",
)
TRANSITION_KEYS = ("target", "event", "guard", "action", "priority", "contract")
_TYPES: dict[str, StateKind] = {
    "final": "final",
    "shallow history": "shallow_history",
    "deep history": "deep_history",
}
_PRIORITIES = {"high": 1, "low": -1}
#: keys an including state may not carry: its content comes from the included root (convention 5).
_REPLACED_BY_INCLUDE = ("type", "initial", "states", "parallel states", "memory")


def default_navigation() -> Mapping[str, object]:
    """``runtime.navigation.NAVIGATION_FUNCTIONS`` when that module exists, else no functions."""
    try:
        from runtime.navigation import NAVIGATION_FUNCTIONS
    except ImportError:
        return {}
    return NAVIGATION_FUNCTIONS


@dataclass
class _Build:
    """Mutable state while composing one chart."""

    top: Path
    states: list[StateModel] = field(default_factory=list)
    transitions: list[dict] = field(default_factory=list)
    declarations: dict[str, Declaration] = field(default_factory=dict)
    names: dict[str, tuple[str, int]] = field(default_factory=dict)
    #: per included file, the written root name → the including state's name (targets are renamed).
    aliases: dict[str, dict[str, str]] = field(default_factory=dict)
    including: tuple[Path, ...] = ()
    lenient: bool = False
    #: nesting level of each state added so far (the root is 1), for the limits of issue 12 item 7
    depths: dict[str, int] = field(default_factory=dict)
    #: problems collected instead of raised (``lenient``), see :attr:`ChartModel.load_findings`.
    findings: list[Finding] = field(default_factory=list)


def _chart_root(path: Path, build: _Build) -> tuple[CommentedMap, CommentedMap]:
    """Read a chart file: its ``statechart`` mapping and root state; merges its declarations."""
    data = read_yaml(path)
    top = checked_mapping(data, "chart", file=path, line=1, keys=("statechart",))
    if "statechart" not in top:
        raise ChartError("chart: missing top-level key 'statechart'", file=path, line=1)
    chart = checked_mapping(
        top["statechart"], "statechart", file=path, line=yaml_line(top, "statechart"), keys=CHART_KEYS
    )
    for key in ("name", "root state"):
        if key not in chart:
            raise ChartError(f"statechart: missing key {key!r}", file=path, line=yaml_line(chart))
    check_name(str(chart["name"]), "statechart", file=path, line=yaml_line(chart, "name"))
    preamble = scalar_text(chart, "preamble", "statechart", file=path)
    if preamble is not None:
        decls = parse_preamble(
            chart["preamble"],
            file=str(path),
            line=code_line(chart, "preamble"),
            findings=build.findings if build.lenient else None,
        )
        merge_declarations(build.declarations, decls)
    return chart, chart["root state"]


def _state(
    node: object,
    *,
    parent: str | None,
    file: Path,
    line: int,
    build: _Build,
    name: str | None = None,
    own: CommentedMap | None = None,
) -> str:
    """Add the state at ``node`` (and its descendants) to ``build``; returns its name.

    ``name``/``own`` are given when ``node`` is the root of an included chart: the including state's
    name, and the including state's mapping (its own transitions and contracts, convention 5).
    """
    node = checked_mapping(node, "state", file=file, line=line, keys=STATE_KEYS)
    written = scalar_text(node, "name", "state", file=file)
    if written is None:
        raise ChartError("state: missing 'name'", file=file, line=yaml_line(node))
    what = f"state {name or written}"
    check_name(written, "state", file=file, line=yaml_line(node, "name"))
    if name is None or name not in build.depths:
        build.depths[name or written] = build.depths[parent] + 1 if parent is not None else 1
        check_state_limits(
            len(build.depths), build.depths[name or written], what, file=file, line=yaml_line(node)
        )
    if "include" in node:
        return _include(node, written, parent=parent, file=file, build=build)
    if name is None:
        name = written
        if name in build.names:
            first = build.names[name]
            raise ChartError(
                f"{what}: duplicate state name (first defined at {first[0]}:{first[1]})",
                file=file,
                line=yaml_line(node),
            )
        build.names[name] = (str(file), yaml_line(node))
    if "states" in node and "parallel states" in node:
        raise ChartError(
            f"{what}: cannot have both 'states' and 'parallel states'", file=file, line=yaml_line(node)
        )
    stype = node.get("type")
    if stype is not None and stype not in _TYPES:
        raise ChartError(
            f"{what}: unknown type {stype!r} (expected one of: {', '.join(_TYPES)})",
            file=file,
            line=yaml_line(node, "type"),
        )
    kids_key = "parallel states" if "parallel states" in node else "states"
    kids = sequence(node, kids_key, what, file=file)
    if stype is not None and kids:
        raise ChartError(
            f"{what}: a {stype} state cannot have children", file=file, line=yaml_line(node, kids_key)
        )
    kind: StateKind = (
        _TYPES[stype]
        if stype
        else ("orthogonal" if kids_key == "parallel states" and kids else "compound" if kids else "basic")
    )
    if "initial" in node and kind != "compound":
        raise ChartError(
            f"{what}: only a compound state has an 'initial'", file=file, line=yaml_line(node, "initial")
        )
    if "memory" in node and not kind.endswith("history"):
        raise ChartError(
            f"{what}: only a history state has a 'memory'", file=file, line=yaml_line(node, "memory")
        )
    on_entry, on_exit = (
        scalar_text(node, "on entry", what, file=file),
        scalar_text(node, "on exit", what, file=file),
    )
    contracts = read_contracts(node, what, file=file)
    code_lines = {
        role: code_line(node, key)
        for role, key in (("entry", "on entry"), ("exit", "on exit"))
        if node.get(key) is not None
    }
    state_line, state_file, included = yaml_line(node), file, None
    if own is not None:  # the including state: its location, its own entry/exit/contracts on top
        state_line, state_file, included = yaml_line(own), Path(build.names[name][0]), file
        for key, role in (("on entry", "entry"), ("on exit", "exit")):
            if own.get(key) is not None:
                if node.get(key) is not None:
                    raise ChartError(
                        f"{what}: {key!r} is given both here and in the included root state "
                        f"({file}:{yaml_line(node, key)})",
                        file=state_file,
                        line=yaml_line(own, key),
                    )
                code_lines[role] = code_line(own, key)
        on_entry = on_entry or scalar_text(own, "on entry", what, file=state_file)
        on_exit = on_exit or scalar_text(own, "on exit", what, file=state_file)
        mine = read_contracts(own, what, file=state_file)
        contracts = Contracts(
            *(
                a + b
                for a, b in zip(
                    (mine.preconditions, mine.postconditions, mine.invariants),
                    (contracts.preconditions, contracts.postconditions, contracts.invariants),
                    strict=True,
                )
            )
        )
    if own is not None:
        build.aliases.setdefault(str(file), {})[written] = name
        _transitions(own, name, file=state_file, build=build)
    _transitions(node, name, file=file, build=build)
    index = len(build.states)
    build.states.append(None)  # type: ignore[arg-type]  # placeholder: parents precede children
    children = tuple(
        _state(kid, parent=name, file=file, line=kids.lc.item(i)[0] + 1, build=build)
        for i, kid in enumerate(kids)
    )
    build.states[index] = StateModel(
        name=name,
        kind=kind,
        parent=parent,
        children=children,
        initial=scalar_text(node, "initial", what, file=file),
        on_entry=on_entry,
        on_exit=on_exit,
        memory=scalar_text(node, "memory", what, file=file),
        contracts=contracts,
        line=state_line,
        file=str(state_file),
        included_from=None if included is None else str(included),
        code_lines=code_lines,
    )
    return name


def _include(node: CommentedMap, name: str, *, parent: str | None, file: Path, build: _Build) -> str:
    what = f"state {name}"
    for key in _REPLACED_BY_INCLUDE:
        if key in node:
            raise ChartError(
                f"{what}: {key!r} cannot be combined with 'include' (the included chart's root "
                "state gives the content)",
                file=file,
                line=yaml_line(node, key),
            )
    target = include_path(node["include"], file=file, line=yaml_line(node, "include"), what=what)
    if target.resolve() in build.including or target.resolve() == file.resolve():
        raise ChartError(
            f"{what}: include cycle through {target}", file=file, line=yaml_line(node, "include")
        )
    if not target.is_file():
        raise ChartError(
            f"{what}: included chart {node['include']!r} not found (resolved to {target})",
            file=file,
            line=yaml_line(node, "include"),
        )
    if name in build.names:
        first = build.names[name]
        raise ChartError(
            f"{what}: duplicate state name (first defined at {first[0]}:{first[1]})",
            file=file,
            line=yaml_line(node),
        )
    build.names[name] = (str(file), yaml_line(node))
    outer = build.including
    build.including = (*outer, file.resolve())
    try:
        chart, root = _chart_root(target, build)
        _state(
            root,
            parent=parent,
            file=target,
            line=yaml_line(chart, "root state"),
            build=build,
            name=name,
            own=node,
        )
    finally:
        build.including = outer
    return name


def _transitions(node: CommentedMap, source: str, *, file: Path, build: _Build) -> None:
    seq = sequence(node, "transitions", f"state {source}", file=file)
    for i, item in enumerate(seq):
        line = seq.lc.item(i)[0] + 1
        what = f"transition {i + 1} of state {source}"
        item = checked_mapping(item, what, file=file, line=line, keys=TRANSITION_KEYS)
        target = scalar_text(item, "target", what, file=file)
        event = scalar_text(item, "event", what, file=file)
        if event is not None:
            check_name(event, f"{what}: event", file=file, line=yaml_line(item, "event"))
        priority = item.get("priority", 0)
        if isinstance(priority, str) and priority in _PRIORITIES:
            priority = _PRIORITIES[priority]
        elif isinstance(priority, bool) or not isinstance(priority, int):
            raise ChartError(
                f"{what}: priority must be an integer, 'high' or 'low', not {priority!r}",
                file=file,
                line=yaml_line(item, "priority"),
            )
        build.transitions.append(
            dict(
                source=source,
                target=target,
                event=event,
                guard=scalar_text(item, "guard", what, file=file),
                action=scalar_text(item, "action", what, file=file),
                priority=priority,
                contracts=read_contracts(item, what, file=file),
                line=line,
                file=str(file),
                code_lines={
                    role: code_line(item, role) for role in ("guard", "action") if item.get(role) is not None
                },
            )
        )


def _check_structure(build: _Build) -> None:
    names = {s.name for s in build.states}
    for t in build.transitions:
        # a target naming an included chart's root state means the including state
        t["target"] = build.aliases.get(t["file"], {}).get(t["target"], t["target"])
        if t["target"] is not None and t["target"] not in names:
            raise ChartError(
                f"transition {t['source']} -> {t['target']}: unknown target state {t['target']!r}",
                file=t["file"],
                line=t["line"],
            )
    for s in build.states:
        if s.kind in ("final",) and any(t["source"] == s.name for t in build.transitions):
            raise ChartError(
                f"state {s.name}: a final state cannot have outgoing transitions", file=s.file, line=s.line
            )


def load_chart(
    path: str | Path,
    *,
    params: Mapping[str, str] | None = None,
    navigation: Mapping[str, object] | None = None,
    lenient: bool = False,
) -> ChartModel:
    """Parse, compose and check one chart.

    :param path: the chart YAML file.
    :param params: ``--param`` overrides, ``{NAME: VALUE-string}``, parsed by the declared type.
    :param navigation: registry of navigation functions (name → signature) the chart may call;
        default :func:`default_navigation`.
    :param lenient: do not raise for code outside the subset, Moore violations or preamble statements
        that are not declarations: collect them in :attr:`ChartModel.load_findings` (``hillclimb
        check``/``render`` report them). Structural errors still raise, and so does any contract
        condition with a construct outside the subset: sismic would evaluate it (issue 12 item 1), so
        no command accepts it.
    :raises ChartError: malformed YAML/structure, bad declaration, code outside the subset, Moore violation.

    Rules of the C translation only (findings of kind ``c``, :mod:`statecharts.translatable`) never
    raise here: sismic runs such charts; ``generate`` and ``check`` refuse them.
    :raises ParameterError: unknown parameter, badly typed value or value outside its range.
    """
    path = Path(path)
    build = _Build(top=path, lenient=lenient)
    chart, root = _chart_root(path, build)
    root_name = _state(root, parent=None, file=path, line=yaml_line(chart, "root state"), build=build)
    _check_structure(build)
    apply_params(build.declarations, dict(params or {}), file=str(path))
    pairs = Counter((t["source"], t["target"]) for t in build.transitions)
    seen: Counter[tuple[str, str | None]] = Counter()
    for t in build.transitions:
        pair = (t["source"], t["target"])
        if pairs[pair] > 1:  # distinct trace labels, so coverage counts each (issue 10)
            seen[pair] += 1
            t["ordinal"] = seen[pair]
    transitions = tuple(TransitionModel(index=i, **t) for i, t in enumerate(build.transitions))
    events = frozenset(t.event for t in transitions if t.event)
    model = ChartModel(
        name=str(chart["name"]),
        description=scalar_text(chart, "description", "statechart", file=path) or "",
        source=str(path),
        root=root_name,
        states={s.name: s for s in build.states},
        transitions=transitions,
        declarations=build.declarations,
        events=events,
    )
    findings, use = check_chart_code(
        model, navigation=default_navigation() if navigation is None else navigation
    )
    for finding in contract_findings(findings):
        # a construct outside the subset in a contract is refused by every command, even one that only
        # draws the chart; an undeclared name (sismic charts create variables in actions) is a finding
        if finding.severity == "error" and (not lenient or finding.kind in ("subset", "syntax")):
            raise finding.to_error()
    for finding in findings:
        if finding.severity == "error" and finding.kind != "c" and not lenient:
            raise finding.to_error()
    return replace(
        model,
        events=events | frozenset(use.sent),
        inputs_used=frozenset(use.read & INPUTS.keys()),
        outputs_used=frozenset(use.assigned & OUTPUTS.keys()),
        navigation_used=frozenset(use.called),
        uses_math=use.uses_math,
        load_findings=tuple(build.findings),
        code=use.trees,
        event_parameters=tuple(
            EventParameter(e, p, t, i, origin[0] or str(path), origin[1])  # type: ignore[arg-type]
            for i, ((e, p), t) in enumerate(sorted(use.event_types.items()))
            for origin in [use.event_origins[(e, p)]]
        ),
    )
