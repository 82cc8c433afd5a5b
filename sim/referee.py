"""The referee: classifies each run's outcome from the simulated robot, not from the controller
(SPEC §2).

Outcomes:

* ``success`` — the robot reached the top edge of a ramp (a front cliff sensor over the top-edge
  drop, or its centre within ``top_zone`` of the top edge), came back down to the floor, and the
  controller is in PHASE_DONE;
* ``false_hill`` — the controller entered PHASE_CLIMB while the robot was not on a ramp, or reached
  PHASE_DONE without ever having been on one (the run ends at once when ``end_on_false_hill``);
* ``climb_failed`` (**extension**) — PHASE_DONE after being on a ramp, but the top was never reached
  or the robot was not back on the floor (the thesis's ``*`` results: hill found, climb failed);
* ``fell`` — the centre of mass went over a drop (ends the run);
* ``stuck`` — less than ``stuck_distance`` of net motion during ``stuck_time``;
* ``timeout`` — the time cap was reached;
* ``error`` — the controller raised.

On mesh terrain (:mod:`sim.terrain`) "on a ramp" means standing on ground tilted at least
``HILL_TILT_DEG`` (5°), "the top" a front cliff sensor over a drop after that, and "back on the floor"
z ≤ ``max_step``.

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
    S_CLIMBT,
    S_ENDT,
    S_FALSE,
    S_H,
    S_ONRAMP,
    S_OUT,
    S_SURF,
    S_TOP,
    S_U,
    S_V,
    S_X,
    S_Y,
    S_Z,
)
from sim.scene import R_LEN
from sim.terrain import has_terrain, on_hill

RUNNING, SUCCESS, FALSE_HILL, FELL, TIMEOUT, STUCK, ERROR, CLIMB_FAILED = range(8)
OUTCOMES = ("running", "success", "false_hill", "fell", "timeout", "stuck", "error", "climb_failed")


@njit(cache=True)
def end(state: np.ndarray, outcome: int, tick: int) -> None:
    state[S_OUT] = outcome
    state[S_ENDT] = tick


@njit(cache=True)
def judge_phase(state: np.ndarray, phase: int, tick: int, cfg: np.ndarray) -> None:
    """Read the controller's phase after its step at ``tick`` (the robot has not moved yet)."""
    if phase >= PHASE_CLIMB and state[S_CLIMBT] < 0:
        state[S_CLIMBT] = tick
        if int(state[S_SURF]) == 0 and not _terrain_hill(state, cfg):
            state[S_FALSE] = 1.0  # climb entered on flat ground (thesis 4.3's false hill)
            if cfg[C_ENDFALSE] > 0:
                end(state, FALSE_HILL, tick)
                return
    if phase == PHASE_DONE:
        if state[S_FALSE] > 0 or state[S_ONRAMP] == 0:
            end(state, FALSE_HILL, tick)
        elif state[S_TOP] > 0 and int(state[S_SURF]) == 0 and state[S_Z] <= cfg[C_MAXSTEP]:
            end(state, SUCCESS, tick)
        else:
            end(state, CLIMB_FAILED, tick)


@njit(cache=True)
def judge_motion(state: np.ndarray, ramps: np.ndarray, front_over_top: bool, fell: bool, tick: int,
                 cfg: np.ndarray) -> None:
    """After the physics of ``tick``: top reached, fall, stuck, time cap."""
    surf = int(state[S_SURF])
    if fell:
        end(state, FELL, tick)
        return
    if surf > 0 and (front_over_top or ramps[surf - 1][R_LEN] - state[S_U] < cfg[C_TOPZ]):
        state[S_TOP] = 1.0
    if surf == 0 and has_terrain(cfg):  # mesh terrain: tilted ground is a hill, a drop ahead its top
        if _terrain_hill(state, cfg):
            state[S_ONRAMP] = 1.0
        if front_over_top and state[S_ONRAMP] > 0:
            state[S_TOP] = 1.0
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
    """On mesh terrain, the robot stands on ground tilted at least ``sim.terrain.HILL_TILT_DEG``."""
    if not has_terrain(cfg):
        return False
    return on_hill(cfg, state[S_U], state[S_V], math.cos(state[S_H]), math.sin(state[S_H]), cfg[C_WDROP])


def outcome_name(code: int) -> str:
    return OUTCOMES[int(code)]


