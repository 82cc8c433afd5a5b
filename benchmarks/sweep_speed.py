"""Sweep throughput per controller: missions per minute and simulated seconds per wall second.

Runs a real sweep (process pool, batched tasks, SQLite store) of ``--missions`` seeds of the thesis
default setting on ``--worlds`` for each available controller (bounce; sismic and c when present),
then extrapolates the full thesis reproduction (3 tables × 5 settings × 2 worlds × 100 seeds = 3000
missions; 2600 distinct because the default setting is shared) at the measured rate: at the measured
outcome mix (missions/min) and, as an upper bound, with every run going to the cap (simulated s per
wall s). ``--worlds nhc1,nhc3`` measures both thesis worlds in the one sweep.

    .venv/bin/python benchmarks/sweep_speed.py --missions 100 --max-time 7200 --workers 2 \
        --worlds nhc1,nhc3 --batch 25 --controllers c
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

from hillclimb.errors import HillclimbError
from hillclimb.experiments.executor import run_sweep
from hillclimb.experiments.spec import THESIS_DEFAULT, ExperimentSpec, WorldRef, make_setting
from hillclimb.experiments.store import ResultStore


def measure(
    kind: str, *, missions: int, max_time: float, workers: int, worlds: list[str], batch: int, faults: str
) -> None:
    # the bounce controller has no parameters; the statechart controllers run the thesis default
    setting = make_setting({} if kind == "bounce" else THESIS_DEFAULT)
    spec = ExperimentSpec(
        name=f"bench-{kind}",
        controller=kind,
        settings=(setting,),
        worlds=tuple(WorldRef(w, w) for w in worlds),
        seeds=tuple(range(missions)),
        faults=faults,
        position_sd=0.02,
        heading_sd_deg=2.0,
        max_time=max_time,
        batch=batch,
    )
    with tempfile.TemporaryDirectory() as tmp:
        db = Path(tmp) / "bench.db"
        t0 = time.perf_counter()
        try:
            run_sweep(spec, db=db, workers=workers, progress=False)
        except HillclimbError as exc:
            print(f"{kind:7s} unavailable: {exc.describe()}")
            return
        except Exception as exc:  # a controller kind that is not built yet
            print(f"{kind:7s} unavailable: {type(exc).__name__}: {exc}")
            return
        wall = time.perf_counter() - t0
        with ResultStore(db, readonly=True) as store:
            runs = store.runs()
    simulated = sum(r["mission_time"] or 0.0 for r in runs)
    per_min = len(runs) / wall * 60
    outcomes: dict[str, int] = {}
    for r in runs:
        outcomes[r["outcome"]] = outcomes.get(r["outcome"], 0) + 1
    thesis_min = 2600 / per_min
    # every run to the cap: the bound that holds whatever the controller's outcomes turn out to be
    capped_min = 2600 * max_time / (simulated / wall) / 60
    print(
        f"{kind:7s} {len(runs):4d} missions in {wall:7.1f} s wall: {per_min:8.1f} missions/min, "
        f"{simulated / wall:9.0f} simulated s per wall s; full thesis (2600 distinct runs) ≈ "
        f"{thesis_min:.1f} min at this mix, ≤ {capped_min:.1f} min if every run hit the "
        f"{max_time:g} s cap; outcomes {outcomes}"
    )


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--missions", type=int, default=20)
    ap.add_argument("--max-time", type=float, default=7200.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--worlds", default="nhc1", help="comma-separated world names")
    ap.add_argument("--batch", type=int, default=25)
    ap.add_argument("--faults", default="thesis")
    ap.add_argument("--controllers", default="bounce,sismic,c")
    args = ap.parse_args()
    print(
        f"{args.missions} missions per controller, cap {args.max_time:g} s, {args.workers} workers, "
        f"worlds {args.worlds}, batch {args.batch}, faults {args.faults}"
    )
    for kind in args.controllers.split(","):
        measure(
            kind,
            missions=args.missions,
            max_time=args.max_time,
            workers=args.workers,
            worlds=args.worlds.split(","),
            batch=args.batch,
            faults=args.faults,
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
