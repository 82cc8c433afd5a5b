"""Where a robot-tick goes: ns per robot-tick of each piece of the simulator's step (issue 9, "Speed of
the step").

First a whole closed-loop run as ``benchmarks/step_speed.py`` figure 1 makes it (``--robots`` NHC1
robots or generated worlds, C controller in the simulator's loop, thesis faults, ``--time`` s), its
process CPU split so the rows add up to the whole: building the simulator, the noise refills, the
Python between kernel calls, and the loop kernel divided by the CPU's time-stamp counter between the
C step and the sections of an instrumented copy of ``advance`` (``benchmarks/step_sections.py``;
the run is checked state for state against the plain loop). The counter reads cost time of their own
(their row): the instrumented run is slower than a plain one, the other rows are its share.

Then each piece alone, timed on robot states recorded in a real closed-loop run:

A batch of ``--robots`` NHC1 robots (C controller, thesis faults) runs to ``--at`` seconds; the running
robots' states, inputs and wheel commands are the inputs every piece is then timed on, each piece
called ``--reps`` times over all of them in a numba loop (so only the piece itself is measured):

* the whole :func:`sim.engine.advance` (one control period, on copies of the states), the C
  controller's ``hc_step_batch`` and the noise block refill (per robot-tick);
* the sensor model (:func:`sim.sensors.sense`) and its parts: wall IR ray, bumper scan, cliff and
  wheel-drop probes;
* the sub-step physics parts: wheel travel, wheels on ground, body push-out, surface change;
* the 3-D frame, the referee (phase and motion).

The parts do not add up exactly to the whole (loop and call overhead, branches the recorded states do
not take). Figures are printed, never asserted. Run: ``python benchmarks/step_profile.py``;
``--single SEED --time S``: only the end-to-end split of one NHC1 mission through the OI stream
(``benchmarks/step_speed.py`` figure 3 is ``--single 3 --time 600``).
"""

from __future__ import annotations

import argparse
import ctypes
import math
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
from numba import njit
from step_sections import SECTIONS, _cycles, cycles_overhead, timed_advance

from generator.oi_stream import encode_frames
from sim.borrow import borrowed
from sim.config import C_ACC, C_BOTH, C_DT, C_FALL, C_SUB, C_TBOTH
from sim.contacts import ray_cast, resolve_xy, touch_scan
from sim.controllers import create_controller
from sim.engine import NOISE_ROBOT_BLOCKS, Simulator, advance, wheels_on_ground
from sim.kinematics import S_H, S_OUT, S_SURF, S_U, S_V, S_VL, change_surface, frame, wheel_travel
from sim.referee import RUNNING, judge_motion, judge_phase
from sim.robot import WALL_SENSOR_RANGE
from sim.sensors import CLIFF_F, CLIFF_L, F_BUMPR, WHEEL_F, WHEEL_L, drop_depth, sense
from sim.world.builtin import load_world


@njit
def _timed_batch_loop(step: Any, cs: int, rec_p: int, mask_p: int, out_p: int, n: int, left: np.ndarray,
                      right: np.ndarray, phases: np.ndarray, states: np.ndarray, active: np.ndarray,
                      segs: np.ndarray, bounds: np.ndarray, index: np.ndarray, ramps: np.ndarray,
                      cfg: np.ndarray, worlds: np.ndarray, world_of: np.ndarray, faults: np.ndarray,
                      noise: np.ndarray, row0: int, rec: np.ndarray, presses: np.ndarray, tick0: int,
                      pose: np.ndarray, row_step: int, ticks: int, split: np.ndarray) -> tuple[int, int, int]:
    """generator.controller._batch_loop with the time-stamp counter read around its two parts:
    ``split`` accumulates the counts of the C step, of ``advance`` (the instrumented copy,
    benchmarks/step_sections.py) and, from ``split[2]`` on, that copy's sections."""
    running = 0
    for k in range(ticks):
        c0 = _cycles()
        step(cs, rec_p, mask_p, out_p, n)
        c1 = _cycles()
        running = timed_advance(states, active, left, right, phases, segs, bounds, index, ramps, cfg, worlds,
                                world_of, faults, noise, row0 + k * row_step, rec, presses, tick0 + k, pose,
                                split[2:])
        c2 = _cycles()
        split[0] += c1 - c0
        split[1] += c2 - c1
        if running == 0:
            return k + 1, 0, 0
    return ticks, running, 0


#: inlined as generator.controller._stream_loop inlines advance (sim.engine.advance_inlined)
_timed_advance_inlined = njit(inline="always")(timed_advance.py_func)


@njit
def _timed_stream_loop(step: Any, cs: int, rec_p: int, frames_p: int, mask_p: int, out_p: int, status_p: int,
                       n: int, records: np.ndarray, frames: np.ndarray, left: np.ndarray, right: np.ndarray,
                       phases: np.ndarray, states: np.ndarray, active: np.ndarray, segs: np.ndarray,
                       bounds: np.ndarray, index: np.ndarray, ramps: np.ndarray, cfg: np.ndarray,
                       worlds: np.ndarray, world_of: np.ndarray, faults: np.ndarray, noise: np.ndarray,
                       row0: int, rec: np.ndarray, presses: np.ndarray, tick0: int, pose: np.ndarray,
                       row_step: int, ticks: int, split: np.ndarray) -> tuple[int, int, int]:
    """generator.controller._stream_loop with the time-stamp counter read around its three parts:
    ``split[0]`` the frame encoding, ``split[1]`` the C stream entry (parser and step), ``split[2]``
    ``advance`` (the instrumented copy), from ``split[3]`` on that copy's sections."""
    records, frames = borrowed(records), borrowed(frames)
    states, active, left, right = borrowed(states), borrowed(active), borrowed(left), borrowed(right)
    phases, noise, rec, pose = borrowed(phases), borrowed(noise), borrowed(rec), borrowed(pose)
    segs, bounds, index, ramps = borrowed(segs), borrowed(bounds), borrowed(index), borrowed(ramps)
    cfg, worlds, faults, presses = borrowed(cfg), borrowed(worlds), borrowed(faults), borrowed(presses)
    world_of = borrowed(world_of)
    running = 0
    for k in range(ticks):
        c0 = _cycles()
        encode_frames(records, frames)
        c1 = _cycles()
        code = step(cs, rec_p, frames_p, mask_p, out_p, status_p, n)
        c2 = _cycles()
        if code != 0:
            return k, running, code
        running = _timed_advance_inlined(states, active, left, right, phases, segs, bounds, index, ramps, cfg,
                                         worlds, world_of, faults, noise, row0 + k * row_step, rec, presses,
                                         tick0 + k, pose, split[3:])
        c3 = _cycles()
        split[0] += c1 - c0
        split[1] += c2 - c1
        split[2] += c3 - c2
        if running == 0:
            return k + 1, 0, 0
    return ticks, running, 0


@contextmanager
def timed_refills() -> Iterator[list[float]]:
    """While the block runs, ``NoiseSource.refill`` (the Python side of the noise refills) is timed:
    the CPU seconds it took so far are in the yielded list's one item."""
    from sim.faults import NoiseSource

    cpu = [0.0]
    plain = NoiseSource.refill

    def timed(self: NoiseSource, alive: np.ndarray | None = None, blocks: int | None = None) -> None:
        t = time.process_time()
        plain(self, alive, blocks)
        cpu[0] += time.process_time() - t

    NoiseSource.refill = timed  # type: ignore[method-assign]
    try:
        yield cpu
    finally:
        NoiseSource.refill = plain  # type: ignore[method-assign]


def single_mission(seed: int, duration: float) -> None:
    """Where the CPU time of one NHC1 mission goes as ``benchmarks/step_speed.py`` figure 3 runs it
    (``run_missions`` with one C controller: the Open Interface stream path, CController.via_stream),
    per tick: building the simulator, the noise refills, the Python between kernel calls, and the loop
    kernel split by the time-stamp counter between the frame encoding, the C stream entry and the
    sections of ``advance``. Checked state for state against the plain loop."""
    from pathlib import Path

    from generator.controller import _kernel_entries
    from sim.kinematics import S_ENDT

    world = load_world("nhc1")
    for warm in (True, False):
        controller = create_controller("c", n=1)  # made before the clock starts, as step_speed.py does
        with timed_refills() as refill_cpu:
            t0 = time.process_time()
            sim = Simulator(world, seeds=[seed], faults="thesis", max_time=5.0 if warm else duration)
            t1 = time.process_time()
            setup_refill = refill_cpu[0]
            split = np.zeros(4 + len(SECTIONS))
            kernel_cpu = 0.0
            # CController.step_closed_loop (stream path) and Simulator.step_many, with the kernel timed
            controller._bind(sim.inputs, sim.active)
            _, stream = _kernel_entries(Path(controller.library._name))
            encoder = controller._encoder
            assert encoder is not None
            args = (stream, controller.instances.ctypes.data, sim.inputs.ctypes.data,
                    encoder.frames.ctypes.data, sim.active.ctypes.data, controller.outputs.ctypes.data,
                    controller._status.ctypes.data, 1, *encoder.kernel_args, controller._left,
                    controller._right, controller._phase)
            while sim.running:
                noise = sim.noise
                row0 = noise.take(sim.active, max(1, NOISE_ROBOT_BLOCKS // max(1, sim.running)))
                k0 = time.process_time()
                done, running, code = _timed_stream_loop(*args, sim.state, sim.active, *sim.world_arrays(),
                                                         sim.fault_array, noise.block, row0, sim.inputs,
                                                         sim.presses, sim.tick, sim._pose, 1,
                                                         noise.size - row0, split)
                kernel_cpu += time.process_time() - k0
                if code != 0:
                    raise SystemExit(f"the C parser rejected a frame (status {code})")
                noise.row = row0 + done
                sim.tick += done
                sim.running = running
            total = time.process_time() - t0
    check = Simulator(world, seeds=[seed], faults="thesis", max_time=duration)
    plain = create_controller("c", n=1)
    while check.running:
        plain.step_closed_loop(check)
    if not np.array_equal(check.state, sim.state):
        raise SystemExit("benchmarks/step_sections.py no longer matches sim.engine.advance")
    ticks = int(sim.state[0, S_ENDT])
    ns = 1e9 / ticks
    refill = refill_cpu[0] - setup_refill
    python = total - (t1 - t0) - refill - kernel_cpu
    overhead = cycles_overhead(100_000)
    scale = kernel_cpu / split[:3].sum()
    encode, c_step = (max(split[k] - overhead * ticks, 0.0) for k in (0, 1))
    sections = np.maximum(split[3:3 + len(SECTIONS)] - overhead * ticks, 0.0)
    reads = split[:3].sum() - encode - c_step - sections.sum()
    rows = [("whole mission (CPU of the process; the controller made before)", total),
            ("  building the simulator (incl. first noise block)", t1 - t0),
            ("  noise refills (Python: NoiseSource.refill, one kernel call)", refill),
            ("  Python between kernel calls", python),
            ("  loop kernel: OI frame encoding (encode_frames)", encode * scale),
            ("  loop kernel: C hc_stream_step_batch (parser, conversion, step)", c_step * scale),
            ("  loop kernel: advance", sections.sum() * scale)]
    rows += [(f"    {name}", part * scale) for name, part in zip(SECTIONS, sections, strict=True)]
    rows += [("  loop kernel: the profile's counter reads (absent from a plain run)", reads * scale)]
    print(f"one NHC1 mission (seed {seed}, C through the OI stream, thesis faults, {duration:g} s): {ticks} "
          f"ticks, {ticks / total / 1e6:.2f} M ticks/s; ns per tick:")
    for name, cpu in rows:
        print(f"  {name:<70} {cpu * ns:8.1f}")


def end_to_end(robots: int, duration: float, generated: bool) -> None:
    """Where the CPU time of a whole closed-loop run goes (the way benchmarks/step_speed.py's figure 1
    runs it: ``run_missions`` with the C controller in the simulator's loop), per robot-tick of the
    robots still running: building the simulator, the noise refills (Python), the rest of the Python
    between kernel calls, and the loop kernel's CPU time split between the C step and ``advance`` by
    the time-stamp counter."""
    from pathlib import Path

    from generator.controller import _kernel_entries
    from sim.kinematics import S_ENDT
    from sim.world.generate import generate_world

    world: Any = [generate_world(seed=s) for s in range(robots)] if generated else load_world("nhc1")
    for warm in (True, False):
        with timed_refills() as refill_cpu:
            t0 = time.process_time()
            sim = Simulator(world, seeds=list(range(robots)), faults="thesis",
                            max_time=5.0 if warm else duration)
            controller = create_controller("c", n=robots)
            t1 = time.process_time()
            setup_refill = refill_cpu[0]
            split = np.zeros(3 + len(SECTIONS))
            kernel_cpu = 0.0
            # CController.step_closed_loop and Simulator.step_many, with the kernel timed
            controller._bind(sim.inputs, sim.active)
            batch, _ = _kernel_entries(Path(controller.library._name))
            args = (batch, controller.instances.ctypes.data, sim.inputs.ctypes.data, sim.active.ctypes.data,
                    controller.outputs.ctypes.data, robots, controller._left, controller._right,
                    controller._phase)
            while sim.running:
                noise = sim.noise
                row0 = noise.take(sim.active, max(1, NOISE_ROBOT_BLOCKS // max(1, sim.running)))
                ticks = noise.size - row0
                k0 = time.process_time()
                done, running, _ = _timed_batch_loop(*args, sim.state, sim.active, *sim.world_arrays(),
                                                     sim.fault_array, noise.block, row0, sim.inputs,
                                                     sim.presses, sim.tick, sim._pose, 1, ticks, split)
                kernel_cpu += time.process_time() - k0
                noise.row = row0 + done
                sim.tick += done
                sim.running = running
            total = time.process_time() - t0
    # the instrumented copy must be advance: the same batch through the toolkit's own loop
    check = Simulator(world, seeds=list(range(robots)), faults="thesis", max_time=duration)
    plain = create_controller("c", n=robots)
    while check.running:
        plain.step_closed_loop(check)
    if not np.array_equal(check.state, sim.state):
        raise SystemExit("benchmarks/step_sections.py no longer matches sim.engine.advance")
    robot_ticks = int(sim.state[:, S_ENDT].sum())
    ns = 1e9 / robot_ticks
    refill = refill_cpu[0] - setup_refill
    python = total - (t1 - t0) - refill - kernel_cpu
    # cycles -> CPU seconds of the kernel; every section (and the C step's pair) less what an empty
    # section costs (two counter reads), the reads themselves a row of their own, so the rows add up
    overhead = cycles_overhead(100_000)
    stepped = split[2 + len(SECTIONS)]
    scale = kernel_cpu / (split[0] + split[1])
    c_cycles = max(split[0] - overhead * stepped, 0.0)
    sections = np.maximum(split[2:2 + len(SECTIONS)] - overhead * stepped, 0.0)
    reads = split[0] + split[1] - c_cycles - sections.sum()
    rows = [("whole run (CPU of the process)", total),
            ("  building the simulator and controller (incl. first noise block)", t1 - t0),
            ("  noise refills (Python: NoiseSource.refill, one kernel call)", refill),
            ("  Python between kernel calls", python),
            ("  loop kernel: C hc_step_batch (finished robots masked)", c_cycles * scale),
            ("  loop kernel: advance", sections.sum() * scale)]
    rows += [(f"    {name}", part * scale) for name, part in zip(SECTIONS, sections, strict=True)]
    rows += [("  loop kernel: the profile's counter reads (absent from a plain run)", reads * scale)]
    where = "generated worlds, one each" if generated else "NHC1"
    print(f"end to end: {robots} robots ({where}), C, thesis faults, {duration:g} s: {robot_ticks} "
          f"robot-ticks of running robots, {robot_ticks / total / 1e6:.2f} M robot-ticks/s per core; "
          f"ns per robot-tick:")
    for name, cpu in rows:
        print(f"  {name:<70} {cpu * ns:8.1f}")


@njit
def _time_sense(states: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
                ramps: np.ndarray, cfg: np.ndarray, faults: np.ndarray, noise: np.ndarray, rec: np.ndarray,
                reps: int) -> float:
    states, segs, bounds, index = borrowed(states), borrowed(segs), borrowed(bounds), borrowed(index)
    ramps, cfg, faults, noise = borrowed(ramps), borrowed(cfg), borrowed(faults), borrowed(noise)
    rec = borrowed(rec)
    pose = np.zeros((4, 3))
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            c, s = frame(states[i], ramps, pose)
            sense(states[i], pose, segs, bounds, index, ramps, cfg, faults, noise[i, 0], rec, i, 0, 0, c, s)
            acc += rec[i]["wallSignal"]
    return acc


@njit
def _time_frame(states: np.ndarray, ramps: np.ndarray, reps: int) -> float:
    states, ramps = borrowed(states), borrowed(ramps)
    pose = np.zeros((4, 3))
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            c, s = frame(states[i], ramps, pose)
            acc += c + pose[0, 2]
    return acc


@njit
def _time_ray(states: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
              reps: int) -> float:
    states, segs, bounds, index = borrowed(states), borrowed(segs), borrowed(bounds), borrowed(index)
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            st = states[i]
            surf = int(st[S_SURF])
            c, s = math.cos(st[S_H]), math.sin(st[S_H])
            ox, oy = st[S_U] - s * 0.04, st[S_V] + c * 0.04
            dx, dy = (c + s) * 0.7071067811865476, (s - c) * 0.7071067811865476
            t = ray_cast(ox, oy, dx, dy, segs, bounds[surf, 1], bounds[surf, 3], WALL_SENSOR_RANGE, index,
                         2 * surf + 1)
            acc += min(t, 9.0)
    return acc


@njit
def _time_trig(states: np.ndarray, reps: int) -> float:
    states = borrowed(states)
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            acc += math.cos(states[i, S_H]) + math.sin(states[i, S_H])
    return acc


@njit
def _time_touch(states: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray, cfg: np.ndarray,
                faults: np.ndarray, reps: int) -> float:
    states, segs, bounds, index = borrowed(states), borrowed(segs), borrowed(bounds), borrowed(index)
    cfg, faults = borrowed(cfg), borrowed(faults)
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            st = states[i]
            surf = int(st[S_SURF])
            c, s = math.cos(st[S_H]), math.sin(st[S_H])
            left, right, behind = touch_scan(st[S_U], st[S_V], c, s, segs, bounds[surf, 0], bounds[surf, 2],
                                             cfg[C_BOTH], cfg[C_TBOTH], faults[F_BUMPR], index, 2 * surf)
            acc += left + right + behind
    return acc


@njit
def _time_probes(states: np.ndarray, ramps: np.ndarray, reps: int) -> float:
    """The 4 cliff and 3 wheel-drop depth probes of sense (ramp geometry, no mesh terrain)."""
    states, ramps = borrowed(states), borrowed(ramps)
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            st = states[i]
            surf = int(st[S_SURF])
            c, s = math.cos(st[S_H]), math.sin(st[S_H])
            px, py = st[S_U], st[S_V]
            for k in range(4):
                acc += drop_depth(surf, ramps, px + c * CLIFF_F[k] - s * CLIFF_L[k],
                                  py + s * CLIFF_F[k] + c * CLIFF_L[k])
            for k in range(3):
                acc += drop_depth(surf, ramps, px + c * WHEEL_F[k] - s * WHEEL_L[k],
                                  py + s * WHEEL_F[k] + c * WHEEL_L[k])
    return acc


@njit
def _time_wheels(states: np.ndarray, left: np.ndarray, cfg: np.ndarray, reps: int) -> float:
    states, left, cfg = borrowed(states), borrowed(left), borrowed(cfg)
    acc = 0.0
    dt_s = cfg[C_DT] / cfg[C_SUB]
    for _ in range(reps):
        for i in range(states.shape[0]):
            vl, sl = wheel_travel(states[i, S_VL], left[i] / 1000.0, cfg[C_ACC], dt_s)
            vr, sr = wheel_travel(states[i, S_VL], -left[i] / 1000.0, cfg[C_ACC], dt_s)
            acc += sl + sr + vl + vr
    return acc


@njit
def _time_ground(states: np.ndarray, ramps: np.ndarray, cfg: np.ndarray, reps: int) -> float:
    states, ramps, cfg = borrowed(states), borrowed(ramps), borrowed(cfg)
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            a, b, c = wheels_on_ground(states[i], ramps, cfg)
            acc += a + b + c
    return acc


@njit
def _time_push(states: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
               reps: int) -> float:
    states, segs, bounds, index = borrowed(states), borrowed(segs), borrowed(bounds), borrowed(index)
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            st = states[i]
            surf = int(st[S_SURF])
            mx, my = 0.0015 * math.cos(st[S_H]), 0.0015 * math.sin(st[S_H])
            contact, approach, nx, ny, x1, y1 = resolve_xy(st[S_U] + mx, st[S_V] + my, segs, bounds[surf, 0],
                                                           bounds[surf, 2], mx, my, index, 2 * surf)
            acc += x1 + approach
    return acc


@njit
def _time_surface(states: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
                  ramps: np.ndarray, cfg: np.ndarray, reps: int) -> float:
    """change_surface on a scratch copy of each row (it may move the robot between surfaces)."""
    states, segs, bounds, index = borrowed(states), borrowed(segs), borrowed(bounds), borrowed(index)
    ramps, cfg = borrowed(ramps), borrowed(cfg)
    acc = 0.0
    row = np.zeros(states.shape[1])
    for _ in range(reps):
        for i in range(states.shape[0]):
            row[:] = states[i]
            acc += change_surface(row, ramps, cfg[C_FALL], segs, bounds[0, 0], bounds[0, 2], index)
    return acc


@njit
def _time_copy(states: np.ndarray, reps: int) -> float:
    states = borrowed(states)
    row = np.zeros(states.shape[1])
    acc = 0.0
    for _ in range(reps):
        for i in range(states.shape[0]):
            row[:] = states[i]
            acc += row[0]
    return acc


@njit
def _time_referee(states: np.ndarray, phases: np.ndarray, ramps: np.ndarray, cfg: np.ndarray, tick: int,
                  reps: int) -> float:
    states, phases, ramps, cfg = borrowed(states), borrowed(phases), borrowed(ramps), borrowed(cfg)
    acc = 0.0
    row = np.zeros(states.shape[1])
    for _ in range(reps):
        for i in range(states.shape[0]):
            row[:] = states[i]
            judge_phase(row, ramps, int(phases[i]), tick, cfg)
            judge_motion(row, ramps, False, False, tick + 1, cfg)
            acc += row[S_OUT]
    return acc


@njit
def _time_advance(pool: np.ndarray, states: np.ndarray, active: np.ndarray, left: np.ndarray,
                  right: np.ndarray, phases: np.ndarray, segs: np.ndarray, bounds: np.ndarray,
                  index: np.ndarray, ramps: np.ndarray, cfg: np.ndarray, worlds: np.ndarray,
                  world_of: np.ndarray, faults: np.ndarray, noise: np.ndarray, rec: np.ndarray,
                  presses: np.ndarray, tick: int, pose: np.ndarray, reps: int) -> float:
    """One advance per rep, each on a fresh copy of the recorded states (the copy is timed apart)."""
    pool, states, active, left = borrowed(pool), borrowed(states), borrowed(active), borrowed(left)
    right, phases, segs, bounds = borrowed(right), borrowed(phases), borrowed(segs), borrowed(bounds)
    index, ramps, cfg, worlds = borrowed(index), borrowed(ramps), borrowed(cfg), borrowed(worlds)
    world_of, faults, noise, rec = borrowed(world_of), borrowed(faults), borrowed(noise), borrowed(rec)
    presses, pose = borrowed(presses), borrowed(pose)
    acc = 0.0
    for _ in range(reps):
        states[:] = pool
        active[:] = True
        acc += advance(states, active, left, right, phases, segs, bounds, index, ramps, cfg, worlds, world_of,
                       faults, noise, 0, rec, presses, tick, pose)
    return acc


@njit
def _time_pool_copy(pool: np.ndarray, states: np.ndarray, active: np.ndarray, reps: int) -> float:
    pool, states, active = borrowed(pool), borrowed(states), borrowed(active)
    acc = 0.0
    for _ in range(reps):
        states[:] = pool
        active[:] = True
        acc += states[0, 0]
    return acc


def record(robots: int, at: float, generated: bool) -> tuple[Simulator, Any, np.ndarray]:
    """A simulator of ``robots`` NHC1 robots (or each in its own generated world) run to ``at`` s with
    the C controller, the controller, and which robots are still running."""
    from sim.world.generate import generate_world

    world: Any = [generate_world(seed=s) for s in range(robots)] if generated else load_world("nhc1")
    sim = Simulator(world, seeds=list(range(robots)), faults="thesis", max_time=3600.0)
    controller = create_controller("c", n=robots)
    while sim.time < at and sim.running:
        controller.step_closed_loop(sim)
    keep = sim.state[:, S_OUT] == RUNNING
    return sim, controller, keep


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--robots", type=int, default=256)
    ap.add_argument("--at", type=float, default=120.0, help="simulated seconds before recording")
    ap.add_argument("--reps", type=int, default=400)
    ap.add_argument("--time", type=float, default=300.0, help="simulated seconds of the end-to-end run")
    ap.add_argument("--generated", action="store_true",
                    help="each robot in its own generated world, one multi-world batch (only the whole "
                         "step, the C step and the noise are timed)")
    ap.add_argument("--single", type=int, metavar="SEED",
                    help="only the end-to-end split of one NHC1 mission with this seed through the OI stream "
                         "(step_speed.py figure 3 runs seed 3 for 600 s: --single 3 --time 600)")
    args = ap.parse_args()
    if args.single is not None:
        single_mission(args.single, args.time)
        return 0
    end_to_end(args.robots, args.time, args.generated)
    sim, controller, keep = record(args.robots, args.at, args.generated)
    states = np.ascontiguousarray(sim.state[keep])
    n = states.shape[0]
    on_ramp = int((states[:, S_SURF] > 0).sum())
    segs, bounds, index, ramps, cfg = sim.segments, sim.seg_bounds, sim.index, sim.ramps, sim.cfg
    faults = sim.fault_array
    noise = np.ascontiguousarray(sim.noise.block[keep])
    rec = np.ascontiguousarray(sim.inputs[keep])
    left = controller.outputs["leftWheelSpeed"][keep].astype(np.float64)
    right = controller.outputs["rightWheelSpeed"][keep].astype(np.float64)
    phases = controller.outputs["phase"][keep].copy()
    reps = args.reps
    scratch = states.copy()
    active = np.ones(n, dtype=np.bool_)
    where = "generated-world" if args.generated else "NHC1"
    print(f"{n} running {where} robots at {sim.time:.0f} s ({on_ramp} on the ramp), thesis faults, "
          f"{reps} repetitions; ns per robot-tick:")

    def timed(fn: Any, *a: Any) -> float:
        fn(*a[:-1], 1)  # compile
        t0 = time.process_time()
        fn(*a)
        return (time.process_time() - t0) / (reps * n) * 1e9

    copy = timed(_time_pool_copy, states, scratch, active, reps)
    rows: list[tuple[str, float]] = []
    whole = timed(_time_advance, states, scratch, active, left, right, phases, segs, bounds, index, ramps,
                  cfg, sim.world_offsets, sim.world_of[keep], faults, noise, rec, sim.presses, sim.tick,
                  np.zeros((4, 3)), reps) - copy
    rows.append(("advance (whole control period, excl. controller)", whole))
    # the C controller's batch step on the recorded inputs (instances keep evolving: a fair average)
    lib = controller.library
    inputs = np.ascontiguousarray(sim.inputs)
    mask = np.ones(sim.n, dtype=np.uint8)
    outputs = controller.outputs
    p = ctypes.c_void_p
    args_c = (p(controller.instances.ctypes.data), p(inputs.ctypes.data), p(mask.ctypes.data),
              p(outputs.ctypes.data), sim.n)
    t0 = time.process_time()
    for _ in range(reps):
        lib.hc_step_batch(*args_c)
    rows.append(("C hc_step_batch (through ctypes)", (time.process_time() - t0) / (reps * sim.n) * 1e9))
    t0 = time.process_time()
    blocks = max(1, reps // 20)
    for _ in range(blocks):
        sim.noise.refill(sim.active)
    rows.append(("noise block refill (Generator draws + IR range filter)",
                 (time.process_time() - t0) / (blocks * sim.n * sim.noise.block.shape[1]) * 1e9))
    if args.generated:  # the pieces below index one world's arrays
        for name, ns in rows:
            print(f"  {name:<52} {ns:8.1f}")
        return 0
    rows.append(("sense (3-D frame + all sensors)",
                 timed(_time_sense, states, segs, bounds, index, ramps, cfg, faults, noise, rec, reps)))
    rows.append(("  3-D frame alone", timed(_time_frame, states, ramps, reps)))
    rows.append(("  wall IR ray cast", timed(_time_ray, states, segs, bounds, index, reps)))
    rows.append(("  bumper scan", timed(_time_touch, states, segs, bounds, index, cfg, faults, reps)))
    rows.append(("  4 cliff + 3 wheel-drop probes", timed(_time_probes, states, ramps, reps)))
    rows.append(("  cos + sin of the heading", timed(_time_trig, states, reps)))
    rows.append(("physics: wheel travel (both wheels)", timed(_time_wheels, states, left, cfg, reps)))
    rows.append(("physics: wheels on ground", timed(_time_ground, states, ramps, cfg, reps)))
    rows.append(("physics: body push-out (resolve_xy)", timed(_time_push, states, segs, bounds, index, reps)))
    row_copy = timed(_time_copy, states, reps)
    rows.append(("physics: change_surface",
                 timed(_time_surface, states, segs, bounds, index, ramps, cfg, reps) - row_copy))
    rows.append(("referee (judge_phase + judge_motion)",
                 timed(_time_referee, states, phases, ramps, cfg, sim.tick, reps) - row_copy))
    for name, ns in rows:
        print(f"  {name:<52} {ns:8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
