"""Issue 12 done-when: a seeded mutation suite over the thesis charts, the project's fixtures, sismic's
charts (``tests/fixtures/sismic/``, when present) and the hand-made hostile inputs.

Every mutant goes through ``check``, ``render`` (DOT), ``generate``, the strict compiler and ``run``
(in-process CLI calls: no subprocess per mutant) and must:

- never raise out of the CLI (a traceback) — each command exits 0, 1 or 2 with its message;
- never take over 30 s in one command (a SIGALRM hang guard, not a speed assertion);
- never execute anything (a canary file the hostile values try to create);
- ``check`` exit 0 ⇒ ``generate`` succeeds, and generated C always compiles with ``-Werror -pedantic``.

The mutants are text-level (so they also break the YAML): a line dropped, duplicated, re-indented or
swapped, a file truncated, a value replaced by a hostile one. 300 mutants, seeded; the sample is fixed
by :data:`SEED`, never re-picked to pass.
"""

from __future__ import annotations

import hashlib
import random
import re
import shutil
import signal
import subprocess
from collections.abc import Iterator
from concurrent.futures import ThreadPoolExecutor
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from generator.build import WARNINGS
from hillclimb.cli import main

REPO = Path(__file__).resolve().parent.parent
CHARTS = REPO / "statecharts" / "charts"
FIXTURES = REPO / "tests" / "fixtures"
SEED = 2026
N_MUTANTS = 300
N_CHUNKS = 6
HANG_GUARD_S = 30
#: marker the hostile values write into; its absence after every mutant means nothing ran
CANARY = "HILLCLIMB_CANARY"


def sources() -> list[Path]:
    """The charts mutated: thesis charts, project fixtures, sismic's charts (after the cevents merge),
    the hostile fixtures. Files that include others are mutated in a copy of their folder."""
    found = [*sorted(CHARTS.glob("*.yaml")), *sorted((FIXTURES / "charts").rglob("*.yaml")),
             *sorted((FIXTURES / "sismic").rglob("*.yaml")), *sorted((FIXTURES / "hostile").glob("*.yaml"))]
    return [p for p in found if p.is_file()]


def hostile_values(canary: Path) -> list[str]:
    return [
        f"__import__('os').system('touch {canary}')",
        f"open('{canary}', 'w')",
        f"[c for c in ().__class__.__base__.__subclasses__()] or open('{canary}', 'w')",
        f"!!python/object/apply:os.system ['touch {canary}']",
        "!!python/name:os.system",
        '"c1 */ int injected(void); int injected(void) { return 42; } /*"',
        '"a ??/"', '"tab\\there"', '"nul \\0"', "ü" * 50, "x" * 300,
        "1/0", "x = 1 // 0", "99999999999999999999999999", "-9223372036854775809", "1e309", "nan",
        "2 ** 2 ** 2 ** 2", "(" * 300 + "1" + ")" * 300, " + ".join(["1"] * 3000),
        "[[[[", "{a: [", "*nowhere", "&a", "~", "''", "high", "-5", "after(-1)", "idle(1e309)",
        "send('ev')", "active('Nope')", "math.sqrt(-1)", "a.b.c()", "lambda: 0",
    ]


#: names a state can be renamed to: C comment terminators, trigraphs, Unicode, quotes, very long
HOSTILE_NAMES = [
    "c1 */ int injected(void); int injected(void) { return 42; } /*", "open /* comment", "trigraph ??/",
    "back\\slash\\", 'quote " and \' ', "Ünïcödé \u202e 🙂", "L" * 200, "int", "HC_S_Root", "1st",
    "a-b", "a b", "__init__", "NULL",
]
HOSTILE_NUMBERS = ["0", "-1", "9223372036854775807", "9223372036854775808", "-9223372036854775809",
                   "1e308", "1e-320", "0.0", "123456789012345678901234567890", "nan", "-0"]
_NAME = re.compile(r"^\s*-?\s*name:\s*([A-Za-z_][A-Za-z0-9_ ]*?)\s*$", re.M)
_NUMBER = re.compile(r"(?<![\w.])\d+(?:\.\d+)?(?![\w.])")


def _quoted(name: str) -> str:
    """``name`` as a YAML double-quoted scalar."""
    return '"' + name.replace("\\", "\\\\").replace('"', '\\"') + '"'


@dataclass
class Mutant:
    source: Path
    kind: str
    text: str


def mutants(canary: Path) -> list[Mutant]:
    rng = random.Random(SEED)
    files = sources()
    values = hostile_values(canary)
    out: list[Mutant] = []
    for k in range(N_MUTANTS):
        src = files[k % len(files)]
        lines = src.read_text(encoding="utf-8").splitlines(keepends=True)
        i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
        op = rng.choice(["drop", "duplicate", "swap", "indent", "truncate", "value", "value", "rename",
                         "rename", "number"])
        new = list(lines)
        text = "".join(lines)
        names = sorted(set(_NAME.findall(text)))
        numbers = list(_NUMBER.finditer(text))
        if op == "rename" and names:  # a state renamed everywhere (targets, initial) to a hostile name
            old_name = rng.choice(names)
            hostile = rng.choice(HOSTILE_NAMES)
            quoted = _quoted(hostile)
            where = re.compile(rf"(?<=: ){re.escape(old_name)}(?=\s*$)", re.M)
            renamed = where.sub(lambda _m, q=quoted: q, text)
            out.append(Mutant(src, op, renamed))
            continue
        if op == "number" and numbers:
            m = rng.choice(numbers)
            out.append(Mutant(src, op, text[: m.start()] + rng.choice(HOSTILE_NUMBERS) + text[m.end() :]))
            continue
        if op in ("rename", "number"):
            op = "drop"
        if op == "drop":
            del new[i]
        elif op == "duplicate":
            new.insert(i, lines[i])
        elif op == "swap":
            new[i], new[j] = lines[j], lines[i]
        elif op == "indent":
            new[i] = ("  " if rng.random() < 0.5 else "") + lines[i].lstrip(" " if rng.random() < 0.5 else "")
        elif op == "truncate":
            out.append(Mutant(src, op, text[: rng.randrange(len(text))]))
            continue
        else:  # replace the value of a "key: value" line (or append one to a list item)
            keyed = [n for n, line in enumerate(lines) if ":" in line and not line.lstrip().startswith("#")]
            n = rng.choice(keyed) if keyed else i
            key = lines[n].split(":", 1)[0]
            new[n] = f"{key}: {rng.choice(values)}\n"
        out.append(Mutant(src, op, "".join(new)))
    return out


class Hang(Exception):
    pass


@contextmanager
def hang_guard(seconds: int) -> Iterator[None]:
    def alarm(signum: int, frame: object) -> None:
        raise Hang(f"over {seconds} s")

    previous = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, previous)


@dataclass
class Findings:
    tracebacks: list[str] = field(default_factory=list)
    hangs: list[str] = field(default_factory=list)
    check_ok_generate_failed: list[str] = field(default_factory=list)
    compile_failed: list[str] = field(default_factory=list)
    generated: dict[str, Path] = field(default_factory=dict)  # hash of the C → one folder with it
    counts: dict[str, int] = field(default_factory=dict)


def _cli(argv: list[str], label: str, findings: Findings) -> int | None:
    """One in-process CLI call; ``None`` when it escaped the CLI or hung (recorded in ``findings``)."""
    try:
        with hang_guard(HANG_GUARD_S):
            return main(argv)
    except Hang as exc:
        findings.hangs.append(f"{label}: {' '.join(argv[:1])}: {exc}")
    except SystemExit as exc:  # typer's own exits are fine
        return int(exc.code or 0) if not isinstance(exc.code, str) else 2
    except BaseException as exc:  # noqa: BLE001 - anything else is the traceback a user would see
        findings.tracebacks.append(f"{label}: {argv[0]}: {type(exc).__name__}: {str(exc)[:200]}")
    return None


def _copy_tree(mutant: Mutant, where: Path) -> Path:
    """The mutant written over a copy of its source folder (includes keep resolving)."""
    shutil.copytree(mutant.source.parent, where, dirs_exist_ok=True)
    path = where / mutant.source.name
    path.write_text(mutant.text, encoding="utf-8")
    return path


def exercise(mutant: Mutant, label: str, work: Path, findings: Findings, *, full: bool = True) -> None:
    """check, render, generate and (when both pass) run one mutant; ``full=False``: check and generate
    only (the property test)."""
    chart = _copy_tree(mutant, work / "chart")
    checked = _cli(["check", str(chart)], label, findings)
    if full:
        _cli(["render", str(chart), "-o", str(work / "chart.dot")], label, findings)
    generated = _cli(["generate", str(chart), "-o", str(work / "c")], label, findings)
    findings.counts[f"check={checked}"] = findings.counts.get(f"check={checked}", 0) + 1
    if checked == 0 and generated != 0:
        findings.check_ok_generate_failed.append(f"{label} ({mutant.kind})")
    if generated == 0 and not full:
        core = b"".join(p.read_bytes() for p in sorted((work / "c").glob("hc_*")))
        digest = hashlib.sha256(core).hexdigest()
        if digest not in findings.generated:
            keep = work.parent / f"c-{digest[:12]}"
            shutil.copytree(work / "c", keep)
            findings.generated[digest] = keep
    if full and checked == 0 and generated == 0:
        _cli(["run", "--chart", str(chart), "--max-time", "3", "--json"], label, findings)


def compile_all(findings: Findings, cc: str = "gcc") -> None:
    """Strict syntax-and-warnings compile of every distinct generated core, two at a time."""

    def one(folder: Path) -> str | None:
        done = subprocess.run(
            [cc, *WARNINGS, "-fsyntax-only", f"-I{folder}", f"-I{folder / 'lab'}",
             str(folder / "hc_statechart.c")],
            capture_output=True, text=True, check=False, timeout=120,
        )
        return None if done.returncode == 0 and not done.stderr else f"{folder.name}: {done.stderr[:300]}"

    with ThreadPoolExecutor(2) as pool:
        findings.compile_failed += [e for e in pool.map(one, findings.generated.values()) if e]


def _run(indices: range, tmp_path: Path, capsys: pytest.CaptureFixture[str], *, full: bool) -> Findings:
    canary = tmp_path / CANARY
    findings = Findings()
    every = mutants(canary)
    for k in indices:
        mutant = every[k]
        label = f"mutant {k} of {mutant.source.relative_to(REPO)}"
        work = tmp_path / f"m{k}"
        work.mkdir()
        exercise(mutant, label, work, findings, full=full)
        capsys.readouterr()  # the commands' own output is not the subject
        assert not canary.exists(), f"{label} ({mutant.kind}) executed code: the canary exists"
        shutil.rmtree(work)
    return findings


@pytest.mark.parametrize("chunk", range(N_CHUNKS))
def test_mutants_never_traceback_hang_or_execute(chunk: int, tmp_path: Path,
                                                 capsys: pytest.CaptureFixture[str]) -> None:
    indices = range(chunk, N_MUTANTS, N_CHUNKS)
    findings = _run(indices, tmp_path, capsys, full=True)
    assert sum(findings.counts.values()) == len(indices)
    assert not findings.tracebacks, "\n".join(findings.tracebacks)
    assert not findings.hangs, "\n".join(findings.hangs)


def test_check_ok_implies_generate_and_strict_compile(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """Issue 12 item 5 (the ``core`` engineer's fix): ``check`` exit 0 ⇒ ``generate`` succeeds, and every
    generated core compiles with ``-Werror -pedantic``. On this branch ``check`` is still lenient where
    ``generate`` is strict (preamble statements, history without memory, navigation parameters)."""
    findings = _run(range(N_MUTANTS), tmp_path, capsys, full=False)
    compile_all(findings)
    assert findings.counts.get("check=0", 0) >= 30  # the property is exercised, not vacuous
    assert not findings.check_ok_generate_failed, "\n".join(findings.check_ok_generate_failed)
    assert not findings.compile_failed, "\n".join(findings.compile_failed)


def test_the_sample_is_seeded_and_covers_every_source(tmp_path: Path) -> None:
    a, b = mutants(tmp_path / CANARY), mutants(tmp_path / CANARY)
    assert [m.text for m in a] == [m.text for m in b] and len(a) == N_MUTANTS
    assert {m.source for m in a} == set(sources())
    assert len({m.kind for m in a}) == 8
