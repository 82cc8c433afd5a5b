"""Issue 12 item 9: libFuzzer on the *generated* thesis controller, through its CyberSim DLL entry
``irobotNavigationStatechartSimulation`` and the OI stream parser, for a bounded 20 s, seeded with the
kept corpus (``generator/fuzz/corpus/``)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from generator.fuzz.run import CORPUS, build_fuzzer, generated_core, run_fuzzer, write_seed_corpus

REPO = Path(__file__).resolve().parent.parent
CONTROLLER = REPO / "statecharts" / "charts" / "controller.yaml"


def test_the_kept_corpus_is_the_seed_corpus(tmp_path: Path) -> None:
    fresh = {p.name: p.read_bytes() for p in write_seed_corpus(tmp_path / "corpus")}
    kept = {p.name: p.read_bytes() for p in CORPUS.iterdir()}
    assert kept == fresh and all(len(b) == 84 for b in kept.values())  # 52 data bytes + 8 + 24


def test_libfuzzer_on_the_generated_thesis_controller_finds_nothing(tmp_path: Path) -> None:
    if shutil.which("clang") is None:
        pytest.fail("clang is not installed (apt-get install clang libclang-rt-dev)")
    core = generated_core(CONTROLLER, tmp_path)
    entry = (core / "irobotNavigationStatechartSimulation.c").read_text()
    assert "irobotNavigationStatechartSimulation(" in entry
    binary = build_fuzzer(core, tmp_path)
    done = run_fuzzer(binary, seconds=20, corpus=tmp_path / "found", seeds=(CORPUS,))
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Done" in done.stderr and "ERROR" not in done.stderr and "runtime error" not in done.stderr
    runs = int(re.search(r"stat::number_of_executed_units:\s+(\d+)", done.stderr).group(1))  # type: ignore[union-attr]
    assert runs > 10_000  # it really ran (a figure, not a speed goal)
    assert len(list(CORPUS.iterdir())) == 7  # the kept corpus is only read
