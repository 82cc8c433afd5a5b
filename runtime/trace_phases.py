"""What the robot was doing at each tick of a trace, for pictures: mission phase and events.

The trace's ``phase`` column is the referee's (search / climb / done, :mod:`sim.interface`); a picture
also wants the climb split into its way up and its way down (thesis 3.3: Turn Down, Drive Down and the
Down Avoid states), and the ticks the controller sat in the lab template's pause region. Both come from
the state labels, so they follow the thesis controller's state names (``controller.yaml``); a chart
without them shows only search / climb / done. The simulator itself knows nothing of states: this module
joins the two, as ``runtime/`` does.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from runtime.trace_properties import PAUSE_STATES
from sim.interface import PHASE_CLIMB, PHASE_DONE

#: phase names, in the order a legend lists them
PHASES = ("search", "climb", "descent", "paused", "done")


def _is_descent(label: str) -> bool:
    # the climb machine's way down: Turn Down, Drive Down, Down Avoid Backup/Turn/Drive (thesis 3.3.3)
    return any(leaf.endswith(" Down") or leaf.startswith("Down ") for leaf in label.split("+"))


def _is_paused(label: str) -> bool:
    return any(leaf in PAUSE_STATES for leaf in label.split("+"))


def trace_phases(trace: Any) -> np.ndarray:
    """``(T,)`` phase name of every tick (one of :data:`PHASES`): paused wins over the mission phase (a
    pause can happen in any of them), descent is the part of the climb phase in a way-down state."""
    paused = np.array([_is_paused(label) for label in trace.state_labels], dtype=bool)
    descent = np.array([_is_descent(label) for label in trace.state_labels], dtype=bool)
    state = np.asarray(trace.state, dtype=np.intp)
    phase = np.asarray(trace.phase)
    names = np.full(len(state), "search", dtype="<U7")
    names[phase == PHASE_CLIMB] = "climb"
    if len(trace.state_labels):
        names[(phase == PHASE_CLIMB) & descent[state]] = "descent"
        names[paused[state]] = "paused"
    names[phase == PHASE_DONE] = "done"
    return names


def trace_events(trace: Any) -> dict[str, np.ndarray]:
    """Where things happened, ``{label: (K, 2) world x, y}``: ``collision`` — a bumper pressed (the first
    tick of each press the controller saw; under a fault profile this includes spurious bumps, thesis
    4.4) — and ``paused`` — the first tick of each stay in the pause region (the lab template starts
    paused, SPEC §2, so a mission usually has one at its start)."""
    xy = np.asarray(trace.pose)[:, :2]
    inputs = trace.inputs
    bump = np.asarray(inputs["bumpLeft"], dtype=bool) | np.asarray(inputs["bumpRight"], dtype=bool)
    paused = trace_phases(trace) == "paused"
    return {"collision": xy[_rising(bump)], "paused": xy[_rising(paused)]}


def _rising(flags: np.ndarray) -> np.ndarray:
    """Ticks where ``flags`` turns true (tick 0 counts when it starts true)."""
    return np.flatnonzero(flags & ~np.concatenate(([False], flags[:-1])))
