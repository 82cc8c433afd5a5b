"""The batched simulator: ``n`` robots sharing one world, stepped in lockstep.

One control period (:meth:`Simulator.step`) for every running robot, in one numba kernel: the
referee reads the controller's phase, the wheels follow the commands (sub-steps, contacts, surface
changes, see :mod:`sim.kinematics` / :mod:`sim.contacts`), then the sensors fill the next inputs
record (:mod:`sim.sensors`) and the referee checks the motion (:mod:`sim.referee`). Robots are
independent — a robot's results never depend on the batch it ran in.

The kernels are compiled on first use and cached by numba in a directory named by the hash of
``sim/``'s sources (:mod:`sim.kernel_cache`), so an edit of a kernel *called* from another module never
leaves a stale caller. Set ``NUMBA_DISABLE_JIT=1`` to run every kernel as plain Python (slow, for debugging).

Deviation from a rigid-body model: a collision stops the body's normal motion within the step (no
penetration); the ``contact_decel_time`` deceleration exists only in the accelerometer reading.
"""

from __future__ import annotations

import math
import threading
import weakref
from collections import OrderedDict
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numba import njit

from hillclimb.errors import SimulationError
from sim.borrow import borrowed
from sim.config import C_ACC, C_DECEL, C_DT, C_FALL, C_SUB, C_VMAX, C_WDROP, SimConfig
from sim.contacts import CONTACT_SLOP, resolve_xy
from sim.faults import FaultProfile, NoiseSource, resolve
from sim.interface import empty_inputs
from sim.kinematics import (
    S_ACCF,
    S_ANCT,
    S_ANCX,
    S_ANCY,
    S_ANCZ,
    S_CLIMBT,
    S_COLL,
    S_CONTACT,
    S_DIST,
    S_ENDT,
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
    S_SIZE,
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
from sim.robot import BODY_RADIUS, WHEEL_TRACK
from sim.scene import R_LEN, Scene, compile_scene
from sim.sensors import CLIFF_F, CLIFF_L, WHEEL_F, WHEEL_L, drop_depth, sense
from sim.spatial import build_index
from sim.terrain import (
    body_plane,
    has_terrain,
    over_drop,
    resolve_terrain,
    sample,
    terrain_frame,
    travel_factor,
    wheel_grip,
)
from sim.world.model import StartPose, World


@njit(cache=True)
def _terrain_drop(cfg: np.ndarray, u: float, v: float, c: float, s: float, zc: float, gx: float, gy: float,
                  k: int) -> float:
    """How far the ground under contact ``k`` (sensors.WHEEL_F/WHEEL_L) lies below the body plane
    (centre height ``zc``, world gradient ``gx``, ``gy``) on mesh terrain."""
    dx, dy = c * WHEEL_F[k] - s * WHEEL_L[k], s * WHEEL_F[k] + c * WHEEL_L[k]
    return zc + gx * dx + gy * dy - sample(cfg, u + dx, v + dy)[0]


@njit(cache=True)
def wheels_on_ground(st: np.ndarray, ramps: np.ndarray, cfg: np.ndarray) -> tuple[bool, bool, bool]:
    """Whether the left wheel, right wheel and caster touch ground: the ground below the contact point
    is at most ``wheel_drop_depth`` down (the wheel's suspension travel; beyond it the wheel-drop
    switch fires, :mod:`sim.sensors`), or the robot is stepping down over a low edge (``fall_depth``)."""
    surf = int(st[S_SURF])
    if surf == 0 and not has_terrain(cfg):
        return True, True, True
    c, s = math.cos(st[S_H]), math.sin(st[S_H])
    u, v, limit = st[S_U], st[S_V], cfg[C_WDROP]
    if surf == 0:
        # mesh terrain: the same depth below the body plane the wheel-drop switches read (sim.sensors)
        zc, gx, gy = body_plane(cfg, u, v, c, s)
        dl = _terrain_drop(cfg, u, v, c, s, zc, gx, gy, 0)
        dr = _terrain_drop(cfg, u, v, c, s, zc, gx, gy, 1)
        dc = _terrain_drop(cfg, u, v, c, s, zc, gx, gy, 2)
        return dl <= limit, dr <= limit, dc <= limit
    if 0.0 < drop_depth(surf, ramps, u, v) <= cfg[C_FALL]:
        # the centre is past a board edge no higher than fall_depth: the robot has stepped down and
        # straddles the edge, wheels on the floor, until its body clears the board (change_surface).
        # Without this the wheel beyond the edge read the board's plane extended over the floor, spun
        # free, and the robot pivoted up the slope until the edge was high enough to be a fall
        return True, True, True
    left = drop_depth(surf, ramps, u + c * WHEEL_F[0] - s * WHEEL_L[0], v + s * WHEEL_F[0] + c * WHEEL_L[0])
    right = drop_depth(surf, ramps, u + c * WHEEL_F[1] - s * WHEEL_L[1], v + s * WHEEL_F[1] + c * WHEEL_L[1])
    caster = drop_depth(surf, ramps, u + c * WHEEL_F[2] - s * WHEEL_L[2], v + s * WHEEL_F[2] + c * WHEEL_L[2])
    return left <= limit, right <= limit, caster <= limit


@njit(cache=True, inline="always")
def _held(presses: np.ndarray, tick: int, button: int) -> int:
    for k in range(presses.shape[0]):
        if presses[k, 2] == button and presses[k, 0] <= tick < presses[k, 1]:
            return 1
    return 0


@njit(cache=True, inline="always")
def _finish_tick(st: np.ndarray, pose: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray,
                 ramps: np.ndarray, cfg: np.ndarray, faults: np.ndarray, noise: np.ndarray, rec: np.ndarray,
                 i: int, presses: np.ndarray, tick: int) -> tuple[float, float]:
    """3-D pose, odometry report and sensors for the inputs of ``tick``; returns the cosine and
    sine of the heading (computed once per tick)."""
    c, s = frame(st, ramps, pose)
    on_terrain = has_terrain(cfg) and int(st[S_SURF]) == 0
    if on_terrain:  # mesh terrain: the body rests on the ground
        terrain_frame(cfg, st[S_U], st[S_V], c, s, cfg[C_WDROP], pose)
    st[S_X], st[S_Y], st[S_Z] = pose[0, 0], pose[0, 1], pose[0, 2]
    # the forward axis depends on the heading and the surface only (off mesh terrain): same cached
    # heading, same surface, same world heading (kinematics.heading_cs)
    wh_key = TRIG_WH + st[S_SURF]
    if on_terrain or st[S_TRK] != wh_key:
        st[S_WH] = math.atan2(pose[1, 1], pose[1, 0])
        st[S_TRK] = TRIG_CS if on_terrain else wh_key
    st[S_TICK] = tick
    rep_d = math.floor(st[S_ODD] + 0.5)
    rep_a = math.floor(st[S_ODA] + 0.5)
    dd, da = rep_d - st[S_REPD], rep_a - st[S_REPA]
    st[S_REPD], st[S_REPA] = rep_d, rep_a
    st[S_NETD] += abs(dd)
    rec[i]["distance"] = int(max(-32768.0, min(32767.0, dd)))
    rec[i]["angle"] = int(max(-32768.0, min(32767.0, da)))
    sense(st, pose, segs, bounds, index, ramps, cfg, faults, noise, rec, i, _held(presses, tick, 0),
          _held(presses, tick, 1), c, s)
    return c, s


#: robots × noise blocks drawn per refill (sim.faults.NoiseSource ``blocks``): a single robot draws
#: 16 blocks (4 096 ticks) at once, a batch of 16 or more one block each
NOISE_ROBOT_BLOCKS = 16

#: columns of the world offsets (see :class:`Simulator`): where a world's rows start in the stacked
#: segments, segment bounds, spatial index, ramps and settings vector
W_SEGS, W_BOUNDS, W_INDEX, W_RAMPS, W_CFG = range(5)


@njit(cache=True)
def initialize(states: np.ndarray, segs: np.ndarray, bounds: np.ndarray, index: np.ndarray, ramps: np.ndarray,
               cfg: np.ndarray, worlds: np.ndarray, world_of: np.ndarray, faults: np.ndarray,
               noise: np.ndarray, row: int, rec: np.ndarray, presses: np.ndarray, pose: np.ndarray) -> None:
    """Sensors of tick 0 for every robot (state rows already hold the start poses on the floor; a
    start inside a ramp footprint is placed on that ramp). World arrays as in :func:`advance`."""
    states, rec, noise, pose = borrowed(states), borrowed(rec), borrowed(noise), borrowed(pose)
    segs, bounds, index, ramps = borrowed(segs), borrowed(bounds), borrowed(index), borrowed(ramps)
    cfg, faults, presses, worlds = borrowed(cfg), borrowed(faults), borrowed(presses), borrowed(worlds)
    for i in range(states.shape[0]):
        w = world_of[i]
        w_segs = segs[worlds[w, W_SEGS]:worlds[w + 1, W_SEGS]]
        w_bounds = bounds[worlds[w, W_BOUNDS]:worlds[w + 1, W_BOUNDS]]
        w_index = index[worlds[w, W_INDEX]:worlds[w + 1, W_INDEX]]
        w_ramps = ramps[worlds[w, W_RAMPS]:worlds[w + 1, W_RAMPS]]
        w_cfg = cfg[worlds[w, W_CFG]:worlds[w + 1, W_CFG]]
        st = states[i]
        change_surface(st, w_ramps, w_cfg[C_FALL], w_segs, w_bounds[0, 0], w_bounds[0, 2], w_index)
        _finish_tick(st, pose, w_segs, w_bounds, w_index, w_ramps, w_cfg, faults, noise[i, row], rec, i,
                     presses, 0)
        st[S_ANCX], st[S_ANCY], st[S_ANCZ], st[S_ANCT] = st[S_X], st[S_Y], st[S_Z], 0.0


@njit(cache=True)
def advance(states: np.ndarray, active: np.ndarray, left: np.ndarray, right: np.ndarray, phases: np.ndarray,
            all_segs: np.ndarray, all_bounds: np.ndarray, all_index: np.ndarray, all_ramps: np.ndarray,
            all_cfg: np.ndarray, worlds: np.ndarray, world_of: np.ndarray, faults: np.ndarray,
            noise: np.ndarray, row: int, rec: np.ndarray, presses: np.ndarray, tick: int,
            pose: np.ndarray) -> int:
    """One control period for every running robot, after the controller's step on the inputs of
    ``tick``; fills the inputs of ``tick + 1``. Returns how many robots are still running.

    The robots may be in different worlds: ``all_*`` are the worlds' scene arrays stacked, world
    ``w``'s rows from ``worlds[w, W_*]`` to ``worlds[w + 1, W_*]``, robot ``i`` in world
    ``world_of[i]``; each robot sees only the slices of its world (views, no copies), so its results
    are those of a batch of its world alone. ``pose``: a (4, 3) scratch array."""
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
        judge_phase(st, ramps, int(phases[i]), tick, cfg)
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
            if surf == 0:  # on the floor only ramp entry can happen (change_surface's floor half)
                leave_floor(st, ramps)
            elif change_surface(st, ramps, cfg[C_FALL], segs, bounds[0, 0], bounds[0, 2], index):
                fell = True
                break
            if terrain and surf == 0 and over_drop(cfg, st[S_U], st[S_V]):
                fell = True  # mesh terrain: centre of mass over the face of a drop
                break
        st[S_VLIN] = 0.5 * (st[S_VL] + st[S_VR])
        st[S_OMEGA] = (st[S_VR] - st[S_VL]) / WHEEL_TRACK
        st[S_ACCF] = (st[S_VLIN] - v_before) / dt
        c, s = _finish_tick(st, pose, segs, bounds, index, ramps, cfg, faults, noise[i, row], rec, i, presses,
                            tick + 1)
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
    return running


#: :func:`advance` inlined into the calling kernel (numba IR inlining), for the loops that call it once
#: per tick (generator.controller): a call of the plain kernel passes its 19 arrays as ~150 scalars
#: and cost ~110 ns (measured on a finished robot: 136 ns, inlined 8 ns), which a one-robot tick pays
#: in full and a batch once for all its robots. The same code, so the same results; only callers
#: compiled with it pay the extra compile time. Not cached itself (never called from Python; its
#: callers are cached), so it shares no cache index with ``advance``
advance_inlined = njit(inline="always")(advance.py_func)


#: the scenes and spatial indexes of worlds simulated more than once, by world identity, the most
#: recently used last (see :func:`compiled_world`); and the worlds compiled once so far (no arrays)
_COMPILED: OrderedDict[int, tuple[World, SimConfig, float, Scene, np.ndarray]] = OrderedDict()
_ONCE: OrderedDict[int, weakref.ref[World]] = OrderedDict()
#: how many worlds :data:`_COMPILED` keeps, and :data:`_ONCE` remembers
COMPILED_WORLDS, ONCE_WORLDS = 16, 1024
_COMPILED_LOCK = threading.Lock()


def compiled_world(world: World, config: SimConfig, reach: float) -> tuple[Scene, np.ndarray]:
    """``world``'s scene under ``config`` and its spatial index for disc tests up to ``reach``, reused
    from the second simulator of the same world object with the same settings on (a sweep, or a
    benchmark, makes a simulator per mission or batch in the same few worlds: compiling NHC1's scene
    and index took ~1.4 ms, ~35 ns per tick of a 600 s mission). Worlds simulated once, like a sweep's
    generated ones, are not kept, so they never push out the reused ones. A world is frozen, and the
    kept arrays are read-only (the simulator stacks copies of them); a world with mesh terrain
    (mutable height arrays) is compiled every time."""
    key = id(world)
    with _COMPILED_LOCK:  # sweeps may build simulators in threads
        hit = _COMPILED.get(key)
        if hit is not None and hit[0] is world and hit[1] == config and hit[2] == reach:
            _COMPILED.move_to_end(key)
            return hit[3], hit[4]
        seen = _ONCE.pop(key, None)
        again = seen is not None and seen() is world
    scene = compile_scene(world, config)
    index = build_index(scene.segments, scene.seg_bounds, reach)
    if world.terrain is not None:
        return scene, index
    with _COMPILED_LOCK:
        if again:
            for a in (scene.segments, scene.seg_bounds, scene.ramps, index):
                a.setflags(write=False)
            _COMPILED[key] = (world, config, reach, scene, index)
            while len(_COMPILED) > COMPILED_WORLDS:
                _COMPILED.popitem(last=False)
        else:
            _ONCE[key] = weakref.ref(world)
            while len(_ONCE) > ONCE_WORLDS:
                _ONCE.popitem(last=False)
    return scene, index


class Simulator:
    """``n`` robots in one world, or each in its own world, stepped in lockstep. Use :meth:`step`
    once per control period after the controller.

    :param world: the world of every robot, or one world per robot (a sequence of ``n`` worlds; the
        same object may repeat): robots of different worlds are stepped in one batch (issue 9: a
        sweep over generated worlds runs one robot per world), each with the results it has alone.
    :param seeds: one seed per robot (fault noise); ``n = len(seeds)``.
    :param start_poses: one start pose per robot (default: its world's start pose).
    :param max_time: time cap, s (outcome ``timeout``).
    """

    def __init__(self, world: World | Sequence[World], *, seeds: Sequence[int],
                 config: SimConfig | None = None, faults: FaultProfile | str = "clean",
                 start_poses: Sequence[StartPose] | None = None, max_time: float = 3600.0) -> None:
        self.config = config or SimConfig()
        self.faults = resolve(faults)
        self.seeds = [int(s) for s in seeds]
        self.n = len(self.seeds)
        if self.n < 1:
            raise SimulationError("need at least one seed", field="seeds")
        if not (isinstance(max_time, (int, float)) and math.isfinite(max_time) and max_time > 0):
            raise SimulationError(f"expected a positive number of seconds, got {max_time!r}",
                                  field="max_time")
        robot_worlds = [world] * self.n if isinstance(world, World) else list(world)
        if len(robot_worlds) != self.n or not all(isinstance(w, World) for w in robot_worlds):
            raise SimulationError(f"expected one world or {self.n} worlds (one per seed), got "
                                  f"{len(robot_worlds)}", field="world")
        #: the distinct worlds (first appearance order) and each robot's position among them
        self.worlds: list[World] = []
        slot: dict[int, int] = {}
        for w in robot_worlds:
            if id(w) not in slot:
                slot[id(w)] = len(self.worlds)
                self.worlds.append(w)
        self.world_of = np.array([slot[id(w)] for w in robot_worlds], dtype=np.int64)
        poses = list(start_poses) if start_poses is not None else [w.start for w in robot_worlds]
        if len(poses) != self.n:
            raise SimulationError(f"expected {self.n} start poses, got {len(poses)}", field="start_poses")
        self.max_ticks = int(math.ceil(max_time / self.config.dt - 1e-9))
        # spatial index of the segments (sim.spatial), for the largest reach of a disc test
        reach = BODY_RADIUS + max(CONTACT_SLOP, self.faults.spurious_bump_range)
        compiled = [compiled_world(w, self.config, reach) for w in self.worlds]
        self.scenes: list[Scene] = [scene for scene, _ in compiled]
        #: the first world's scene (the only one of a one-world batch)
        self.scene: Scene = self.scenes[0]
        parts: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        for w, (scene, index) in zip(self.worlds, compiled, strict=True):
            cfg = self.config.kernel_array(max_ticks=self.max_ticks)
            if w.terrain is not None:  # mesh terrain rides after the settings (sim.terrain)
                cfg = np.concatenate([cfg, w.terrain.kernel_block(self.config.wall_sensor_height,
                                                                  self.config.body_clearance)])
            parts.append((scene.segments, scene.seg_bounds, index, scene.ramps, cfg))
        # the worlds' arrays stacked, world w's rows from offsets[w] to offsets[w + 1] (columns W_*)
        sizes = np.array([[len(a) for a in part] for part in parts], dtype=np.int64)
        self.world_offsets = np.zeros((len(parts) + 1, 5), dtype=np.int64)
        self.world_offsets[1:] = np.cumsum(sizes, axis=0)
        segs, bounds, index, ramps, cfg = (np.ascontiguousarray(np.concatenate([p[k] for p in parts]))
                                           for k in range(5))
        self.segments, self.seg_bounds, self.index, self.ramps, self.cfg = segs, bounds, index, ramps, cfg
        self.fault_array = self.faults.as_array()
        self.presses = self.config.press_intervals()
        # small batches draw several noise blocks at once: more ticks per step_many call
        self.noise = NoiseSource(self.seeds, enabled=not self.faults.is_clean,
                                 wall_corr=self.faults.wall_correlation(self.config.dt),
                                 blocks=max(1, NOISE_ROBOT_BLOCKS // self.n))
        self.state = np.zeros((self.n, S_SIZE))
        self.state[:, S_U] = [p.x for p in poses]
        self.state[:, S_V] = [p.y for p in poses]
        self.state[:, S_H] = [math.atan2(math.sin(p.heading), math.cos(p.heading)) for p in poses]
        self.state[:, S_CLIMBT] = -1.0
        self.active = np.ones(self.n, dtype=np.bool_)
        self.inputs = empty_inputs(self.n)
        self.tick = 0
        self.running = self.n
        self._pose = np.zeros((4, 3))  # the kernels' scratch 3-D pose (no allocation per tick)
        initialize(self.state, *self.world_arrays(), self.fault_array, self.noise.block, self.noise.take(),
                   self.inputs, self.presses, self._pose)

    def world_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
                                    np.ndarray]:
        """The kernels' world arguments: segments, segment bounds, spatial index, ramps, settings
        (each the worlds' rows stacked), the world offsets and each robot's world."""
        return (self.segments, self.seg_bounds, self.index, self.ramps, self.cfg, self.world_offsets,
                self.world_of)

    @property
    def time(self) -> float:
        return self.tick * self.config.dt

    def step(self, left: np.ndarray, right: np.ndarray, phases: np.ndarray) -> int:
        """Advance one control period with the wheel commands and phases the controller gave for the
        current inputs; returns how many robots are still running."""
        self.running = advance(self.state, self.active, left, right, phases, *self.world_arrays(),
                               self.fault_array, self.noise.block, self.noise.take(self.active),
                               self.inputs, self.presses, self.tick, self._pose)
        self.tick += 1
        return self.running

    def step_many(self, loop: Callable[..., tuple[int, int, int]], controller_args: tuple[Any, ...]) -> int:
        """Advance up to one noise refill of control periods with a controller that runs inside a numba
        kernel: the same ticks as alternating ``controller.step`` and :meth:`step`, without a Python
        round trip per tick. ``loop(*controller_args, states, active, *world_arrays, faults, noise,
        row, inputs, presses, tick, pose, row_step, ticks)`` (``controller_args`` end with the ``left,
        right, phases`` buffers the controller writes and :func:`advance` reads; ``world_arrays`` as
        :meth:`world_arrays`) steps the controller on the current inputs, then :func:`advance`, per
        tick, and returns ``(ticks done, robots running, controller status)``; it stops early when no
        robot is running or the controller reports a non-zero status (that tick is then not advanced).
        Returns the controller status (0 = fine)."""
        noise = self.noise
        # a refill skips finished robots, and draws more ticks at once as fewer run (fewer Python
        # round trips per robot-tick: a batch of generated worlds ends with one robot running)
        row0 = noise.take(self.active, max(1, NOISE_ROBOT_BLOCKS // max(1, self.running)))
        # a clean profile reads row 0 forever; one refill's ticks per call keep progress reports coming
        ticks, row_step = (noise.size - row0, 1) if noise.enabled else (noise.size, 0)
        done, running, code = loop(*controller_args, self.state, self.active, *self.world_arrays(),
                                   self.fault_array, noise.block, row0, self.inputs, self.presses, self.tick,
                                   self._pose, row_step, ticks)
        if noise.enabled:
            noise.row = row0 + done
        if done:
            self.tick += done
            self.running = running
        return code

    def abort(self, mask: np.ndarray, outcome: int) -> None:
        """End the runs in ``mask`` (e.g. with ``error``) at the current tick."""
        sel = mask & (self.state[:, S_OUT] == RUNNING)
        self.state[sel, S_OUT] = outcome
        self.state[sel, S_ENDT] = self.tick
        self.active[sel] = False
        self.running = int(self.active.sum())

    # read-outs ---------------------------------------------------------------------------------
    def world_pose(self) -> np.ndarray:
        """``(n, 5)``: x, y, z, heading (world, of the forward axis' projection), surface id."""
        return self.state[:, [S_X, S_Y, S_Z, S_WH, S_SURF]]

    def column(self, name: str) -> np.ndarray:
        """A state column by its ``S_*`` name without the prefix, e.g. ``column("COLL")``."""
        from sim import kinematics

        return self.state[:, getattr(kinematics, "S_" + name)]

