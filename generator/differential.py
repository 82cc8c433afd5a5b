"""Differential testing of any chart: random scenarios through sismic and through the compiled C core.

``hillclimb equivalence --chart CHART --random N [--seed S]`` (issue 10 item 4). A **scenario** is a list
of steps; one step is

1. ``wait`` control periods pass without a macro step (sismic: the clock moves; C:
   ``hc_advance_clock``), so ``after()``/``idle()`` fire at the times they would on a real host;
2. optionally one external event with random parameters of its inferred types
   (:attr:`~statecharts.model.ChartModel.event_parameters`) is
   queued: sismic ``queue(name, **parameters)``, C ``hc_queue_values``;
3. the inputs the chart reads (interface inputs, :mod:`statecharts.interface`) get random values of
   their types;
4. one macro step: sismic ``execute_once()`` at ``tick × period``, C ``hc_step``.

After the initialisation and after every step both sides must agree on the active configuration, every
variable (and output), and the events the step sent (sismic: ``bind()``; C: the outbox), names and
parameters. Where sismic raises (non-determinism, conflicting transitions, a history state without
memory) the C core must report that error bit, and the scenario ends there. The C queues are bounded
(``HC_EVENT_QUEUE``, ``HC_OUTBOX``): a scenario that fills one ends as ``limit`` when sismic's own
queue is longer than the C capacity (a documented limit, not a divergence).

Scenarios are deterministic: scenario ``k`` of seed ``S`` draws from ``random.Random(f"{S}/{k}")``, so
``--seed S`` reproduces a run and :func:`Scenario.to_json` / ``--replay FILE`` reproduces one scenario.
"""

from __future__ import annotations

import ast
import ctypes
import json
import math
import random
from collections.abc import Callable, Iterator, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from generator.c_layout import HC_MAX_ACTIVE, OUTPUTS_DTYPE
from generator.codegen import DEFAULT_CONTROL_PERIOD, EVENT_QUEUE_SIZE, OUTBOX_SIZE, tick_events
from hillclimb.errors import BuildError, SimulationError
from sim.interface import INPUTS_DTYPE, empty_inputs
from statecharts.interface import INPUTS
from statecharts.model import ChartModel

Value = bool | int | float
#: hc_core_error() bits (hc_core.h)
NONDETERMINISM, CONFLICT, QUEUE_FULL, OUTBOX_FULL, NO_MEMORY = 1, 2, 4, 8, 16
_TYPES = {0: "bool", 1: "int", 2: "float"}
_P = ctypes.c_void_p


@dataclass(frozen=True)
class Step:
    """One step of a scenario (see the module docstring)."""

    wait: int = 0
    event: str | None = None
    params: Mapping[str, Value] = field(default_factory=dict)
    inputs: Mapping[str, Value] = field(default_factory=dict)


@dataclass(frozen=True)
class Scenario:
    """Steps, and the seed/index they were drawn from (``None`` for a replayed file)."""

    steps: tuple[Step, ...]
    seed: int | None = None
    index: int | None = None

    def to_json(self) -> str:
        return json.dumps(
            {"seed": self.seed, "index": self.index, "steps": [asdict(s) for s in self.steps]}, default=dict
        )

    @staticmethod
    def from_json(text: str, *, source: str = "scenario") -> Scenario:
        """:raises SimulationError: not a scenario written by :meth:`to_json`."""
        try:
            data = json.loads(text)
            steps = tuple(
                Step(
                    wait=int(s["wait"]), event=s["event"], params=dict(s["params"]), inputs=dict(s["inputs"])
                )
                for s in data["steps"]
            )
        except (ValueError, KeyError, TypeError) as exc:
            raise SimulationError(
                f"not a scenario (expected JSON with 'steps': [{{wait, event, params, inputs}}]): {exc}",
                file=source,
                field="--replay",
            ) from None
        return Scenario(steps=steps, seed=data.get("seed"), index=data.get("index"))


@dataclass(frozen=True)
class Snapshot:
    """What both sides must agree on after a step."""

    configuration: tuple[str, ...]
    variables: tuple[tuple[str, Value], ...]
    sent: tuple[tuple[str, tuple[tuple[str, Value], ...]], ...]


@dataclass
class Outcome:
    """One scenario's result: ``agree``, ``raised`` (both sides report sismic's error), ``limit`` (a C
    queue bound was reached) or ``diverged`` (with the first difference)."""

    scenario: Scenario
    verdict: str
    steps: int
    detail: str = ""

    @property
    def agrees(self) -> bool:
        return self.verdict != "diverged"


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b and type(a) is type(b) if isinstance(a, bool) or isinstance(b, bool) else a == b


def _typed(value: object, ctype: str) -> Value:
    if ctype == "bool":
        return bool(value)
    if ctype == "int":
        return int(value)  # type: ignore[call-overload]
    return float(value)  # type: ignore[arg-type]


# ---- the two sides ------------------------------------------------------------------------------------


class SismicSide:
    """sismic 1.6.14, stepped like the project's adapter (its private fields, as the semantics tests)."""

    def __init__(
        self, model: ChartModel, variables: list[tuple[str, str]], inputs: list[str], period: float
    ) -> None:
        from sismic.interpreter import Interpreter

        from statecharts.to_sismic import to_sismic

        self.model, self.variables, self.period = model, variables, period
        self.interp = Interpreter(to_sismic(model), ignore_contract=True, initial_context={"math": math})
        self.ctx = self.interp._evaluator._context
        if model.navigation_used:  # bound to this instance's own grid, as runtime.sismic_controller does
            from runtime.navigation import Navigation

            nav = Navigation.from_parameters(self.ctx, used=model.navigation_used, source=model.source)
            self.ctx.update(nav.functions())
        self.ctx.update(dict.fromkeys(inputs, 0))
        self.sent: list[Any] = []
        self.interp.bind(self.sent.append)  # sismic's bind(): every event the chart sends
        self.tick = 0
        self.interp.execute_once()

    def snapshot(self) -> Snapshot:
        sent = tuple((e.name, tuple(sorted((k, v) for k, v in e.data.items()))) for e in self.sent)
        self.sent.clear()
        return Snapshot(
            tuple(sorted(self.interp._configuration)),
            tuple((name, _typed(self.ctx.get(name, 0), ctype)) for name, ctype in self.variables),
            sent,
        )

    def step(self, step: Step, record: np.void) -> Snapshot:
        self.tick += step.wait + 1
        self.interp.clock.time = self.tick * self.period
        if step.event is not None:
            self.interp.queue(step.event, **dict(step.params))
        for name, value in step.inputs.items():
            self.ctx[name] = value
        for event in tick_events(self.model, record):  # type: ignore[arg-type]  # a record reads like a mapping
            self.interp.queue(event)
        self.interp.execute_once()
        return self.snapshot()

    def queued(self) -> int:
        return max(len(self.interp._external_queue), len(self.interp._internal_queue))

    def leaves(self) -> tuple[str, ...]:
        """The active leaves of the configuration (sismic's ``leaf_for``), by name."""
        return tuple(sorted(self.interp.statechart.leaf_for(list(self.interp._configuration))))


class CSide:
    """The compiled core through its exported entries (hc_init, hc_step, hc_queue_values, the outbox)."""

    def __init__(self, library: Path) -> None:
        try:
            lib = ctypes.CDLL(str(library))
        except OSError as exc:
            raise BuildError(f"cannot load controller library: {exc}", file=library) from None
        i32, dbl, i64, name = ctypes.c_int32, ctypes.c_double, ctypes.c_int64, ctypes.c_char_p
        for fn, res, args in (
            ("hc_controller_size", i32, []),
            ("hc_controller_alignment", i32, []),
            ("hc_init", None, [_P]),
            ("hc_step", None, [_P, _P, _P]),
            ("hc_advance_clock", None, [_P, ctypes.c_uint32]),
            ("hc_queue_values", i32, [_P, i32, _P, _P]),
            ("hc_core_error", i32, [_P]),
            ("hc_core_is_active", i32, [_P, i32]),
            ("hc_state_count", i32, []),
            ("hc_state_name", name, [i32]),
            ("hc_core_variable_count", i32, []),
            ("hc_core_variable_name", name, [i32]),
            ("hc_core_variable_type", i32, [i32]),
            ("hc_core_variable", dbl, [_P, i32]),
            ("hc_core_event_count", i32, []),
            ("hc_core_event_name", name, [i32]),
            ("hc_event_param_count", i32, []),
            ("hc_event_param_event", i32, [i32]),
            ("hc_event_param_name", name, [i32]),
            ("hc_event_param_type", i32, [i32]),
            ("hc_outbox_count", i32, [_P]),
            ("hc_outbox_event", i32, [_P, i32]),
            ("hc_outbox_int", i64, [_P, i32, i32]),
            ("hc_outbox_float", dbl, [_P, i32, i32]),
        ):
            try:
                func = getattr(lib, fn)
            except AttributeError:
                raise BuildError(
                    f"library does not export {fn} (generated before events in the C?)", file=library
                ) from None
            func.restype, func.argtypes = res, args
        self.lib = lib
        size, align = lib.hc_controller_size(), lib.hc_controller_alignment()
        self._raw = np.zeros(size + align, dtype=np.uint8)
        self.ptr = self._raw.ctypes.data + (-self._raw.ctypes.data) % align
        self.states = [lib.hc_state_name(i).decode() for i in range(lib.hc_state_count())]
        self.variables = [
            (lib.hc_core_variable_name(i).decode(), _TYPES[lib.hc_core_variable_type(i)])
            for i in range(lib.hc_core_variable_count())
        ]
        self.events = [lib.hc_core_event_name(i).decode() for i in range(lib.hc_core_event_count())]
        self.params: dict[int, list[tuple[int, str, str]]] = {}
        for i in range(lib.hc_event_param_count()):
            self.params.setdefault(lib.hc_event_param_event(i), []).append(
                (i, lib.hc_event_param_name(i).decode(), _TYPES[lib.hc_event_param_type(i)])
            )
        n_params = max(1, lib.hc_event_param_count())
        self._ints = np.zeros(n_params, dtype=np.int64)
        self._floats = np.zeros(n_params, dtype=np.float64)
        self._out = np.zeros(1, dtype=OUTPUTS_DTYPE)
        lib.hc_init(self.ptr)

    def event_types(self) -> dict[str, dict[str, str]]:
        """Event name → {parameter: type}, as the C core declares them."""
        return {e: {p: t for _i, p, t in self.params.get(k, [])} for k, e in enumerate(self.events)}

    def error(self) -> int:
        return int(self.lib.hc_core_error(self.ptr))

    def snapshot(self) -> Snapshot:
        lib, ptr = self.lib, self.ptr
        config = tuple(sorted(n for i, n in enumerate(self.states) if lib.hc_core_is_active(ptr, i)))
        values = tuple(
            (name, _typed(lib.hc_core_variable(ptr, i), t)) for i, (name, t) in enumerate(self.variables)
        )
        sent = []
        for k in range(lib.hc_outbox_count(ptr)):
            event = lib.hc_outbox_event(ptr, k)
            params = []
            for i, pname, ptype in self.params.get(event, []):
                raw = lib.hc_outbox_float(ptr, k, i) if ptype == "float" else lib.hc_outbox_int(ptr, k, i)
                params.append((pname, _typed(raw, ptype)))
            sent.append((self.events[event], tuple(sorted(params))))
        return Snapshot(config, values, tuple(sent))

    def reported_leaves(self) -> tuple[str, ...]:
        """The active leaves the last ``hc_step`` reported in its outputs (``active``/``nActive``)."""
        row = self._out[0]
        return tuple(self.states[int(s)] for s in row["active"][: int(row["nActive"])])

    def step(self, step: Step, record: np.ndarray) -> Snapshot:
        if step.wait:
            self.lib.hc_advance_clock(self.ptr, step.wait)
        if step.event is not None:
            event = self.events.index(step.event)
            for i, pname, ptype in self.params.get(event, []):
                if ptype == "float":
                    self._floats[i] = float(step.params[pname])
                else:
                    self._ints[i] = int(step.params[pname])
            self.lib.hc_queue_values(self.ptr, event, self._ints.ctypes.data, self._floats.ctypes.data)
        self.lib.hc_step(self.ptr, record.ctypes.data, self._out.ctypes.data)
        return self.snapshot()


# ---- scenarios --------------------------------------------------------------------------------------


def _delays(model: ChartModel) -> list[float]:
    """The literal seconds of every after()/idle() of the chart (waits are drawn around them)."""
    out: list[float] = []
    for _element, role, code, _line, _file in model.iter_code():
        if role != "guard":
            continue
        for node in ast.walk(ast.parse(code.strip(), mode="eval")):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id in ("after", "idle")
                and node.args
                and isinstance(node.args[0], ast.Constant)
                and isinstance(node.args[0].value, (int, float))
                and not isinstance(node.args[0].value, bool)
            ):
                out.append(float(node.args[0].value))
    return out


def _value(
    rng: random.Random, ctype: str, lo: int | None = None, hi: int | None = None, *, p_true: float = 0.5
) -> Value:
    if ctype == "bool":
        return rng.random() < p_true
    if ctype == "int":
        if lo is not None and hi is not None:
            return rng.choice([lo, hi, 0, 1, rng.randint(lo, hi)]) if lo <= 0 <= hi else rng.randint(lo, hi)
        return rng.choice([0, 1, -1, 2, 3, rng.randint(-5, 10), rng.randint(-1000, 1000)])
    return rng.choice([0.0, -0.0, 0.5, -1.25, 2.0, rng.uniform(-10.0, 10.0), rng.uniform(-1e3, 1e3)])


@dataclass(frozen=True)
class ScenarioSpace:
    """What a random scenario can contain: events with parameter types, inputs, the waits around delays."""

    events: Mapping[str, Mapping[str, str]]
    inputs: tuple[str, ...]
    delays: tuple[float, ...]
    period: float
    max_steps: int = 30

    def draw(self, seed: int, index: int) -> Scenario:
        rng = random.Random(f"{seed}/{index}")
        names = sorted(self.events)
        steps = []
        for _ in range(rng.randint(1, self.max_steps)):
            roll = rng.random()
            if roll < 0.45 or not self.delays:
                wait = rng.choice([0, 0, 0, 1, 2, rng.randint(0, 20)])
            else:  # just before, at, or after one of the chart's delays (after(10): ~667 ticks of 15 ms)
                delay = rng.choice(self.delays)
                wait = max(
                    0,
                    round(delay / self.period)
                    + rng.randint(-3, 3)
                    - (0 if roll < 0.8 else rng.randint(0, round(delay / self.period))),
                )
            event = rng.choice(names) if names and rng.random() < 0.7 else None
            params = {p: _value(rng, t) for p, t in sorted(self.events[event].items())} if event else {}
            inputs = {}
            for name in self.inputs:
                spec = INPUTS[name]
                # flags are mostly off: an input named like an event queues it whenever it is on, and
                # several at once mostly end in sismic's non-determinism
                inputs[name] = _value(rng, spec.type, spec.lo, spec.hi, p_true=0.15)
            steps.append(Step(wait=wait, event=event, params=params, inputs=inputs))
        return Scenario(steps=tuple(steps), seed=seed, index=index)


def chart_inputs(model: ChartModel) -> tuple[str, ...]:
    """The interface inputs the chart reads or receives as events (a declaration shadows an input: sismic's
    elevator has its own ``current``)."""
    named = {e for e in model.events if e in INPUTS and INPUTS[e].type == "bool"}
    return tuple(sorted((set(model.inputs_used) | named) - set(model.declarations)))


def scenario_space(
    model: ChartModel, c_events: Mapping[str, Mapping[str, str]], period: float = DEFAULT_CONTROL_PERIOD
) -> ScenarioSpace:
    """The space of ``model``'s scenarios (event parameter types as the C core declares them)."""
    return ScenarioSpace(
        events=c_events, inputs=chart_inputs(model), delays=tuple(sorted(set(_delays(model)))), period=period
    )


# ---- running ---------------------------------------------------------------------------------------


def _difference(a: Snapshot, b: Snapshot) -> str | None:
    if a.configuration != b.configuration:
        return f"active configuration: sismic {list(a.configuration)} C {list(b.configuration)}"
    for (name, want), (_n, have) in zip(a.variables, b.variables, strict=True):
        if not _same(want, have):
            return f"variable {name}: sismic {want!r} C {have!r}"
    if a.sent != b.sent:
        return f"sent events: sismic {list(a.sent)} C {list(b.sent)}"
    return None


def run_scenario(
    model: ChartModel, library: Path, scenario: Scenario, period: float = DEFAULT_CONTROL_PERIOD
) -> Outcome:
    """Run one scenario through both sides (fresh instances) and compare after every step."""
    from sismic.exceptions import ConflictingTransitionsError, NonDeterminismError

    c = CSide(library)
    space_inputs = list(chart_inputs(model))
    try:
        sis = SismicSide(model, c.variables, space_inputs, period)
    except Exception as exc:  # noqa: BLE001 - sismic raising in its initialisation step is a result
        return _raised(scenario, c, 0, exc, ConflictingTransitionsError, NonDeterminismError)
    where = _difference(sis.snapshot(), c.snapshot())
    if where is not None or c.error():
        return Outcome(scenario, "diverged", 0, f"after initialisation: {where or f'C error {c.error()}'}")
    record = empty_inputs(1)
    for k, step in enumerate(scenario.steps, start=1):
        for name, value in step.inputs.items():
            record[0][name] = value
        try:
            expected = sis.step(step, record[0])
        except Exception as exc:  # noqa: BLE001 - where sismic raises, C must report it
            c.step(step, record)
            return _raised(scenario, c, k, exc, ConflictingTransitionsError, NonDeterminismError)
        got = c.step(step, record)
        if c.error() & (QUEUE_FULL | OUTBOX_FULL):
            if sis.queued() >= EVENT_QUEUE_SIZE or len(expected.sent) > OUTBOX_SIZE:
                return Outcome(scenario, "limit", k, "a C event queue bound was reached")
            return Outcome(
                scenario,
                "diverged",
                k,
                f"step {k}: C reports a full queue, sismic holds {sis.queued()} events",
            )
        if c.error():
            return Outcome(
                scenario, "diverged", k, f"step {k}: C reported error {c.error()}, sismic did not raise"
            )
        where = _difference(expected, got) or _leaves_difference(sis.leaves(), c.reported_leaves())
        if where is not None:
            return Outcome(scenario, "diverged", k, f"step {k}: {where}")
    return Outcome(scenario, "agree", len(scenario.steps))


def _leaves_difference(leaves: tuple[str, ...], reported: tuple[str, ...]) -> str | None:
    """The C step reports the active leaves it keeps apart from the configuration (rebuilt only by a
    step that changes it): they must be sismic's, by name, at most HC_MAX_ACTIVE."""
    if leaves[:HC_MAX_ACTIVE] != reported:
        return f"reported active leaves: sismic {list(leaves)} C {list(reported)}"
    return None


def _raised(
    scenario: Scenario, c: CSide, k: int, exc: Exception, conflict: type, nondeterminism: type
) -> Outcome:
    want = (
        NONDETERMINISM
        if isinstance(exc, nondeterminism)
        else CONFLICT
        if isinstance(exc, conflict)
        else NO_MEMORY
    )
    if c.error() & want:
        return Outcome(scenario, "raised", k, f"step {k}: sismic raised {type(exc).__name__}, C reported it")
    return Outcome(
        scenario,
        "diverged",
        k,
        f"step {k}: sismic raised {type(exc).__name__}: {exc}; C error bits {c.error()} (expected {want})",
    )


def compile_chart(model: ChartModel, *, cc: str = "gcc") -> Path:
    """Generate ``model``'s C core into a scratch folder and build it; the library lives in the build
    cache (keyed by the sources' content, :func:`generator.build.build`), so a chart compiles once."""
    import tempfile

    from generator.build import build
    from generator.generate import generate

    with tempfile.TemporaryDirectory(prefix="hillclimb-differential-") as scratch:
        generate(model, scratch)
        return build(Path(scratch), cc=cc)


@dataclass
class RandomReport:
    """Result of ``--random N``: per-verdict counts and the first divergence."""

    chart: str
    seed: int
    scenarios: int
    steps: int
    verdicts: dict[str, int]
    first: Outcome | None

    @property
    def agrees(self) -> bool:
        return self.first is None

    def to_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = dict(
            chart=self.chart,
            seed=self.seed,
            scenarios=self.scenarios,
            steps=self.steps,
            verdicts=self.verdicts,
            agrees=self.agrees,
        )
        if self.first is not None:
            out["divergence"] = dict(
                detail=self.first.detail,
                step=self.first.steps,
                scenario=json.loads(self.first.scenario.to_json()),
            )
        return out


def run_random(
    model: ChartModel,
    library: Path,
    *,
    n: int,
    seed: int,
    progress: Callable[[int], None] | None = None,
    scenarios: Iterator[Scenario] | None = None,
) -> RandomReport:
    """``n`` random scenarios of seed ``seed`` (or the given ``scenarios``); stops at the first divergence."""
    c_events = CSide(library).event_types()
    space = scenario_space(model, c_events)
    todo = scenarios if scenarios is not None else (space.draw(seed, k) for k in range(n))
    verdicts: dict[str, int] = {}
    steps = count = 0
    for scenario in todo:
        outcome = run_scenario(model, library, scenario)
        verdicts[outcome.verdict] = verdicts.get(outcome.verdict, 0) + 1
        steps += outcome.steps
        count += 1
        if progress is not None:
            progress(count)
        if not outcome.agrees:
            return RandomReport(model.name, seed, count, steps, verdicts, outcome)
    return RandomReport(model.name, seed, count, steps, verdicts, None)


__all__ = [
    "INPUTS_DTYPE",
    "Outcome",
    "RandomReport",
    "Scenario",
    "Step",
    "compile_chart",
    "run_random",
    "run_scenario",
    "scenario_space",
]
