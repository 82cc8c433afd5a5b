"""The referee: classifies each run's outcome from the simulated robot, not from the controller
(SPEC §2).

A world has one **hill** ramp; any other ramp is a **decoy** (a dead end, issue 11 item 3,
:mod:`sim.world.model`). Only the hill's top counts. The phase is the controller's *current* one: a
controller may leave the climb machine and search again (chart convention 6, e.g. after a dead end), and
every entry into the climb phase is judged as the first was.

Outcomes:

* ``success`` — the robot reached the top edge of the hill (a front cliff sensor over the top-edge
  drop, or its centre within ``top_zone`` of the top edge) in the climb phase, came back down to the
  floor, and the controller is in PHASE_DONE;
* ``false_hill`` — the controller entered PHASE_CLIMB while the robot was not on a ramp (any ramp: a
  decoy is a real slope), or reached PHASE_DONE without ever having been on one (the run ends at once
  when ``end_on_false_hill``);
* ``climb_failed`` (**extension**) — the robot left the hill, in the climb phase, without having reached
  its top (the moment it happens), or PHASE_DONE after being on a ramp with the hill's top never reached
  or not back on the floor, the last ramp of the climb being the hill (the thesis's ``*`` results: hill
  found, climb failed). Leaving a *decoy* in the climb phase is not a failure: the robot is back on the
  floor and may search again;
* ``wrong_hill`` (**extension**) — PHASE_DONE with the hill's top never reached while the last ramp
  driven in the climb phase was a decoy: the controller took a dead end for the hill (whether or not it
  reached the decoy's top);
* ``fell`` — the centre of mass went over a drop, i.e. out of the support polygon (the wheels and
  caster on ground plus the drop edge the body rests on when a wheel hangs, see :mod:`sim.engine`;
  ends the run), off any ramp's side or top;
* ``stuck`` — less than ``stuck_distance`` of net motion during ``stuck_time``;
* ``timeout`` — the time cap was reached;
* ``error`` — the controller raised.

On mesh terrain (no boards) the hill is ground tilted at least 5° or raised above the floor level by
more than a step, its top a front cliff sensor over a drop at least :data:`TERRAIN_TOP_MIN` up.

Search time is the first tick in PHASE_CLIMB; mission time is when the run ended.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from sim.config import C_DT, C_ENDFALSE, C_MAXSTEP, C_MAXTICKS, C_STUCKD, C_STUCKT, C_TOPZ, C_WDROP
from sim.interface import PHASE_CLIMB, PHASE_DONE
from sim.kinematics import (
    S_ANCT,
    S_ANCX,
    S_ANCY,
    S_ANCZ,
    S_CLIMBR,
    S_CLIMBT,
    S_ENDT,
    S_FALSE,
    S_H,
    S_ONRAMP,
    S_OUT,
    S_PHASE,
    S_SURF,
    S_TOP,
    S_U,
    S_V,
    S_X,
    S_Y,
    S_Z,
)
from sim.scene import R_HILL, R_LEN
from sim.terrain import has_terrain, on_hill

#: on mesh terrain a drop ahead is a hill's top only this high up (m): a front cliff over a 2 cm step of a
#: small mound is no hill top (docs/decoys.md, Ramps and hills); the lowest generated ramp top is 0.14 m
TERRAIN_TOP_MIN = 0.10

RUNNING, SUCCESS, FALSE_HILL, FELL, TIMEOUT, STUCK, ERROR, CLIMB_FAILED, WRONG_HILL = range(9)
OUTCOMES = ("running", "success", "false_hill", "fell", "timeout", "stuck", "error", "climb_failed",
            "wrong_hill")


@njit(cache=True)
def end(state: np.ndarray, outcome: int, tick: int) -> None:
    state[S_OUT] = outcome
    state[S_ENDT] = tick


@njit(cache=True, inline="always")
def judge_phase(state: np.ndarray, ramps: np.ndarray, phase: int, tick: int, cfg: np.ndarray) -> None:
    """Read the controller's phase after its step at ``tick`` (the robot has not moved yet)."""
    previous = state[S_PHASE]
    state[S_PHASE] = phase
    if phase >= PHASE_CLIMB and previous < PHASE_CLIMB:
        # a climb begins: the first one (search time), or again after a search (a decoy left behind)
        if state[S_CLIMBT] < 0:
            state[S_CLIMBT] = tick
        if int(state[S_SURF]) > 0:
            state[S_CLIMBR] = state[S_SURF]
        if int(state[S_SURF]) == 0 and not _terrain_hill(state, cfg):
            state[S_FALSE] = 1.0  # climb entered on flat ground (thesis 4.3's false hill)
            if cfg[C_ENDFALSE] > 0:
                end(state, FALSE_HILL, tick)
                return
    if phase == PHASE_DONE:
        last = int(state[S_CLIMBR])
        if state[S_FALSE] > 0 or state[S_ONRAMP] == 0:
            end(state, FALSE_HILL, tick)
        elif state[S_TOP] > 0 and int(state[S_SURF]) == 0 and state[S_Z] <= cfg[C_MAXSTEP]:
            end(state, SUCCESS, tick)
        elif state[S_TOP] == 0 and last > 0 and ramps[last - 1][R_HILL] == 0:
            end(state, WRONG_HILL, tick)  # done after a decoy: a dead end taken for the hill
        else:
            end(state, CLIMB_FAILED, tick)


@njit(cache=True, inline="always")
def judge_motion(state: np.ndarray, ramps: np.ndarray, front_over_top: bool, fell: bool, tick: int,
                 cfg: np.ndarray) -> None:
    """After the physics of ``tick``: top reached, fall, stuck, time cap."""
    surf = int(state[S_SURF])
    if fell:
        end(state, FELL, tick)
        return
    climbing = state[S_PHASE] >= PHASE_CLIMB
    if climbing and surf > 0:
        state[S_CLIMBR] = surf
    # the top counts only in the climb phase (issue 9 item 4: a search could drive up to it), and only
    # the hill's (a decoy's top is a dead end, issue 11 item 3)
    if climbing and surf > 0 and ramps[surf - 1][R_HILL] > 0 \
            and (front_over_top or ramps[surf - 1][R_LEN] - state[S_U] < cfg[C_TOPZ]):
        state[S_TOP] = 1.0
    on_board = surf > 0
    if surf == 0 and has_terrain(cfg):  # mesh terrain: tilted or raised ground is a hill, a drop its top
        on_board = _terrain_hill(state, cfg)
        if on_board:
            state[S_ONRAMP] = 1.0
        if climbing and front_over_top and state[S_ONRAMP] > 0 and state[S_Z] >= TERRAIN_TOP_MIN:
            state[S_TOP] = 1.0
            on_board = True  # the top edge of a hill is on it, whatever its tilt there
    left = int(state[S_CLIMBR])
    on_hill_last = left == 0 or ramps[left - 1][R_HILL] > 0  # 0: terrain, where every slope is the hill
    if climbing and not on_board and on_hill_last and state[S_FALSE] == 0 and state[S_TOP] == 0:
        # a climb that began on the hill (or a terrain hill) left it without having reached the top
        # (SPEC §2); leaving a decoy is not a failure: back on the floor, the search may go on
        end(state, CLIMB_FAILED, tick)
        return
    dx, dy, dz = state[S_X] - state[S_ANCX], state[S_Y] - state[S_ANCY], state[S_Z] - state[S_ANCZ]
    if math.sqrt(dx * dx + dy * dy + dz * dz) >= cfg[C_STUCKD]:
        state[S_ANCX], state[S_ANCY], state[S_ANCZ], state[S_ANCT] = state[S_X], state[S_Y], state[S_Z], tick
    elif (tick - state[S_ANCT]) * cfg[C_DT] >= cfg[C_STUCKT]:
        end(state, STUCK, tick)
        return
    if tick >= cfg[C_MAXTICKS]:
        end(state, TIMEOUT, tick)


@njit(cache=True)
def _terrain_hill(state: np.ndarray, cfg: np.ndarray) -> bool:
    """On mesh terrain, the robot is on a hill: on ground tilted at least ``sim.terrain.HILL_TILT_DEG``,
    or raised above the floor level by more than a step (a hill's flat top or landing is still the hill:
    a curved ramp flattening under the body is not "left", issue 11; docs/decoys.md)."""
    if not has_terrain(cfg):
        return False
    if state[S_Z] > cfg[C_MAXSTEP]:
        return True
    return on_hill(cfg, state[S_U], state[S_V], math.cos(state[S_H]), math.sin(state[S_H]), cfg[C_WDROP])


def outcome_name(code: int) -> str:
    return OUTCOMES[int(code)]


