"""State and transition coverage of a chart over recorded traces (``hillclimb coverage``).

A trace gives per tick the active configuration label (active leaf states joined by ``+``) after that
tick's step and the fired transitions (``source->target``, internal ``source->``, ``#n`` appended when
several transitions share source and target: :attr:`~statecharts.model.TransitionModel.label`; joined
by ``;``), see :class:`sim.trace.Trace` and :meth:`sim.interface.Controller.states`.

A state is covered when it (or, for a composite state, one of its descendants) was active: after some
tick's step, in the initial configuration (which every trace starts from but records no tick of: the
first step's source states), or as the source of a fired transition. A transition is covered when its
label fired. Traces written before labels had ``#n`` name a shared pair without it; such a label
covers every transition of that pair (the old, ambiguous reading).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from hillclimb.errors import TraceError
from statecharts.model import ChartModel


@dataclass(frozen=True)
class ChartCoverage:
    """Counts per state (ticks active) and per transition index (times fired)."""

    model: ChartModel
    state_ticks: dict[str, int]
    transition_fired: dict[int, int]
    #: states known active without a recorded tick (initial configuration, sources of fired transitions)
    visited: frozenset[str] = frozenset()

    @property
    def states(self) -> dict[str, bool]:
        """State name → covered, for the non-pseudo states."""
        return {n: self.state_ticks[n] > 0 or n in self.visited for n in self.state_ticks}

    @property
    def transitions(self) -> dict[int, bool]:
        return {i: c > 0 for i, c in self.transition_fired.items()}

    def ratio(self) -> tuple[float, float]:
        """(state coverage, transition coverage), each in [0, 1] (1.0 when there is nothing to cover)."""
        s, t = self.states, self.transitions
        return (sum(s.values()) / len(s) if s else 1.0, sum(t.values()) / len(t) if t else 1.0)

    def table(self) -> str:
        """Plain-text report: one line per state and transition, then the totals."""
        lines = ["states                                  ticks"]
        covered = self.states
        for name, ticks in self.state_ticks.items():
            depth = len(self.model.ancestors(name))
            mark = " " if covered[name] else "✗"
            lines.append(f"{mark} {'  ' * depth}{name:<{36 - 2 * depth}} {ticks:>7}")
        if any(covered[n] and not ticks for n, ticks in self.state_ticks.items()):
            lines.append("  (covered with 0 ticks: active only before the first recorded step, or as the")
            lines.append("   source of a fired transition)")
        lines.append("transitions                             fired")
        for t in self.model.transitions:
            fired = self.transition_fired[t.index]
            lines.append(f"{' ' if fired else '✗'} {t.display:<36} {fired:>7}")
        s, tr = self.ratio()
        n_s, n_t = sum(self.states.values()), sum(self.transitions.values())
        lines.append(
            f"state coverage {n_s}/{len(self.states)} ({100 * s:.1f} %), transition coverage "
            f"{n_t}/{len(self.transitions)} ({100 * tr:.1f} %)"
        )
        return "\n".join(lines)


def coverage_from_labels(
    model: ChartModel, states: Iterable[str], fired: Iterable[str], *, source: str | None = None
) -> ChartCoverage:
    """Coverage from per-tick configuration labels and fired-transition labels.

    :param source: the trace file, for error messages.
    :raises TraceError: a label names a state or transition the chart does not have.
    """
    ticks = {n: 0 for n, s in model.states.items() if not s.is_history}
    for label, count in Counter(states).items():
        active: set[str] = set()
        for leaf in filter(None, label.split("+")):
            if leaf not in model.states:
                raise TraceError(
                    f"state {leaf!r} is not a state of chart {model.name!r} (wrong --chart?)",
                    file=source,
                    field="states",
                )
            active |= {leaf, *model.ancestors(leaf)}
        for name in active:
            ticks[name] += count
    by_label: dict[str, list[int]] = {t.label: [t.index] for t in model.transitions}
    for t in model.transitions:
        if t.ordinal:  # an old trace's label of a shared pair
            by_label.setdefault(f"{t.source}->{t.target or ''}", []).append(t.index)
    fired_count = {t.index: 0 for t in model.transitions}
    visited: set[str] = set(initial_configuration(model))
    for label, count in Counter(fired).items():
        for one in filter(None, label.split(";")):
            if one not in by_label:
                raise TraceError(
                    f"transition {one!r} is not a transition of chart {model.name!r} (wrong --chart?)",
                    file=source,
                    field="fired",
                )
            for index in by_label[one]:
                fired_count[index] += count
                src = model.transitions[index].source
                visited |= {src, *model.ancestors(src)}
    return ChartCoverage(model, ticks, fired_count, frozenset(visited))


def initial_configuration(model: ChartModel) -> list[str]:
    """The states sismic (and the C) enter at initialisation, before any recorded tick: the root, each
    compound state's initial, every region of an orthogonal state (history states are pseudo-states
    and enter their memory, which is their default here)."""
    out: list[str] = []
    todo = [model.root]
    while todo:
        name = todo.pop()
        state = model.states.get(name)
        if state is None:  # a bad initial/memory: `check` reports it; nothing is entered there
            continue
        if state.is_history:
            if state.memory is not None:
                todo.append(state.memory)
            continue
        out.append(name)
        if state.kind == "compound" and state.initial is not None:
            todo.append(state.initial)
        elif state.kind == "orthogonal":
            todo.extend(state.children)
    return out


def coverage_from_traces(model: ChartModel, paths: Iterable[str | Path]) -> ChartCoverage:
    """Coverage over recorded trace files (:meth:`sim.trace.Trace.load`), summed."""
    from sim.trace import Trace

    states: list[str] = []
    fired: list[str] = []
    for path in paths:
        trace = Trace.load(path)
        one_states, one_fired = trace.states(), trace.transitions()
        coverage_from_labels(model, one_states, one_fired, source=str(path))  # validates, names the file
        states += one_states
        fired += one_fired
    return coverage_from_labels(model, states, fired)
