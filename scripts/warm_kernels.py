"""Compile the simulator's numba kernels and build the thesis chart's C library once, before the tests.

On a fresh machine the kernel cache (``sim/kernel_cache.py``) is empty, and ~2 CPU-minutes of numba
compilation is paid by every process that needs a kernel before some process has written it: both
pytest workers and the CLI, Dask and wheel subprocesses their tests start. Compiling each entry point
once here (the batch loop, the Open Interface stream loop, the plain step of the Python controllers:
independent kernels, so on two cores) lets every test process load them instead. It changes no result:
the tests run the same kernels, loaded rather than compiled.

Run: ``python scripts/warm_kernels.py`` (``./test.sh`` runs it beside ruff and mypy).
"""

from __future__ import annotations

import sys
import time
from concurrent.futures import ProcessPoolExecutor

#: entry points, grouped so the two groups take about as long: (controller kind, robots) per mission
GROUPS: tuple[tuple[tuple[str, int], ...], ...] = (
    (("c", 2), ("bounce", 2)),      # the batch loop (C), the plain step (bounce)
    (("c", 1), ("sismic", 1)),      # the OI stream loop (C), the plain step with a Python controller
)


def warm(group: tuple[tuple[str, int], ...]) -> str:
    from sim.controllers import create_controller
    from sim.mission import run_missions
    from sim.world.builtin import load_world

    world = load_world("nhc1")
    done = []
    for kind, n in group:
        t0 = time.monotonic()
        run_missions(world, create_controller(kind, n=n), seeds=list(range(n)), faults="thesis", max_time=1.0)
        done.append(f"{kind} ×{n} {time.monotonic() - t0:.0f} s")
    return ", ".join(done)


def main() -> int:
    t0 = time.monotonic()
    try:
        with ProcessPoolExecutor(max_workers=len(GROUPS)) as pool:
            lines = list(pool.map(warm, GROUPS))
    except Exception as exc:  # e.g. no C compiler: one line; the tests then report it where it matters
        print(f"[warm] not done: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1
    print(f"[warm] kernels ready in {time.monotonic() - t0:.0f} s ({'; '.join(lines)})", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
