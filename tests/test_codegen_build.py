"""The generated core builds warning-free (SPEC §7) with gcc, clang and mingw, and runs clean under
ASan + UBSan; the thesis controller generates, builds and matches the sismic adapter on random inputs."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from generator.build import WARNINGS, build
from generator.controller import CController
from generator.generate import generate
from sim.interface import empty_inputs

REPO = Path(__file__).resolve().parent.parent
SEMANTICS = REPO / "tests" / "fixtures" / "charts" / "semantics"
CONTROLLER = REPO / "statecharts" / "charts" / "controller.yaml"


@pytest.mark.parametrize("cc", ["gcc", "clang"])
def test_every_fixture_and_the_thesis_controller_compile_with_strict_flags(tmp_path: Path, cc: str) -> None:
    if shutil.which(cc) is None:
        pytest.fail(f"{cc} is not installed (apt-get install {cc})")
    charts = sorted(SEMANTICS.glob("*.yaml")) + [CONTROLLER]
    for chart in charts:
        out = tmp_path / chart.stem
        files = {p.name for p in generate(chart, out)}
        assert {"hc_core.h", "hc_statechart.c", "hc_python_ops.h", "Makefile"} <= files
        # the generated translation unit (the platform layer is F's and built by the other tests)
        done = subprocess.run(
            [cc, *WARNINGS, "-fsyntax-only", f"-I{out}", f"-I{out / 'lab'}", str(out / "hc_statechart.c")],
            capture_output=True,
            text=True,
            check=False,
        )
        assert done.returncode == 0 and not done.stderr, f"{chart.name}: {done.stderr}"
    # one complete library per compiler: every warning is a BuildError there
    assert build(tmp_path / CONTROLLER.stem, cc=cc, cache_dir=tmp_path / "cache").is_file()


def test_the_thesis_controller_builds_as_a_windows_dll(tmp_path: Path) -> None:
    if shutil.which("x86_64-w64-mingw32-gcc") is None:
        pytest.fail("mingw is not installed (apt-get install gcc-mingw-w64)")
    generate(CONTROLLER, tmp_path / "src")
    assert build(tmp_path / "src", target="windows", cache_dir=tmp_path / "cache").name == "libstatechart.dll"


def test_generated_code_points_back_to_the_yaml(tmp_path: Path) -> None:
    generate(SEMANTICS / "inner_first.yaml", tmp_path)
    text = (tmp_path / "hc_statechart.c").read_text()
    assert "HC_S_Outer = 1, /* inner_first.yaml:11 */" in text
    assert "HC_T_In1__to__In2 = 4, /* In1->In2 (inner_first.yaml:31) */" in text
    assert "static int transitions_Deep(" in text and "static int transitions_Other(" in text
    assert "malloc" not in text and "static hc_" not in (tmp_path / "hc_core.h").read_text()


def test_the_thesis_controller_matches_the_sismic_adapter_on_random_inputs(tmp_path: Path) -> None:
    from runtime.sismic_controller import SismicController

    generate(CONTROLLER, tmp_path / "src")
    library = build(tmp_path / "src", cache_dir=tmp_path / "cache")
    rng = np.random.default_rng(11)
    n = 4
    sismic, cee = SismicController(n), CController(n, library=library)
    dist = np.zeros(n, dtype=np.int64)
    for tick in range(400):
        r = empty_inputs(n)
        r["play"] = tick < 5
        for name, p in (("bumpLeft", 0.03), ("bumpRight", 0.03), ("wall", 0.2), ("cliffFrontLeft", 0.02)):
            r[name] = rng.random(n) < p
        r["wallSignal"] = rng.integers(0, 1000, n)
        dist += rng.integers(0, 3, n)
        r["netDistance"] = dist
        r["netAngle"] = rng.integers(-180, 180, n)
        r["accelX"], r["accelY"] = rng.normal(0, 0.12, n), rng.normal(0, 0.12, n)
        wheels_s, wheels_c = sismic.step(r, np.ones(n, bool)), cee.step(r, np.ones(n, bool))
        assert sismic.states() == cee.states() and sismic.fired() == cee.fired(), f"tick {tick}"
        assert np.array_equal(wheels_s[0], wheels_c[0]) and np.array_equal(wheels_s[1], wheels_c[1])
        assert np.array_equal(sismic.phases(), cee.phases())


def test_differential_tests_run_clean_under_asan_and_ubsan() -> None:
    # ASan must be the first library loaded: the sanitized cores run in a child pytest
    runtimes = [
        subprocess.run(
            ["gcc", f"-print-file-name={name}"], capture_output=True, text=True, check=True
        ).stdout.strip()
        for name in ("libasan.so", "libubsan.so")
    ]
    env = dict(
        os.environ,
        LD_PRELOAD=":".join(runtimes),
        HC_CODEGEN_SANITIZE="1",
        PYTHONPATH=str(REPO),
        HC_CODEGEN_EXAMPLES="20",
        ASAN_OPTIONS="detect_leaks=0:abort_on_error=1",
        UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1",
    )
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-p",
            "no:cacheprovider",
            "-p",
            "no:xdist",
            str(REPO / "tests" / "test_codegen_semantics.py"),
        ],
        capture_output=True,
        text=True,
        env=env,
        cwd=REPO,
        timeout=600,
    )
    assert done.returncode == 0, (done.stdout[-3000:], done.stderr[-3000:])
    assert "runtime error" not in done.stderr and "AddressSanitizer" not in done.stderr
