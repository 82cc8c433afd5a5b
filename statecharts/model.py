"""The parsed statechart model: one pure, immutable description of a chart for every consumer.

:func:`statecharts.loader.load_chart` builds a :class:`ChartModel` from sismic YAML (includes already
composed, parameters already applied); the sismic adapter (:func:`statecharts.to_sismic.to_sismic`), the
renderers, the model checks, coverage and the C generator all read this model, never the YAML.

Reading guide for the C generator:

- ``model.states`` is ordered depth-first in document order, root first; ``state.children`` keeps the
  YAML order. ``state.kind`` is one of :data:`STATE_KINDS`; ``state.initial`` names the initial child of
  a compound state (``None`` for the others); ``state.memory`` is the default target of a history
  state (``None``: sismic 1.6.14 fails entering it before its parent was exited once; the C rules
  accept it only where a model check proves that never happens, :mod:`statecharts.analysis.translatable`).
- ``model.code`` holds the checked typed tree (:mod:`statecharts.code`) of every piece of code.
- ``model.transitions`` is in document order (per source state: the order of its ``transitions:``
  list, which is the order sismic evaluates them in). ``target is None`` is an internal transition
  (no exit/entry). ``priority`` is sismic's integer (``high`` = 1, ``low`` = -1, default 0; higher first).
  ``event is None`` is an eventless (automatic) transition.
- Code (``on_entry``, ``on_exit``, ``guard``, ``action``) is Python of the C-translatable subset
  checked by :mod:`statecharts.expressions`: guards are expressions, actions are statements. ``/`` is
  Python's true division (cast to ``double`` in C), ``//`` floor division, ``%`` Python modulo.
- ``model.declarations``: parameters (UPPER_CASE, overridable) and variables, with their type, the
  value after ``--param`` overrides (``value``) and the written default (``default``).
- ``line`` numbers are 1-based; ``file`` is the YAML file the element was written in (an included
  file for composed parts).
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from types import MappingProxyType
from typing import Literal

from hillclimb.errors import ChartError
from statecharts.code import Code

StateKind = Literal["basic", "compound", "orthogonal", "final", "shallow_history", "deep_history"]
#: every value of :attr:`StateModel.kind`.
STATE_KINDS: tuple[str, ...] = ("basic", "compound", "orthogonal", "final", "shallow_history", "deep_history")
ChartType = Literal["int", "float", "bool"]
Value = int | float | bool


@dataclass(frozen=True)
class Condition:
    """One contract condition (a Python expression) with where it was written."""

    code: str
    line: int
    file: str


@dataclass(frozen=True)
class Contracts:
    """sismic contracts of one state or transition: ``before`` / ``after`` / ``always`` conditions."""

    preconditions: tuple[Condition, ...] = ()
    postconditions: tuple[Condition, ...] = ()
    invariants: tuple[Condition, ...] = ()

    def __bool__(self) -> bool:
        return bool(self.preconditions or self.postconditions or self.invariants)


@dataclass(frozen=True)
class StateModel:
    """One state.

    :ivar name: unique name in the (composed) chart.
    :ivar kind: one of :data:`STATE_KINDS`.
    :ivar parent: enclosing state, ``None`` for the root.
    :ivar children: direct children in document order (empty for non-composite states).
    :ivar initial: initial child of a compound state, else ``None``.
    :ivar on_entry: entry action code (where Moore outputs are assigned), or ``None``.
    :ivar on_exit: exit action code, or ``None``.
    :ivar memory: default state of a history pseudo-state, or ``None``.
    :ivar contracts: the state's contracts.
    :ivar line: line of the state's ``name:`` key.
    :ivar file: the file the state was written in.
    :ivar included_from: for the state that carries ``include:``, the included file; else ``None``.
    """

    name: str
    kind: StateKind
    parent: str | None
    children: tuple[str, ...]
    initial: str | None
    on_entry: str | None
    on_exit: str | None
    memory: str | None
    contracts: Contracts
    line: int
    file: str
    included_from: str | None = None
    #: YAML line of the first line of each code role (``entry``, ``exit``) present.
    code_lines: Mapping[str, int] = field(default_factory=dict)

    @property
    def is_composite(self) -> bool:
        return self.kind in ("compound", "orthogonal")

    @property
    def is_history(self) -> bool:
        return self.kind in ("shallow_history", "deep_history")


@dataclass(frozen=True)
class TransitionModel:
    """One transition.

    :ivar source: the state the transition is declared in.
    :ivar target: target state, ``None`` for an internal transition.
    :ivar event: triggering event, ``None`` for an eventless transition.
    :ivar guard: guard expression, or ``None``.
    :ivar action: action statements, or ``None``.
    :ivar priority: sismic priority (``high`` = 1, default 0, ``low`` = -1; any int allowed).
    :ivar contracts: the transition's contracts.
    :ivar line: line of the transition's first key.
    :ivar file: the file it was written in.
    :ivar index: position in :attr:`ChartModel.transitions` (document order).
    """

    source: str
    target: str | None
    event: str | None
    guard: str | None
    action: str | None
    priority: int
    contracts: Contracts
    line: int
    file: str
    index: int
    #: YAML line of the first line of each code role (``guard``, ``action``) present.
    code_lines: Mapping[str, int] = field(default_factory=dict)
    #: 1-based rank among the transitions with the same source and target when there are several
    #: (their trace labels differ by it), else 0.
    ordinal: int = 0

    @property
    def internal(self) -> bool:
        return self.target is None

    @property
    def label(self) -> str:
        """The trace label: ``source->target`` (``source->`` for an internal transition), with
        ``#ordinal`` when several transitions share source and target (each its own coverage row)."""
        return f"{self.source}->{self.target or ''}" + (f"#{self.ordinal}" if self.ordinal else "")

    @property
    def display(self) -> str:
        """Name in reports: ``source->target``, ``source (internal)``, plus `` #ordinal``."""
        what = f"{self.source} (internal)" if self.target is None else f"{self.source}->{self.target}"
        return what + (f" #{self.ordinal}" if self.ordinal else "")

    def describe(self) -> str:
        """Human name for messages, e.g. ``transition Drive -> Test for Hill``."""
        what = (
            f"transition {self.source} -> {self.target}"
            if self.target
            else f"internal transition of {self.source}"
        )
        return what + (f" on {self.event}" if self.event else "")


def split_label(label: str) -> tuple[str, str, int]:
    """``(source, target, ordinal)`` of a trace label (:attr:`TransitionModel.label`); ``target`` is
    ``""`` for an internal transition, ``ordinal`` 0 when the label carries none (traces written before
    transitions had ordinals, or a pair of states with one transition)."""
    head, sep, tail = label.rpartition("#")
    ordinal = 0
    if sep and tail.isdigit() and "->" in head:
        label, ordinal = head, int(tail)
    source, _, target = label.partition("->")
    return source, target, ordinal


@dataclass(frozen=True)
class Declaration:
    """One preamble declaration ``NAME: type = literal  # comment [lo, hi]`` (chart convention 2).

    :ivar kind: ``parameter`` for UPPER_CASE names (overridable with ``--param``), else ``variable``.
    :ivar default: the literal written in the chart.
    :ivar value: the value in force (``default`` unless overridden by ``params``).
    :ivar range: closed ``(lo, hi)`` from the comment, or ``None``.
    :ivar comment: the trailing comment without ``#`` (unit/source), ``""`` if none.
    """

    name: str
    type: ChartType
    default: Value
    value: Value
    kind: Literal["parameter", "variable"]
    range: tuple[Value, Value] | None
    comment: str
    line: int
    file: str


@dataclass(frozen=True)
class EventParameter:
    """One typed parameter of one event (``send('E', p=value)``, ``event.p``), inferred by the code
    checks (:mod:`statecharts.expressions`, "Event parameters").

    :ivar event: the event's name; :ivar name: the parameter's name (a Python identifier).
    :ivar type: its chart type; :ivar index: its id in the C tables (sorted by event, then name).
    :ivar file, line: where its type was inferred from.
    """

    event: str
    name: str
    type: ChartType
    index: int
    file: str
    line: int


@dataclass(frozen=True)
class Finding:
    """One problem found in a chart (by the loader's checks or ``hillclimb check``).

    :ivar kind: short machine name, e.g. ``subset``, ``moore``, ``undeclared``, ``overlap``.
    :ivar severity: ``error`` or ``warning``.
    :ivar element: the state or transition, e.g. ``transition Drive -> Test for Hill (guard)``.
    :ivar witness: for solver findings, an assignment of names to values showing the problem.
    """

    kind: str
    severity: Literal["error", "warning"]
    element: str
    file: str | None
    line: int | None
    message: str
    witness: Mapping[str, object] | None = None

    def describe(self) -> str:
        where = (
            f"{self.file}:{self.line}: "
            if self.file and self.line
            else (f"{self.file}: " if self.file else "")
        )
        return f"{where}{self.element}: {self.message}"

    def to_error(self) -> ChartError:
        return ChartError(f"{self.element}: {self.message}", file=self.file, line=self.line)


def _frozen(d: Mapping) -> MappingProxyType:
    return MappingProxyType(dict(d))


@dataclass(frozen=True, eq=False)
class ChartModel:
    """A whole chart, includes composed.

    :ivar name: ``statechart.name``.
    :ivar description: ``statechart.description`` or ``""``.
    :ivar source: path of the top-level YAML file.
    :ivar root: name of the root state.
    :ivar states: name → state, depth-first document order, root first.
    :ivar transitions: all transitions in document order (``index`` is the position here).
    :ivar declarations: name → declaration (merged from included charts), preamble order.
    :ivar events: events that trigger a transition or are sent with ``send``.
    :ivar inputs_used: interface inputs read anywhere in the chart's code.
    :ivar outputs_used: interface outputs assigned anywhere.
    :ivar navigation_used: navigation functions called anywhere.
    """

    name: str
    description: str
    source: str
    root: str
    states: Mapping[str, StateModel]
    transitions: tuple[TransitionModel, ...]
    declarations: Mapping[str, Declaration]
    events: frozenset[str] = frozenset()
    inputs_used: frozenset[str] = frozenset()
    outputs_used: frozenset[str] = frozenset()
    navigation_used: frozenset[str] = frozenset()
    uses_math: bool = False
    #: problems the loader found and (collecting, ``lenient=True``) did not raise: preamble statements
    #: outside the declarations, code outside the subset; :func:`statecharts.analysis.check_model`
    #: reports them.
    load_findings: tuple[Finding, ...] = ()
    #: the typed tree of every piece of code the checks accepted (:mod:`statecharts.code`), by
    #: :meth:`code_keys` / :meth:`contract_keys`; built once by the loader.
    code: Mapping[tuple[str, object, str], Code] = field(default_factory=dict)
    #: the typed parameters of the chart's events, sorted by (event, name); built once by the loader.
    event_parameters: tuple[EventParameter, ...] = ()
    _by_source: Mapping[str, tuple[TransitionModel, ...]] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "states", _frozen(self.states))
        object.__setattr__(self, "declarations", _frozen(self.declarations))
        by_source: dict[str, list[TransitionModel]] = {}
        for t in self.transitions:
            by_source.setdefault(t.source, []).append(t)
        object.__setattr__(self, "_by_source", _frozen({k: tuple(v) for k, v in by_source.items()}))

    def _repr_svg_(self) -> str:
        """Jupyter: the chart's diagram, the Graphviz SVG of ``hillclimb render`` (issue 13).

        :raises RenderError: Graphviz is missing or fails.
        """
        from statecharts.render import svg_text

        return svg_text(self)

    # -- navigation ------------------------------------------------------------------------------
    def state(self, name: str) -> StateModel:
        """The state called ``name``; :class:`ChartError` listing the states if there is none."""
        try:
            return self.states[name]
        except KeyError:
            raise ChartError(
                f"no state {name!r}; states are: {', '.join(self.states)}", file=self.source
            ) from None

    def ancestors(self, name: str) -> tuple[str, ...]:
        """Enclosing states of ``name``, innermost first, ending with the root."""
        out: list[str] = []
        parent = self.state(name).parent
        while parent is not None:
            out.append(parent)
            parent = self.states[parent].parent
        return tuple(out)

    def descendants(self, name: str) -> tuple[str, ...]:
        """All states nested in ``name`` (not ``name`` itself), depth-first in document order."""
        out: list[str] = []
        stack = list(reversed(self.state(name).children))
        while stack:
            child = stack.pop()
            out.append(child)
            stack.extend(reversed(self.states[child].children))
        return tuple(out)

    def leaves(self) -> tuple[str, ...]:
        """States that can be active leaves of a configuration: basic and final states (history
        pseudo-states are never active)."""
        return tuple(n for n, s in self.states.items() if s.kind in ("basic", "final"))

    def transitions_from(self, name: str) -> tuple[TransitionModel, ...]:
        """Transitions declared in state ``name``, in evaluation (document) order."""
        return self._by_source.get(name, ())

    def iter_code(self) -> Iterator[tuple[str, str, str, int, str]]:
        """Every piece of code as ``(element, role, code, line, file)``; ``role`` is ``entry``,
        ``exit``, ``guard`` or ``action``; ``line`` is the YAML line of the code's first line."""
        for s in self.states.values():
            if s.on_entry:
                yield f"state {s.name}", "entry", s.on_entry, s.code_lines.get("entry", s.line), s.file
            if s.on_exit:
                yield f"state {s.name}", "exit", s.on_exit, s.code_lines.get("exit", s.line), s.file
        for t in self.transitions:
            if t.guard:
                yield t.describe(), "guard", t.guard, t.code_lines.get("guard", t.line), t.file
            if t.action:
                yield t.describe(), "action", t.action, t.code_lines.get("action", t.line), t.file

    def code_keys(self) -> Iterator[tuple[str, object, str]]:
        """The key in :attr:`code` of each piece :meth:`iter_code` yields, in the same order:
        ``("state", name, role)`` or ``("transition", index, role)``."""
        for s in self.states.values():
            for role, text in (("entry", s.on_entry), ("exit", s.on_exit)):
                if text:
                    yield "state", s.name, role
        for t in self.transitions:
            for role, text in (("guard", t.guard), ("action", t.action)):
                if text:
                    yield "transition", t.index, role

    def contract_keys(self) -> Iterator[tuple[str, object, str]]:
        """The key in :attr:`code` of each condition :meth:`iter_contracts` yields, in the same
        order: ``(owner kind, name or index, "before:0")`` …"""
        owners: list[tuple[str, object, Contracts]] = [
            ("state", s.name, s.contracts) for s in self.states.values()
        ]
        owners += [("transition", t.index, t.contracts) for t in self.transitions]
        for kind, owner, contracts in owners:
            for role, conditions in (
                ("before", contracts.preconditions),
                ("after", contracts.postconditions),
                ("always", contracts.invariants),
            ):
                for i in range(len(conditions)):
                    yield kind, owner, f"{role}:{i}"

    def tree(self, kind: str, owner: object, role: str) -> Code | None:
        """The checked typed tree of one piece of code (see :meth:`code_keys`), ``None`` when the
        chart has no such code or it is outside the subset (a leniently loaded chart)."""
        return self.code.get((kind, owner, role))

    def iter_contracts(self) -> Iterator[tuple[str, str, str, int, str]]:
        """Every contract condition as ``(element, role, code, line, file)``; ``role`` is ``before``,
        ``after`` or ``always`` (sismic's precondition, postcondition, invariant)."""
        owners: list[tuple[str, Contracts]] = [(f"state {s.name}", s.contracts) for s in self.states.values()]
        owners += [(t.describe(), t.contracts) for t in self.transitions]
        for element, contracts in owners:
            for role, conditions in (
                ("before", contracts.preconditions),
                ("after", contracts.postconditions),
                ("always", contracts.invariants),
            ):
                for c in conditions:
                    yield element, role, c.code, c.line, c.file

    def machine(self, name: str) -> ChartModel:
        """The sub-chart rooted at compound state ``name`` (for ``render --machine``).

        Transitions are those whose source and target (if any) both lie inside it. Unknown or
        non-composite ``name`` → :class:`ChartError` listing the composite states.
        """
        state = self.states.get(name)
        if state is None or not state.is_composite:
            choices = ", ".join(n for n, s in self.states.items() if s.is_composite)
            raise ChartError(
                f"no compound state {name!r} to show as a machine; compound states are: {choices}",
                file=self.source,
                field="--machine",
            )
        keep = (name, *self.descendants(name))
        inside = set(keep)
        states = {n: self.states[n] for n in keep}
        states[name] = replace(state, parent=None)
        kept = [
            t for t in self.transitions if t.source in inside and (t.target is None or t.target in inside)
        ]
        renumber = {t.index: i for i, t in enumerate(kept)}
        kept = [replace(t, index=i) for i, t in enumerate(kept)]
        code = {
            (kind, renumber[owner] if kind == "transition" else owner, role): tree  # type: ignore[index]
            for (kind, owner, role), tree in self.code.items()
            if (owner in renumber if kind == "transition" else owner in inside)
        }
        return ChartModel(
            name=name,
            description=state.name,
            source=self.source,
            root=name,
            states=states,
            transitions=tuple(kept),
            declarations=self.declarations,
            events=self.events,
            inputs_used=self.inputs_used,
            outputs_used=self.outputs_used,
            navigation_used=self.navigation_used,
            uses_math=self.uses_math,
            code=code,
            event_parameters=self.event_parameters,
        )
