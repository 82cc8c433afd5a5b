"""An instrumented copy of :func:`sim.engine.advance` for ``benchmarks/step_profile.py``: the same code
with the CPU's time-stamp counter read between its sections, so a real closed-loop run's time splits
in place (the pieces timed alone run hot on one recorded state and miss what a run's variety costs).

It must stay a copy of ``advance`` (and of ``_finish_tick`` inlined): ``step_profile.py`` runs the
same batch through both and stops when their final states differ. Benchmark code, never imported by
the toolkit.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic

from sim.borrow import borrowed
from sim.config import C_ACC, C_DECEL, C_DT, C_FALL, C_SUB, C_VMAX, C_WDROP
from sim.contacts import resolve_xy
from sim.engine import W_BOUNDS, W_CFG, W_INDEX, W_RAMPS, W_SEGS, _held, wheels_on_ground
from sim.kinematics import (
    S_ACCF,
    S_COLL,
    S_CONTACT,
    S_DIST,
    S_H,
    S_IMPF,
    S_IMPL,
    S_IMPT,
    S_NETD,
    S_ODA,
    S_ODD,
    S_OMEGA,
    S_OUT,
    S_REPA,
    S_REPD,
    S_SURF,
    S_TICK,
    S_TRC,
    S_TRK,
    S_TRS,
    S_U,
    S_V,
    S_VL,
    S_VLIN,
    S_VR,
    S_WH,
    S_X,
    S_Y,
    S_Z,
    TRIG_CS,
    TRIG_WH,
    change_surface,
    frame,
    leave_floor,
    trig_cached,
    wheel_travel,
)
from sim.referee import RUNNING, judge_motion, judge_phase
from sim.robot import WHEEL_TRACK
from sim.scene import R_LEN
from sim.sensors import CLIFF_F, CLIFF_L, sense
from sim.terrain import has_terrain, over_drop, resolve_terrain, terrain_frame, travel_factor, wheel_grip

#: the sections ``split[0:6]`` of :func:`timed_advance` count (``split[6]``: robot-ticks)
SECTIONS = ("referee: controller phase (judge_phase)",
            "motion: wheels, traction, push-out (resolve_xy), odometry sums",
            "surface change (ramp entry / leaving)",
            "3-D frame, world heading, odometry report, buttons",
            "sensors (sense: IR ray, bumpers, cliffs, wheel drops, accelerometer)",
            "top edge and referee: motion (judge_motion)")


@intrinsic
def _cycles(typingctx: Any) -> Any:
    """The CPU's time-stamp counter (``llvm.readcyclecounter``: rdtsc on x86)."""
    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(ir.IntType(64), []),
                                            "llvm.readcyclecounter")
        return builder.call(fn, [])

    return types.uint64(), codegen


@njit
def cycles_overhead(reps: int) -> float:
    """Counts one empty section costs (two reads, the accumulation)."""
    acc = np.zeros(1)
    for _ in range(reps):
        c0 = _cycles()
        acc[0] += _cycles() - c0
    return acc[0] / reps


@njit
def timed_advance(states: np.ndarray, active: np.ndarray, left: np.ndarray, right: np.ndarray,
                  phases: np.ndarray, all_segs: np.ndarray, all_bounds: np.ndarray, all_index: np.ndarray,
                  all_ramps: np.ndarray, all_cfg: np.ndarray, worlds: np.ndarray, world_of: np.ndarray,
                  faults: np.ndarray, noise: np.ndarray, row: int, rec: np.ndarray, presses: np.ndarray,
                  tick: int, pose: np.ndarray, split: np.ndarray) -> int:
    """:func:`sim.engine.advance` with the time-stamp counter read between its sections (``split``
    accumulates them, see :data:`SECTIONS`)."""
    states, active, left, right = borrowed(states), borrowed(active), borrowed(left), borrowed(right)
    phases, noise, rec, pose = borrowed(phases), borrowed(noise), borrowed(rec), borrowed(pose)
    all_segs, all_bounds, all_index = borrowed(all_segs), borrowed(all_bounds), borrowed(all_index)
    all_ramps, all_cfg, worlds = borrowed(all_ramps), borrowed(all_cfg), borrowed(worlds)
    faults, presses = borrowed(faults), borrowed(presses)
    running = 0
    current = -1
    segs, bounds, index, ramps, cfg = all_segs, all_bounds, all_index, all_ramps, all_cfg
    nsub, dt, dt_s, vmax, terrain = 1, 0.0, 0.0, 0.0, False
    for i in range(states.shape[0]):
        st = states[i]
        if st[S_OUT] != RUNNING:
            active[i] = False
            continue
        w = world_of[i]
        if w != current:  # robots of one world are usually neighbours: slice once per run of them
            current = w
            segs = all_segs[worlds[w, W_SEGS]:worlds[w + 1, W_SEGS]]
            bounds = all_bounds[worlds[w, W_BOUNDS]:worlds[w + 1, W_BOUNDS]]
            index = all_index[worlds[w, W_INDEX]:worlds[w + 1, W_INDEX]]
            ramps = all_ramps[worlds[w, W_RAMPS]:worlds[w + 1, W_RAMPS]]
            cfg = all_cfg[worlds[w, W_CFG]:worlds[w + 1, W_CFG]]
            nsub = int(cfg[C_SUB])
            dt = cfg[C_DT]
            dt_s = dt / nsub
            vmax = cfg[C_VMAX] / 1000.0
            terrain = has_terrain(cfg)
        c0 = _cycles()
        judge_phase(st, ramps, int(phases[i]), tick, cfg)
        c1 = _cycles()
        split[0] += c1 - c0
        if st[S_OUT] != RUNNING:
            active[i] = False
            continue
        target_l = max(-vmax, min(vmax, left[i] / 1000.0))
        target_r = max(-vmax, min(vmax, right[i] / 1000.0))
        v_before = st[S_VLIN]
        fell = False
        for _ in range(nsub):
            surf = int(st[S_SURF])
            vl, sl = wheel_travel(st[S_VL], target_l, cfg[C_ACC], dt_s)
            vr, sr = wheel_travel(st[S_VR], target_r, cfg[C_ACC], dt_s)
            st[S_VL], st[S_VR] = vl, vr
            # a drive wheel over a drop spins in the air: no traction (issue 9 item 5); the robot then
            # pivots about that wheel's point, its body rim dragging on the edge. It does not tip while
            # its centre is over ground: its support polygon is the wheels and caster on ground plus
            # the drop edge where the body's underside (15 mm clearance) rests on it, so the centre
            # leaves it exactly when it goes over the drop (change_surface: fell)
            if surf > 0 or terrain:  # on flat floor every wheel is on ground (a call costs ~40 ns)
                ground_l, ground_r, _ = wheels_on_ground(st, ramps, cfg)
                if not ground_l:
                    sl = 0.0
                if not ground_r:
                    sr = 0.0
                if terrain and surf == 0:  # mesh terrain: nor up ground past the traction limit
                    sl, sr = wheel_grip(cfg, st[S_U], st[S_V], st[S_H], sl, sr)
            ds = 0.5 * (sl + sr)
            dphi = sr - sl
            if dphi != 0.0:  # the division only when turning (±0 / track is ±0): off the heading's path
                dphi /= WHEEL_TRACK
            hm = st[S_H] + 0.5 * dphi
            if trig_cached(st, hm):  # driving straight on
                ch, sh = st[S_TRC], st[S_TRS]
            else:
                ch, sh = math.cos(hm), math.sin(hm)
            mx, my = ds * ch, ds * sh
            x0, y0 = st[S_U], st[S_V]
            kt = 1.0
            if terrain and surf == 0:  # mesh terrain: horizontal share of the distance driven
                kt = travel_factor(cfg, x0, y0, ch, sh)
                mx, my = mx * kt, my * kt
            contact, approach, nx, ny, x1, y1 = resolve_xy(x0 + mx, y0 + my, segs, bounds[surf, 0],
                                                           bounds[surf, 2], mx, my, index, 2 * surf)
            if terrain and surf == 0:  # mesh terrain: steep rising ground is a wall (sim.terrain)
                contact, approach, nx, ny, x1, y1 = resolve_terrain(cfg, x0, y0, x1, y1, ch, sh, contact,
                                                                    approach, nx, ny)
            st[S_U], st[S_V] = x1, y1
            h = st[S_H] + dphi
            if not -3.0 < h < 3.0:  # the wrap below leaves |h| < 3 as it is (its floor is 0), bit for bit
                h = h - 2.0 * math.pi * math.floor((h + math.pi) / (2.0 * math.pi))
            st[S_H] = h
            ddx, ddy = x1 - x0, y1 - y0
            travelled = math.sqrt(ddx * ddx + ddy * ddy)
            forward = 1000.0 * (ddx * ch + ddy * sh)
            if terrain and surf == 0:  # elsewhere kt = 1 (x / 1 is x)
                travelled, forward = travelled / kt, forward / kt
            st[S_DIST] += travelled
            st[S_ODD] += forward
            st[S_ODA] += math.degrees(dphi)
            pressed = approach > 1e-12
            if pressed and st[S_CONTACT] == 0:
                # a new collision: the normal velocity stops over contact_decel_time (thesis 4.3)
                st[S_COLL] += 1
                a = approach / dt_s / cfg[C_DECEL]
                c, s = math.cos(st[S_H]), math.sin(st[S_H])
                st[S_IMPT] = cfg[C_DECEL]
                st[S_IMPF] = a * (nx * c + ny * s)
                st[S_IMPL] = a * (-nx * s + ny * c)
            # a contact starts with a push into the obstacle and lasts while within the slop
            st[S_CONTACT] = 1.0 if pressed or (contact and st[S_CONTACT] > 0) else 0.0
            c2 = _cycles()
            split[1] += c2 - c1
            if surf == 0:  # on the floor only ramp entry can happen (change_surface's floor half)
                leave_floor(st, ramps)
            elif change_surface(st, ramps, cfg[C_FALL], segs, bounds[0, 0], bounds[0, 2], index):
                fell = True
                break
            if terrain and surf == 0 and over_drop(cfg, st[S_U], st[S_V]):
                fell = True  # mesh terrain: centre of mass over the face of a drop
                break
        c3 = _cycles()
        split[2] += c3 - c2
        st[S_VLIN] = 0.5 * (st[S_VL] + st[S_VR])
        st[S_OMEGA] = (st[S_VR] - st[S_VL]) / WHEEL_TRACK
        st[S_ACCF] = (st[S_VLIN] - v_before) / dt
        c, s = frame(st, ramps, pose)
        on_terrain = has_terrain(cfg) and int(st[S_SURF]) == 0
        if on_terrain:
            terrain_frame(cfg, st[S_U], st[S_V], c, s, cfg[C_WDROP], pose)
        st[S_X], st[S_Y], st[S_Z] = pose[0, 0], pose[0, 1], pose[0, 2]
        wh_key = TRIG_WH + st[S_SURF]
        if on_terrain or st[S_TRK] != wh_key:
            st[S_WH] = math.atan2(pose[1, 1], pose[1, 0])
            st[S_TRK] = TRIG_CS if on_terrain else wh_key
        st[S_TICK] = tick + 1
        rep_d = math.floor(st[S_ODD] + 0.5)
        rep_a = math.floor(st[S_ODA] + 0.5)
        dd, da = rep_d - st[S_REPD], rep_a - st[S_REPA]
        st[S_REPD], st[S_REPA] = rep_d, rep_a
        st[S_NETD] += abs(dd)
        rec[i]["distance"] = int(max(-32768.0, min(32767.0, dd)))
        rec[i]["angle"] = int(max(-32768.0, min(32767.0, da)))
        play, adv = _held(presses, tick + 1, 0), _held(presses, tick + 1, 1)
        c4 = _cycles()
        split[3] += c4 - c3
        sense(st, pose, segs, bounds, index, ramps, cfg, faults, noise[i, row], rec, i, play, adv, c, s)
        c5 = _cycles()
        split[4] += c5 - c4
        if st[S_IMPT] > 0.0:
            st[S_IMPT] -= dt  # the window spans at least one sample (it was shown just now)
        over_top = False
        surf = int(st[S_SURF])
        if surf > 0:
            for k in (1, 2):
                if st[S_U] + c * CLIFF_F[k] - s * CLIFF_L[k] > ramps[surf - 1][R_LEN]:
                    over_top = True
        elif terrain:  # mesh terrain: a front cliff sensor over a drop (a hill's top edge, sim.referee)
            over_top = rec[i]["cliffFrontLeft"] > 0 or rec[i]["cliffFrontRight"] > 0
        judge_motion(st, ramps, over_top, fell, tick + 1, cfg)
        if st[S_OUT] != RUNNING:
            active[i] = False
        else:
            running += 1
        split[5] += _cycles() - c5
        split[6] += 1
    return running
