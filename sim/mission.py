"""Running missions: a batch of seeded runs of one controller kind in one world (or one world per run).

Seeds decide everything random: robot ``i`` of a batch draws its sensor faults from ``seeds[i]``,
and controllers with a ``reseed(seeds)`` method (optional, e.g. :class:`~sim.bounce.BounceController`)
are reseeded with the same list — so a batch of n gives the same per-robot results as n single runs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from hillclimb.errors import SimulationError
from sim.config import SimConfig
from sim.engine import Simulator
from sim.faults import FaultProfile, resolve
from sim.interface import Controller
from sim.kinematics import S_CLIMBT, S_COLL, S_DIST, S_ENDT, S_OUT
from sim.referee import ERROR, outcome_name
from sim.robot import BODY_RADIUS
from sim.scene import compile_scene
from sim.trace import Recorder, Trace
from sim.world.model import StartPose, World

#: outcome of a run whose controller violated one of the chart's contracts (``run --contracts``); the
#: referee ends it as ``error``, the mission records what happened (issue 12 item 4)
CONTRACT_VIOLATION = "contract_violation"


@dataclass
class MissionResult:
    """The outcome of one run (times in simulated seconds, distance in metres)."""

    seed: int
    outcome: str
    search_time: float | None
    mission_time: float
    collisions: int
    distance: float
    ticks: int
    trace: Trace | None = None
    detail: str = ""

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready values (without the trace)."""
        return {"seed": self.seed, "outcome": self.outcome, "search_time": self.search_time,
                "mission_time": self.mission_time, "collisions": self.collisions, "distance": self.distance,
                "ticks": self.ticks, "detail": self.detail}


def run_missions(world: World | Sequence[World], controller: Controller, *, seeds: Sequence[int],
                 config: SimConfig | None = None,
                 faults: FaultProfile | str = "clean", max_time: float = 3600.0,
                 start_poses: Sequence[StartPose] | None = None, record: bool = False,
                 progress: Callable[[float], None] | None = None,
                 stop: Callable[[], bool] | None = None) -> list[MissionResult]:
    """Run ``len(seeds)`` missions in lockstep, robot ``i`` controlled by ``controller``'s robot ``i``.

    :param world: the world of every robot, or one world per seed (robots of different worlds in one
        batch, see :class:`~sim.engine.Simulator`; each result is the one its world alone gives).

    :param progress: called now and then with the fraction of ``max_time`` simulated.
    :param stop: asked before every tick (e.g. "was SIGINT received?"); when it answers true the
        missions end where they are: outcome ``running``, detail ``interrupted``, and the traces hold
        every tick simulated so far with ``interrupted: true`` in their metadata (issue 12 item 8).
    """
    seeds = [int(s) for s in seeds]
    if getattr(controller, "n", None) != len(seeds):
        raise SimulationError(f"the controller drives {getattr(controller, 'n', '?')} robots but "
                              f"{len(seeds)} seeds were given", field="seeds")
    config = config or SimConfig()
    profile = resolve(faults)
    sim = Simulator(world, seeds=seeds, config=config, faults=profile, start_poses=start_poses,
                    max_time=max_time)
    reseed = getattr(controller, "reseed", None)
    if callable(reseed):
        reseed(seeds)
    recorder = Recorder(len(seeds)) if record else None
    detail = ""
    report_every = max(1, int(round(10.0 / config.dt)))
    next_report = report_every
    # a controller that can run inside the simulator's loop (the C core) does many ticks per call;
    # recording needs every tick in Python, so it takes the plain path
    closed_loop = getattr(controller, "step_closed_loop", None) if recorder is None else None
    interrupted = False
    #: robot → violated contract (SismicController with contracts on): that run ends as contract_violation
    record_violations = getattr(controller, "record_violations", None)  # optional, like reseed()
    if callable(record_violations):
        record_violations()
    found = getattr(controller, "violations", None)
    violations: dict[int, str] = found if isinstance(found, dict) else {}
    violated: set[int] = set()
    while sim.running:
        if stop is not None and stop():
            interrupted = True
            break
        try:
            if closed_loop is not None:
                closed_loop(sim)
            else:
                left, right = controller.step(sim.inputs, sim.active)
                phases = controller.phases()
                if violations and len(violations) > len(violated):  # a sismic contract failed
                    new = [i for i in violations if i not in violated]
                    violated.update(new)
                    sim.abort(np.isin(np.arange(len(seeds)), new), ERROR)
                if recorder is not None:
                    recorder.append(sim.time, sim.world_pose(), sim.inputs, left, right, phases,
                                    controller.states(), controller.fired(), sim.active)
        except Exception as exc:  # a controller bug ends its runs as "error", never the whole program
            detail = f"{type(exc).__name__}: {exc}"
            sim.abort(sim.active.copy(), ERROR)
            break
        if closed_loop is None:
            sim.step(left, right, phases)
        if progress is not None and sim.tick >= next_report:
            progress(min(1.0, sim.time / max_time))
            next_report = (sim.tick // report_every + 1) * report_every
    if progress is not None:
        progress(1.0)
    results = []
    for i, seed in enumerate(seeds):
        st = sim.state[i]
        outcome = outcome_name(int(st[S_OUT]))
        if i in violated:
            outcome = CONTRACT_VIOLATION
        end = sim.tick if outcome == "running" else int(st[S_ENDT])  # "running": interrupted
        trace = None
        if recorder is not None:
            trace = recorder.trace(i, {
                "world": sim.worlds[int(sim.world_of[i])].name, "seed": seed,
                "controller": type(controller).__name__,
                "params": getattr(controller, "params", None), "faults": profile.to_dict(),
                "config": config.to_dict(), "outcome": outcome, "dt": config.dt,
                "interrupted": interrupted})
        results.append(MissionResult(
            seed=seed, outcome=outcome,
            search_time=float(st[S_CLIMBT] * config.dt) if st[S_CLIMBT] >= 0 else None,
            mission_time=float(end * config.dt), collisions=int(st[S_COLL]),
            distance=float(st[S_DIST]),
            ticks=end, trace=trace,
            detail=violations[i] if i in violated else detail if outcome == "error"
            else "interrupted" if interrupted else ""))
    return results


def start_jitter(world: World, *, seed: int, position_sd: float, heading_sd: float,
                 config: SimConfig | None = None) -> StartPose:
    """The world's start pose perturbed by seeded Gaussian noise (metres, radians), redrawn until the
    body is clear of every floor obstacle and ramp (the unperturbed pose after 100 failed draws)."""
    if not all(math.isfinite(v) and v >= 0 for v in (position_sd, heading_sd)):
        raise SimulationError("standard deviations must be finite and ≥ 0", field="start_jitter")
    scene = compile_scene(world, config or SimConfig())
    rng = np.random.default_rng(np.random.SeedSequence([int(seed) & 0xFFFFFFFF, 0x57]))
    s = world.start
    for _ in range(100):
        dx, dy = rng.normal(0.0, position_sd, 2)
        dh = rng.normal(0.0, heading_sd)
        x, y = s.x + float(dx), s.y + float(dy)
        if scene.floor_clearance(x, y) >= BODY_RADIUS + 0.01:
            h = s.heading + float(dh)
            return StartPose(x=x, y=y, heading=math.atan2(math.sin(h), math.cos(h)))
    return s
