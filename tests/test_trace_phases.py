"""Phases and events of a trace for pictures: search / climb / descent / paused / done, bumps, pauses."""

from __future__ import annotations

import numpy as np

from runtime.trace_phases import trace_events, trace_phases
from sim.interface import INPUTS_DTYPE, PHASE_CLIMB, PHASE_DONE, PHASE_SEARCH
from sim.trace import Trace

TICKS = [  # (state label, referee phase, bumper pressed)
    ("Paused Ready", PHASE_SEARCH, False),
    ("Resuming", PHASE_SEARCH, False),
    ("Drive", PHASE_SEARCH, False),
    ("Drive", PHASE_SEARCH, True),
    ("Bump Backup", PHASE_SEARCH, True),
    ("Test for Hill", PHASE_SEARCH, False),
    ("Search Up Right", PHASE_CLIMB, False),
    ("Drive Up", PHASE_CLIMB, True),
    ("Paused Held", PHASE_CLIMB, False),
    ("Drive Up", PHASE_CLIMB, False),
    ("Turn Down", PHASE_CLIMB, False),
    ("Down Avoid Turn", PHASE_CLIMB, False),
    ("Drive Down", PHASE_CLIMB, False),
    ("Done", PHASE_DONE, False),
]


def make_trace() -> Trace:
    n = len(TICKS)
    labels = list(dict.fromkeys(t[0] for t in TICKS))
    inputs = np.zeros(n, INPUTS_DTYPE)
    inputs["bumpLeft"] = [t[2] for t in TICKS]
    pose = np.zeros((n, 5))
    pose[:, 0] = np.arange(n)  # x = tick number, so positions name the tick
    return Trace(
        time=np.arange(n) * 0.015,
        pose=pose,
        inputs=inputs,
        left=np.zeros(n, np.int16),
        right=np.zeros(n, np.int16),
        phase=np.array([t[1] for t in TICKS], np.int8),
        state=np.array([labels.index(t[0]) for t in TICKS], np.int32),
        fired=np.zeros(n, np.int32),
        state_labels=labels,
        fired_labels=[""],
    )


def test_phases_split_climb_into_up_and_down_and_mark_pauses() -> None:
    assert trace_phases(make_trace()).tolist() == [
        "paused", "paused", "search", "search", "search", "search",
        "climb", "climb", "paused", "climb", "descent", "descent", "descent", "done",
    ]


def test_events_are_first_ticks_of_bumps_and_pauses() -> None:
    events = trace_events(make_trace())
    assert events["collision"][:, 0].tolist() == [3.0, 7.0]  # the press over ticks 3-4 counts once
    assert events["paused"][:, 0].tolist() == [0.0, 8.0]
