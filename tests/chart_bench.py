"""A test bench for one robot's chart under sismic: inputs are sticky between ticks, contracts on.

Shared by the search, climb and controller chart tests (tests/ is on sys.path under pytest).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from generator.equivalence import Lockstep
from runtime.sismic_controller import SismicController
from sim.config import SimConfig
from sim.controllers import create_controller
from sim.interface import empty_inputs
from sim.mission import run_missions, start_jitter
from sim.world.generate import generate_world

CHARTS = Path(__file__).resolve().parent.parent / "statecharts" / "charts"


def design_lockstep(world_seed: int, params: dict[str, str], max_time: float) -> Lockstep:
    """sismic and the generated C of the improved chart in lockstep (generator.equivalence) for
    ``max_time`` s on design world ``mixed`` ``world_seed`` as its sweeps run seed 0 (thesis faults,
    5 cm / 10 deg start jitter); the returned lockstep holds the first divergence (or None) and the ticks
    compared."""
    world = generate_world(seed=world_seed, family="mixed")
    pose = start_jitter(world, seed=0, position_sd=0.05, heading_sd=math.radians(10.0))
    config = SimConfig()
    chart = CHARTS / "improved.yaml"
    lockstep = Lockstep(SismicController(1, chart=chart, params=params, period_s=config.dt),
                        create_controller("c", n=1, chart=chart, params=params or None, seed=0),
                        period_s=config.dt)
    run_missions(world, lockstep, seeds=[0], config=config, faults="thesis", max_time=max_time,
                 start_poses=[pose])
    return lockstep


class ChartBench:
    """Drive one chart tick by tick with scripted sensor values.

    :param chart: chart file name under ``statecharts/charts`` (``None``: the complete controller).
    :param params: ``--param`` overrides, as strings.
    """

    def __init__(self, chart: str | None = None, **params: str) -> None:
        self.ctl = SismicController(1, chart=CHARTS / chart if chart else None, params=params, contracts=True)
        self.inputs = empty_inputs(1)

    def tick(self, **values: float) -> str:
        """Set the given inputs (they stay set), step once, return the active state label."""
        for name, value in values.items():
            self.inputs[name] = value
        self.ctl.step(self.inputs, np.ones(1, dtype=bool))
        return self.ctl.states()[0]

    def press(self, ticks: int = 3) -> str:
        """Hold play for ``ticks`` ticks, then release; returns the state after the release tick."""
        for _ in range(ticks):
            self.tick(play=1)
        return self.tick(play=0)

    @property
    def ctx(self) -> dict:
        return self.ctl.contexts[0]

    @property
    def wheels(self) -> tuple[int, int]:
        return int(self.ctl._left[0]), int(self.ctl._right[0])

    @property
    def grid(self) -> np.ndarray:
        return self.ctl.navigation[0].grid.values
