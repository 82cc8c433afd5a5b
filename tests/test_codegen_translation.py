"""Translation rules of the C generator: names, literals, what is rejected with a GenerationError."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from generator.c_expressions import float_literal, int_literal
from generator.c_names import c_string, identifier
from generator.codegen import tick_events
from generator.generate import generate, render_core
from hillclimb.errors import GenerationError
from sim.interface import empty_inputs
from statecharts.analysis import check_model
from statecharts.loader import load_chart


def _chart(tmp_path: Path, body: str, preamble: str = "n: int = 0\nx: float = 0.0") -> Path:
    text = textwrap.dedent("""\
        statechart:
          name: t
          preamble: |
        {preamble}
          root state:
            name: Root
            initial: A
            states:
        {body}
        """).format(
        preamble=textwrap.indent(preamble, "    "), body=textwrap.indent(textwrap.dedent(body), "      ")
    )
    path = tmp_path / "t.yaml"
    path.write_text(text)
    return path


def test_identifiers_are_valid_unique_c_names() -> None:
    taken: set[str] = set()
    assert identifier("Test for Hill", taken, prefix="HC_S_") == "HC_S_Test_for_Hill"
    assert identifier("Test-for Hill", taken, prefix="HC_S_") == "HC_S_Test_for_Hill_2"
    assert identifier("2nd", taken) == "n2nd"
    assert identifier("int", taken) == "int_" and identifier("errno", taken) == "errno_"


def test_c_strings_and_literals_round_trip() -> None:
    assert c_string('a"b\\c??=ü') == '"a\\"b\\\\c\\?\\?=\\303\\274"'
    assert float_literal(0.1) == "0.1" and float_literal(1e16) == "1e+16" and float_literal(3.0) == "3.0"
    assert float_literal(float("inf")) == "HUGE_VAL"
    assert int_literal(7).code == "7" and not int_literal(7).wide
    assert int_literal(-(2**40)).code == f"(-INT64_C({2**40}))"


def test_events_come_from_bool_inputs_in_record_order(tmp_path: Path) -> None:
    path = _chart(
        tmp_path,
        """\
        - name: A
          transitions:
            - event: wall
              target: A
            - event: bumpLeft
              target: A
            - event: ping
              target: A
        """,
    )
    model = load_chart(path)
    rec = empty_inputs(1)[0]
    rec["wall"], rec["bumpLeft"] = 1, 1
    assert tick_events(model, rec) == ["bumpLeft", "wall"]  # INPUTS_DTYPE order, not document order
    core = render_core(model)["hc_statechart.c"]
    assert "if (in->bumpLeft != 0) {\n        (void)hc_queue(c, HC_EV_bumpLeft);" in core
    assert "ping" in core and "in->ping" not in core


@pytest.mark.parametrize(
    ("code", "message"),
    [
        ("n = x / 2", "assigns a float expression to int n"),
        ("n = netDistance / 2", "assigns a float expression to int n"),
        ("x = math.hypot(accelX, accelY)", "math.hypot is computed by CPython's own algorithm"),
        ("leftWheelSpeed = 0.5", None),  # the Moore check rejects outputs outside entry before us
    ],
)
def test_inexact_code_is_a_generation_error_naming_the_element(
    tmp_path: Path, code: str, message: str | None
) -> None:
    path = _chart(
        tmp_path,
        f"""\
        - name: A
          transitions:
            - target: A
              guard: wall
              action: |
                {code}
        """,
    )
    if message is None:
        with pytest.raises(Exception, match="leftWheelSpeed"):
            generate(path, tmp_path / "out")
        return
    with pytest.raises(GenerationError, match=message) as info:
        generate(path, tmp_path / "out")
    assert "transition A -> A (action)" in info.value.message
    assert (
        info.value.location.file == str(path) and info.value.location.line == 15
    )  # the code line in the YAML


def test_float_output_in_entry_is_rejected(tmp_path: Path) -> None:
    path = _chart(
        tmp_path,
        """\
        - name: A
          on entry: leftWheelSpeed = x * 2
        """,
    )
    with pytest.raises(GenerationError, match=r"state A \(on entry\): assigns a float expression to int"):
        generate(path, tmp_path / "out")


def test_history_without_memory_entered_first_warns_and_reports_where_sismic_raises(tmp_path: Path) -> None:
    """B -> H enters the history before A was ever exited: sismic 1.6.14 has no memory to restore and
    raises; check warns, and the C core sets HC_CORE_NO_MEMORY there (differential check in
    tests/test_sismic_charts.py)."""
    path = _chart(
        tmp_path,
        """\
        - name: B
          transitions:
            - target: H
              guard: bumpLeft
        - name: A
          initial: a
          states:
            - name: H
              type: shallow history
            - name: a
        """,
    ).read_text()
    chart = tmp_path / "first.yaml"
    chart.write_text(path.replace("initial: A", "initial: B", 1))
    (warning,) = [f for f in check_model(load_chart(chart)) if "can be entered before A" in f.message]
    assert warning.severity == "warning"
    core = render_core(load_chart(chart))["hc_statechart.c"]
    assert "c->error = (uint8_t)(c->error | HC_CORE_NO_MEMORY);" in core


def test_history_without_memory_entered_only_after_exit_is_generated(tmp_path: Path) -> None:
    # every way into H leaves A first (a -> B exits A), so sismic always has a memory: accepted
    path = _chart(
        tmp_path,
        """\
        - name: A
          initial: a
          states:
            - name: H
              type: deep history
            - name: a
              transitions:
                - target: B
                  guard: bumpLeft
        - name: B
          transitions:
            - target: H
              guard: bumpRight
        """,
    )
    assert any(p.name == "hc_statechart.c" for p in generate(path, tmp_path / "out"))
    assert not [f for f in check_model(load_chart(path)) if "can be entered before" in f.message]


def test_more_parallel_leaves_than_the_outputs_hold_is_rejected(tmp_path: Path) -> None:
    regions = "".join(
        f"    - name: R{i}\n      initial: r{i}\n      states:\n        - name: r{i}\n" for i in range(5)
    )
    path = _chart(tmp_path, "- name: A\n  parallel states:\n" + textwrap.indent(regions, "  "))
    with pytest.raises(GenerationError, match="up to 5 leaf states"):
        generate(path, tmp_path / "out")


def test_int_division_keeps_python_floor_semantics_in_the_generated_text(tmp_path: Path) -> None:
    path = _chart(
        tmp_path,
        """\
        - name: A
          transitions:
            - guard: 0 < netAngle < 10
              action: |
                n = netAngle // -3 + netAngle % 4
                x = n / 2
        """,
    )
    core = render_core(load_chart(path))["hc_statechart.c"]
    assert (
        "c->v.n = (hc_floordiv_i(in->netAngle, (-3)) + hc_mod_i(in->netAngle, 4));"
        in core
    )
    assert "c->v.x = ((double)c->v.n / 2);" in core
    assert "return (0 < in->netAngle) && (in->netAngle < 10);" in core


def test_a_model_and_params_together_are_rejected(tmp_path: Path) -> None:
    model = load_chart(_chart(tmp_path, "- name: A\n"))
    with pytest.raises(GenerationError, match="params are applied when loading"):
        generate(model, tmp_path / "out", params={"X": "1"})
    files = generate(model, tmp_path / "out")
    assert np.all([p.exists() for p in files])
