"""State and transition coverage of a chart over recorded traces (``hillclimb coverage``).

A trace gives per tick the active configuration label (active leaf states joined by ``+``) and the
fired transitions (``source->target``, internal ``source->``, joined by ``;``), see
:class:`sim.trace.Trace` and :meth:`sim.interface.Controller.states`. A state is covered when it (or,
for a composite state, one of its descendants) was active in some tick; a transition when its label
fired. Transitions sharing a label (same source and target) are covered together.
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

    @property
    def states(self) -> dict[str, bool]:
        """State name → covered, for the non-pseudo states."""
        return {n: self.state_ticks[n] > 0 for n in self.state_ticks}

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
        for name, ticks in self.state_ticks.items():
            depth = len(self.model.ancestors(name))
            mark = " " if ticks else "✗"
            lines.append(f"{mark} {'  ' * depth}{name:<{36 - 2 * depth}} {ticks:>7}")
        lines.append("transitions                             fired")
        for t in self.model.transitions:
            fired = self.transition_fired[t.index]
            lines.append(f"{' ' if fired else '✗'} {t.label:<36} {fired:>7}")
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
    by_label: dict[str, list[int]] = {}
    for t in model.transitions:
        by_label.setdefault(t.label, []).append(t.index)
    fired_count = {t.index: 0 for t in model.transitions}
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
    return ChartCoverage(model, ticks, fired_count)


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
