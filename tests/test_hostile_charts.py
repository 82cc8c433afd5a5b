"""Hand-made hostile charts (issue 12 items 4 and 7): each is one clear error naming the file (and line
where there is one) from ``check``, ``render`` and ``generate`` — no traceback, no hang, nothing run."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import pytest

from hillclimb.cli import main
from statecharts import yaml_source

HOSTILE = Path(__file__).resolve().parent / "fixtures" / "hostile"
CANARY = "HILLCLIMB_CANARY"
BASE = "statechart:\n  name: t\n  root state:\n    name: Root\n    initial: A\n    states:\n      - name: A\n"


def _deep_yaml() -> str:
    return "statechart: " + "[" * 5000 + "]" * 5000 + "\n"


def _deep_states() -> str:
    depth = yaml_source.MAX_STATE_DEPTH + 2
    lines = ["statechart:", "  name: deep", "  root state:"]
    for d in range(depth):
        pre = "    " + "    " * d
        lines += [f"{pre}name: S{d}", f"{pre}initial: S{d + 1}", f"{pre}states:", f"{pre}  -"]
    lines.append("    " + "    " * depth + f"name: S{depth}")
    return "\n".join(lines) + "\n"


def _many_states() -> str:
    kids = "".join(f"      - name: S{i}\n" for i in range(yaml_source.MAX_STATES + 1))
    return "statechart:\n  name: big\n  root state:\n    name: Root\n    initial: S0\n    states:\n" + kids


def _huge_file() -> str:
    return BASE + "# " + "x" * yaml_source.MAX_CHART_BYTES + "\n"


def _guard(expr: str) -> str:
    return BASE + f"        transitions:\n          - target: A\n            guard: {expr}\n"


def _preamble(chars: int) -> str:
    """A chart whose preamble is ``chars`` characters or more of flat declarations (one per line)."""
    lines, n = [], 0
    while n < chars:
        lines.append(f"    P{len(lines)}: int = {len(lines)}  # a declared parameter [0, 100000]\n")
        n += len(lines[-1]) - 4
    return ("statechart:\n  name: t\n  preamble: |\n" + "".join(lines)
            + "  root state:\n    name: Root\n    initial: A\n    states:\n      - name: A\n")


def _alias_bomb() -> str:
    lines = ["x0: &x0 [a, a, a, a, a, a, a, a, a, a]"]
    for k in range(1, 30):
        lines.append(f"x{k}: &x{k} [" + ", ".join([f"*x{k - 1}"] * 10) + "]")
    return "\n".join(lines) + "\n" + BASE


GENERATED: dict[str, tuple[Callable[[], str], str]] = {
    "deep-yaml": (_deep_yaml, "nested deeper than"),
    "deep-states": (_deep_states, "states nested deeper than"),
    "many-states": (_many_states, "more than 1000 states"),
    "huge-file": (_huge_file, "larger than"),
    "guard-20000-terms": (lambda: _guard(" + ".join(["bumpLeft"] * 20000) + " > 3"), "code longer than"),
    "preamble-too-long": (lambda: _preamble(yaml_source.MAX_PREAMBLE_CHARS + 1),
                          f"preamble: code longer than {yaml_source.MAX_PREAMBLE_CHARS} characters"),
    "guard-deep-tree": (lambda: _guard(" + ".join(["1"] * 2000) + " > 3"), "nested deeper than"),
    "guard-parentheses": (lambda: _guard("(" * 1000 + "1" + ")" * 1000), "too many nested parentheses"),
    "alias-bomb": (_alias_bomb, "more than 100 YAML aliases"),
    "nul-name": (lambda: BASE.replace("name: A\n", 'name: "A\\0"\n').replace("initial: A", 'initial: "A\\0"'),
                 "control character U+0000"),
    "local-tag": (lambda: BASE + "        on entry: !shell 'rm -rf /'\n", "YAML tag '!shell' is not allowed"),
}
#: charts whose defect is in code only: ``render`` draws them (its loading is lenient about code)
LENIENT_RENDER = {"guard-parentheses"}
FILES = {
    "python_tag.yaml": "YAML tag '!!python/name:os.system' is not allowed",
    "python_object.yaml": "YAML tag '!!python/object/apply:os.system' is not allowed",
    "long_include.yaml": "include name must have 1 to 255 characters",
    "binary_include.yaml": "binary.bin:2: not a UTF-8 text file (byte 0x80 at offset 128)",
}


def _commands(chart: Path, out: Path) -> list[list[str]]:
    return [["check", str(chart)], ["render", str(chart), "-o", str(out / "c.dot")],
            ["generate", str(chart), "-o", str(out / "c")]]


def _refused(chart: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], message: str,
             *, names: str | None = None) -> None:
    """Every command refuses ``chart`` with ``message``, naming ``names`` (default: the chart's file)."""
    for argv in _commands(chart, tmp_path):
        code = main(argv)  # an escaping exception fails the test: that is the traceback a user would see
        said = capsys.readouterr()
        text = said.err + said.out  # check reports findings on stdout, errors on stderr
        assert "Traceback" not in text
        if argv[0] == "render" and chart.stem in LENIENT_RENDER:
            assert code == 0, text  # the diagram only shows the guard's text
            continue
        assert code in (1, 2), f"{argv[0]}: exit {code}"
        assert message in text and (names or chart.name) in text, f"{argv[0]}: {text}"
    assert not (tmp_path / CANARY).exists()


@pytest.mark.parametrize("case", sorted(GENERATED))
def test_generated_hostile_chart_is_refused(case: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    make, message = GENERATED[case]
    chart = tmp_path / f"{case}.yaml"
    chart.write_text(make(), encoding="utf-8")
    _refused(chart, tmp_path, capsys, message)


@pytest.mark.parametrize("name", sorted(FILES))
def test_hostile_fixture_is_refused(name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                    monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    _refused(HOSTILE / name, tmp_path, capsys, FILES[name], names="binary.bin" if "binary" in name else None)


def test_binary_chart_names_the_offset(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    chart = tmp_path / "binary.yaml"
    chart.write_bytes(b"statechart:\n  name: \xff\xfe\n")
    _refused(chart, tmp_path, capsys, "binary.yaml:2: not a UTF-8 text file (byte 0xff at offset 20)")


def test_a_chart_at_the_limits_is_accepted(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The limits refuse only what is over them: 1000 states in a ring still check and generate."""
    n = yaml_source.MAX_STATES - 1
    kids = "".join(f"      - name: S{i}\n        transitions:\n          - target: S{(i + 1) % n}\n"
                   f"            guard: bumpLeft\n" for i in range(n))
    chart = tmp_path / "ring.yaml"
    chart.write_text("statechart:\n  name: ring\n  root state:\n    name: Root\n    initial: S0\n"
                     "    states:\n" + kids)
    assert main(["check", str(chart)]) == 0
    assert main(["generate", str(chart), "-o", str(tmp_path / "c")]) == 0
    assert "HC_S_S998" in (tmp_path / "c" / "hc_statechart.c").read_text()
    capsys.readouterr()


def test_a_long_preamble_under_its_own_limit_is_accepted(tmp_path: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    """A preamble is one flat declaration per line, so it has a limit of its own above one guard's: the
    improved chart's ~120 commented declarations are close to MAX_CODE_CHARS, and a chart with twice as
    many still checks and generates."""
    assert yaml_source.MAX_PREAMBLE_CHARS > 2 * yaml_source.MAX_CODE_CHARS
    chart = tmp_path / "long_preamble.yaml"
    chart.write_text(_preamble(2 * yaml_source.MAX_CODE_CHARS))
    assert main(["check", str(chart)]) == 0
    assert main(["generate", str(chart), "-o", str(tmp_path / "c")]) == 0
    capsys.readouterr()


def test_a_contract_outside_the_subset_is_refused_and_never_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    chart = HOSTILE / "contract_canary.yaml"
    code = main(["run", "--chart", str(chart), "--contracts", "--max-time", "1"])
    assert not (tmp_path / CANARY).exists(), "run --contracts executed the chart's contract"
    assert code == 2 and main(["check", str(chart)]) != 0
    capsys.readouterr()


def test_int64_bounds_of_declarations(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A mutant found it: ``y = 9223372036854775808`` passed check and the C refused the constant. One past
    int64_t is refused by check; INT64_MIN itself is accepted and compiles strictly (it has no literal of
    its own in C)."""
    from generator.build import build
    from generator.generate import generate

    too_big = tmp_path / "too_big.yaml"
    too_big.write_text("statechart:\n  name: t\n  preamble: |\n    y = 9223372036854775808\n"
                       "  root state:\n    name: Root\n    initial: A\n    states:\n      - name: A\n")
    assert main(["check", str(too_big)]) != 0
    assert "does not fit in a 64-bit int" in capsys.readouterr().err
    smallest = tmp_path / "smallest.yaml"
    smallest.write_text("statechart:\n  name: t\n  preamble: |\n    y = -9223372036854775808\n"
                        "  root state:\n    name: Root\n    initial: A\n    states:\n      - name: A\n"
                        "        transitions:\n          - target: A\n"
                        "            guard: y < -9223372036854775807\n")
    assert main(["check", str(smallest)]) == 0
    out = tmp_path / "c"
    generate(smallest, out)
    assert build(out, cc="gcc").is_file()
