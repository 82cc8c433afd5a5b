"""CController over the built test core: batch and stream paths, the lab entry, sanitizers, fuzzing."""

from __future__ import annotations

import ctypes
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from generator.build import build
from generator.c_layout import OUTPUTS_DTYPE, assemble
from generator.controller import CController, from_chart, load_library
from generator.fuzz.run import build_fuzzer, run_fuzzer
from generator.oi_stream import encode_group6
from hillclimb.errors import ChartError, SimulationError
from sim.controllers import create_controller
from sim.interface import INPUTS_DTYPE, PHASE_CLIMB, PHASE_SEARCH, empty_inputs

REPO = Path(__file__).resolve().parent.parent
FIXTURE_CORE = REPO / "tests" / "fixtures" / "c"


@pytest.fixture(scope="module")
def library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    src = assemble(FIXTURE_CORE, tmp_path_factory.mktemp("controller-core"))
    return build(src, cache_dir=tmp_path_factory.getbasetemp() / "hc-cache")


def _random_inputs(rng: np.random.Generator, n: int) -> np.ndarray:
    rec = empty_inputs(n)
    rec["play"] = rng.random(n) < 0.1
    rec["bumpLeft"] = rng.random(n) < 0.05
    rec["bumpRight"] = rng.random(n) < 0.05
    rec["netDistance"] = rng.integers(0, 60, n)
    rec["accelX"] = rng.normal(0.0, 0.15, n)
    rec["accelY"] = rng.normal(0.0, 0.05, n)
    rec["wallSignal"] = rng.integers(0, 4096, n)
    return rec


def test_hand_computed_mission_of_the_test_core(library: Path) -> None:
    ctl = CController(1, library=library)
    assert ctl.via_stream  # single missions go through the stream parser
    rec = empty_inputs(1)
    everyone = np.ones(1, dtype=bool)
    left, right = ctl.step(rec, everyone)
    assert (left[0], right[0]) == (0, 0) and ctl.states() == ["Level+Paused"]  # starts paused
    rec["play"] = 1
    left, right = ctl.step(rec, everyone)
    assert (left[0], right[0]) == (100, 120) and ctl.fired() == ["Paused->Drive"]
    rec["play"], rec["bumpRight"], rec["netDistance"] = 0, 1, 1000
    assert tuple(int(v[0]) for v in ctl.step(rec, everyone)) == (-50, -40)
    assert ctl.states() == ["Backup+Level"] and ctl.fired() == ["Drive->Backup"]
    rec["bumpRight"], rec["netDistance"], rec["accelX"] = 0, 1024, 0.15  # 0.0225 >= 0.02: tilted
    ctl.step(rec, everyone)
    assert ctl.states() == ["Backup+Tilted"] and ctl.fired() == ["Level->Tilted"]
    assert ctl.phases().tolist() == [PHASE_CLIMB]
    rec["netDistance"], rec["accelX"], rec["play"] = 1025, 0.1, 1  # backed up 25 mm, level, pause
    ctl.step(rec, everyone)
    assert ctl.states() == ["Level+Paused"] and ctl.fired() == ["Backup->Paused;Tilted->Level"]
    assert ctl.phases().tolist() == [PHASE_SEARCH]
    rec["play"] = 0
    ctl.step(rec, everyone)
    rec["play"] = 1
    ctl.step(rec, everyone)
    assert ctl.fired() == ["Paused->Backup"]  # resume returns to the remembered state


def test_batch_and_stream_paths_agree_step_by_step(library: Path) -> None:
    n, rng = 16, np.random.default_rng(7)
    batch = CController(n, library=library, via_stream=False)
    stream = CController(n, library=library, via_stream=True)
    active = np.ones(n, dtype=bool)
    for tick in range(300):
        rec = _random_inputs(rng, n)
        active[rng.integers(0, n)] = tick < 250
        assert all(np.array_equal(a, b) for a, b in zip(batch.step(rec, active), stream.step(rec, active),
                                                         strict=True))
        assert np.array_equal(batch.outputs, stream.outputs)
        assert batch.states() == stream.states() and batch.fired() == stream.fired()


def test_inactive_robots_are_not_stepped(library: Path) -> None:
    ctl = CController(2, library=library, via_stream=False)
    rec = empty_inputs(2)
    rec["play"] = 1
    left, _ = ctl.step(rec, np.array([True, False]))
    assert left.tolist() == [100, 0] and ctl.states()[0] == "Drive+Level"
    rec["play"] = 0
    ctl.step(rec, np.array([True, True]))
    assert ctl.states() == ["Drive+Level", "Level+Paused"]


def test_instances_are_independent_and_echo_inputs(library: Path) -> None:
    ctl = CController(3, library=library, via_stream=True)
    rec = _random_inputs(np.random.default_rng(3), 3)
    rec["bumpLeft"], rec["wall"] = 1, 1
    ctl.step(rec, np.ones(3, dtype=bool))
    lib = ctypes.CDLL(str(library))
    size = ctl.library.hc_controller_size()
    for i in range(3):
        seen = np.zeros(1, dtype=INPUTS_DTYPE)
        lib.hc_fixture_last_inputs(ctypes.c_void_p(ctl.instances.ctypes.data + i * size),
                                   ctypes.c_void_p(seen.ctypes.data))
        assert seen[0] == rec[i]  # what went through encode -> C parser is what the simulator had


def test_cybersim_entry_runs_the_static_instance_like_an_instance(library: Path) -> None:
    lib = load_library(library)
    lib.hc_static_reset()
    ctl = CController(1, library=library, via_stream=False)
    rng = np.random.default_rng(11)
    for _ in range(100):
        rec = _random_inputs(rng, 1)
        frame = ctypes.create_string_buffer(encode_group6(rec), 56)
        accel = (ctypes.c_double * 3)(rec["accelX"][0], rec["accelY"][0], rec["accelZ"][0])
        right, left = ctypes.c_int16(), ctypes.c_int16()
        status = lib.irobotNavigationStatechartSimulation(
            int(rec["netDistance"][0]), int(rec["netAngle"][0]), ctypes.addressof(frame), 56,
            ctypes.addressof(accel), 3, ctypes.addressof(right), ctypes.addressof(left))
        expect_left, expect_right = ctl.step(rec, np.ones(1, dtype=bool))
        assert status == 0 and (left.value, right.value) == (expect_left[0], expect_right[0])


def test_outputs_layout_matches_c(library: Path) -> None:
    assert OUTPUTS_DTYPE.itemsize == 32 and INPUTS_DTYPE.itemsize == 87
    lib = load_library(library)
    assert lib.hc_controller_size() % lib.hc_controller_alignment() == 0


def test_bad_arguments_are_clear_errors(library: Path) -> None:
    with pytest.raises(SimulationError, match="at least one robot"):
        CController(0, library=library)
    ctl = CController(2, library=library)
    with pytest.raises(SimulationError, match="INPUTS_DTYPE"):
        ctl.step(empty_inputs(3), np.ones(3, dtype=bool))
    # from_chart generates, builds and loads (G2); a bad chart is the loader's one clear error
    with pytest.raises(ChartError, match="cannot read chart"):
        from_chart(Path("/no/such/chart.yaml"), n=1)
    with pytest.raises(ChartError, match="cannot read chart"):
        create_controller("c", n=1, chart=Path("/no/such/chart.yaml"), params={}, contracts=False, seed=0)


def test_sanitizer_build_of_the_test_core(tmp_path: Path) -> None:
    # ASan must be the first library loaded, so the sanitized build runs in a child Python
    src = assemble(FIXTURE_CORE, tmp_path / "src")
    library = build(src, cc="gcc", sanitize=True, cache_dir=tmp_path / "cache")
    runtimes = [subprocess.run(["gcc", f"-print-file-name={name}"], capture_output=True, text=True,
                               check=True).stdout.strip() for name in ("libasan.so", "libubsan.so")]
    script = (
        "import sys, numpy as np\n"
        "from generator.controller import CController\n"
        "from sim.interface import empty_inputs\n"
        "rng = np.random.default_rng(5)\n"
        "for stream in (True, False):\n"
        "    c = CController(8, library=sys.argv[1], via_stream=stream)\n"
        "    for t in range(300):\n"
        "        r = empty_inputs(8)\n"
        "        r['play'] = rng.random(8) < 0.2; r['bumpLeft'] = rng.random(8) < 0.2\n"
        "        r['netDistance'] = rng.integers(-2**31, 2**31 - 1, 8)\n"
        "        r['accelX'] = rng.choice([0.0, 0.5, np.nan, np.inf], 8)\n"
        "        c.step(r, rng.random(8) < 0.9)\n"
        "print('sanitized ok')\n"
    )
    env = dict(os.environ, LD_PRELOAD=":".join(runtimes), ASAN_OPTIONS="detect_leaks=0:abort_on_error=1",
               UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1", PYTHONPATH=str(REPO))
    done = subprocess.run([sys.executable, "-c", script, str(library)], capture_output=True, text=True,
                          env=env, cwd=REPO, timeout=120)
    assert done.returncode == 0 and "sanitized ok" in done.stdout, done.stderr[-2000:]
    assert "runtime error" not in done.stderr


def test_libfuzzer_finds_nothing_in_bounded_time(tmp_path: Path) -> None:
    binary = build_fuzzer(FIXTURE_CORE, tmp_path)
    done = run_fuzzer(binary, seconds=8, corpus=tmp_path / "corpus")
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Done" in done.stderr and "ERROR" not in done.stderr
