"""The simulator's results are bit-identical to the recorded reference (issue 9, "Speed of the step").

``tests/data/reference_traces.json`` holds the sha256 of every trace array of a set of missions (nhc1,
nhc3, generated worlds; clean and thesis faults; sismic and C) and the results of longer C missions
run in the simulator's closed loop, recorded before the simulator was optimized. Any difference is a
bug of the optimization, never a new baseline. Regenerate only for a deliberate model change:
``python tests/test_sim_reference.py --write``.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path
from typing import Any

import pytest

from sim.mission import MissionResult, run_missions

DATA = Path(__file__).parent / "data" / "reference_traces.json"

#: traced missions: (world, faults, seed, time cap s); each run by sismic and by C
TRACED = [
    ("nhc1", "clean", 1, 70.0),
    ("nhc1", "thesis", 2, 40.0),
    ("nhc3", "thesis", 3, 40.0),
    ("generated:4", "clean", 1, 40.0),
    ("generated:5", "thesis", 2, 40.0),
    ("generated:7", "thesis", 2, 240.0),  # a whole mission: search, climb, top, descent (success)
]
#: C missions in the closed loop (no trace): (world, faults, seeds, time cap s); several robots per
#: batch, long enough to climb, collide, fall and time out
CLOSED = [
    ("nhc1", "thesis", [1, 2, 3, 4, 5, 6], 900.0),
    ("nhc3", "thesis", [1, 2, 3], 900.0),
    ("generated:7", "thesis", [1, 2], 600.0),
    ("generated:8", "clean", [3], 600.0),
]
#: C missions of a multi-world batch (one robot in each generated world, seed = world seed), in the
#: closed loop: (first world seed, number of worlds, faults, time cap s). Recorded before the
#: trig cache and the kernel inlining of issue 9's third speed round
MULTI = [(10, 12, "thesis", 3600.0)]
#: terrain (needs the CyberSim reference data): C from the ramp north of the platform, traced
TERRAIN_START = (11.2, 15.3, -90.0)
TERRAIN_CAP = 200.0


def _world(name: str) -> Any:
    from generator.equivalence import load_case_world

    return load_case_world(name)


def _controller(kind: str, n: int) -> Any:
    from sim.controllers import create_controller

    return create_controller(kind, n=n)


def _digest(result: MissionResult) -> dict[str, str]:
    trace = result.trace
    assert trace is not None
    return {name: hashlib.sha256(getattr(trace, name).tobytes()).hexdigest()
            for name in ("time", "pose", "inputs", "left", "right", "phase")}


def _summary(result: MissionResult) -> list[Any]:
    return [result.outcome, result.ticks, result.search_time, result.collisions, result.distance.hex()]


def traced(world: str, faults: str, seed: int, cap: float, kind: str) -> dict[str, Any]:
    (result,) = run_missions(_world(world), _controller(kind, 1), seeds=[seed], faults=faults, max_time=cap,
                             record=True)
    return {"result": _summary(result), "trace": _digest(result)}


def closed(world: str, faults: str, seeds: list[int], cap: float) -> list[list[Any]]:
    results = run_missions(_world(world), _controller("c", len(seeds)), seeds=seeds, faults=faults,
                           max_time=cap)
    return [_summary(r) for r in results]


def multi(first: int, count: int, faults: str, cap: float) -> list[list[Any]]:
    seeds = list(range(first, first + count))
    results = run_missions([_world(f"generated:{s}") for s in seeds], _controller("c", count), seeds=seeds,
                           faults=faults, max_time=cap)
    return [_summary(r) for r in results]


def terrain_world(folder: Path) -> Any:
    import math
    from dataclasses import replace

    from sim.world.cybersim import import_cybersim
    from sim.world.model import StartPose

    world, _warnings = import_cybersim(folder / "Environment - Ramps and hills.xml")
    x, y, h = TERRAIN_START
    return replace(world, start=StartPose(x, y, math.radians(h)))


def terrain(folder: Path) -> dict[str, Any]:
    world = terrain_world(folder)
    (result,) = run_missions(world, _controller("c", 1), seeds=[1], faults="thesis", max_time=TERRAIN_CAP,
                             record=True)
    return {"result": _summary(result), "trace": _digest(result)}


def reference() -> dict[str, Any]:
    return json.loads(DATA.read_text())


def _key(world: str, faults: str, seeds: object, cap: float) -> str:
    return f"{world}/{faults}/{seeds}/{cap:g}"


@pytest.mark.parametrize(("world", "faults", "seed", "cap"), TRACED,
                         ids=[f"{w}-{f}-{s}" for w, f, s, _ in TRACED])
@pytest.mark.parametrize("kind", ["sismic", "c"])
def test_traced_missions_match_the_reference(world: str, faults: str, seed: int, cap: float,
                                             kind: str) -> None:
    want = reference()["traced"][_key(world, faults, seed, cap)]
    assert traced(world, faults, seed, cap, kind) == want


@pytest.mark.parametrize(("world", "faults", "seeds", "cap"), CLOSED,
                         ids=[f"{w}-{f}" for w, f, _, _ in CLOSED])
def test_closed_loop_missions_match_the_reference(world: str, faults: str, seeds: list[int],
                                                  cap: float) -> None:
    want = reference()["closed"][_key(world, faults, ",".join(map(str, seeds)), cap)]
    assert closed(world, faults, seeds, cap) == want


@pytest.mark.parametrize(("first", "count", "faults", "cap"), MULTI,
                         ids=[f"generated{f}-{f + n - 1}-{fa}" for f, n, fa, _ in MULTI])
def test_multi_world_batch_matches_the_reference(first: int, count: int, faults: str, cap: float) -> None:
    want = reference()["multi"][_key("generated", faults, f"{first}-{first + count - 1}", cap)]
    assert multi(first, count, faults, cap) == want


def test_terrain_mission_matches_the_reference(cybersim_dir: Path) -> None:
    assert terrain(cybersim_dir) == reference()["terrain"]


def write() -> None:
    from tests.conftest import CYBERSIM_DIR

    out: dict[str, Any] = {"traced": {}, "closed": {}, "multi": {}}
    for world, faults, seed, cap in TRACED:
        runs = {kind: traced(world, faults, seed, cap, kind) for kind in ("sismic", "c")}
        assert runs["sismic"] == runs["c"], (world, faults, seed)  # sismic and C agree tick for tick
        out["traced"][_key(world, faults, seed, cap)] = runs["c"]
    for world, faults, seeds, cap in CLOSED:
        out["closed"][_key(world, faults, ",".join(map(str, seeds)), cap)] = closed(world, faults, seeds, cap)
    for first, count, faults, cap in MULTI:
        key = _key("generated", faults, f"{first}-{first + count - 1}", cap)
        out["multi"][key] = multi(first, count, faults, cap)
    out["terrain"] = terrain(CYBERSIM_DIR)
    DATA.parent.mkdir(exist_ok=True)
    DATA.write_text(json.dumps(out, indent=1) + "\n")
    print(f"wrote {DATA}")


if __name__ == "__main__" and "--write" in sys.argv:
    write()
