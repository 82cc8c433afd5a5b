"""Running a sweep: expand a spec into tasks, skip the runs already stored, and run the rest on a
local process pool or a Dask cluster through one ``concurrent.futures`` code path (issue 6).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import signal
import time
from collections.abc import Callable, Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor, as_completed
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hillclimb.errors import ExperimentError
from hillclimb.experiments.spec import ExperimentSpec
from hillclimb.experiments.store import ResultStore
from hillclimb.experiments.tasks import MissionTask, group_tasks, run_task_group


@dataclass(frozen=True)
class SweepSummary:
    """What a sweep did: runs in the spec, already stored at start, and newly run."""

    spec_hash: str
    total: int
    skipped: int
    ran: int
    wall_time: float


def plan_tasks(spec: ExperimentSpec, done: set[tuple[str, str, int]]) -> list[MissionTask]:
    """Tasks for every (setting, world, seed) not in ``done``, at most ``spec.batch`` seeds each.

    Ordered seed block first, so a partial sweep has covered every setting and world about equally.
    """
    chunks: dict[tuple[int, int, int], tuple[int, ...]] = {}
    for si, setting in enumerate(spec.settings):
        for wi, world in enumerate(spec.worlds):
            todo = [s for s in spec.seeds if (setting.key, world.label, s) not in done]
            for b in range(0, len(todo), spec.batch):
                chunks[(b // spec.batch, si, wi)] = tuple(todo[b : b + spec.batch])
    return [
        MissionTask.of(spec, spec.settings[si], spec.worlds[wi], seeds)
        for (_block, si, wi), seeds in sorted(chunks.items())
    ]


def preflight(spec: ExperimentSpec) -> None:
    """Check worlds, fault profile and every setting's controller parameters in this process, so bad
    input fails at once with one clear error instead of inside every worker."""
    from hillclimb.experiments.tasks import controller_params, load_task_world
    from sim.controllers import create_controller
    from sim.faults import FaultProfile

    FaultProfile.named(spec.faults)
    for world in spec.worlds:
        load_task_world(world)
    for setting in spec.settings:
        create_controller(
            spec.controller,
            n=1,
            chart=None if spec.chart is None else Path(spec.chart),
            params=controller_params(setting),
            contracts=spec.contracts,
            seed=0,
        )


def _quiet_worker() -> None:
    # Ctrl-C goes to the whole process group; the parent handles it, workers must not print tracebacks.
    signal.signal(signal.SIGINT, signal.SIG_IGN)


@contextmanager
def open_executor(
    *, workers: int | None = None, scheduler: str | None = None, dask_local: bool = False
) -> Iterator[Executor]:
    """A ``concurrent.futures`` executor: a local process pool (default, all cores), a Dask cluster at
    ``scheduler`` (``tcp://HOST:PORT``), or a Dask ``LocalCluster`` with ``workers`` processes."""
    if workers is not None and workers < 1:
        raise ExperimentError(f"expected at least 1 worker, got {workers}", field="--workers")
    if scheduler is not None or dask_local:
        from distributed import Client, LocalCluster

        cluster = None
        try:
            if scheduler is not None:
                client = Client(scheduler, timeout="20s")
            else:
                cluster = LocalCluster(
                    n_workers=workers or os.cpu_count() or 1,
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    silence_logs=logging.ERROR,
                )
                client = Client(cluster)
        except OSError as exc:
            raise ExperimentError(f"cannot reach the Dask scheduler: {exc}", field="--scheduler") from None
        try:
            yield client.get_executor(pure=False)
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
        return
    pool = ProcessPoolExecutor(
        max_workers=workers or os.cpu_count() or 1,
        mp_context=multiprocessing.get_context("forkserver"),
        initializer=_quiet_worker,
    )
    try:
        yield pool
    except BaseException:
        # stop at once: running batches are lost (they are not stored), queued ones are cancelled
        for proc in list(getattr(pool, "_processes", {}).values()):
            proc.terminate()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def run_sweep(
    spec: ExperimentSpec,
    *,
    db: str | Path,
    workers: int | None = None,
    scheduler: str | None = None,
    dask_local: bool = False,
    progress: bool = True,
    pool: Executor | None = None,
) -> SweepSummary:
    """Run every run of ``spec`` not yet in ``db``, storing each task's rows as it finishes.

    :param progress: show a rich progress bar (runs done, rate, time left) on stderr.
    :param pool: an executor from :func:`open_executor` to run on (``hillclimb tune`` keeps one open
        for all its trials); default: open one from ``workers``/``scheduler``/``dask_local``.
    """
    t0 = time.perf_counter()
    with ResultStore(db) as store:
        store.add_spec(spec.hash, spec.name, spec.to_json())
        done = store.done_keys(spec.hash)
        total = len(spec.settings) * len(spec.worlds) * len(spec.seeds)
        keys = {(st.key, w.label, s) for st in spec.settings for w in spec.worlds for s in spec.seeds}
        skipped = len(done & keys)
        tasks = plan_tasks(spec, done)
        if tasks:
            preflight(spec)
        ran = 0
        if tasks:
            with (
                contextlib.nullcontext(pool) if pool is not None
                else open_executor(workers=workers, scheduler=scheduler, dask_local=dask_local) as running,
                _progress_bar(progress, total=total, completed=skipped, name=spec.name) as advance,
            ):
                # tasks differing only in world share a batch of spec.batch runs (robots of different
                # worlds, issue 9); resuming redoes at most the groups that were running
                futures: dict[Future[Any], tuple[MissionTask, ...]] = {
                    running.submit(run_task_group, g): g for g in group_tasks(tasks, robots=spec.batch)}
                for fut in as_completed(futures):
                    ran += store.add_runs(fut.result())
                    advance(sum(len(t.seeds) for t in futures[fut]))
    return SweepSummary(spec.hash, total, skipped, ran, time.perf_counter() - t0)


@contextmanager
def _progress_bar(enabled: bool, *, total: int, completed: int, name: str) -> Iterator[Callable[[int], None]]:
    if not enabled:
        yield lambda _n: None
        return
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TaskProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    class RateColumn(TextColumn):
        def render(self, task: Any) -> Any:  # runs per minute over the runs of this session
            speed = task.finished_speed or task.speed
            from rich.text import Text

            return Text(f"{speed * 60:.1f} runs/min" if speed else "– runs/min")

    columns = (
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TaskProgressColumn(),
        RateColumn(""),
        TimeElapsedColumn(),
        TextColumn("left"),
        TimeRemainingColumn(),
    )
    with Progress(*columns, console=Console(stderr=True), transient=False) as bar:
        task_id = bar.add_task(name, total=total, completed=completed)
        yield lambda n: bar.advance(task_id, n)
