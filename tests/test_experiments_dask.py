"""Sweeps (and tunes) through a real Dask cluster: ``dask scheduler`` and two ``dask worker`` processes
on 127.0.0.1, reached with ``--scheduler tcp://127.0.0.1:PORT``, give the same rows as the local pool
(issue 11; the other tests use a LocalCluster).

The scheduler binds a free port itself (``--port 0``) and writes its address to a scheduler file, so no
port is guessed. Every process runs in its own session and is ended (SIGTERM, then SIGKILL) when the
context exits, also when the test failed or timed out.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from hillclimb.experiments.executor import run_sweep
from hillclimb.experiments.spec import load_spec
from hillclimb.experiments.store import ResultStore

DASK = Path(sys.executable).with_name("dask")
HILLCLIMB = Path(sys.executable).with_name("hillclimb")
#: the columns a run's result consists of (run_time and versions are bookkeeping)
RESULT = ("setting_key", "world", "seed", "outcome", "search_time", "mission_time", "collisions", "distance",
          "ticks")
SWEEP = """\
name: bounce-dask
controller: {kind: bounce}
worlds: [obstacle-front, nhc1]
seeds: 6
faults: thesis
start_jitter: {position_sd: 0.02, heading_sd_deg: 2.0}
max_time: 60
batch: 2
"""
#: a small tune: 2 trials of 2 C-controller missions on NHC1, validated on NHC3
TUNE = """\
name: tune-dask
controller: {kind: c}
parameters:
  DRIVE_SPEED: [20, 100]
  N_DIRECTIONS: [8, 36]
trials: 2
sampler: {seed: 5, startup_trials: 1}
training: {worlds: [nhc1], seeds: 2}
validation: {worlds: [nhc3], seeds: 2}
faults: thesis
max_time: 900
batch: 1
"""


def _end(procs: list[subprocess.Popen[bytes]]) -> None:
    for proc in procs:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
    for proc in procs:
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)


@contextlib.contextmanager
def dask_cluster(folder: Path, *, workers: int = 2, timeout: float = 90.0) -> Iterator[str]:
    """Start the cluster, wait until ``workers`` workers are connected, yield ``tcp://127.0.0.1:PORT``."""
    from distributed import Client

    scheduler_file = folder / "scheduler.json"
    logs = folder / "dask-logs"
    logs.mkdir(parents=True, exist_ok=True)
    procs: list[subprocess.Popen[bytes]] = []

    def start(args: list[str], log: str) -> None:
        with (logs / log).open("wb") as out:
            procs.append(subprocess.Popen([str(DASK), *args], stdout=out, stderr=subprocess.STDOUT,
                                          start_new_session=True))

    try:
        start(["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard", "--no-show",
               "--scheduler-file", str(scheduler_file)], "scheduler.log")
        deadline = time.monotonic() + timeout
        while not scheduler_file.is_file() and time.monotonic() < deadline:
            if procs[0].poll() is not None:
                raise RuntimeError(f"dask scheduler exited: {(logs / 'scheduler.log').read_text()[-2000:]}")
            time.sleep(0.1)
        time.sleep(0.2)  # the file is written in one go, but give the writer a moment to close it
        address = json.loads(scheduler_file.read_text())["address"]
        for i in range(workers):
            start(["worker", address, "--nworkers", "1", "--nthreads", "1", "--no-dashboard",
                   "--name", f"w{i}", "--local-directory", str(folder / f"w{i}")], f"worker{i}.log")
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(workers, timeout=max(1.0, deadline - time.monotonic()))
        yield address
    finally:
        _end(procs)


@pytest.fixture(scope="module")
def scheduler(tmp_path_factory: pytest.TempPathFactory) -> Iterator[str]:
    with dask_cluster(tmp_path_factory.mktemp("dask")) as address:
        yield address


def rows(db: Path) -> list[tuple[object, ...]]:
    with ResultStore(db, readonly=True) as store:
        return [tuple(r[c] for c in RESULT) for r in store.runs()]


def test_sweep_through_a_dask_scheduler_gives_the_local_pools_rows(tmp_path: Path, scheduler: str) -> None:
    spec = tmp_path / "spec.yaml"
    spec.write_text(SWEEP)
    done = subprocess.run([str(HILLCLIMB), "sweep", str(spec), "-o", str(tmp_path / "dask.db"), "--scheduler",
                           scheduler, "-q"], capture_output=True, text=True, timeout=180)
    assert done.returncode == 0, done.stderr
    assert "12 runs, 0 already done, 12 run now" in done.stdout
    run_sweep(load_spec(spec), db=tmp_path / "pool.db", workers=1, progress=False)
    assert rows(tmp_path / "dask.db") == rows(tmp_path / "pool.db")
    assert len(rows(tmp_path / "pool.db")) == 12
    # the tasks ran on the cluster's worker processes (6 tasks of 2 seeds, none in this process)
    assert sum(executed(scheduler).values()) >= 6


def executed(scheduler: str) -> dict[str, int]:
    """Tasks each worker of the cluster has executed so far."""
    from distributed import Client

    def count(dask_worker: Any) -> int:
        return int(dask_worker.state.executed_count)

    with Client(scheduler, timeout="30s") as client:
        return dict(client.run(count))


def test_tune_through_a_dask_scheduler_gives_the_local_pools_trials(tmp_path: Path, scheduler: str) -> None:
    from hillclimb.experiments.tune import load_tune_spec, result_lines, run_tune

    spec = tmp_path / "tune.yaml"
    spec.write_text(TUNE)
    before = sum(executed(scheduler).values())
    done = subprocess.run([str(HILLCLIMB), "tune", str(spec), "-o", str(tmp_path / "dask.db"), "--scheduler",
                           scheduler, "-q"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    # 2 trials and the validation of (at most) 2 settings, one seed per task: 4 + 4 tasks at most
    assert sum(executed(scheduler).values()) - before >= 6
    local = run_tune(load_tune_spec(spec), db=tmp_path / "pool.db", workers=1, progress=False)
    lines = [line for line in done.stdout.splitlines() if line.startswith(("trial", "best", "validation"))]
    assert lines == result_lines(local) and len(lines) == 2 + 1 + 2
    assert rows(tmp_path / "dask.db") == rows(tmp_path / "pool.db")

