"""Issue 11 evaluation table: success (Wilson 95 %), outcomes, median successful mission and its ratio to
the world's physical limit (``hillclimb worlds limit``), per spec and setting of a results database.

    hillclimb sweep holdout-thesis -o holdout.db && hillclimb sweep holdout-improved -o holdout.db
    .venv/bin/python benchmarks/improved_evaluation.py holdout.db
    .venv/bin/python benchmarks/improved_evaluation.py ablation.db     # one line per setting

The limit is computed per world (generated worlds are regenerated from their seed and family), so the
ratio column is the median over successful runs of mission time / that world's limit. The median's 95 %
interval is a percentile bootstrap (``hillclimb.experiments.statistics.median_interval``, seeded).

``--clearance`` adds a second table: success by the hill's ramp clearance (``hillclimb worlds limit``:
how much wider than the robot the narrowest way up between the boxes on the ramp is), in bands.
"""

from __future__ import annotations

import argparse
import math
import sqlite3
import statistics
from collections import Counter
from functools import cache
from typing import cast

from hillclimb.errors import WorldError
from hillclimb.experiments.spec import world_from_label
from hillclimb.experiments.statistics import median_interval, wilson_interval
from hillclimb.experiments.tasks import load_task_world
from sim.world.limits import physical_limit, ramp_clearance
from sim.world.model import World

#: clearance bands of the second table (m): [low, high)
BANDS = ((0.0, 0.03), (0.03, 0.07), (0.07, 0.2), (0.2, 1.0))


@cache
def world_of(label: str) -> World:
    """The world of a row label: a built-in name, a world file or ``generated:SEED{params}``."""
    return cast(World, load_task_world(world_from_label(label)))


@cache
def limit_seconds(label: str) -> float:
    """Physical limit (s) of a world row label."""
    return physical_limit(world_of(label)).seconds


@cache
def clearance_of(label: str) -> float:
    """The ramp clearance of a row's world; NaN (in no band) for a world without a hill ramp (mesh
    terrain), which ``ramp_clearance`` refuses."""
    try:
        return ramp_clearance(world_of(label))
    except WorldError:
        return math.nan


def clearance_table(groups: dict[tuple[str, str], list[tuple[str, str, float]]]) -> None:
    labels = [f"{100 * lo:.0f}-{100 * hi:.0f} cm" if hi < 1 else "no narrowing" for lo, hi in BANDS]
    print("\nsuccess by ramp clearance (margin on the robot's radius; 20 cm: nothing on the ramp narrows it)")
    print(f"{'spec':20s} {'setting':38s} " + " ".join(f"{t:>16s}" for t in labels))
    for (spec, setting), runs in groups.items():
        cells = []
        for lo, hi in BANDS:
            band = [o for w, o, _ in runs if lo <= clearance_of(w) < hi]
            wins = sum(1 for o in band if o == "success")
            cells.append(f"{wins:>7d} / {len(band):<4d}" + (f"{wins / len(band):4.0%}" if band else "    "))
        print(f"{spec:20s} {setting or '(default)':38s} " + " ".join(f"{c:>16s}" for c in cells))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("database")
    parser.add_argument("--no-limit", action="store_true", help="skip the physical-limit column")
    parser.add_argument("--clearance", action="store_true", help="add success by the hill's ramp clearance")
    args = parser.parse_args()
    db = sqlite3.connect(args.database)
    rows = db.execute("SELECT spec_name, setting_key, world, outcome, mission_time FROM runs "
                      "ORDER BY spec_name, setting_key, world, seed").fetchall()
    groups: dict[tuple[str, str], list[tuple[str, str, float]]] = {}
    for spec, setting, world, outcome, time_s in rows:
        groups.setdefault((spec, setting), []).append((world, outcome, time_s))
    print(f"{'spec':20s} {'setting':38s} {'n':>4s} {'success':>8s} {'Wilson 95 %':>14s} "
          f"{'median s':>9s} {'median 95 %':>12s} {'x limit':>8s}  outcomes")
    for (spec, setting), runs in groups.items():
        n = len(runs)
        wins = [(w, t) for w, o, t in runs if o == "success"]
        lo, hi = wilson_interval(len(wins), n)
        median = statistics.median(t for _, t in wins) if wins else float("nan")
        mlo, mhi = median_interval([t for _, t in wins])
        ratio = (statistics.median(t / limit_seconds(w) for w, t in wins)
                 if wins and not args.no_limit else float("nan"))
        counts = Counter(o for _, o, _ in runs)
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        print(f"{spec:20s} {setting or '(default)':38s} {n:4d} {len(wins) / n:8.1%} "
              f"{f'{lo:.1%}-{hi:.1%}':>14s} {median:9.0f} {f'{mlo:.0f}-{mhi:.0f}':>12s} {ratio:8.1f}  "
              f"{outcomes}")
    if args.clearance:
        clearance_table(groups)


if __name__ == "__main__":
    main()
