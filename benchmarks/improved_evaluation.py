"""Issue 11 evaluation table: success (Wilson 95 %), outcomes, median successful mission and its ratio to
the world's physical limit (``hillclimb worlds limit``), per spec and setting of a results database.

    hillclimb sweep holdout-thesis -o holdout.db && hillclimb sweep holdout-improved -o holdout.db
    .venv/bin/python benchmarks/improved_evaluation.py holdout.db
    .venv/bin/python benchmarks/improved_evaluation.py ablation.db     # one line per setting

The limit is computed per world (generated worlds are regenerated from their seed and family), so the
ratio column is the median over successful runs of mission time / that world's limit.
"""

from __future__ import annotations

import argparse
import json
import sqlite3
import statistics
from collections import Counter
from functools import cache

from hillclimb.experiments.statistics import wilson_interval
from sim.world.builtin import load_world
from sim.world.generate import generate_world
from sim.world.limits import physical_limit


@cache
def limit_seconds(label: str) -> float:
    """Physical limit (s) of a world row label: a built-in name or ``generated:SEED{params}``."""
    if label.startswith("generated:"):
        seed_text, _, params = label[len("generated:"):].partition("{")
        world = generate_world(seed=int(seed_text), **(json.loads("{" + params) if params else {}))
    else:
        world = load_world(label)
    return physical_limit(world).seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("database")
    parser.add_argument("--no-limit", action="store_true", help="skip the physical-limit column")
    args = parser.parse_args()
    db = sqlite3.connect(args.database)
    rows = db.execute("SELECT spec_name, setting_key, world, outcome, mission_time FROM runs "
                      "ORDER BY spec_name, setting_key, world, seed").fetchall()
    groups: dict[tuple[str, str], list[tuple[str, str, float]]] = {}
    for spec, setting, world, outcome, time_s in rows:
        groups.setdefault((spec, setting), []).append((world, outcome, time_s))
    print(f"{'spec':20s} {'setting':38s} {'n':>4s} {'success':>8s} {'Wilson 95 %':>14s} "
          f"{'median s':>9s} {'x limit':>8s}  outcomes")
    for (spec, setting), runs in groups.items():
        n = len(runs)
        wins = [(w, t) for w, o, t in runs if o == "success"]
        lo, hi = wilson_interval(len(wins), n)
        median = statistics.median(t for _, t in wins) if wins else float("nan")
        ratio = (statistics.median(t / limit_seconds(w) for w, t in wins)
                 if wins and not args.no_limit else float("nan"))
        counts = Counter(o for _, o, _ in runs)
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(counts.items()))
        print(f"{spec:20s} {setting or '(default)':38s} {n:4d} {len(wins) / n:8.1%} "
              f"{f'{lo:.1%}-{hi:.1%}':>14s} {median:9.0f} {ratio:8.1f}  {outcomes}")


if __name__ == "__main__":
    main()
