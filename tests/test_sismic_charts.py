"""sismic's own example and test charts (tests/fixtures/sismic, LGPL, see NOTICE.md) through the generator.

Issue 10's done-when, as data: every chart listed in :data:`PASSING` generates C that compiles with
``-std=c99 -Wall -Wextra -Werror -pedantic`` under gcc and clang and agrees with sismic on random
scenarios (``hillclimb equivalence --chart X --random N``; 50 here to keep the suite fast, 200 in the
README); every chart in :data:`REFUSED` is refused with one line naming the construct and why C cannot
have it. A chart in neither list fails the test, so a new fixture must be classified.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from generator.build import build
from generator.differential import (
    CSide,
    Scenario,
    Step,
    compile_chart,
    run_random,
    run_scenario,
    scenario_space,
)
from generator.generate import generate
from hillclimb.cli import main
from hillclimb.errors import HillclimbError
from sim.interface import empty_inputs
from statecharts.loader import load_chart
from statecharts.model import ChartModel

SISMIC = Path(__file__).resolve().parent / "fixtures" / "sismic"
RANDOM = 50
PASSING = (
    "actions",
    "composite",
    "deep_history",
    "elevator",
    "elevator_buttons",
    "elevator_contract",
    "final",
    "history",
    "infinite",
    "internal",
    "nested_parallel",
    "nondeterministic",
    "parallel",
    "priority",
    "simple",
    "stopwatch",
)
#: chart → the reason its single error line must give
REFUSED = {
    "heating_off_property": "reads event.event.name: the meta-events a sismic property statechart receives",
    "heating_on_property": "reads event.event.name: the meta-events a sismic property statechart receives",
    "heating_property": "reads event.event.name: the meta-events a sismic property statechart receives",
    "tester_elevator_7th_floor_never_reached": "event.state of sismic's meta-event 'state entered'",
    "tester_elevator_moves_after_10s": "event.state of sismic's meta-event 'state entered'",
    "microwave": "found 'POWER_VALUES = [300, 600, 900, 1200, 1500]' (C has no lists",
    "microwave_with_contracts": "found 'POWER_VALUES = [300, 600, 900, 1200, 1500]'",
    "writer_options": "found 'output = []' (C has no lists",
    "stopwatch_external": "call of stopwatch.reset is outside the C-translatable subset: a method of a "
    "Python object",
    "timer": "print() writes to Python's console, which a C controller does not have",
}


def test_every_fixture_is_classified() -> None:
    charts = {p.stem for p in SISMIC.glob("*.yaml")}
    assert charts == set(PASSING) | set(REFUSED)
    assert len(PASSING) >= 16  # issue 10: at least 16 of sismic's charts


@pytest.mark.parametrize("name", PASSING)
def test_chart_compiles_strictly_and_agrees_with_sismic(name: str, tmp_path: Path) -> None:
    model = load_chart(SISMIC / f"{name}.yaml")
    generate(model, tmp_path / "c")
    build(tmp_path / "c", cc="clang")  # strict flags; raises BuildError with the compiler's message
    library = compile_chart(model, cc="gcc")
    report = run_random(model, library, n=RANDOM, seed=1)
    assert report.agrees, report.first.detail if report.first else ""
    assert report.scenarios == RANDOM and report.steps >= RANDOM
    assert report.verdicts.get("agree", 0) + report.verdicts.get("raised", 0) > RANDOM // 2


@pytest.mark.parametrize("name", sorted(REFUSED))
def test_refused_chart_gets_one_clear_line(
    name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    code = main(["generate", str(SISMIC / f"{name}.yaml"), "-o", str(tmp_path / "c")])
    out, err = capsys.readouterr()
    assert code != 0 and not out
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert f"{name}.yaml:" in lines[0] and REFUSED[name] in lines[0]
    assert not (tmp_path / "c").exists()


def _compiled(name: str) -> tuple[ChartModel, Path]:
    model = load_chart(SISMIC / f"{name}.yaml")
    return model, compile_chart(model)


def test_events_and_parameters_reach_the_c_and_come_back_out() -> None:
    """elevator_buttons: button_2_pushed sends floorSelected(floor=2) to the outbox (sismic's bind())."""
    model, library = _compiled("elevator_buttons")
    scenario = Scenario(steps=(Step(event="button_2_pushed"), Step(wait=3), Step(event="button_0_pushed")))
    outcome = run_scenario(model, library, scenario)
    assert outcome.verdict == "agree", outcome.detail
    c = CSide(library)
    assert c.event_types()["floorSelected"] == {"floor": "int"}
    c.step(Step(event="button_2_pushed"), empty_inputs(1))
    assert c.snapshot().sent == (("floorSelected", (("floor", 2),)),)


def test_typed_external_event_drives_the_elevator() -> None:
    """elevator: queue floorSelected(floor=3); the C moves floor by floor like sismic."""
    model, library = _compiled("elevator")
    steps = (Step(event="floorSelected", params={"floor": 3}),) + tuple(Step() for _ in range(12))
    outcome = run_scenario(model, library, Scenario(steps=steps))
    assert outcome.verdict == "agree", outcome.detail
    c = CSide(library)
    record = empty_inputs(1)
    for step in steps:
        snap = c.step(step, record)
    assert dict(snap.variables)["current"] == 3 and dict(snap.variables)["destination"] == 3
    assert "doorsOpen" in snap.configuration


def test_a_divergence_is_reported_with_a_replayable_scenario(tmp_path: Path) -> None:
    """The comparison is real: sismic's simple chart against the C of a chart that differs in one
    target must diverge, and the printed scenario replays to the same divergence."""
    text = (SISMIC / "simple.yaml").read_text()
    broken = tmp_path / "simple.yaml"
    s2 = "      - name: s2\n        transitions:\n          - target: "
    broken.write_text(text.replace(s2 + "s3", s2 + "s1"))
    assert broken.read_text() != text
    library = compile_chart(load_chart(broken))
    model = load_chart(SISMIC / "simple.yaml")
    report = run_random(model, library, n=50, seed=7)
    assert report.first is not None and "active configuration" in report.first.detail
    again = run_scenario(model, library, Scenario.from_json(report.first.scenario.to_json()))
    assert (again.verdict, again.detail) == ("diverged", report.first.detail)


@pytest.mark.parametrize("name", ["history", "nested_parallel"])
def test_a_core_that_keeps_a_stale_configuration_diverges(name: str, tmp_path: Path) -> None:
    """The C step keeps the active sources and the reported active leaves apart from the configuration,
    rebuilt by a step that changes it. A core whose step forgets that rebuild must be caught (by the
    configuration, or by the leaves it reports), and the real core agrees on the same scenarios."""
    model = load_chart(SISMIC / f"{name}.yaml")
    generate(model, tmp_path / "c")
    source = tmp_path / "c" / "hc_statechart.c"
    text = source.read_text()
    rebuild = "            hc_update_phase(c);\n            hc_configuration_changed(c);\n"
    assert text.count(rebuild) == 1
    source.write_text(text.replace(rebuild, "            hc_update_phase(c);\n"))
    stale = build(tmp_path / "c")
    report = run_random(model, stale, n=20, seed=4)
    assert report.first is not None
    assert "active configuration" in report.first.detail or "reported active leaves" in report.first.detail
    assert run_random(model, compile_chart(model), n=20, seed=4).agrees


def test_cli_random_json_and_replay(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    chart = str(SISMIC / "stopwatch.yaml")
    code = main(["equivalence", "--chart", chart, "--random", "5", "--seed", "2", "--json"])
    out, _err = capsys.readouterr()
    assert code == 0, out
    data = json.loads(out)
    assert data["agrees"] and data["scenarios"] == 5 and data["seed"] == 2
    scenario = tmp_path / "s.json"
    scenario.write_text(Scenario(steps=(Step(event="start"), Step(wait=70), Step(wait=70))).to_json())
    code = main(["equivalence", "--chart", chart, "--replay", str(scenario)])
    out, _err = capsys.readouterr()
    assert code == 0 and "1 scenarios, 3 steps compared (1 agree" in out
    scenario.write_text("{}")
    code = main(["equivalence", "--chart", chart, "--replay", str(scenario)])
    out, err = capsys.readouterr()
    assert code != 0 and "not a scenario" in err and "Traceback" not in out + err


def test_the_thesis_controller_agrees_on_random_scenarios() -> None:
    """Random inputs, play presses and waits through the thesis controller (navigation functions bound
    to each side's own grid): the same chart the missions of tests/test_equivalence.py compare."""
    model = load_chart(Path(__file__).resolve().parent.parent / "statecharts" / "charts" / "controller.yaml")
    report = run_random(model, compile_chart(model), n=20, seed=3)
    assert report.agrees, report.first.detail if report.first else ""
    assert report.verdicts == {"agree": 20}


def test_same_seed_same_scenarios() -> None:
    model, library = _compiled("stopwatch")
    space = scenario_space(model, CSide(library).event_types())
    assert space.draw(5, 3) == space.draw(5, 3) and space.draw(5, 3) != space.draw(5, 4)
    assert space.delays == (0.2, 1.0)


def test_loading_errors_are_hillclimb_errors() -> None:
    with pytest.raises(HillclimbError):
        load_chart(SISMIC / "timer.yaml")
