"""Speed and memory of the generated C controller (SPEC §7: figures from a script, not from tests).

Prints

1. the C step cost, median / p99 / worst, measured **inside C** by a small timing harness that replays
   the inputs of a recorded mission through ``hc_step`` (``clock_gettime`` around every step; the
   loop overhead, measured with an empty loop, is subtracted), with ``N_DIRECTIONS = 72`` — goal: median
   ≤ 1 µs;
2. the static memory: ``hc_controller_size()`` and ``size`` of the ``.so``;
3. closed-loop mission speed of C vs sismic on the same mission — goal: ≥ 50× faster;
4. batched throughput: ``hc_step_batch`` alone, and the simulator with C in closed loop (robot-ticks/s on
   one core) — goal: ≥ 300 000 robot-ticks/s.

Run: ``.venv/bin/python benchmarks/c_speed.py [--world nhc1] [--time 600] [--robots 256]``.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from generator.build import WARNINGS  # noqa: E402
from generator.controller import CController, from_chart  # noqa: E402
from runtime.sismic_controller import SismicController  # noqa: E402
from sim.config import SimConfig  # noqa: E402
from sim.mission import run_missions  # noqa: E402
from sim.world.builtin import load_world  # noqa: E402

HARNESS = r"""
/* timing harness: replay recorded inputs through hc_step, time every step */
#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "hc_core.h"

static long long now_ns(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (long long)t.tv_sec * 1000000000LL + t.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    long long x = *(const long long *)a, y = *(const long long *)b;
    return (x > y) - (x < y);
}

static hc_controller_t controller;

int main(int argc, char **argv)
{
    FILE *f;
    long size, n, i, rounds = argc > 2 ? atol(argv[2]) : 5, r;
    hc_inputs_t *in;
    hc_outputs_t out;
    long long *dt, overhead, t0, t1, sum = 0;
    if (argc < 2 || (f = fopen(argv[1], "rb")) == NULL) {
        return 1;
    }
    fseek(f, 0, SEEK_END);
    size = ftell(f);
    fseek(f, 0, SEEK_SET);
    n = size / (long)sizeof(hc_inputs_t);
    in = malloc((size_t)size);
    dt = malloc(sizeof(long long) * (size_t)(n * rounds));
    if (in == NULL || dt == NULL || fread(in, sizeof(hc_inputs_t), (size_t)n, f) != (size_t)n) {
        return 1;
    }
    fclose(f);
    for (i = 0; i < 1000; ++i) {
        t0 = now_ns();
        t1 = now_ns();
        dt[i % n] = t1 - t0;
    }
    qsort(dt, (size_t)(n < 1000 ? n : 1000), sizeof(long long), cmp);
    overhead = dt[(n < 1000 ? n : 1000) / 2];
    for (r = 0; r < rounds; ++r) {
        hc_init(&controller);
        for (i = 0; i < n; ++i) {
            t0 = now_ns();
            hc_step(&controller, &in[i], &out);
            t1 = now_ns();
            dt[r * n + i] = t1 - t0 - overhead;
            sum += out.leftWheelSpeed;
        }
    }
    t0 = now_ns();
    for (r = 0; r < rounds; ++r) {
        hc_init(&controller);
        for (i = 0; i < n; ++i) {
            hc_step(&controller, &in[i], &out);
            sum += out.rightWheelSpeed;
        }
    }
    t1 = now_ns();
    /* per step the fastest of the rounds (same state, same inputs): preemption and cache noise removed,
     * so the largest of these is the true worst-case step */
    for (i = 0; i < n; ++i) {
        for (r = 1; r < rounds; ++r) {
            if (dt[r * n + i] < dt[i]) {
                dt[i] = dt[r * n + i];
            }
        }
    }
    qsort(dt, (size_t)n, sizeof(long long), cmp);
    printf("%ld %lld %lld %lld %.1f %lld %lld\n", n, dt[n / 2], dt[(n * 999) / 1000], dt[n - 1],
           (double)(t1 - t0) / (double)(n * rounds), sum, overhead);
    return 0;
}
"""


class Replay:
    """Plays back recorded wheel speeds and phases: the simulator's own cost on the same mission."""

    def __init__(self, left: np.ndarray, right: np.ndarray, phase: np.ndarray) -> None:
        self.n, self.k = 1, 0
        self.left, self.right, self.phase = left, right, phase

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        k = min(self.k, len(self.left) - 1)
        self.k += 1
        return self.left[k:k + 1], self.right[k:k + 1]

    def phases(self) -> np.ndarray:
        return self.phase[max(min(self.k, len(self.phase)) - 1, 0):][:1]

    def states(self) -> list[str]:
        return [""]

    def fired(self) -> list[str]:
        return [""]


def record_inputs(world_name: str, *, params: dict[str, str],
                  max_time: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, float, str]:
    """A sismic mission: inputs (the C harness replays them), wheel speeds, phases, wall time, outcome."""
    # warm-up: with a cold kernel cache (a first run after a source change) the simulator's kernels
    # compiled inside the timed mission (measured: sismic 50.9 s for what takes 1.4 s warm)
    run_missions(load_world(world_name), SismicController(1, params=params), seeds=[1],
                 config=SimConfig(play_presses=(0.5,)), max_time=1.0, record=True)
    ctl = SismicController(1, params=params)
    start = time.perf_counter()
    result = run_missions(load_world(world_name), ctl, seeds=[1], config=SimConfig(play_presses=(0.5,)),
                          max_time=max_time, record=True)[0]
    assert result.trace is not None
    wall = time.perf_counter() - start
    trace = result.trace
    return trace.inputs, trace.left, trace.right, trace.phase, wall, result.outcome


def c_step_cost(inputs: np.ndarray, *, params: dict[str, str], work: Path) -> tuple[str, float]:
    """Run the timing harness over ``inputs``; returns the printable figures and the mean step, ns."""
    from generator.generate import generate

    src = work / "harness"
    generate(REPO / "statecharts" / "charts" / "controller.yaml", src, params=params)
    harness = work / "hc_timing_main.c"
    harness.write_text(HARNESS)
    data = work / "inputs.bin"
    data.write_bytes(np.ascontiguousarray(inputs).tobytes())
    exe = work / "hc_timing"
    sources = [str(p) for p in sorted(src.glob("*.c"))]
    cmd = ["gcc", *WARNINGS, "-O2", f"-I{src}", f"-I{src / 'lab'}", str(harness), *sources, "-lm",
           "-o", str(exe)]
    subprocess.run(cmd, check=True)
    steps, median, p999, worst, mean, _, clock = subprocess.run(
        [str(exe), str(data), "5"], check=True, capture_output=True, text=True).stdout.split()
    # a step that fires nothing now costs less than the spread of two clock reads: its timed cost minus
    # the clock's median cost can be <= 0, so the median is then given as a bound, not as "0 ns"
    shown = (f"{median} ns" if int(median) > 0
             else f"below the clock's resolution (a clock read pair: {clock} ns)")
    return (f"C step cost over {steps} recorded steps (N_DIRECTIONS=72, fastest of 5 replays per step): "
            f"median {shown}, p99.9 {p999} ns, worst {worst} ns; mean {float(mean):.0f} ns in an untimed "
            f"loop   goal: median <= 1000 ns", float(mean))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--world", default="nhc1")
    parser.add_argument("--time", type=float, default=600.0, help="simulated seconds of the mission")
    parser.add_argument("--robots", type=int, default=256, help="batch size for the throughput figures")
    args = parser.parse_args()
    params = {"N_DIRECTIONS": "72"}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        inputs, left, right, phase, sismic_wall, outcome = record_inputs(args.world, params=params,
                                                                         max_time=args.time)
        line, step_mean = c_step_cost(inputs, params=params, work=work)
        print(line)

        lib = from_chart(None, n=1, params=params).library
        so = Path(lib._name)
        size_out = subprocess.run(["size", str(so)], capture_output=True,
                                  text=True).stdout.strip().splitlines()
        print(f"static memory: hc_controller_size() = {lib.hc_controller_size()} bytes per controller; "
              f"size {so.name}: {size_out[-1].split()[:4]} (text data bss dec)")

        world = load_world(args.world)
        config = SimConfig(play_presses=(0.5,))
        start = time.perf_counter()
        run_missions(world, Replay(left, right, phase), seeds=[1], config=config, max_time=args.time)
        sim_wall = time.perf_counter() - start
        print(f"closed-loop mission ({args.world}, {len(inputs)} ticks): sismic {sismic_wall:.2f} s "
              f"({outcome}); the simulator alone, stepped from Python (replaying the wheel speeds) "
              f"{sim_wall:.3f} s; C runs inside the simulator's numba loop (no Python per tick)")
        for via_stream, path in ((False, "hc_step_batch"), (True, "OI stream frames")):
            ctl = from_chart(None, n=1, params=params, via_stream=via_stream)
            # warm-up: numba loads (or compiles) the closed-loop kernel on the first call in a process
            run_missions(world, from_chart(None, n=1, params=params, via_stream=via_stream), seeds=[1],
                         config=config, max_time=1.0)
            start = time.perf_counter()
            c_result = run_missions(world, ctl, seeds=[1], config=config, max_time=args.time)[0]
            c_wall = time.perf_counter() - start
            # the two runs can differ in length (different outcome): compare per tick as well
            per_tick_s, per_tick_c = sismic_wall / len(inputs), c_wall / max(c_result.ticks, 1)
            print(f"  C via {path}: {c_wall:.3f} s ({c_result.outcome}, {c_result.ticks} ticks) = "
                  f"{sismic_wall / c_wall:.1f}x faster (goal >= 50x); per tick sismic "
                  f"{per_tick_s * 1e6:.1f} us "
                  f"vs C {per_tick_c * 1e6:.2f} us = {per_tick_s / per_tick_c:.0f}x")
        sismic_step = (sismic_wall - sim_wall) / len(inputs) * 1e9
        print(f"  controller step alone: sismic {sismic_step:,.0f} ns vs C {step_mean:.0f} ns per tick = "
              f"{sismic_step / step_mean:,.0f}x")

        n = args.robots
        batch = CController(n, library=Path(so), via_stream=False)
        ticks = min(len(inputs), 4000)
        records = np.ascontiguousarray(np.repeat(inputs[:ticks, None], n, axis=1))
        active = np.ones(n, dtype=np.uint8)
        start = time.perf_counter()
        for k in range(ticks):
            batch.step(records[k], active)
        wall = time.perf_counter() - start
        print(f"hc_step_batch alone: {n} robots x {ticks} ticks in {wall:.3f} s = "
              f"{n * ticks / wall:,.0f} robot-ticks/s (incl. one ctypes call per tick)")

        batch = from_chart(None, n=n, params=params, via_stream=False)
        start = time.perf_counter()
        results = run_missions(world, batch, seeds=list(range(1, n + 1)),
                               config=config, max_time=min(args.time, 120.0))
        wall = time.perf_counter() - start
        robot_ticks = sum(r.ticks for r in results)
        c_rate = robot_ticks / wall
        print(f"simulator + C in closed loop: {n} robots, {robot_ticks} robot-ticks in {wall:.2f} s = "
              f"{c_rate:,.0f} robot-ticks/s   goal: >= 300,000")
        m = 8
        sismic = SismicController(m, params=params)
        start = time.perf_counter()
        results = run_missions(world, sismic, seeds=list(range(1, m + 1)), config=config, max_time=60.0)
        wall = time.perf_counter() - start
        s_rate = sum(r.ticks for r in results) / wall
        print(f"simulator + sismic in closed loop: {m} robots, {s_rate:,.0f} robot-ticks/s; "
              f"batched C is {c_rate / s_rate:.0f}x faster")


if __name__ == "__main__":
    main()
