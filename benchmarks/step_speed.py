"""The three speed figures of issue 9 ("Speed of the step"), per core (CPU seconds of this process):

1. batched simulator + C controller in NHC1 (``--robots`` robots, thesis faults, ``--time`` s) —
   goal ≥ 5 M robot-ticks/s per core;
2. generated worlds, one robot each (thesis faults, cap ``--cap`` s), C controller — goal ≥ 2 M
   robot-ticks/s per core; ``--group`` robots of different worlds per batch, the controller made once
   per batch (what the sweep executor does for a spec with ``batch: GROUP``; ``--group 1``: each world
   its own batch, as before issue 9's multi-world batches). A checkout without multi-world batches
   (``--baseline``) runs each world alone and makes the controller per world;
3. one C mission in NHC1 vs the same sismic mission (same process, same seed, ``--mission-time`` s;
   their results are checked equal) — goal ≥ 150×.

``--baseline DIR`` runs the same measurements again in a subprocess on another checkout (e.g. the code
before an optimization), so both sets of figures come from the same load on a shared machine;
``--repeat N`` measures both N times, interleaved, and prints the best figure of each (on a loaded
machine single runs of the same code differed by 15 %); ``--concurrent`` runs the two side by side
each time (two processes on the two cores), so a load change hits both alike.

Run: ``python benchmarks/step_speed.py [--worlds 1000] [--baseline /path/to/old/checkout] [--repeat 3]``.
Figures are printed, never asserted; compilation is excluded (warm-up runs first).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parent.parent


def _multi_world() -> bool:
    """Whether this checkout's simulator steps robots of different worlds in one batch."""
    import inspect

    from sim.engine import Simulator

    return "Sequence[World]" in str(inspect.signature(Simulator.__init__).parameters["world"].annotation)


def figures(args: argparse.Namespace) -> dict[str, Any]:
    from sim.controllers import create_controller
    from sim.mission import run_missions
    from sim.world.builtin import load_world
    from sim.world.generate import generate_world

    nhc1 = load_world("nhc1")
    # warm-up (compilation excluded): the batch path (n > 1) and the single mission's OI stream path
    run_missions(nhc1, create_controller("c", n=2), seeds=[1, 2], faults="thesis", max_time=5.0)
    run_missions(nhc1, create_controller("c", n=1), seeds=[1], faults="thesis", max_time=5.0)
    # and the plain step the sismic mission takes (a cold numba cache compiled it inside figure 3's
    # sismic time: 23 s instead of ~1.7 s, a 1 166x "speed-up" that was compilation)
    run_missions(nhc1, create_controller("sismic", n=1), seeds=[1], faults="thesis", max_time=1.0)
    if _multi_world():
        run_missions([nhc1, generate_world(seed=0)], create_controller("c", n=2), seeds=[1, 2],
                     faults="thesis", max_time=5.0)
    out: dict[str, Any] = {}
    t0 = time.process_time()
    res = run_missions(nhc1, create_controller("c", n=args.robots), seeds=list(range(args.robots)),
                       faults="thesis", max_time=args.time)
    cpu = time.process_time() - t0
    out["batch"] = (sum(r.ticks for r in res), cpu)
    ticks, cpu, setup = 0, 0.0, 0.0
    worlds = [generate_world(seed=seed) for seed in range(args.worlds)]
    group = args.group if _multi_world() else 1
    for lo in range(0, args.worlds, group):
        chunk = worlds[lo:lo + group]
        seeds = list(range(lo, lo + len(chunk)))
        t0 = time.process_time()
        controller = create_controller("c", n=len(chunk))  # the sweep executor makes one per batch
        t1 = time.process_time()
        res = run_missions(chunk if group > 1 else chunk[0], controller, seeds=seeds, faults="thesis",
                           max_time=args.cap)
        cpu += time.process_time() - t1
        setup += t1 - t0
        ticks += sum(r.ticks for r in res)
    out["generated"] = (ticks, cpu, setup, group)
    mission = []
    for kind in ("c", "sismic"):
        t0 = time.process_time()
        controller = create_controller(kind, n=1)
        t1 = time.process_time()
        (res,) = run_missions(nhc1, controller, seeds=[3], faults="thesis", max_time=args.mission_time)
        mission.append((res, time.process_time() - t1, t1 - t0))
    (c, c_cpu, c_setup), (s, s_cpu, s_setup) = mission
    same = (c.outcome, c.ticks, c.collisions, c.distance) == (s.outcome, s.ticks, s.collisions, s.distance)
    out["mission"] = (c.ticks, c_cpu, s_cpu, same, c_setup, s_setup)
    if _has_batch_entry_for_one():
        # the same C core through hc_step_batch instead of the CyberSim stream entry (no OI frame
        # encoded and parsed per tick): what an embedding that calls the core directly pays
        from generator.controller import from_chart

        # warm-up: the n = 2 run above does not make this path ready (measured: 1.18 s for the first
        # mission without it, 0.013 s after), then a fresh controller for the timed mission
        batch_entry = from_chart(None, n=1, via_stream=False)
        run_missions(nhc1, batch_entry, seeds=[3], faults="thesis", max_time=1.0)
        batch_entry = from_chart(None, n=1, via_stream=False)
        t0 = time.process_time()
        (b,) = run_missions(nhc1, batch_entry, seeds=[3], faults="thesis", max_time=args.mission_time)
        b_cpu = time.process_time() - t0
        b_same = ((b.outcome, b.ticks, b.collisions, b.distance)
                  == (s.outcome, s.ticks, s.collisions, s.distance))
        out["mission_batch_entry"] = (b_cpu, b_same)
    return out


def _has_batch_entry_for_one() -> bool:
    """Whether this checkout's C controller takes ``via_stream`` (older baselines may not)."""
    import inspect

    from generator.controller import from_chart

    return "via_stream" in inspect.signature(from_chart).parameters


def best(kept: dict[str, Any] | None, new: dict[str, Any]) -> dict[str, Any]:
    """The better of two measurements, figure by figure (least CPU for the same work; a load spike
    on a shared machine only ever slows a run down)."""
    if kept is None:
        return new
    out = dict(kept)
    for key in ("batch", "generated"):
        if new[key][0] / new[key][1] > kept[key][0] / kept[key][1]:
            out[key] = new[key]
    ticks, c_cpu, s_cpu, same, c_setup, s_setup = kept["mission"]
    n = new["mission"]
    out["mission"] = (ticks, min(c_cpu, n[1]), min(s_cpu, n[2]), same and n[3], min(c_setup, n[4]),
                      min(s_setup, n[5]))
    if "mission_batch_entry" in kept and "mission_batch_entry" in new:
        (k_cpu, k_same), (n_cpu, n_same) = kept["mission_batch_entry"], new["mission_batch_entry"]
        out["mission_batch_entry"] = (min(k_cpu, n_cpu), k_same and n_same)
    return out


def report(label: str, f: dict[str, Any], args: argparse.Namespace) -> None:
    ticks, cpu = f["batch"]
    print(f"[{label}] 1. NHC1, {args.robots} robots, C, thesis faults, {args.time:g} s: "
          f"{ticks / cpu / 1e6:.2f} M robot-ticks/s per core (goal ≥ 5)")
    ticks, cpu, setup, *rest = f["generated"]
    group = rest[0] if rest else 1
    batches = -(-args.worlds // group)
    print(f"[{label}] 2. {args.worlds} generated worlds, 1 robot each, {group} worlds per batch, C, thesis "
          f"faults, cap {args.cap:g} s: {ticks / cpu / 1e6:.2f} M robot-ticks/s per core (goal ≥ 2); with "
          f"the controller made per batch ({setup / batches:.3f} s each): "
          f"{ticks / (cpu + setup) / 1e6:.2f} M")
    ticks, c_cpu, s_cpu, same, c_setup, s_setup = f["mission"]
    print(f"[{label}] 3. one NHC1 mission ({ticks} ticks): C {c_cpu:.3f} s, sismic {s_cpu:.2f} s CPU: "
          f"C {s_cpu / c_cpu:.0f}× faster (goal ≥ 150); with making the controller (C {c_setup:.2f} s, "
          f"sismic {s_setup:.2f} s): {(s_cpu + s_setup) / (c_cpu + c_setup):.0f}×; same result: {same}")
    if "mission_batch_entry" in f:
        b_cpu, b_same = f["mission_batch_entry"]
        print(f"[{label}] 3b. the same mission, C through hc_step_batch (no OI frame per tick): "
              f"C {b_cpu:.3f} s: {s_cpu / b_cpu:.0f}× faster than sismic; same result: {b_same}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=256)
    ap.add_argument("--time", type=float, default=300.0)
    ap.add_argument("--worlds", type=int, default=50)
    ap.add_argument("--cap", type=float, default=7200.0)
    ap.add_argument("--group", type=int, default=10,
                    help="robots of different worlds per batch (figure 2; 10: a spec's default batch)")
    ap.add_argument("--mission-time", type=float, default=600.0)
    ap.add_argument("--baseline", type=Path, help="another checkout to measure in the same run")
    ap.add_argument("--repeat", type=int, default=1,
                    help="measure this tree and the baseline this often, interleaved; print the best of each")
    ap.add_argument("--concurrent", action="store_true",
                    help="run this tree and the baseline side by side (two processes at once) each time")
    ap.add_argument("--json", action="store_true", help=argparse.SUPPRESS)  # the baseline's output
    args = ap.parse_args()
    if args.json:
        print(json.dumps(figures(args)))
        return 0
    print(f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores")
    mine: dict[str, Any] | None = None
    old: dict[str, Any] | None = None
    cmd = [sys.executable, str(Path(__file__).resolve()), "--json", "--robots", str(args.robots),
           "--time", str(args.time), "--worlds", str(args.worlds), "--cap", str(args.cap),
           "--group", str(args.group), "--mission-time", str(args.mission_time)]

    def start(tree: Path) -> subprocess.Popen[str]:
        env = {**os.environ, "PYTHONPATH": str(tree.resolve())}
        return subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                                cwd=tree)

    def result(proc: subprocess.Popen[str], label: str) -> dict[str, Any]:
        out, err = proc.communicate()
        if proc.returncode != 0:
            raise SystemExit(f"{label} failed: {err.strip()[-500:]}")
        return dict(json.loads(out.strip().splitlines()[-1]))

    for _ in range(args.repeat):  # both see the same load; the best of each kept
        if args.baseline and args.concurrent:  # this tree and the baseline at the same time
            procs = start(REPO), start(args.baseline)
            mine, old = best(mine, result(procs[0], "this tree")), best(old, result(procs[1], "baseline"))
            continue
        mine = best(mine, figures(args))
        if args.baseline:
            old = best(old, result(start(args.baseline), "baseline"))
    assert mine is not None
    report("this tree", mine, args)
    if old is not None:
        report("baseline", old, args)
        for key, name in (("batch", "NHC1 batch"), ("generated", "generated worlds (simulation)")):
            print(f"speed-up {name}: {(mine[key][0] / mine[key][1]) / (old[key][0] / old[key][1]):.2f}×")
    return 0


if __name__ == "__main__":
    sys.exit(main())
