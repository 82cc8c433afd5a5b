"""Names a chart sees from the robot, and their C fields (chart convention 3).

Derived from :mod:`sim.interface` (the single table of the sensor interface), never duplicated:

- **inputs** a chart may read: every field of :data:`sim.interface.INPUTS_DTYPE`; ``u1`` flags are
  ``bool``, other integers ``int``, ``accelX/Y/Z`` ``float``;
- **outputs** a chart assigns in ``on entry`` only (Moore, thesis 3.1): ``leftWheelSpeed`` and
  ``rightWheelSpeed``, ``int`` mm/s, written by the C function through ``pLeftWheelSpeed`` /
  ``pRightWheelSpeed`` (SPEC §4; note the C argument order is right before left).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import MappingProxyType
from typing import Literal

import numpy as np

from sim.interface import EXTRA_FIELDS, INPUTS_DTYPE, SENSOR_FIELDS

ChartType = Literal["int", "float", "bool"]


@dataclass(frozen=True)
class InterfaceName:
    """One interface name as a chart sees it.

    :ivar name: the name used in guards/actions (the C field name of SPEC §4, flattened).
    :ivar type: chart type (``int``, ``float`` or ``bool``).
    :ivar c_expr: C expression reading (input) or pointer writing (output) it in the generated code.
    :ivar lo: smallest value the field can hold (from its numpy type), ``None`` for floats.
    :ivar hi: largest value, ``None`` for floats.
    """

    name: str
    type: ChartType
    c_expr: str
    lo: int | None = None
    hi: int | None = None


def _chart_type(kind: str) -> ChartType:
    if kind == "u1":
        return "bool"
    return "float" if kind.startswith("f") else "int"


def _input(name: str, kind: str, c_expr: str) -> InterfaceName:
    ctype = _chart_type(kind)
    if ctype == "bool":
        return InterfaceName(name, ctype, c_expr, 0, 1)
    if ctype == "int":
        info = np.iinfo(INPUTS_DTYPE[name])
        return InterfaceName(name, ctype, c_expr, int(info.min), int(info.max))
    return InterfaceName(name, ctype, c_expr)


_C_BY_NAME = {name: c for name, _k, c, _p in SENSOR_FIELDS} | {name: c for name, _k, c in EXTRA_FIELDS}

#: inputs a chart may read, in :data:`INPUTS_DTYPE` order.
INPUTS: MappingProxyType[str, InterfaceName] = MappingProxyType(
    {name: _input(name, INPUTS_DTYPE[name].str[1:], _C_BY_NAME[name]) for name in INPUTS_DTYPE.names or ()}
)

#: outputs a chart assigns (wheel speeds, mm/s, −500…500 per SPEC §3).
OUTPUTS: MappingProxyType[str, InterfaceName] = MappingProxyType(
    {
        "leftWheelSpeed": InterfaceName("leftWheelSpeed", "int", "*pLeftWheelSpeed", -500, 500),
        "rightWheelSpeed": InterfaceName("rightWheelSpeed", "int", "*pRightWheelSpeed", -500, 500),
    }
)
