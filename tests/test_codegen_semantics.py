"""Differential tests: sismic and the generated C core agree step by step on every semantic fixture.

The sismic side is driven exactly like ``runtime.sismic_controller.SismicController`` (initialisation
step at time 0 with every input 0, then per tick: clock = tick × period, the record's fields copied into
the context as Python scalars, one ``execute_once()``), plus the documented event mapping
(:func:`generator.codegen.tick_events`). After every step both sides must have the same configuration,
the same value of every variable and output, the same fired transitions, active-leaf label and phase.
Where sismic raises (non-determinism, conflicting transitions) the C core must report it.

``HC_CODEGEN_SANITIZE=1`` builds the cores with ASan + UBSan (run by ``test_codegen_build.py`` in a child
process with the sanitizer runtimes preloaded).
"""

from __future__ import annotations

import ctypes
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from sismic.exceptions import ConflictingTransitionsError, NonDeterminismError
from sismic.interpreter import Interpreter

from generator.build import build
from generator.codegen import DEFAULT_CONTROL_PERIOD, EVENT_QUEUE_SIZE, tick_events
from generator.controller import CController
from generator.generate import generate
from sim.interface import INPUTS_DTYPE, PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH, empty_inputs
from statecharts.loader import load_chart
from statecharts.model import ChartModel
from statecharts.to_sismic import to_sismic, transition_labels

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "charts" / "semantics"
SANITIZE = os.environ.get("HC_CODEGEN_SANITIZE") == "1"
EXAMPLES = int(os.environ.get("HC_CODEGEN_EXAMPLES", "60"))
NONDETERMINISM, CONFLICT, QUEUE_FULL = 1, 2, 4
_FLAGS = (
    "bumpLeft",
    "bumpRight",
    "wall",
    "cliffLeft",
    "cliffRight",
    "cliffFrontLeft",
    "cliffFrontRight",
    "play",
    "advance",
)


@dataclass(frozen=True)
class Snapshot:
    """What both sides must agree on after a step."""

    configuration: frozenset[str]
    variables: tuple[tuple[str, object], ...]
    fired: str
    states: str
    wheels: tuple[int, int]
    phase: int


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


class SismicDriver:
    """sismic, stepped like the project's sismic adapter."""

    def __init__(self, model: ChartModel, variables: list[str]) -> None:
        self.model, self.variables = model, variables
        statechart = to_sismic(model)
        self.labels = transition_labels(model, statechart)  # the trace labels the C reports too
        self.interp = Interpreter(statechart, ignore_contract=True, initial_context={"math": math})
        self.ctx = self.interp._evaluator._context
        self.ctx.update(dict.fromkeys(INPUTS_DTYPE.names, 0))
        self.interp.execute_once()
        self.tick, self.phase, self.queued = 0, PHASE_SEARCH, 0
        self._phase(None)

    def _phase(self, entered: list[str] | None) -> None:
        config = self.interp._configuration
        if "Done" in config or (entered is not None and "Done" in entered):
            self.phase = PHASE_DONE
        elif "Climb" in config and self.phase < PHASE_CLIMB:
            self.phase = PHASE_CLIMB
        elif "Search" in config and "Climb" not in config and self.phase == PHASE_CLIMB:
            self.phase = PHASE_SEARCH  # back from the climb machine (chart convention 6, issue 11 item 3)

    def snapshot(self, fired: str = "") -> Snapshot:
        config = self.interp._configuration
        return Snapshot(
            frozenset(config),
            tuple((v, self.ctx.get(v, 0)) for v in self.variables),
            fired,
            "+".join(sorted(self.interp.statechart.leaf_for(list(config)))),
            (int(self.ctx.get("leftWheelSpeed", 0)), int(self.ctx.get("rightWheelSpeed", 0))),
            self.phase,
        )

    def step(self, record: np.void) -> Snapshot:
        self.tick += 1
        self.interp.clock._time = self.tick * DEFAULT_CONTROL_PERIOD
        self.ctx.update(zip(INPUTS_DTYPE.names, record.tolist(), strict=True))
        for event in tick_events(self.model, record):
            self.interp.queue(event)
        self.queued = len(self.interp._external_queue)
        macro = self.interp.execute_once()
        fired = (
            ""
            if macro is None
            else ";".join(self.labels[id(s.transition)] for s in macro.steps if s.transition)
        )
        if macro is not None:
            self._phase([n for s in macro.steps for n in s.entered_states])
        return self.snapshot(fired)


class CDriver:
    """The generated core through F's CController (batch path) plus the core's introspection entries."""

    def __init__(self, library: Path) -> None:
        self.ctl = CController(1, library=library, via_stream=False)
        lib = self.ctl.library
        for name, res, args in (
            ("hc_core_is_active", ctypes.c_int32, [ctypes.c_void_p, ctypes.c_int32]),
            ("hc_core_error", ctypes.c_int32, [ctypes.c_void_p]),
            ("hc_core_variable", ctypes.c_double, [ctypes.c_void_p, ctypes.c_int32]),
            ("hc_core_variable_type", ctypes.c_int32, [ctypes.c_int32]),
            ("hc_core_variable_name", ctypes.c_char_p, [ctypes.c_int32]),
            ("hc_core_variable_count", ctypes.c_int32, []),
        ):
            getattr(lib, name).restype, getattr(lib, name).argtypes = res, args
        self.lib = lib
        self.variables = [lib.hc_core_variable_name(i).decode() for i in range(lib.hc_core_variable_count())]
        self._types = [lib.hc_core_variable_type(i) for i in range(len(self.variables))]

    @property
    def ptr(self) -> int:
        return self.ctl.instances.ctypes.data

    def error(self) -> int:
        return self.lib.hc_core_error(self.ptr)

    def snapshot(self) -> Snapshot:
        config = frozenset(
            n for i, n in enumerate(self.ctl.state_names) if self.lib.hc_core_is_active(self.ptr, i)
        )
        values = []
        for i, name in enumerate(self.variables):
            raw = self.lib.hc_core_variable(self.ptr, i)
            values.append(
                (name, bool(raw) if self._types[i] == 0 else int(raw) if self._types[i] == 1 else raw)
            )
        out = self.ctl.outputs[0]
        return Snapshot(
            config,
            tuple(values),
            self.ctl.fired()[0],
            self.ctl.states()[0],
            (int(out["leftWheelSpeed"]), int(out["rightWheelSpeed"])),
            int(out["phase"]),
        )

    def step(self, record: np.void) -> Snapshot:
        self.ctl.step(np.array([record], dtype=INPUTS_DTYPE), np.ones(1, dtype=bool))
        return self.snapshot()


def assert_same(expected: Snapshot, got: Snapshot, *, tick: int, with_outputs: bool = True) -> None:
    assert got.configuration == expected.configuration, f"tick {tick}: configuration"
    for (name, want), (name_c, have) in zip(expected.variables, got.variables, strict=True):
        assert name == name_c and _same(want, have), f"tick {tick}: {name} sismic {want!r} C {have!r}"
    if with_outputs:
        assert (got.fired, got.states, got.wheels, got.phase) == (
            expected.fired,
            expected.states,
            expected.wheels,
            expected.phase,
        ), f"tick {tick}"


def run_both(model: ChartModel, library: Path, records: list[np.void]) -> list[Snapshot]:
    """Step sismic and C on ``records``; assert they agree after every step; return sismic's snapshots."""
    cee = CDriver(library)
    sis = SismicDriver(model, cee.variables)
    assert_same(sis.snapshot(), cee.snapshot(), tick=0, with_outputs=False)
    out = []
    for tick, record in enumerate(records, start=1):
        try:
            expected = sis.step(record)
        except (NonDeterminismError, ConflictingTransitionsError) as exc:
            cee.step(record)
            want = NONDETERMINISM if isinstance(exc, NonDeterminismError) else CONFLICT
            assert cee.error() & want, f"tick {tick}: sismic raised {type(exc).__name__}, C did not report it"
            return out
        got = cee.step(record)
        if cee.error() & QUEUE_FULL:  # a documented limit: sismic's queue is unbounded
            assert sis.queued > EVENT_QUEUE_SIZE
            return out
        assert cee.error() == 0, f"tick {tick}: C reported error {cee.error()}, sismic did not raise"
        assert_same(expected, got, tick=tick)
        out.append(expected)
    return out


@pytest.fixture(scope="module")
def compiled(tmp_path_factory: pytest.TempPathFactory) -> dict[str, tuple[ChartModel, Path]]:
    cache: dict[str, tuple[ChartModel, Path]] = {}

    def get(name: str) -> tuple[ChartModel, Path]:
        if name not in cache:
            model = load_chart(FIXTURES / f"{name}.yaml")
            out = tmp_path_factory.mktemp(name)
            generate(model, out)
            cache[name] = (model, build(out, cc="gcc", sanitize=SANITIZE))
        return cache[name]

    return get  # type: ignore[return-value]


def records(fields: dict[str, st.SearchStrategy]) -> st.SearchStrategy[list[np.void]]:
    def make(values: dict[str, object]) -> np.void:
        rec = empty_inputs(1)[0].copy()
        for name, value in values.items():
            rec[name] = value
        return rec

    one = st.fixed_dictionaries(fields).map(make)
    return st.lists(one, min_size=1, max_size=40)


_BOOL = st.booleans()
_RARE = st.sampled_from([False, False, False, True])
_FLOAT = st.one_of(
    st.sampled_from([0.0, -0.0, 0.25, -0.25, 0.3, -0.7, 1.0, 2.5]),
    st.floats(-20.0, 20.0, allow_nan=False, allow_infinity=False),
)
_INT = st.one_of(st.sampled_from([0, 1, -1, 3, -3, 7, -7, 50, -50, 51]), st.integers(-1000, 1000))
FLAGS = {name: _BOOL for name in _FLAGS}
CASES = {
    "priorities": FLAGS,
    "inner_first": FLAGS,
    "history_shallow": FLAGS,
    "history_deep": FLAGS,
    "internal": FLAGS | {"wallSignal": st.integers(0, 4095)},
    "events": {name: _RARE for name in _FLAGS},
    "parallel": {name: _RARE for name in _FLAGS},
    "timers": {name: _RARE for name in _FLAGS},
    "final": {name: _RARE for name in _FLAGS},
    "expressions": FLAGS
    | {
        "netDistance": _INT,
        "netAngle": _INT,
        "wallSignal": st.integers(0, 4095),
        "accelX": _FLOAT,
        "accelY": _FLOAT,
        "accelZ": _FLOAT,
    },
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_sismic_and_c_agree_step_by_step(name: str, compiled) -> None:
    model, library = compiled(name)

    @settings(
        max_examples=EXAMPLES,
        deadline=None,
        derandomize=True,
        database=None,
        suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    )
    @given(records(CASES[name]))
    def check(seq: list[np.void]) -> None:
        run_both(model, library, seq)

    check()


# -- hand-computed scenarios (the fixtures do what their names say) ----------------------------------
def _seq(*ticks: dict[str, object]) -> list[np.void]:
    out = []
    for values in ticks:
        rec = empty_inputs(1)[0].copy()
        for k, v in values.items():
            rec[k] = v
        out.append(rec)
    return out


def _trace(*codes: int) -> int:
    value = 0
    for k in codes:
        value = (value * 31 + k) % 1000003
    return value


def test_priorities_high_class_first_then_document_order(compiled) -> None:
    model, library = compiled("priorities")
    steps = run_both(model, library, _seq({"bumpLeft": 1, "bumpRight": 1}, {"bumpLeft": 0}, {"bumpLeft": 1}))
    # the first of the three A->C transitions (priority high) beats the earlier default one
    assert [s.fired for s in steps] == ["A->C#1", "", ""]
    assert dict(steps[0].variables)["last"] == 2 and steps[0].wheels == (-30, 30)


def test_priorities_two_enabled_in_one_class_is_nondeterminism(compiled) -> None:
    model, library = compiled("priorities")
    cee = CDriver(library)
    cee.step(_seq({"bumpLeft": 1, "cliffLeft": 1})[0])
    assert cee.error() == NONDETERMINISM and cee.ctl.states() == ["A"] and cee.ctl.fired() == [""]


def test_inner_first_and_entry_exit_order(compiled) -> None:
    model, library = compiled("inner_first")
    steps = run_both(model, library, _seq({"bumpLeft": 1}, {"cliffFrontRight": 1}, {"cliffFrontLeft": 1}))
    # bumpLeft: In1's transition wins over Outer's high-priority one (inner-first, sismic 1.6.14)
    assert steps[0].fired == "In1->In2" and steps[0].states == "Deep"
    init = (1, 2)
    assert dict(steps[0].variables)["trace"] == _trace(*init, 52, 91, 3, 4)
    # Deep -> Other: exits Deep, In2, Outer (innermost first); Other -> Deep enters Outer, In2, Deep
    assert dict(steps[2].variables)["trace"] == _trace(*init, 52, 91, 3, 4, 54, 53, 51, 5, 55, 1, 3, 4)


@pytest.mark.parametrize(("name", "resumed"), [("history_shallow", "W21"), ("history_deep", "W22")])
def test_history_resumes_the_remembered_state(compiled, name: str, resumed: str) -> None:
    model, library = compiled(name)
    steps = run_both(model, library, _seq({"bumpLeft": 1}, {"bumpRight": 1}, {"play": 1}, {"advance": 1}))
    assert [s.states for s in steps] == ["W21", "W22", "Pause", resumed]


def test_parallel_regions_fire_in_name_order_and_exit_in_sismic_order(compiled) -> None:
    model, library = compiled("parallel")
    steps = run_both(model, library, _seq({"bumpLeft": 1}, {}, {"cliffRight": 1}))
    assert steps[0].fired == "a1->a2;b1->b2" and steps[1].fired == "c1->c2"
    assert steps[1].states == "a2+b2+c2"
    # P -> Q exits the regions in reversed sismic descendants order: children stored reversed (Rb, Rc, Ra)
    trace = dict(steps[2].variables)["trace"]
    # P; the regions in one step, by name (Ra, Rb, Rc); then each region's initial, leaves by name
    entered = (1, 2, 8, 5, 3, 9, 6)
    step1 = (53, 4, 59, 10)
    # exits: a2, c2, b2, Ra, Rc, Rb (reversed BFS over children stored as Rb, Rc, Ra), P; enter Q
    assert trace == _trace(*entered, *step1, 56, 7, 54, 57, 60, 52, 55, 58, 51, 11)


def test_events_are_queued_from_bool_inputs_and_eventless_goes_first(compiled) -> None:
    model, library = compiled("events")
    steps = run_both(
        model, library, _seq({"play": 1}, {}, {"cliffRight": 1}, {"wall": 1, "bumpLeft": 1}, {}, {}, {})
    )
    # play -> internal transition sends ping (served next tick); the eventless transitions of ticks 4
    # and 5 keep bumpLeft queued until tick 6
    assert [s.fired for s in steps] == [
        "Idle->",
        "Idle->Pinged",
        "Pinged->Idle#2",  # the eventless one of the two Pinged -> Idle transitions
        "Idle->Idle2",
        "Idle2->Idle#2",
        "Idle->Busy",
        "",
    ]
    assert dict(steps[-1].variables)["got"] == (((2 * 3) + 3) * 3 + 1)


def test_timers_follow_the_tick_clock(compiled) -> None:
    model, library = compiled("timers")
    steps = run_both(model, library, _seq(*({} for _ in range(12))))
    # T1 entered at time 0: after(0.045) holds at tick 3 (3 * 0.015 - 0.045 >= 0.0 in doubles); T2 entered
    # at 0.045: after(0.1) first holds at tick 10 (0.15 - 0.1 >= 0.045)
    fired = {tick: s.fired for tick, s in enumerate(steps, start=1) if s.fired}
    assert fired == {3: "T1->T2", 10: "T2->T1"}


def test_final_state_at_the_root_empties_the_configuration(compiled) -> None:
    model, library = compiled("final")
    steps = run_both(model, library, _seq({"bumpLeft": 1}, {"bumpRight": 1}, {"cliffLeft": 1}, {"wall": 1}))
    assert [s.states for s in steps] == ["c1", "Done", "", ""]
    assert [s.phase for s in steps] == [PHASE_CLIMB, PHASE_DONE, PHASE_DONE, PHASE_DONE]
    assert dict(steps[2].variables)["exits"] == 101
