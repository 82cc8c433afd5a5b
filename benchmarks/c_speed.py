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
    qsort(dt, (size_t)(n * rounds), sizeof(long long), cmp);
    printf("%ld %lld %lld %lld %.1f %lld\n", n * rounds, dt[n * rounds / 2], dt[(n * rounds * 99) / 100],
           dt[n * rounds - 1], (double)(t1 - t0) / (double)(n * rounds), sum);
    return 0;
}
"""


def record_inputs(world_name: str, *, params: dict[str, str],
                  max_time: float) -> tuple[np.ndarray, float, str]:
    """A sismic mission's inputs (the C harness replays them), its wall time and its outcome."""
    ctl = SismicController(1, params=params)
    start = time.perf_counter()
    result = run_missions(load_world(world_name), ctl, seeds=[1], config=SimConfig(play_presses=(0.5,)),
                          max_time=max_time, record=True)[0]
    assert result.trace is not None
    return result.trace.inputs, time.perf_counter() - start, result.outcome


def c_step_cost(inputs: np.ndarray, *, params: dict[str, str], work: Path) -> list[str]:
    """Run the timing harness over ``inputs``; returns the figures as printable lines."""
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
    steps, median, p99, worst, mean, _ = subprocess.run([str(exe), str(data), "5"], check=True,
                                                         capture_output=True, text=True).stdout.split()
    return [f"C step cost over {steps} recorded steps (N_DIRECTIONS=72): median {median} ns, p99 {p99} ns, "
            f"worst {worst} ns, mean {float(mean):.0f} ns (untimed loop)   goal: median <= 1000 ns"]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--world", default="nhc1")
    parser.add_argument("--time", type=float, default=600.0, help="simulated seconds of the mission")
    parser.add_argument("--robots", type=int, default=256, help="batch size for the throughput figures")
    args = parser.parse_args()
    params = {"N_DIRECTIONS": "72"}
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        inputs, sismic_wall, outcome = record_inputs(args.world, params=params, max_time=args.time)
        for line in c_step_cost(inputs, params=params, work=work):
            print(line)

        ctl = from_chart(None, n=1, params=params)
        lib = ctl.library
        so = Path(lib._name)
        size_out = subprocess.run(["size", str(so)], capture_output=True,
                                  text=True).stdout.strip().splitlines()
        print(f"static memory: hc_controller_size() = {lib.hc_controller_size()} bytes per controller; "
              f"size {so.name}: {size_out[-1].split()[:4]} (text data bss dec)")

        start = time.perf_counter()
        c_result = run_missions(load_world(args.world), ctl, seeds=[1], config=SimConfig(play_presses=(0.5,)),
                                max_time=args.time)[0]
        c_wall = time.perf_counter() - start
        print(f"closed-loop mission ({args.world}, {args.time:g} s simulated, {len(inputs)} ticks): "
              f"sismic {sismic_wall:.2f} s ({outcome}), C {c_wall:.3f} s ({c_result.outcome}): "
              f"{sismic_wall / c_wall:.0f}x faster   goal: >= 50x")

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
        results = run_missions(load_world(args.world), batch, seeds=list(range(1, n + 1)),
                               config=SimConfig(play_presses=(0.5,)), max_time=min(args.time, 120.0))
        wall = time.perf_counter() - start
        robot_ticks = sum(r.ticks for r in results)
        print(f"simulator + C in closed loop: {n} robots, {robot_ticks} robot-ticks in {wall:.2f} s = "
              f"{robot_ticks / wall:,.0f} robot-ticks/s   goal: >= 300,000")


if __name__ == "__main__":
    main()
