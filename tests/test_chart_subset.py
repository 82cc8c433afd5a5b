"""The C-translatable expression subset and the Moore check (statecharts/expressions.py)."""

from __future__ import annotations

from pathlib import Path

import pytest

from hillclimb.errors import ChartError
from statecharts.loader import load_chart

CHARTS = Path(__file__).parent / "fixtures" / "charts"

TEMPLATE = """\
statechart:
  name: subset
  preamble: |
    SPEED: int = 40
    x: int = 0
  root state:
    name: root
    initial: Drive
    states:
      - name: Drive
        transitions:
          - target: Test for Hill
            event: go
            {key}: {code}
      - name: Test for Hill
"""


def load_with(tmp_path: Path, key: str, code: str, **kwargs: object):
    path = tmp_path / "subset.yaml"
    path.write_text(TEMPLATE.format(key=key, code=code))
    return load_chart(path, **kwargs)  # type: ignore[arg-type]


def test_comprehension_fixture_names_transition_and_line() -> None:
    with pytest.raises(ChartError) as err:
        load_chart(CHARTS / "subset_comprehension.yaml", navigation={"sum": None})
    assert err.value.location.line == 12
    assert err.value.message == (
        "transition Drive -> Test for Hill (guard): a list comprehension is outside the C-translatable subset"
    )


@pytest.mark.parametrize(
    ("key", "code", "message"),
    [
        ("guard", "'[i for i in (1, 2)] == 0'", "a list comprehension is outside the C-translatable subset"),
        ("guard", "'(lambda: 1)() > 0'", "call of a lambda is outside the C-translatable subset"),
        ("guard", "'x in (1, 2)'", "comparison with 'in' is outside the C-translatable subset"),
        ("guard", "'SPEED ** 2 > 0'", "the ** operator is outside the C-translatable subset"),
        ("guard", "'y > 0'", "name 'y' is not declared"),
        ("guard", "'math.pi > 0'", "attribute access is outside the C-translatable subset"),
        ("guard", "'math.exp(1) > 0'", "call of math.exp is outside the C-translatable subset"),
        ("guard", "'x.real > 0'", "attribute access is outside the C-translatable subset"),
        (
            "guard",
            '\'"a" == "a"\'',
            "string 'a' outside active()/send() is outside the C-translatable subset",
        ),
        ("guard", "'after(1) and active(\"Nowhere\")'", "active('Nowhere') names no state of the chart"),
        ("guard", "'send(\"go\")'", "send() is only available in actions"),
        ("guard", "'x +'", "invalid Python (invalid syntax); expected an expression"),
        ("action", "'import math'", "an import is outside the C-translatable subset"),
        ("action", "'for i in (1, 2): x += i'", "a for loop is outside the C-translatable subset"),
        ("action", "'x = (1, 2)[0]'", "a subscript is outside the C-translatable subset"),
        ("action", "'z = 1'", "assigns undeclared variable 'z'"),
        ("action", "'SPEED = 1'", "assigns parameter SPEED, which is read-only"),
        ("action", "'bumpLeft = 1'", "assigns interface input bumpLeft, which is read-only"),
        ("action", "'send(\"go\", n=[1])'", "a list is outside the C-translatable subset"),
        ("action", "'send(\"go\", delay=1)'", "send() parameters are 'name=value' (not **, delay= or name=)"),
        ("guard", "'event.name == 1'", "event.name is not a parameter: C events are enum values"),
        ("guard", "'event.event.name == 1'", "reads event.event.name: the meta-events a sismic property"),
        ("action", "'x = after(2)'", "after() is only available in guards"),
        ("action", "'x = max(1)'", "max() needs at least 2 arguments"),
        ("action", "'x = math.atan2(1)'", "math.atan2() takes 2 arguments, got 1"),
        ("action", "'x = choose(1, 2)'", "call of unknown function 'choose'"),
        ("action", "'x = f\"{x}\"'", "an f-string is outside the C-translatable subset"),
    ],
)
def test_forbidden_constructs(tmp_path: Path, key: str, code: str, message: str) -> None:
    with pytest.raises(ChartError) as err:
        load_with(tmp_path, key, code)
    assert err.value.location.line == 14
    assert err.value.message.startswith(f"transition Drive -> Test for Hill on go ({key}): ")
    assert message in err.value.message


def test_allowed_constructs_pass(tmp_path: Path) -> None:
    code = (
        "|\n              if bumpLeft and not bumpRight:\n                x = -SPEED // 2 % 7\n"
        "              elif 0 < netAngle <= 90:\n                x += int_nav(abs(x), min(1, 2, 3))\n"
        "              else:\n                x = round_up(math.hypot(accelX, accelY) * 100.0) if x else 0\n"
        "              send('go')"
    )
    model = load_with(tmp_path, "action", code, navigation={"int_nav": None, "round_up": None})
    assert model.navigation_used == {"int_nav", "round_up"}
    assert model.uses_math
    assert model.inputs_used == {"bumpLeft", "bumpRight", "netAngle", "accelX", "accelY"}


def test_error_points_at_the_code_line_of_a_block(tmp_path: Path) -> None:
    code = "|\n              x = 1\n              x = [1][0]"
    with pytest.raises(ChartError) as err:
        load_with(tmp_path, "action", code)
    assert err.value.location.line == 16


def test_navigation_arity_comes_from_the_registry(tmp_path: Path) -> None:
    class Signature:
        args = ("int", "int")
        returns = "int"

    with pytest.raises(ChartError, match=r"nav\(\) takes 2 arguments, got 1"):
        load_with(tmp_path, "action", "'x = nav(1)'", navigation={"nav": Signature()})


def test_moore_violation_fixture() -> None:
    with pytest.raises(ChartError) as err:
        load_chart(CHARTS / "moore_violation.yaml")
    assert err.value.location.line == 13
    assert err.value.message == (
        "transition Drive -> Stop on bump (action): assigns output rightWheelSpeed "
        "outside 'on entry' (outputs depend only on the active state: Moore machine, "
        "thesis 3.1)"
    )
