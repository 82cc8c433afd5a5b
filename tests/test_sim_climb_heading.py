"""Closed loop (issue 9 item 1): the climb's uphill search really finds the fall line.

Ten seeded missions per thesis world with the thesis fault profile, each started on the floor 0.35 m
before the foot of the ramp and turned up to 35 degrees off it (seeded), so the search finds the hill
within seconds. On the ramp, facing straight up the fall line gives accelY = 0, so
``atan2(accelY, accelX)`` is the Drive Up heading error. Before the fix (Search Up Right/Left ended
after 1-3 ticks on a wheel transient) the median was 22 degrees, up to 35. The successes also must
not have had a drive wheel over a drop (the wheel-drop switches; issue 9 item 5).
"""

from __future__ import annotations

import math

import numpy as np

from generator.controller import from_chart
from sim.mission import run_missions
from sim.trace import Trace
from sim.world.builtin import load_world
from sim.world.model import StartPose, World


def near_the_foot(world: World, n: int, seed: int) -> list[StartPose]:
    """``n`` seeded start poses before the ramp's low end, facing it within ±35°."""
    face = world.ramps()[0]
    rng = np.random.default_rng(seed)
    eu = np.asarray(face.e_u[:2], dtype=float)
    eu /= np.hypot(*eu)
    up = math.atan2(eu[1], eu[0])
    # where the face emerges from the floor (its low end)
    u_entry = -float(face.point(0.0, face.width / 2)[2]) / float(face.e_u[2])
    poses = []
    for _ in range(n):
        p = np.asarray(face.point(u_entry, face.width * (0.3 + 0.4 * rng.random()))[:2]) - 0.35 * eu
        poses.append(StartPose(x=float(p[0]), y=float(p[1]), heading=up + math.radians(rng.uniform(-35, 35))))
    return poses


def drive_up_error(trace: Trace) -> float | None:
    """Median |atan2(accelY, accelX)| (degrees) over the first Drive Up stretch on the ramp."""
    states = trace.states()
    ticks: list[int] = []
    for k, label in enumerate(states):
        if label == "Drive Up" and trace.pose[k, 4] > 0:
            if ticks and k != ticks[-1] + 1:
                break
            ticks.append(k)
    if not ticks:
        return None
    ax, ay = trace.inputs["accelX"][ticks], trace.inputs["accelY"][ticks]
    return float(np.median(np.abs(np.degrees(np.arctan2(ay, ax)))))


def test_drive_up_follows_the_fall_line() -> None:
    errors = []
    successes = 0
    for name in ("nhc1", "nhc3"):
        world = load_world(name)
        seeds = list(range(10))
        runs = run_missions(world, from_chart(None, n=len(seeds)), seeds=seeds, faults="thesis",
                            max_time=300.0, start_poses=near_the_foot(world, len(seeds), seed=0), record=True)
        for run in runs:
            assert run.trace is not None
            error = drive_up_error(run.trace)
            if error is not None:
                errors.append(error)
            if run.outcome == "success":  # issue 9 item 5: no success with a drive wheel over a drop
                hanging = run.trace.inputs["wheeldropLeft"] | run.trace.inputs["wheeldropRight"]
                assert not hanging.any(), (name, run.seed)
                successes += 1
    assert successes >= 10
    assert len(errors) >= 10  # most of the 20 missions climb
    assert float(np.median(errors)) <= 12.0, sorted(errors)
