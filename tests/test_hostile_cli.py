"""Issue 12 items 6 and 8: the CLI answers bad option values and unwritable outputs with one clear line
(exit 2, no traceback), and SIGINT during ``run --trace`` still writes what was simulated."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from hillclimb.cli import main
from sim.trace import Trace

REPO = Path(__file__).resolve().parent.parent
CONTROLLER = REPO / "statecharts" / "charts" / "controller.yaml"


def _fails_cleanly(argv: list[str], capsys: pytest.CaptureFixture[str], *needles: str) -> str:
    code = main(argv)
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and all(n in err for n in needles), err
    return err


@pytest.fixture
def blocked(tmp_path: Path) -> Path:
    """A folder that cannot be created: its parent is a file."""
    (tmp_path / "file").write_text("x")
    return tmp_path / "file" / "sub"


def test_trace_and_plot_into_an_uncreatable_folder(blocked: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _fails_cleanly(["run", "-c", "bounce", "--max-time", "1", "--trace", str(blocked / "t.npz")], capsys,
                   "--trace", "cannot create folder")
    _fails_cleanly(["run", "-c", "bounce", "--max-time", "1", "--plot", str(blocked / "t.png")], capsys,
                   "--plot", "cannot create folder")


def test_render_into_an_uncreatable_folder(blocked: Path, capsys: pytest.CaptureFixture[str]) -> None:
    _fails_cleanly(["render", str(CONTROLLER), "-o", str(blocked / "c.svg")], capsys, str(blocked))


@pytest.mark.parametrize("value", ["1e308", "inf", "1e7"])
def test_absurd_max_time(value: str, capsys: pytest.CaptureFixture[str]) -> None:
    _fails_cleanly(["run", "-c", "bounce", "--max-time", value], capsys, "--max-time", "finite")


def test_fullwidth_digits_in_a_parameter_are_refused(tmp_path: Path,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    _fails_cleanly(["run", "--max-time", "1", "-p", "DRIVE_SPEED=８０"], capsys, "--param", "ASCII")
    _fails_cleanly(["generate", str(CONTROLLER), "-o", str(tmp_path), "-p", "DRIVE_SPEED=４０"], capsys,
                   "ASCII")


def test_sigint_during_run_writes_the_trace_marked_interrupted(tmp_path: Path) -> None:
    """A real SIGINT to a real subprocess; the trace holds every simulated tick up to it."""
    out = tmp_path / "run.npz"
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    cmd = [sys.executable, "-m", "hillclimb.cli", "run", "-c", "bounce", "--max-time", "100000",
           "--trace", str(out)]
    for wait in (8.0, 25.0):  # the signal must arrive after start-up (imports, JIT); retry once, later
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        time.sleep(wait)
        proc.send_signal(signal.SIGINT)
        _stdout, stderr = proc.communicate(timeout=60)
        assert proc.returncode == 130 and "Traceback" not in stderr, stderr
        if out.exists() and len(Trace.load(out)) > 100:
            break
    assert "marked interrupted" in stderr
    trace = Trace.load(out)
    assert trace.metadata["interrupted"] is True and trace.metadata["outcome"] == "running"
    assert len(trace) > 100  # seconds of simulation, written although the mission never ended
    assert trace.time[-1] < 100000
    assert trace.time[-1] == pytest.approx((len(trace) - 1) * trace.metadata["dt"])
