"""The parsed statechart model: one pure, immutable description of a chart for every consumer.

:func:`statecharts.loader.load_chart` builds a :class:`ChartModel` from sismic YAML (includes already
composed, parameters already applied); the sismic adapter (:func:`statecharts.to_sismic.to_sismic`), the
renderers, the model checks, coverage and the C generator all read this model, never the YAML.

Reading guide for the C generator:

- ``model.states`` is ordered depth-first in document order, root first; ``state.children`` keeps the
  YAML order. ``state.kind`` is one of :data:`STATE_KINDS`; ``state.initial`` names the initial child of
  a compound state (``None`` for the others); ``state.memory`` is the default target of a history
  state (``None``: sismic then uses the parent's initial).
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

    @property
    def internal(self) -> bool:
        return self.target is None

    @property
    def label(self) -> str:
        """The trace label: ``source->target`` (``source->`` for an internal transition)."""
        return f"{self.source}->{self.target or ''}"

    def describe(self) -> str:
        """Human name for messages, e.g. ``transition Drive -> Test for Hill``."""
        what = (
            f"transition {self.source} -> {self.target}"
            if self.target
            else f"internal transition of {self.source}"
        )
        return what + (f" on {self.event}" if self.event else "")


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
        kept = [replace(t, index=i) for i, t in enumerate(kept)]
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
        )
