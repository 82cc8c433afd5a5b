"""Issue 12 item 2: no C injection through names. Every user string that reaches the generated C
(comments, string literals, identifiers) stays text: a state named ``c1 */ int injected(void) ... /*``
must not compile into the controller, and the controller still behaves exactly like sismic."""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from generator.build import WARNINGS, build
from generator.c_names import MAX_IDENTIFIER, c_string, comment, identifier
from generator.controller import CController
from generator.equivalence import Lockstep
from generator.generate import generate
from hillclimb.errors import ChartError
from runtime.sismic_controller import SismicController
from sim.interface import empty_inputs
from statecharts.loader import load_chart

HOSTILE = Path(__file__).resolve().parent / "fixtures" / "hostile"
CHART = HOSTILE / "c_names.yaml"
#: the symbols the names of c_names.yaml would define if any of them escaped its comment or string
INJECTED = {"injected", "injected_chart", "injected_desc", "injected_splice", "injected_decl",
            "injected_root"}


@pytest.mark.parametrize(
    "text",
    ["a */ b", "a /* b", "*/*/", "/*/", "**//**", "a ??/", "???/", "x\\\ny", "nul\x00x", "é\u202e🙂",
     "\r\v\f"],
)
def test_a_comment_is_printable_ascii_without_terminators_or_trigraphs(text: str) -> None:
    out = comment(text)
    assert out.isascii() and out.isprintable()
    assert "*/" not in out and "/*" not in out and "??" not in out and not out.endswith("\\")


def test_string_literals_escape_quotes_backslashes_trigraphs_and_bytes() -> None:
    assert c_string('a"b\\c??/') == '"a\\"b\\\\c\\?\\?/"'
    assert c_string("é\x00") == '"\\303\\251\\000"'


def test_identifiers_are_capped_and_stay_distinct() -> None:
    taken: set[str] = set()
    a, b = identifier("x" * 5000 + "a", taken), identifier("x" * 5000 + "b", taken)
    assert a != b and len(a) <= MAX_IDENTIFIER and len(b) <= MAX_IDENTIFIER
    assert identifier("*/ int f(void); /*", taken) == "int_f_void"


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_hostile_names_do_not_compile_into_the_controller(tmp_path: Path, cc: str) -> None:
    if shutil.which(cc) is None:
        pytest.fail(f"{cc} is not installed (apt-get install {cc})")
    out = tmp_path / "src"
    generate(CHART, out)
    obj = tmp_path / "hc_statechart.o"
    done = subprocess.run(
        [cc, *WARNINGS, "-c", f"-I{out}", f"-I{out / 'lab'}", str(out / "hc_statechart.c"), "-o", str(obj)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0 and not done.stderr, done.stderr
    symbols = subprocess.run(["nm", str(obj)], capture_output=True, text=True, check=True).stdout
    defined = {line.split()[-1] for line in symbols.splitlines() if line.strip()}
    assert not INJECTED & defined, f"injected symbols: {INJECTED & defined}"
    text = "\n".join((out / name).read_text() for name in ("hc_core.h", "hc_statechart.c"))
    assert text.isascii()  # the Unicode name is octal-escaped in strings, <U+XXXX> in comments


def test_hostile_names_still_behave_like_sismic(tmp_path: Path) -> None:
    """Lockstep for 300 ticks on random bumps: same configuration (names decoded from the C strings
    equal sismic's), same wheels; every hostile state is visited."""
    generate(CHART, tmp_path / "src")
    library = build(tmp_path / "src", cache_dir=tmp_path / "cache")
    lock = Lockstep(SismicController(1, chart=CHART), CController(1, library=library, via_stream=False))
    model = load_chart(CHART)
    assert set(lock.candidate.state_names) == set(model.states)  # type: ignore[attr-defined]
    rng = np.random.default_rng(12)
    everyone = np.ones(1, dtype=bool)
    seen = set()
    for _ in range(300):
        rec = empty_inputs(1)
        rec["bumpLeft"] = rng.random() < 0.3
        rec["bumpRight"] = rng.random() < 0.3
        lock.step(rec, everyone)  # raises Diverged on the first difference
        seen.add(lock.states()[0])
    assert seen == {n for n in model.states if n != model.root}


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ('"nul \\0 name"', "control character U+0000"),
        ('"line\\nbreak"', "control character U+000A"),
        ('"' + "n" * 201 + '"', "longer than 200 characters"),
    ],
)
def test_names_a_c_string_cannot_carry_are_refused(tmp_path: Path, name: str, message: str) -> None:
    chart = tmp_path / "bad.yaml"
    chart.write_text(
        f"statechart:\n  name: t\n  root state:\n    name: R\n    initial: {name}\n    states:\n"
        f"      - name: {name}\n"
    )
    with pytest.raises(ChartError, match=re.escape(message)) as err:
        load_chart(chart)
    assert err.value.location.line is not None
