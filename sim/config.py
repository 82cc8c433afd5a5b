"""Simulator settings (:class:`SimConfig`), validated on construction.

Every value has a default that reproduces the thesis's setting (control period 15 ms, thesis
odometry). Bad values raise :class:`~hillclimb.errors.SimulationError` naming the field.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from hillclimb.errors import SimulationError

ODOMETRY_MODES = ("thesis", "lab")
# layout of the float64 settings vector the kernels read (see SimConfig.kernel_array)
C_DT, C_SUB, C_VMAX, C_ACC, C_DECEL, C_MAXSTEP, C_CLIFF, C_WDROP, C_WTHR, C_ODO = range(10)
C_BOTH, C_TOPZ, C_STUCKT, C_STUCKD, C_ENDFALSE, C_MAXTICKS = range(10, 16)
#: tan(C_BOTH) for the bumper scan's tests without atan2 (sim.contacts.touch_scan); NaN: none of them
C_TBOTH = 16
C_FALL = 17
C_SIZE = 18


@dataclass(frozen=True)
class SimConfig:
    """Physics, sensor and referee settings.

    :param dt: control period, s (CyberSim calls the controller every 15 ms).
    :param substeps: physics sub-steps per control period.
    :param max_wheel_speed: wheel command limit, mm/s (SPEC §3: ±500).
    :param wheel_accel: wheel acceleration limit, m/s². **Source: none pins it down** — the Create Open
        Interface spec gives speeds, not accelerations, and CyberSim's ODE motors are not documented.
        0.5 m/s² (0.051 g) keeps starts and stops far under the 0.02 g² hill threshold on the floor.
        It was first chosen over 1 m/s² because the start of Drive Down then read as "no hill" at
        60–80 mm/s (facing downhill accelX = −sin θ + a/g); the climb chart now needs 20 untilted
        samples in a row (docs/navigation.md), so that reason is gone. Plausible range 0.5–2 m/s²;
        ``hillclimb sweep sensitivity`` shows what depends on it (README, reproduction).
    :param contact_decel_time: time over which a collision stops the robot's normal velocity, s; this
        deceleration shows in the accelerometer (thesis 4.3: the 100 mm/s false hill). **Source: a
        physical argument** (a hard bumper against a rigid wall stops within tens of milliseconds;
        ODE's contact stiffness in CyberSim is not documented): 30 ms, plausible range 15–60 ms. At
        30 ms a 50 mm/s hit reads 0.029 g² ≥ 0.02, a 40 mm/s hit 0.0185 (SPEC §3); at 60 ms neither
        reaches the threshold, at 15 ms a 30 mm/s hit does — see the sensitivity statement.
    :param max_step: highest step a wheel can climb (the ramp's low end), m.
    :param body_clearance: ground clearance; ramp side edges higher than this block a floor robot, m.
    :param cliff_depth: ground this far below a cliff sensor counts as a drop, m.
    :param wheel_drop_depth: ground this far below a wheel's contact point drops the wheel, m.
    :param fall_depth: a robot whose centre leaves a board over an edge higher than this falls
        (``fell``); over a lower edge it steps down to the floor, m. **Source: a physical argument** —
        the model's own wheel travel: a wheel over ground up to ``wheel_drop_depth`` (2 cm) down still
        touches it and drives (``sim.engine.wheels_on_ground``), so over such an edge the wheels keep
        the robot on its support and it steps down; beyond it the wheel hangs and the body tips over the
        edge. It was ``max_step`` (1.5 cm, the step a wheel can *climb*) until 2026-12-25: edges of
        1.5–2 cm, off a board's low side, were falls while the wheels there had traction. Plausible
        range 1.5–6 cm (what a Create survives stepping down is not documented); ``hillclimb sweep
        sensitivity`` shows what depends on it (README, reproduction).
    :param wall_threshold: ``wallSignal`` above which the boolean ``wall`` is true.
    :param wall_sensor_height: height of the wall IR ray above the robot's surface, m; a ramp is seen
        from the floor where its surface is higher than this.
    :param odometry: ``"thesis"`` (netDistance = sum of |distance|, netAngle wrapped to −180…180) or
        ``"lab"`` (signed sums), SPEC §3.
    :param play_presses: times (s) at which the play button is pressed.
    :param advance_presses: times (s) at which the advance button is pressed.
    :param press_ticks: how many control periods a press lasts.
    :param bump_both_deg: half-angle of the frontal cone where both bumpers fire, degrees.
    :param top_zone: the top counts as reached when the centre is this close to the top edge, m.
    :param stuck_time: a run is ``stuck`` after this long without ``stuck_distance`` of net motion, s.
    :param stuck_distance: see ``stuck_time``, m.
    :param end_on_false_hill: end a run as soon as the outcome ``false_hill`` is certain.
    """

    dt: float = 0.015
    substeps: int = 1
    max_wheel_speed: float = 500.0
    wheel_accel: float = 0.5
    contact_decel_time: float = 0.03
    max_step: float = 0.015
    body_clearance: float = 0.015
    cliff_depth: float = 0.02
    wheel_drop_depth: float = 0.02
    fall_depth: float = 0.02
    wall_threshold: float = 150.0
    wall_sensor_height: float = 0.06
    odometry: str = "thesis"
    play_presses: tuple[float, ...] = (0.0,)
    advance_presses: tuple[float, ...] = ()
    press_ticks: int = 5
    bump_both_deg: float = 20.0
    top_zone: float = 0.2
    stuck_time: float = 600.0
    stuck_distance: float = 0.05
    end_on_false_hill: bool = True

    def __post_init__(self) -> None:
        positive = ("dt", "max_wheel_speed", "wheel_accel", "contact_decel_time", "stuck_time",
                    "stuck_distance", "top_zone", "cliff_depth", "wheel_drop_depth")
        non_negative = ("max_step", "fall_depth", "body_clearance", "wall_threshold", "wall_sensor_height")
        for name in positive + non_negative:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise SimulationError(f"expected a finite number, got {value!r}", field=name)
            if name in positive and value <= 0 or value < 0:
                raise SimulationError(f"expected a {'positive' if name in positive else 'non-negative'} "
                                      f"number, got {value!r}", field=name)
        for name in ("substeps", "press_ticks"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < 1:
                raise SimulationError(f"expected a positive integer, got {value!r}", field=name)
        if self.odometry not in ODOMETRY_MODES:
            raise SimulationError(f"expected one of {', '.join(ODOMETRY_MODES)}, got {self.odometry!r}",
                                  field="odometry")
        if self.max_wheel_speed > 500:
            raise SimulationError("the Create's wheels run at most 500 mm/s", field="max_wheel_speed")
        if not 0 < self.bump_both_deg < 90:
            raise SimulationError("expected an angle between 0 and 90 degrees", field="bump_both_deg")
        if self.wall_threshold > 4095:
            raise SimulationError("wallSignal ranges 0…4095", field="wall_threshold")
        for name in ("play_presses", "advance_presses"):
            for t in getattr(self, name):
                if isinstance(t, bool) or not isinstance(t, (int, float)) or not t >= 0:
                    raise SimulationError(f"press times are seconds ≥ 0, got {t!r}", field=name)

    def replace(self, **changes: Any) -> SimConfig:
        """A copy with some fields changed (validated again)."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def from_dict(cls, values: dict[str, Any]) -> SimConfig:
        """Build from a mapping (e.g. a JSON/YAML section); unknown keys raise SimulationError."""
        known = {f.name for f in dataclasses.fields(cls)}
        for key in values:
            if key not in known:
                raise SimulationError(f"unknown simulator setting (known: {', '.join(sorted(known))})",
                                      field=str(key))
        data = dict(values)
        for key in ("play_presses", "advance_presses"):
            if key in data:
                data[key] = tuple(data[key])
        return cls(**data)

    def to_dict(self) -> dict[str, Any]:
        data = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        data["play_presses"] = list(self.play_presses)
        data["advance_presses"] = list(self.advance_presses)
        return data

    def kernel_array(self, *, max_ticks: int) -> np.ndarray:
        """The settings as the float64 vector of the kernels (indices ``C_*``)."""
        out = np.zeros(C_SIZE)
        out[[C_DT, C_SUB, C_VMAX, C_ACC, C_DECEL, C_MAXSTEP, C_CLIFF, C_WDROP, C_WTHR]] = [
            self.dt, self.substeps, self.max_wheel_speed, self.wheel_accel, self.contact_decel_time,
            self.max_step, self.cliff_depth, self.wheel_drop_depth, self.wall_threshold]
        out[C_ODO] = ODOMETRY_MODES.index(self.odometry)
        out[C_BOTH] = math.radians(self.bump_both_deg)
        out[C_TBOTH] = math.tan(out[C_BOTH]) if 0.0 < out[C_BOTH] < 1.5 else math.nan
        out[[C_TOPZ, C_STUCKT, C_STUCKD]] = [self.top_zone, self.stuck_time, self.stuck_distance]
        out[C_ENDFALSE] = float(self.end_on_false_hill)
        out[C_FALL] = self.fall_depth
        out[C_MAXTICKS] = max_ticks
        return out

    def press_intervals(self) -> np.ndarray:
        """``(P, 3)`` int64 rows ``(first tick, end tick exclusive, button)``; button 0 = play,
        1 = advance."""
        rows = [(int(round(t / self.dt)), int(round(t / self.dt)) + self.press_ticks, col)
                for col, times in enumerate((self.play_presses, self.advance_presses)) for t in times]
        return np.array(rows, dtype=np.int64).reshape(-1, 3)


#: prefix of a simulator setting in a sweep setting (``sim.wheel_accel``) and of a fault-profile field
#: (``faults.accel_noise_sd``); chart parameters have no dot
SIM_PREFIX, FAULTS_PREFIX = "sim.", "faults."
#: the settings ``--sim`` and a spec's ``sim:`` block may change: the scalar physics, sensor and referee
#: values (button presses and the odometry convention have their own options)
SWEEPABLE = tuple(f.name for f in dataclasses.fields(SimConfig)
                  if f.name not in ("play_presses", "advance_presses", "odometry"))


def _coerce(value: Any, kind: type, field: str) -> Any:
    """``value`` (a number/bool, or the text of one from the command line) as a ``kind``."""
    if isinstance(value, str):
        text = value.strip().lower()
        if kind is bool:
            if text not in ("true", "false", "1", "0"):
                raise SimulationError(f"expected true or false, got {value!r}", field=field)
            return text in ("true", "1")
        try:
            value = int(text) if kind is int else float(text)
        except ValueError:
            raise SimulationError(f"expected {'an integer' if kind is int else 'a number'}, got {value!r}",
                                  field=field) from None
    if kind is bool:
        if not isinstance(value, bool):
            raise SimulationError(f"expected true or false, got {value!r}", field=field)
        return value
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise SimulationError(f"expected a number, got {value!r}", field=field)
    if kind is int:
        if float(value) != int(value):
            raise SimulationError(f"expected an integer, got {value!r}", field=field)
        return int(value)
    return float(value)


def apply_settings(values: dict[str, Any], config: SimConfig, faults: Any) -> tuple[SimConfig, Any]:
    """``config`` and the fault profile ``faults`` (a :class:`~sim.faults.FaultProfile`) with simulator
    settings changed: keys are :data:`SWEEPABLE` names (``wheel_accel``) or ``faults.<field>``
    (``faults.accel_noise_sd``), optionally prefixed ``sim.``; values numbers, bools or their text.
    Every value is validated; an unknown key or a bad value raises SimulationError naming it."""
    from sim.faults import FaultProfile

    sim_changes: dict[str, Any] = {}
    fault_changes: dict[str, Any] = {}
    fault_fields = {f.name: f for f in dataclasses.fields(FaultProfile) if f.name != "name"}
    types = {f.name: f.type for f in dataclasses.fields(SimConfig)}
    for raw_key, value in values.items():
        key = raw_key[len(SIM_PREFIX):] if raw_key.startswith(SIM_PREFIX) else raw_key
        if key.startswith(FAULTS_PREFIX):
            name = key[len(FAULTS_PREFIX):]
            if name not in fault_fields:
                raise SimulationError(f"unknown fault-profile field (known: {', '.join(fault_fields)})",
                                      field=raw_key)
            fault_changes[name] = _coerce(value, float, raw_key)
        elif key in SWEEPABLE:
            kind = {"float": float, "int": int, "bool": bool}[str(types[key])]
            sim_changes[key] = _coerce(value, kind, raw_key)
        else:
            raise SimulationError(f"unknown simulator setting (known: {', '.join(SWEEPABLE)}, "
                                  f"faults.<{'|'.join(fault_fields)}>)", field=raw_key)
    if sim_changes:
        config = config.replace(**sim_changes)
    if fault_changes:
        faults = dataclasses.replace(faults, **fault_changes)
    return config, faults


def parse_assignments(pairs: list[str], *, option: str = "--sim") -> dict[str, str]:
    """``KEY=VALUE`` texts (``--sim wheel_accel=1.0``) as a mapping; a malformed one raises
    SimulationError naming the option."""
    out: dict[str, str] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise SimulationError(f"expected KEY=VALUE, got {pair!r}", field=option)
        out[key.strip()] = value.strip()
    return out
