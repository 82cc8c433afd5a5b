"""The C core stepped inside the simulator's numba loop (``CController.step_closed_loop``) gives the
same missions as stepping it from Python every tick, on both the batch and the stream path."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from generator.controller import from_chart
from generator.oi_stream import FrameEncoder, decode_group6, encode_group6_batch
from sim.interface import INPUTS_DTYPE
from sim.mission import run_missions, start_jitter
from sim.world.builtin import load_world


class PerTick:
    """Hides ``step_closed_loop``: run_missions then calls ``step`` once per tick from Python."""

    def __init__(self, inner: Any) -> None:
        self.inner, self.n = inner, inner.n

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        return self.inner.step(inputs, active)

    def phases(self) -> np.ndarray:
        return self.inner.phases()

    def states(self) -> list[str]:
        return self.inner.states()

    def fired(self) -> list[str]:
        return self.inner.fired()


@pytest.mark.parametrize(("world_name", "via_stream", "faults"),
                         [("nhc1", False, "thesis"), ("nhc3", True, "thesis"), ("nhc3", False, "clean")])
def test_closed_loop_matches_per_tick(world_name: str, via_stream: bool, faults: str) -> None:
    world = load_world(world_name)
    seeds = list(range(6))
    poses = [start_jitter(world, seed=s, position_sd=0.02, heading_sd=math.radians(2.0)) for s in seeds]
    params = {"N_DIRECTIONS": "8", "CELL_SIZE": "100"}
    results = []
    for wrap in (False, True):
        ctl = from_chart(None, n=len(seeds), params=params, via_stream=via_stream)
        # 300 s: several noise blocks of 256 ticks, and some runs end before the cap
        runs = run_missions(world, PerTick(ctl) if wrap else ctl, seeds=seeds, faults=faults,
                            max_time=300.0, start_poses=poses)
        results.append([r.to_dict() for r in runs])
    assert results[0] == results[1]
    assert all(r["ticks"] > 0 for r in results[0])


def test_frame_encoder_reuses_its_buffer_and_round_trips() -> None:
    rec = np.zeros(2, dtype=INPUTS_DTYPE)
    encoder = FrameEncoder(rec)
    rec["bumpLeft"][0], rec["wall"][1], rec["wallSignal"][1] = 1, 7, 300
    first = encoder.encode()
    assert first is encoder.frames
    np.testing.assert_array_equal(first, encode_group6_batch(rec))
    back = decode_group6(first[1])
    assert (back["wall"], back["wallSignal"], back["bumpLeft"]) == (1, 300, 0)
    rec["bumpLeft"][0] = 0  # refilled in place: the next encode sees it
    assert decode_group6(encoder.encode()[0])["bumpLeft"] == 0
    # the checksum makes every frame's 8-bit sum zero
    assert (encoder.frames.sum(axis=1, dtype=np.uint32) % 256 == 0).all()
