"""The controller interface: what the simulator hands a controller every control period, and back.

One **inputs record** per robot per tick, as a numpy structured array of dtype :data:`INPUTS_DTYPE`
(shape ``(n,)`` for a batch of ``n`` robots). Field names are the C names of the CyberSim
``libstatechart`` interface (SPEC §4): the ``irobotSensorGroup6_t`` fields (flattened: ``bumpLeft`` is
``sensors.bumps_wheelDrops.bumpLeft``, ``play`` is ``sensors.buttons.play``), then ``netDistance``
(mm) and ``netAngle`` (deg) and the accelerometer ``accelX/Y/Z`` (g; x forward, y left, z up).

A controller answers with the left and right wheel speeds (mm/s, int16) for every robot. Statecharts
see exactly these names (see ``statecharts/interface.py``), and the C generator maps each one onto its
struct field, so the table below is the single source of truth for the sensor interface.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

#: (field name, numpy type, C expression in the lab's types, Open Interface packet id or None)
SENSOR_FIELDS: tuple[tuple[str, str, str, int | None], ...] = (
    ("bumpRight", "u1", "sensors.bumps_wheelDrops.bumpRight", 7),
    ("bumpLeft", "u1", "sensors.bumps_wheelDrops.bumpLeft", 7),
    ("wheeldropRight", "u1", "sensors.bumps_wheelDrops.wheeldropRight", 7),
    ("wheeldropLeft", "u1", "sensors.bumps_wheelDrops.wheeldropLeft", 7),
    ("wheeldropCaster", "u1", "sensors.bumps_wheelDrops.wheeldropCaster", 7),
    ("wall", "u1", "sensors.wall", 8),
    ("cliffLeft", "u1", "sensors.cliffLeft", 9),
    ("cliffFrontLeft", "u1", "sensors.cliffFrontLeft", 10),
    ("cliffFrontRight", "u1", "sensors.cliffFrontRight", 11),
    ("cliffRight", "u1", "sensors.cliffRight", 12),
    ("virtualWall", "u1", "sensors.virtualWall", 13),
    ("overcurrents", "u1", "sensors.overcurrents", 14),
    ("infrared", "u1", "sensors.infrared", 17),
    ("play", "u1", "sensors.buttons.play", 18),
    ("advance", "u1", "sensors.buttons.advance", 18),
    ("distance", "i2", "sensors.distance", 19),
    ("angle", "i2", "sensors.angle", 20),
    ("chargingState", "u1", "sensors.chargingState", 21),
    ("voltage", "u2", "sensors.voltage", 22),
    ("current", "i2", "sensors.current", 23),
    ("batteryTemperature", "i1", "sensors.batteryTemperature", 24),
    ("batteryCharge", "u2", "sensors.batteryCharge", 25),
    ("batteryCapacity", "u2", "sensors.batteryCapacity", 26),
    ("wallSignal", "u2", "sensors.wallSignal", 27),
    ("cliffLeftSignal", "u2", "sensors.cliffLeftSignal", 28),
    ("cliffFrontLeftSignal", "u2", "sensors.cliffFrontLeftSignal", 29),
    ("cliffFrontRightSignal", "u2", "sensors.cliffFrontRightSignal", 30),
    ("cliffRightSignal", "u2", "sensors.cliffRightSignal", 31),
    ("cargoBayDigitalInputs", "u1", "sensors.cargoBayDigitalInputs", 32),
    ("cargoBayAnalogSignal", "u2", "sensors.cargoBayAnalogSignal", 33),
    ("chargingSourcesAvailable", "u1", "sensors.chargingSourcesAvailable", 34),
    ("oiMode", "u1", "sensors.oiMode", 35),
    ("songNumber", "u1", "sensors.songNumber", 36),
    ("songPlaying", "u1", "sensors.songPlaying", 37),
    ("numberOfStreamPackets", "u1", "sensors.numberOfStreamPackets", 38),
    ("requestedVelocity", "i2", "sensors.requestedVelocity", 39),
    ("requestedRadius", "i2", "sensors.requestedRadius", 40),
    ("requestedRightVelocity", "i2", "sensors.requestedRightVelocity", 41),
    ("requestedLeftVelocity", "i2", "sensors.requestedLeftVelocity", 42),
)

#: Inputs beside the sensor group: odometry and accelerometer (SPEC §4 function arguments).
EXTRA_FIELDS: tuple[tuple[str, str, str], ...] = (
    ("netDistance", "i4", "netDistance"),
    ("netAngle", "i4", "netAngle"),
    ("accelX", "f8", "accelAxes.x"),
    ("accelY", "f8", "accelAxes.y"),
    ("accelZ", "f8", "accelAxes.z"),
)

INPUTS_DTYPE = np.dtype(
    [(name, kind) for name, kind, _c, _p in SENSOR_FIELDS] + [(name, kind) for name, kind, _c in EXTRA_FIELDS]
)
"""numpy dtype of one inputs record."""

#: Controller phases the referee reads (search time = first tick in PHASE_CLIMB).
PHASE_SEARCH = 0
PHASE_CLIMB = 1
PHASE_DONE = 2


def empty_inputs(n: int) -> np.ndarray:
    """A zeroed batch of ``n`` inputs records, with the constant Open Interface values a real Create
    reports at rest (full battery, OI mode *full*, 1 g on z)."""
    rec = np.zeros(n, dtype=INPUTS_DTYPE)
    rec["voltage"] = 16000
    rec["batteryTemperature"] = 25
    rec["batteryCharge"] = 2700
    rec["batteryCapacity"] = 2700
    rec["oiMode"] = 3
    rec["numberOfStreamPackets"] = 1
    rec["accelZ"] = 1.0
    return rec


class Controller(Protocol):
    """A batch of ``n`` controllers stepped in lockstep, one call per control period.

    Implementations: ``sim.bounce.BounceController`` (built in), ``runtime.sismic_controller``
    (sismic interpreting the YAML), ``generator`` (the generated C, loaded as a shared library).
    """

    n: int

    def step(self, inputs: np.ndarray, active: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Advance every active robot's controller by one control period.

        :param inputs: ``(n,)`` array of :data:`INPUTS_DTYPE`.
        :param active: ``(n,)`` bool; robots whose mission ended may be skipped (their outputs are ignored).
        :returns: ``(left, right)`` wheel speeds in mm/s, two ``(n,)`` int16 arrays.
        """
        ...

    def phases(self) -> np.ndarray:
        """``(n,)`` int8 phase per robot: :data:`PHASE_SEARCH`, :data:`PHASE_CLIMB` or :data:`PHASE_DONE`."""
        ...

    def states(self) -> list[str]:
        """Per robot, the label of the active configuration after the last step: the active leaf
        states, sorted, joined by ``+`` (one name for a chart without parallel regions)."""
        ...

    def fired(self) -> list[str]:
        """Per robot, the transitions taken in the last step as ``source->target`` (internal
        transitions as ``source->``), joined by ``;``; empty when none fired."""
        ...
