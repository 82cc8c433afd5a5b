"""Typed event parameters in the C (inferred by statecharts/expressions.py): refusals, sismic agreement."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import pytest

from generator.build import build
from generator.differential import CSide, Scenario, Step, compile_chart, run_random, run_scenario
from generator.generate import generate, render_core
from hillclimb.errors import GenerationError
from sim.interface import empty_inputs
from statecharts.loader import load_chart

#: int, float and bool parameters; a parameter typed through another event's (the fixpoint of rule 1);
#: guards on parameters; a sent event nobody handles (outbox only)
CHART = """\
statechart:
  name: typed events
  preamble: |
    level = 0
    gain = 0.5
    armed = False
    echoes = 0
  root state:
    name: root
    initial: idle
    states:
      - name: idle
        transitions:
          - event: set
            guard: event.on and event.value > 2
            target: busy
            action: |
              level = event.value
              gain = event.scale
              armed = event.on
          - event: set
            guard: not (event.on and event.value > 2)
            action: send('rejected', value=event.value + 1)
      - name: busy
        on entry: send('echo', value=level * 2, scale=gain / 4, on=not armed)
        transitions:
          - event: echo
            action: |
              echoes += 1
              send('report', total=echoes, ratio=event.scale)
          - guard: after(0.3)
            target: idle
          - event: reset
            target: idle
"""


def _chart(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(textwrap.dedent(text))
    return path


def test_parameter_types_are_inferred(tmp_path: Path) -> None:
    model = load_chart(_chart(tmp_path, CHART))
    library = compile_chart(model)
    assert CSide(library).event_types() == {
        "echo": {"on": "bool", "scale": "float", "value": "int"},
        "rejected": {"value": "int"},
        "report": {"ratio": "float", "total": "int"},
        "reset": {},
        "set": {"on": "bool", "scale": "float", "value": "int"},
    }
    core = render_core(model)
    header = core["hc_core.h"]
    assert "int32_t HC_CALL hc_queue_set(hc_controller_t *c, int on, double scale, int64_t value);" in header
    generate(model, tmp_path / "c")
    build(tmp_path / "c", cc="clang")  # -Werror -pedantic: the union of per-event records is C99


def test_typed_events_agree_with_sismic(tmp_path: Path) -> None:
    model = load_chart(_chart(tmp_path, CHART))
    library = compile_chart(model)
    report = run_random(model, library, n=100, seed=11)
    assert report.agrees, report.first.detail if report.first else ""
    assert report.verdicts.get("agree", 0) > 80
    steps = (Step(event="set", params={"on": True, "scale": 0.75, "value": 5}), Step(), Step(wait=25))
    assert run_scenario(model, library, Scenario(steps=steps)).verdict == "agree"
    c = CSide(library)
    record = empty_inputs(1)
    sent = [c.step(step, record).sent for step in steps]
    assert sent[0] == (("echo", (("on", False), ("scale", 0.1875), ("value", 10))),)
    assert sent[1] == (("report", (("ratio", 0.1875), ("total", 1))),)
    assert c.snapshot().configuration == ("idle", "root")  # after(0.3) fired during the wait


@pytest.mark.parametrize(
    ("body", "message"),
    [
        (
            "- event: go\n  guard: event.speed > 1\n  target: A",
            "reads event.speed, whose C type cannot be inferred",
        ),
        (
            "- event: go\n  action: |\n    n = event.k\n    f = event.k\n  target: A",
            "event parameter go.k is a",
        ),
        (
            "- event: go\n  action: |\n    send('out', a=1)\n    send('out', b=1)\n  target: A",
            "send('out') passes ['b'] but",
        ),
    ],
)
def test_untypable_or_conflicting_parameters_are_refused(tmp_path: Path, body: str, message: str) -> None:
    text = (
        "statechart:\n  name: t\n  preamble: |\n    n = 0\n    f = 0.5\n  root state:\n    name: r\n"
        "    initial: A\n    states:\n      - name: A\n        transitions:\n"
        + textwrap.indent(body, "          ")
        + "\n"
    )
    model = load_chart(_chart(tmp_path, text))
    with pytest.raises(GenerationError, match=re.escape(message)):
        render_core(model)


def test_event_and_parameter_names_that_clash_with_the_api_or_c(tmp_path: Path) -> None:
    """Events named like the API's own functions or C keywords, parameters named like the locals."""
    path = _chart(
        tmp_path,
        """\
        statechart:
          name: names
          preamble: |
            n = 0
          root state:
            name: root
            initial: A
            states:
              - name: A
                transitions:
                  - event: values
                    action: n = event.e
                  - event: int
                    action: |
                      n = event.c
                      send('hc_queue_push', hc_queued=event.c, e=1)
                  - event: e
                    action: n = event.hc_queued
        """,
    )
    model = load_chart(path)
    header = render_core(model)["hc_core.h"]
    assert "hc_queue_values_2(hc_controller_t *c, int64_t e);" in header
    assert "hc_queue_int(hc_controller_t *c, int64_t c_);" in header
    generate(model, tmp_path / "c")
    build(tmp_path / "c", cc="clang")
    report = run_random(model, compile_chart(model), n=30, seed=2)
    assert report.agrees and report.verdicts == {"agree": 30}
