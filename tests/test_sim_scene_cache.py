"""Simulators of the same world reuse its compiled scene and spatial index (sim.engine.compiled_world)."""

from __future__ import annotations

import dataclasses

import numpy as np

from sim import engine
from sim.config import SimConfig
from sim.engine import Simulator
from sim.world.builtin import load_world
from sim.world.generate import generate_world


def test_a_world_simulated_again_reuses_its_scene_read_only() -> None:
    world = dataclasses.replace(load_world("nhc3"))  # an object no other test simulated
    first = Simulator(world, seeds=[1], faults="thesis", max_time=5.0)
    second = Simulator(world, seeds=[2], faults="thesis", max_time=5.0)
    third = Simulator(world, seeds=[3], faults="thesis", max_time=5.0)
    assert second.scene is third.scene and first.scene is not second.scene  # kept from the second on
    assert not second.scene.segments.flags.writeable and not engine._COMPILED[id(world)][4].flags.writeable
    assert third.segments.flags.writeable  # the simulator's stacked copy
    for a, b in ((first.segments, third.segments), (first.index, third.index), (first.ramps, third.ramps)):
        assert np.array_equal(a, b)
    # other settings compile again
    other = Simulator(world, seeds=[1], faults="thesis", max_time=5.0,
                      config=dataclasses.replace(SimConfig(), wall_sensor_height=0.2))
    assert other.scene is not third.scene


def test_a_world_simulated_once_is_not_kept() -> None:
    world = generate_world(seed=12345)
    Simulator(world, seeds=[1], max_time=5.0)
    assert id(world) not in engine._COMPILED


def test_runs_with_a_reused_scene_are_those_with_a_fresh_one() -> None:
    world = load_world("nhc1")
    runs = []
    for _ in range(3):
        sim = Simulator(world, seeds=[4, 5], faults="thesis", max_time=30.0)
        while sim.running:
            sim.step(np.full(2, 300.0), np.full(2, 250.0), np.zeros(2, dtype=np.int32))
        runs.append(sim.state.copy())
    assert np.array_equal(runs[0], runs[1]) and np.array_equal(runs[0], runs[2])
