"""Properties of the thesis controller checked on recorded traces (:class:`sim.trace.Trace`).

They read only what a trace holds — per tick the inputs the controller saw, the wheel speeds it
answered, the state label and the fired transitions after its step — so the traces of the sismic
controller and of the generated C are checked by the same code. Row ``k`` is one control step: the
transition that reacts to ``inputs[k]`` appears in ``fired[k]`` and ``state[k]`` (sismic: one macro step
per tick). Each property returns :class:`Violation` values; :func:`check_trace` runs them all.
Parameters (thresholds, distances) are the chart's defaults (``controller.yaml``), overridden by the
trace's recorded ``params`` and then by the ``params`` argument.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, SupportsFloat, cast

from runtime.heading import direction_index, wrap180
from statecharts.model import split_label

CHART = Path(__file__).resolve().parent.parent / "statecharts" / "charts" / "controller.yaml"
PAUSE_STATES = frozenset({"Paused Held", "Paused Ready", "Resuming"})
CLIMB_STATES = frozenset({"Search Up Right", "Search Up Left", "Turn Up", "Drive Up", "Turn Down",
                          "Drive Down", "Up Avoid Backup", "Up Avoid Turn", "Up Avoid Drive",
                          "Down Avoid Backup", "Down Avoid Turn", "Down Avoid Drive", "Done"})


@dataclass(frozen=True)
class Violation:
    """One violated property at one tick."""

    property: str
    tick: int
    time: float
    state: str
    message: str

    def __str__(self) -> str:
        return f"[{self.property}] tick {self.tick} (t={self.time:.3f} s) in {self.state!r}: {self.message}"

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready fields."""
        return asdict(self)


class TraceView:
    """The columns the properties read, as plain Python lists (one pass over the trace)."""

    def __init__(self, trace: Any, params: Mapping[str, float]) -> None:
        self.p = params
        self.n = len(trace)
        self.time = [float(t) for t in trace.time]
        self.states: list[str] = trace.states()
        self.fired: list[list[tuple[str, str]]] = [
            [split_label(t)[:2] for t in f.split(";")] if f else [] for f in trace.transitions()]
        self.left = [int(v) for v in trace.left]
        self.right = [int(v) for v in trace.right]
        self.phase = [int(v) for v in trace.phase]
        inp = trace.inputs
        self.col = {name: inp[name].tolist() for name in inp.dtype.names}

    def __getitem__(self, name: str) -> list:
        return self.col[name]

    def v(self, prop: str, k: int, message: str) -> Violation:
        inside = k < self.n
        return Violation(prop, k, self.time[k] if inside else math.nan, self.states[k] if inside else "",
                         message)

    def edges(self, source: str | None = None, target: str | None = None):
        """``(tick, source, target)`` of every fired transition matching the given ends."""
        for k, fired in enumerate(self.fired):
            for s, t in fired:
                if (source is None or s == source) and (target is None or t == target):
                    yield k, s, t

    def hill(self, k: int) -> bool:
        ax, ay = self["accelX"][k], self["accelY"][k]
        return ax * ax + ay * ay >= self.p["HILL_THRESHOLD"]


Property = Callable[[TraceView], list[Violation]]
PROPERTIES: dict[str, Property] = {}


def _property(fn: Property) -> Property:
    PROPERTIES[fn.__name__] = fn
    return fn


@_property
def wheel_limits(t: TraceView) -> list[Violation]:
    """Wheel speeds stay within ±500 mm/s (SPEC §3)."""
    return [t.v("wheel_limits", k, f"wheels ({t.left[k]}, {t.right[k]}) outside ±500")
            for k in range(t.n) if abs(t.left[k]) > 500 or abs(t.right[k]) > 500]


@_property
def moore_outputs(t: TraceView) -> list[Violation]:
    """Outputs are constant while a state stays active (Moore, thesis 3.1): they change only on a tick
    where a transition with a target fired."""
    out = []
    for k in range(1, t.n):
        moved = any(tgt for _s, tgt in t.fired[k])
        if not moved and (t.left[k], t.right[k]) != (t.left[k - 1], t.right[k - 1]):
            out.append(t.v("moore_outputs", k,
                           f"wheels changed to ({t.left[k]}, {t.right[k]}) without a transition"))
    return out


@_property
def paused_stopped(t: TraceView) -> list[Violation]:
    """While paused (or waiting for the release to resume) the wheels are stopped (lab template)."""
    return [t.v("paused_stopped", k, f"wheels ({t.left[k]}, {t.right[k]}) while paused")
            for k in range(t.n) if t.states[k] in PAUSE_STATES and (t.left[k] or t.right[k])]


@_property
def resume_returns(t: TraceView) -> list[Violation]:
    """A resume returns to exactly the state that was paused (deep history); the first start enters Drive."""
    out, paused_in = [], "Drive"
    for k in range(t.n):
        for s, tgt in t.fired[k]:
            if tgt == "Paused Held" and s not in PAUSE_STATES:
                paused_in = t.states[k - 1] if k else "Drive"
            if s == "Resuming" and t.states[k] != paused_in:
                out.append(t.v("resume_returns", k, f"resumed in {t.states[k]!r}, paused in {paused_in!r}"))
    return out


@_property
def bump_backs_up(t: TraceView) -> list[Violation]:
    """A bump in Drive or Test for Hill leads to Bump Backup at once (thesis 3.2.4), except when the
    hill is detected in Test for Hill (checked first)."""
    out = []
    for k in range(1, t.n):
        prev = t.states[k - 1]
        if prev not in ("Drive", "Test for Hill") or not (t["bumpLeft"][k] or t["bumpRight"][k]):
            continue
        if prev == "Test for Hill" and t.hill(k):
            continue
        if t.states[k] != "Bump Backup":
            out.append(t.v("bump_backs_up", k, f"bump in {prev!r} did not lead to Bump Backup"))
    return out


def _moved_since_entry(t: TraceView, prop: str, state: str, nexts: tuple[str, ...], column: str,
                       at_least: float, *, angle: bool = False) -> list[Violation]:
    """Every exit of ``state`` to one of ``nexts`` happens after ``column`` changed by ``at_least``
    since the tick ``state`` was entered."""
    out, start = [], None
    for k in range(t.n):
        for s, tgt in t.fired[k]:
            if s == state and tgt in nexts and start is not None:
                moved = t[column][k] - t[column][start]
                moved = abs(wrap180(moved)) if angle else abs(moved)
                if moved < at_least:
                    out.append(t.v(prop, k, f"left {state!r} after {moved:g} (< {at_least:g}) {column}"))
            if tgt == state:
                start = k
    return out


def _measured(t: TraceView, prop: str, legs: tuple[tuple[str, str], ...], column: str, at_least: float,
              *, angle: bool = False) -> list[Violation]:
    out: list[Violation] = []
    for state, nxt in legs:
        out += _moved_since_entry(t, prop, state, (nxt,), column, at_least, angle=angle)
    return out


@_property
def backup_distance(t: TraceView) -> list[Violation]:
    """Bump Backup and the avoid backups end only after BACKUP_DISTANCE mm (thesis 3.2.4, 3.3.3)."""
    legs = (("Bump Backup", "Bump Turn"), ("Up Avoid Backup", "Up Avoid Turn"),
            ("Down Avoid Backup", "Down Avoid Turn"))
    return _measured(t, "backup_distance", legs, "netDistance", t.p["BACKUP_DISTANCE"])


@_property
def avoid_turn_angle(t: TraceView) -> list[Violation]:
    """The avoid turns end after AVOID_TURN degrees (thesis 3.3.2)."""
    legs = (("Up Avoid Turn", "Up Avoid Drive"), ("Down Avoid Turn", "Down Avoid Drive"))
    return _measured(t, "avoid_turn_angle", legs, "netAngle", t.p["AVOID_TURN"], angle=True)


@_property
def avoid_drive_distance(t: TraceView) -> list[Violation]:
    """The avoid drives end after AVOID_DRIVE mm (thesis 3.3.2)."""
    legs = (("Up Avoid Drive", "Turn Up"), ("Down Avoid Drive", "Turn Down"))
    return _measured(t, "avoid_drive_distance", legs, "netDistance", t.p["AVOID_DRIVE"])


@_property
def turn_on_lattice(t: TraceView) -> list[Violation]:
    """Turn ends within TURN_TOLERANCE of one of the N_DIRECTIONS headings (thesis 3.2.2)."""
    n, tol = int(t.p["N_DIRECTIONS"]), t.p["TURN_TOLERANCE"]
    out = []
    for k, _s, _t in t.edges("Turn", "Drive"):
        a = float(t["netAngle"][k])
        off = wrap180(a - direction_index(a, n) * (360.0 / n))
        if abs(off) > tol + 1e-9:
            out.append(t.v("turn_on_lattice", k, f"Turn ended at {a:g} deg, {off:+.2f} off a direction"))
    return out


@_property
def test_for_hill_needs_wall(t: TraceView) -> list[Violation]:
    """Test for Hill is entered from Drive only with the wall sensor on (thesis 3.2.4)."""
    return [t.v("test_for_hill_needs_wall", k, "entered Test for Hill with wall false")
            for k, _s, _t in t.edges("Drive", "Test for Hill") if not t["wall"][k]]


@_property
def climb_needs_hill(t: TraceView) -> list[Violation]:
    """The climb machine is entered only when the hill is detected (thesis 3.2.3, 3.2.4)."""
    return [t.v("climb_needs_hill", k, "entered Climb Hill without the tilt") for k, _s, _t in
            t.edges(None, "Climb Hill") if not t.hill(k)]


@_property
def done_after_top(t: TraceView) -> list[Violation]:
    """Done is entered only from Drive Down, without tilt, after Drive Up saw a front cliff (thesis 3.3.3)."""
    out, top = [], False
    for k in range(t.n):
        for s, tgt in t.fired[k]:
            if s == "Drive Up" and tgt == "Turn Down":
                if t["cliffFrontLeft"][k] or t["cliffFrontRight"][k]:
                    top = True
                else:
                    out.append(t.v("done_after_top", k, "left Drive Up for Turn Down without a front cliff"))
            if tgt == "Done":
                if s != "Drive Down":
                    out.append(t.v("done_after_top", k, f"Done entered from {s!r}"))
                elif not top:
                    out.append(t.v("done_after_top", k, "Done before the top edge was reached"))
                elif t.hill(k):
                    out.append(t.v("done_after_top", k, "Done while the hill is still detected"))
    return out


@_property
def phases_in_order(t: TraceView) -> list[Violation]:
    """Phases go search → climb → done, and a climb state means the climb phase or later. The one way
    back is climb → search, out of the climb machine (a dead end left behind, chart convention 6)."""
    out = []
    for k in range(t.n):
        back_to_search = t.phase[k] == 0 and t.phase[k - 1] == 1 and t.states[k] not in CLIMB_STATES
        if k and t.phase[k] < t.phase[k - 1] and not back_to_search:
            out.append(t.v("phases_in_order", k, f"phase went back from {t.phase[k - 1]} to {t.phase[k]}"))
        if t.states[k] in CLIMB_STATES and t.phase[k] < 1:
            out.append(t.v("phases_in_order", k, "climb state in the search phase"))
    return out


@lru_cache(maxsize=4)
def _chart_defaults(chart: str) -> dict[str, float]:
    from statecharts.loader import load_chart

    model = load_chart(chart)
    return {n: d.value for n, d in model.declarations.items() if d.kind == "parameter"}


def trace_parameters(trace: Any, params: Mapping[str, object] | None = None, *,
                     chart: str | Path = CHART) -> dict[str, float]:
    """Parameter values for checking ``trace``: chart defaults < recorded ``params`` < ``params``."""
    values = dict(_chart_defaults(str(chart)))
    recorded = (getattr(trace, "metadata", None) or {}).get("params") or {}
    for source in (recorded, params or {}):
        for name, value in source.items():
            if name in values:
                kind = type(values[name])
                # recorded and given values are numbers or numeric strings
                values[name] = value if kind is bool else kind(float(cast("SupportsFloat | str", value)))
    return values


def check_trace(trace: Any, *, params: Mapping[str, object] | None = None,
                only: list[str] | None = None) -> list[Violation]:
    """All violations of the trace properties (:data:`PROPERTIES`), in property then tick order.

    :param trace: a :class:`sim.trace.Trace` (or anything with the same columns).
    :param params: parameter overrides (``NAME -> value``) beyond those recorded in the trace.
    :param only: names of the properties to check (default all).
    """
    view = TraceView(trace, trace_parameters(trace, params))
    out: list[Violation] = []
    for name, prop in PROPERTIES.items():
        if only is None or name in only:
            out.extend(prop(view))
    return out

