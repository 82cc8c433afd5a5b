"""The generated C reads like hand-kept code (issue 10 item 5), checked on real outputs.

On the thesis controller and three of sismic's charts (tests/fixtures/sismic): every state's entry/exit
code and every transition's guard/action is a named function with its YAML ``file:line`` and the code as
written beside it; the engine dispatches through tables of those functions, never ``case <number>:``;
ints whose declared range is proved an invariant are stored narrow, the others stay ``int64_t``; no
comment cites the Python interpreter's internals; the static engine headers are shipped verbatim; and
the core compiles with every unused-code warning an error under gcc and clang.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from generator.build import WARNINGS
from generator.c_names import comment
from generator.differential import compile_chart, run_random
from generator.generate import ENGINE, ENGINE_FILES, generate
from statecharts.analysis.ranges import proven_ranges
from statecharts.loader import load_chart
from statecharts.model import ChartModel

ROOT = Path(__file__).resolve().parent.parent
CHARTS = {
    "controller": ROOT / "statecharts" / "charts" / "controller.yaml",
    "elevator": ROOT / "tests" / "fixtures" / "sismic" / "elevator.yaml",
    "deep_history": ROOT / "tests" / "fixtures" / "sismic" / "deep_history.yaml",
    "nested_parallel": ROOT / "tests" / "fixtures" / "sismic" / "nested_parallel.yaml",
}
#: unused code of any kind is an error (on top of the build's -Wall -Wextra)
UNUSED = ("-Wunused", "-Wunused-function", "-Wunused-parameter", "-Wunused-variable", "-Wunused-macros")


@pytest.fixture(scope="module", params=sorted(CHARTS))
def generated(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> tuple[
        ChartModel, Path]:
    model = load_chart(CHARTS[request.param])
    out = tmp_path_factory.mktemp(request.param)
    generate(model, out)
    return model, out


def _where(model: ChartModel, file: str, line: int) -> str:
    return f"{Path(file).name}:{line}" if Path(file).parent == Path(model.source).parent else f":{line}"


def _doc_then_function(text: str, where: str, signature: str) -> bool:
    """A comment naming ``where`` directly above a function whose header starts with ``signature``."""
    pattern = re.escape(where) + r"\)[^\n]*\n(?: \*[^\n]*\n)* \*/\n" + re.escape(signature)
    return re.search(pattern, text) is not None


def test_every_piece_of_code_is_a_named_function_with_its_yaml_line(
    generated: tuple[ChartModel, Path],
) -> None:
    model, out = generated
    text = (out / "hc_statechart.c").read_text()
    exits_happen = any(t.target for t in model.transitions) or any(
        s.is_history for s in model.states.values()
    )
    for s in model.states.values():
        for role, code in (("entry", s.on_entry), ("exit", s.on_exit)):
            if not code or (role == "exit" and not exits_happen):
                continue
            where = _where(model, s.file, s.code_lines.get(role, s.line))
            match = re.search(re.escape(where) + r"\):\n((?: \*[^\n]*\n)*) \*/\nstatic void (\w+)\(", text)
            assert match is not None, f"no named {role} function for {s.name} at {where}"
            first = code.strip().splitlines()[0].rstrip()
            assert comment(first) in match.group(1), f"{s.name}: the code as written is not beside the C"
            table = "hc_on_entry" if role == "entry" else "hc_on_exit"
            assert re.search(rf"{table}\[HC_N_STATES\] = \{{[^}}]*\] = {match.group(2)},", text)
    for t in model.transitions:
        for role, code in (("guard", t.guard), ("action", t.action)):
            if not code:
                continue
            where = _where(model, t.file, t.code_lines.get(role, t.line))
            kind = "int" if role == "guard" else "void"
            pattern = re.escape(where) + r"\):\n(?: \*[^\n]*\n)* \*/\nstatic " + kind + r" (\w+)_" + role
            match = re.search(pattern, text)
            assert match is not None, f"no named {role} function for {t.describe()} at {where}"


def test_dispatch_is_by_named_function_not_by_number(generated: tuple[ChartModel, Path]) -> None:
    _model, out = generated
    text = (out / "hc_statechart.c").read_text()
    assert not re.search(r"case\s+-?\d+\s*:", text)
    assert not re.search(r"selected\[n\+\+\] = \d", text)  # transitions by their enum names
    assert "hc_transitions_of[s](c, in, considered, selected + n)" in text


def test_declared_ranges_that_hold_are_stored_narrow(generated: tuple[ChartModel, Path]) -> None:
    model, out = generated
    header = (out / "hc_core.h").read_text()
    proven = proven_ranges(model)
    for decl in model.declarations.values():
        if decl.kind != "variable" or decl.type != "int":
            continue
        member = re.search(rf"\n    (\w+) {decl.name}; /\* {re.escape(decl.name)}", header)
        assert member is not None, decl.name
        narrow = decl.name in proven and -(2**31) <= proven[decl.name][0] <= proven[decl.name][1] < 2**31
        assert (member.group(1) in ("int8_t", "int16_t", "int32_t")) == narrow, (decl.name, member.group(1))
    if model.name == "Hill climbing controller":  # climb.yaml: avoid_sign [-1, 1] is only ever -1 or 1
        assert "int8_t avoid_sign;" in header


def test_no_comment_cites_the_interpreter_and_the_engine_is_static(
    generated: tuple[ChartModel, Path],
) -> None:
    _model, out = generated
    for path in sorted(out.glob("hc_*.[ch]")):
        if path.name in ("hc_io.c", "hc_io.h", "hc_batch.c", "hc_platform.h"):
            continue  # the platform layer, not generated from the chart
        assert "sismic" not in path.read_text().lower(), path.name
    for name in ENGINE_FILES:
        static = (ENGINE / name).read_text()
        assert (out / name).read_text() == static
        assert "{{" not in static and "{%" not in static


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_no_unused_code(generated: tuple[ChartModel, Path], cc: str, tmp_path: Path) -> None:
    _model, out = generated
    if shutil.which(cc) is None:
        pytest.skip(f"{cc} is not installed")
    done = subprocess.run(
        [cc, *WARNINGS, *UNUSED, "-O2", "-c", f"-I{out}", f"-I{out / 'lab'}", str(out / "hc_statechart.c"),
         "-o", str(tmp_path / "core.o")],
        capture_output=True, text=True, check=False,
    )
    assert done.returncode == 0 and not done.stderr.strip(), done.stderr


def _chart(tmp_path: Path, preamble: str, code: str) -> Path:
    path = tmp_path / "ranges.yaml"
    path.write_text(
        "statechart:\n  name: ranges\n  preamble: |\n"
        + "".join(f"    {line}\n" for line in preamble.splitlines())
        + "  root state:\n    name: Root\n    initial: A\n    states:\n      - name: A\n"
        "        transitions:\n          - target: A\n            action: |\n"
        + "".join(f"              {line}\n" for line in code.splitlines())
    )
    return path


def test_only_ranges_no_assignment_can_leave_are_narrow(tmp_path: Path) -> None:
    """``k`` ([0, 3], only ever ``netAngle % 4``) and ``s`` ([-1, 1], only literals) are proven;
    ``n`` ([0, 10] but incremented without bound) and ``m`` (no range) are not: they stay int64_t, and
    the C agrees with the interpreter step for step on random inputs either way."""
    path = _chart(
        tmp_path,
        "k: int = 0  # [0, 3]\ns: int = 1  # [-1, 1]\nn: int = 0  # [0, 10]\nm: int = 0\n"
        "w: int = 0  # [0, 100000]",
        "k = netAngle % 4\ns = -1 if k > 1 else 1\nn = n + 1\nm = m + s * k\nw = 7 * k + abs(s)",
    )
    model = load_chart(path)
    assert proven_ranges(model) == {"k": (0, 3), "s": (-1, 1), "w": (0, 100000)}
    generate(model, tmp_path / "c")
    header = (tmp_path / "c" / "hc_core.h").read_text()
    assert "int8_t k;" in header and "int8_t s;" in header and "int32_t w;" in header
    assert "int64_t n;" in header and "int64_t m;" in header
    report = run_random(model, compile_chart(model), n=20, seed=5)
    assert report.agrees, report.first.detail if report.first else ""
