"""Sweeps end to end with the ``bounce`` controller: resume after ``kill -9``, Dask gives the same rows."""

from __future__ import annotations

import contextlib
import os
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

from hillclimb.experiments.executor import run_sweep
from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.store import ResultStore

HILLCLIMB = Path(sys.executable).with_name("hillclimb")
#: the columns a run's result consists of (run_time and versions are bookkeeping)
RESULT = (
    "setting_key",
    "world",
    "seed",
    "outcome",
    "search_time",
    "mission_time",
    "collisions",
    "distance",
    "ticks",
)

SPEC = """\
name: bounce-small
controller: {{kind: bounce}}
worlds: [obstacle-front, nhc1]
seeds: {seeds}
faults: thesis
start_jitter: {{position_sd: 0.02, heading_sd_deg: 2.0}}
max_time: {cap}
batch: {batch}
"""


def spec_file(tmp_path: Path, *, seeds: int, cap: float, batch: int) -> Path:
    path = tmp_path / "spec.yaml"
    path.write_text(SPEC.format(seeds=seeds, cap=cap, batch=batch))
    return path


def results(db: Path) -> list[tuple[object, ...]]:
    with ResultStore(db, readonly=True) as store:
        return [tuple(r[c] for c in RESULT) for r in store.runs()]


def count(db: Path) -> int:
    try:
        with sqlite3.connect(db, timeout=5) as con:
            return int(con.execute("SELECT COUNT(*) FROM runs").fetchone()[0])
    except sqlite3.DatabaseError:  # not created yet, or being created
        return 0


def test_resume_after_kill_9_loses_and_repeats_nothing(tmp_path: Path) -> None:
    spec = spec_file(tmp_path, seeds=24, cap=120.0, batch=2)
    total = 2 * 24
    killed = tmp_path / "killed.db"
    cmd = [str(HILLCLIMB), "sweep", str(spec), "-o", str(killed), "--workers", "2", "-q"]
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        deadline = time.monotonic() + 120
        while count(killed) < 4 and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        assert proc.poll() is None, proc.stderr.read().decode() if proc.stderr else ""
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait()
    finally:
        # the pool's worker processes are in the sweep's session: end them too
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
    partial = count(killed)
    assert 4 <= partial < total
    rerun = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{total} runs" in rerun.stdout
    done_before = int(rerun.stdout.split(" already done")[0].rsplit(" ", 1)[1])
    assert done_before >= partial  # everything committed before the kill was kept
    fresh = tmp_path / "fresh.db"
    run_sweep(load_spec(spec), db=fresh, workers=2, progress=False)
    resumed = results(killed)
    assert len(resumed) == total == len(set((r[0], r[1], r[2]) for r in resumed))
    assert resumed == results(fresh)


def test_dask_local_cluster_gives_the_same_rows(tmp_path: Path) -> None:
    spec = load_spec(spec_file(tmp_path, seeds=4, cap=60.0, batch=2))
    run_sweep(spec, db=tmp_path / "pool.db", workers=1, progress=False)
    run_sweep(spec, db=tmp_path / "dask.db", workers=2, dask_local=True, progress=False)
    assert results(tmp_path / "dask.db") == results(tmp_path / "pool.db")
    assert len(results(tmp_path / "pool.db")) == 8


def test_report_redraws_best_median_worst_runs(tmp_path: Path) -> None:
    from hillclimb.experiments.report import write_report

    spec = load_spec(spec_file(tmp_path, seeds=3, cap=30.0, batch=3))
    run_sweep(spec, db=tmp_path / "r.db", workers=1, progress=False)
    md, _html = write_report(tmp_path / "r.db", tmp_path / "report")
    text = md.read_text()
    for which in ("best", "median", "worst"):
        assert (tmp_path / "report" / f"s0-trajectory-{which}.png").stat().st_size > 1000
    # re-running one seed alone reproduces the batched run's outcome (determinism from the seed)
    assert "re-run gave" not in text
    assert text.count("| default | ") == 2
