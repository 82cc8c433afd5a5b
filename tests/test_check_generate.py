"""``hillclimb check`` reports exactly what ``hillclimb generate`` refuses (issue 10 item 1, issue 12
item 5): check exit 0 <=> generate succeeds, on every chart of the fixtures and the thesis charts."""

from __future__ import annotations

from pathlib import Path

import pytest

from generator.generate import generate
from hillclimb.errors import HillclimbError
from statecharts.analysis import check_model
from statecharts.loader import load_chart

REPO = Path(__file__).resolve().parent.parent
CHARTS = sorted(
    [*(REPO / "tests" / "fixtures").rglob("*.yaml"), *(REPO / "tests" / "fixtures").rglob("*.yml")]
) + sorted((REPO / "statecharts" / "charts").glob("*.yaml"))


def _check_passes(path: Path) -> bool:
    try:
        findings = check_model(load_chart(path, lenient=True))
    except HillclimbError:
        return False  # check exits 2 with the loader's message
    return not any(f.severity == "error" for f in findings)


def _generates(path: Path, out: Path) -> tuple[bool, str]:
    try:
        generate(path, out)
    except HillclimbError as exc:
        return False, exc.describe()
    return True, ""


@pytest.mark.parametrize("path", CHARTS, ids=lambda p: str(p.relative_to(REPO)))
def test_check_passes_exactly_when_generate_succeeds(path: Path, tmp_path: Path) -> None:
    generated, why = _generates(path, tmp_path / "out")
    assert _check_passes(path) == generated, why or "check reports an error generate does not refuse"


def _chart(tmp_path: Path, code: str, *, key: str = "guard", preamble: str = "x: float = 0.0") -> Path:
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  preamble: |\n    " + preamble + "\n  root state:\n    name: r\n"
        "    initial: A\n    states:\n      - name: A\n        transitions:\n          - target: B\n"
        f"            {key}: {code}\n      - name: B\n"
    )
    return path


@pytest.mark.parametrize(
    ("key", "code", "kind", "message"),
    [
        ("guard", "x > 99999999999999999999", "range", "integer literal 99999999999999999999 does not fit"),
        ("guard", "x / 0 > 1", "zero", "divides by a literal zero"),
        ("guard", "x // -0.0 > 1", "zero", "divides by a literal zero"),
        ("action", "x = 1 / 0", "zero", "divides by a literal zero"),
        ("action", "x %= 0", "zero", "divides by a literal zero"),
        ("action", "n = x", "c", "assigns a float expression to int n"),
        ("action", "x = math.hypot(x, x)", "c", "math.hypot is computed by CPython's own algorithm"),
    ],
)
def test_check_catches_what_the_compiler_refuses(
    tmp_path: Path, key: str, code: str, kind: str, message: str
) -> None:
    path = _chart(tmp_path, code, key=key, preamble="x: float = 0.0\n    n: int = 0")
    errors = [f for f in check_model(load_chart(path, lenient=True)) if f.severity == "error"]
    assert [(f.kind, f.line) for f in errors] == [(kind, 13)]
    assert message in errors[0].message
    with pytest.raises(HillclimbError):
        generate(path, tmp_path / "out")


@pytest.mark.parametrize(
    ("action", "line", "message"),
    [
        (["n = n + 1", "send('go', p=x)", "send('go', q=x)"], 17, "send('go') passes ['q'] but"),
        (["n = n + event.speed"], 15, "reads event.speed, whose C type cannot be inferred"),
        (["n = event.k", "x = event.k"], 16, "event parameter go.k is a float here but a int"),
    ],
)
def test_check_reports_the_event_parameters_generate_refuses(
    tmp_path: Path, action: list[str], line: int, message: str
) -> None:
    # cevents refused these at generate time only; the typed checker infers the types (issue 10 item 3)
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  preamble: |\n    x: float = 0.0\n    n: int = 0\n  root state:\n"
        "    name: r\n    initial: A\n    states:\n      - name: A\n        transitions:\n"
        "          - target: A\n            event: go\n            action: |\n"
        + "".join(f"              {code}\n" for code in action)
    )
    (f,) = [f for f in check_model(load_chart(path, lenient=True)) if f.severity == "error"]
    assert (f.kind, f.line) == ("c", line) and message in f.message, f
    assert not _generates(path, tmp_path / "out")[0]


def test_send_of_an_event_nothing_handles_is_a_warning_and_generates(tmp_path: Path) -> None:
    # sismic delivers it to bound interpreters; the C puts it in the outbox (cevents)
    path = _chart(tmp_path, "send('nobody', v=x)", key="action", preamble="x: float = 0.0")
    (f,) = [f for f in check_model(load_chart(path, lenient=True)) if "nobody" in f.message]
    assert (f.kind, f.severity) == ("event", "warning")
    assert _check_passes(path) and _generates(path, tmp_path / "out")[0]


def test_plain_sismic_preamble_literals_are_typed_declarations(tmp_path: Path) -> None:
    path = tmp_path / "c.yaml"
    path.write_text(
        "statechart:\n  name: c\n  preamble: |\n    x = 0\n    limit = 2.5\n    flag = False\n"
        "  root state:\n    name: r\n    on entry: |\n      x = x + 1\n      flag = limit > x\n"
    )
    model = load_chart(path)
    assert {n: (d.type, d.value) for n, d in model.declarations.items()} == {
        "x": ("int", 0),
        "limit": ("float", 2.5),
        "flag": ("bool", False),
    }
    assert _check_passes(path) and _generates(path, tmp_path / "out")[0]


def test_operands_the_c_evaluates_twice_must_be_pure(tmp_path: Path) -> None:
    grid = (
        "GRID_CELLS: int = 11\n    CELL_SIZE: float = 350.0\n    N_DIRECTIONS: int = 18\n"
        "    SEARCH_DISTANCE: float = 5000.0\n    OBSTACLE_DISTANCE: float = 200.0\n"
        "    HILL_THRESHOLD: float = 0.02\n    x: float = 0.0\n    n: int = 0"
    )
    pure = _chart(tmp_path, "0 < wrap180(x) < 5", preamble=grid)
    assert _check_passes(pure) and _generates(pure, tmp_path / "a")[0]
    # mark_track writes the grid: a chained comparison would call it twice in C
    path = _chart(tmp_path, "0 < mark_track(x, x, x, x) < 5", preamble=grid)
    (f,) = [f for f in check_model(load_chart(path, lenient=True)) if f.severity == "error"]
    assert (f.kind, f.line) == ("c", 19) and "evaluates its middle operands twice" in f.message
    assert not _generates(path, tmp_path / "b")[0]


def test_sismic_version_is_one_the_adapter_supports() -> None:
    import re
    import tomllib
    from importlib.metadata import version

    # the adapter reads sismic's private fields (_configuration, _evaluator._context, clock._time):
    # pyproject bounds the versions it was checked with, and the installed one is inside
    deps = tomllib.loads((REPO / "pyproject.toml").read_text())["project"]["dependencies"]
    (spec,) = [d for d in deps if d.startswith("sismic")]
    low, high = re.fullmatch(r"sismic>=([\d.]+),<([\d.]+)", spec).groups()  # type: ignore[union-attr]

    def key(v: str) -> tuple[int, ...]:
        return tuple(int(p) for p in v.split("."))

    assert key(low) <= key(version("sismic")) < key(high)


#: code and structure that check and generate must judge alike (some refused, most accepted)
_SNIPPETS = (
    "1/0", "n // 0", "99999999999999999999999", "send('zz')", "send('go')", "active('Nope')",
    "math.hypot(1.0, 2.0)", "1 if True else 2.5", "not not bumpLeft", "-(-1)", "min(1)", "abs()",
    "mark_track(1, 2, 3, 4) or 1", "0 < wrap180(1) < 3", "True", "leftWheelSpeed", "1e999", "after(1)",
    "leftWheelSpeed = 1.5", "leftWheelSpeed = 3", "x = 1.5", "d0 = 0.5", "wallSignal > 100", "[c for c in x]",
    "netDistance // 3", "math.floor(2.5) > 1", "x.y", "f(a=1)",
)  # fmt: skip
_STRUCTURE = ("", "deep history", "shallow history", "final", "high", "H", "go")


def test_check_and_generate_agree_on_mutants(tmp_path: Path) -> None:
    import random
    import re

    rng = random.Random(20261215)  # seeded: the same mutants every run
    sources = [p for p in CHARTS if p.parent.name in ("charts", "semantics")]
    judged = refused = 0
    for k in range(60):
        source = rng.choice(sources)
        folder = tmp_path / f"m{k}"
        folder.mkdir()
        for sibling in source.parent.glob("*.yaml"):  # includes resolve beside the chart
            (folder / sibling.name).write_text(sibling.read_text())
        text = source.read_text()
        if k % 2:
            spots = list(re.finditer(r"(guard|action|on entry|on exit): (.+)", text))
            choice = rng.choice(_SNIPPETS)
        else:
            spots = list(re.finditer(r"(memory|initial|priority|target|type|event): (.+)", text))
            choice = rng.choice([*_STRUCTURE, *re.findall(r"name: (.+)", text)])
        if not spots:
            continue
        spot = rng.choice(spots)
        chart = folder / source.name
        chart.write_text(text[: spot.start(2)] + choice + text[spot.end(2) :])
        generated, why = _generates(chart, folder / "out")
        assert _check_passes(chart) == generated, (source.name, spot.group(0), choice, why)
        judged += 1
        refused += not generated
    assert judged >= 50 and 5 <= refused <= judged - 5  # both verdicts occur
