"""The Open Interface sensor stream frame of group 6, as CyberSim hands it to the controller DLL.

Frame (SPEC §4): header 19, byte count 53, packet id 6, the 52 data bytes of packets 7–42 in order
(multi-byte values big-endian), and a checksum that makes the 8-bit sum of all 56 bytes zero. The
encoder turns :data:`sim.interface.INPUTS_DTYPE` records into frames; the decoder is the Python twin of
``hc_parse_group6`` in ``generator/c/irobotNavigationStatechartSimulation.c`` and reports the same
error codes (:data:`STATUS_MESSAGES`).
"""

from __future__ import annotations

import sys

import numpy as np
from numba import njit

from hillclimb.errors import HillclimbError
from sim.interface import INPUTS_DTYPE, SENSOR_FIELDS

FRAME_SIZE = 56
FRAME_HEADER = 19
FRAME_COUNT = 53
FRAME_PACKET_ID = 6
#: where packet 7's byte sits in the frame
DATA_OFFSET = 3

#: data bytes of each group-6 packet (15 and 16 are unused bytes)
PACKET_SIZES: dict[int, int] = {p: 1 for p in range(7, 43)} | {
    p: 2 for p in (19, 20, 22, 23, 25, 26, 27, 28, 29, 30, 31, 33, 39, 40, 41, 42)
}
#: offset of each packet in the frame
PACKET_OFFSETS: dict[int, int] = {}
_at = DATA_OFFSET
for _packet in range(7, 43):
    PACKET_OFFSETS[_packet] = _at
    _at += PACKET_SIZES[_packet]
assert _at == FRAME_SIZE - 1, "group 6 must be 52 data bytes"

#: single-bit fields: field -> bit in its packet's byte (packets 7 and 18)
BITS: dict[str, int] = {"bumpRight": 0, "bumpLeft": 1, "wheeldropRight": 2, "wheeldropLeft": 3,
                        "wheeldropCaster": 4, "play": 0, "advance": 2}
#: one-byte packets the lab's struct holds as ``bool`` (any non-zero byte reads as 1)
BYTE_BOOLS: frozenset[str] = frozenset(
    {"wall", "cliffLeft", "cliffFrontLeft", "cliffFrontRight", "cliffRight", "virtualWall"})

#: status codes shared with the C parser (hc_platform.h)
(STATUS_OK, STATUS_ARGUMENT, STATUS_SIZE, STATUS_HEADER, STATUS_COUNT, STATUS_PACKET_ID,
 STATUS_CHECKSUM) = range(7)
STATUS_MESSAGES: dict[int, str] = {
    STATUS_ARGUMENT: "null pointer or accelAxesSize != 3",
    STATUS_SIZE: f"stream is not {FRAME_SIZE} bytes",
    STATUS_HEADER: f"header byte is not {FRAME_HEADER}",
    STATUS_COUNT: f"byte count is not {FRAME_COUNT}",
    STATUS_PACKET_ID: f"packet id is not {FRAME_PACKET_ID}",
    STATUS_CHECKSUM: "checksum: the 8-bit sum of the frame is not 0",
}


class StreamError(HillclimbError):
    """A sensor stream frame is malformed; :attr:`code` is the C parser's status code for it."""

    def __init__(self, message: str, *, code: int, field: str = "sensorStream") -> None:
        self.code = code
        super().__init__(message, field=field)


def _records(records: np.ndarray | np.void) -> np.ndarray:
    arr = np.asarray(records)
    if arr.dtype != INPUTS_DTYPE:
        raise HillclimbError(f"expected records of sim.interface.INPUTS_DTYPE, got dtype {arr.dtype}",
                             field="records")
    return arr.reshape(-1)


def _gather_plan() -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Byte moves from an INPUTS_DTYPE record to a frame, as ``(k, 2)``/``(k, 3)`` int64 tables:
    plain bytes ``(record byte, frame byte)`` (multi-byte values reordered to big-endian), one-byte
    booleans ``(record byte, frame byte)``, and bits ``(record byte, frame byte, bit weight)``."""
    fields = INPUTS_DTYPE.fields
    assert fields is not None
    little = sys.byteorder == "little"
    moves: list[tuple[int, int]] = []
    bools: list[tuple[int, int]] = []
    bits: list[tuple[int, int, int]] = []
    for name, _kind, _c, packet in SENSOR_FIELDS:
        assert packet is not None
        offset, size, at = fields[name][1], PACKET_SIZES[packet], PACKET_OFFSETS[packet]
        if name in BITS:
            bits.append((offset, at, 1 << BITS[name]))
        elif name in BYTE_BOOLS:
            bools.append((offset, at))
        else:
            moves.extend((offset + (size - 1 - k if little else k), at + k) for k in range(size))
    return (np.array(moves, dtype=np.int64).reshape(-1, 2), np.array(bools, dtype=np.int64).reshape(-1, 2),
            np.array(bits, dtype=np.int64).reshape(-1, 3))


_PLAN = _gather_plan()


@njit(cache=True, inline="always")
def _be16(f: np.ndarray, at: int, value: int) -> int:
    """``value``'s low 16 bits big-endian at ``f[at]``, ``f[at + 1]`` (two's complement for negatives);
    returns the sum of the two bytes (for the checksum)."""
    v = value & 0xFFFF
    f[at] = v >> 8
    f[at + 1] = v & 0xFF
    return (v >> 8) + (v & 0xFF)


@njit(cache=True, inline="always")
def _put(f: np.ndarray, at: int, value: int) -> int:
    """The byte ``value`` at ``f[at]``; returns it (for the checksum)."""
    b = value & 0xFF
    f[at] = b
    return b


@njit(cache=True, inline="always")
def _flag(value: int, weight: int) -> int:
    return weight if value != 0 else 0


@njit(cache=True)
def encode_frames(records: np.ndarray, frames: np.ndarray) -> None:
    """Fill ``frames`` (n, 56) from the INPUTS_DTYPE ``records`` (n,); bytes no field maps to
    (packets 15, 16) are left as they are (zero in a fresh buffer). Written out packet by packet, as
    ``hc_parse_group6`` reads them, the checksum summed from the bytes as they are written: the same
    bytes as the table-driven :func:`encode_plan`, ~20 ns per frame where the tables passed as
    arguments cost ~100 ns (a seventh of a one-robot tick)."""
    for i in range(records.shape[0]):
        r, f = records[i], frames[i]
        f[0], f[1], f[2] = FRAME_HEADER, FRAME_COUNT, FRAME_PACKET_ID
        total = FRAME_HEADER + FRAME_COUNT + FRAME_PACKET_ID + int(f[11]) + int(f[12])  # 15, 16 as they are
        total += _put(f, 3, _flag(r.bumpRight, 1) | _flag(r.bumpLeft, 2) | _flag(r.wheeldropRight, 4)
                      | _flag(r.wheeldropLeft, 8) | _flag(r.wheeldropCaster, 16))  # 7
        total += _put(f, 4, _flag(r.wall, 1))  # 8
        total += _put(f, 5, _flag(r.cliffLeft, 1))  # 9
        total += _put(f, 6, _flag(r.cliffFrontLeft, 1))  # 10
        total += _put(f, 7, _flag(r.cliffFrontRight, 1))  # 11
        total += _put(f, 8, _flag(r.cliffRight, 1))  # 12
        total += _put(f, 9, _flag(r.virtualWall, 1))  # 13
        total += _put(f, 10, r.overcurrents)  # 14; 15, 16 unused
        total += _put(f, 13, r.infrared)  # 17
        total += _put(f, 14, _flag(r.play, 1) | _flag(r.advance, 4))  # 18
        total += _be16(f, 15, r.distance)  # 19
        total += _be16(f, 17, r.angle)  # 20
        total += _put(f, 19, r.chargingState)  # 21
        total += _be16(f, 20, r.voltage)  # 22
        total += _be16(f, 22, r.current)  # 23
        total += _put(f, 24, r.batteryTemperature)  # 24
        total += _be16(f, 25, r.batteryCharge)  # 25
        total += _be16(f, 27, r.batteryCapacity)  # 26
        total += _be16(f, 29, r.wallSignal)  # 27
        total += _be16(f, 31, r.cliffLeftSignal)  # 28
        total += _be16(f, 33, r.cliffFrontLeftSignal)  # 29
        total += _be16(f, 35, r.cliffFrontRightSignal)  # 30
        total += _be16(f, 37, r.cliffRightSignal)  # 31
        total += _put(f, 39, r.cargoBayDigitalInputs)  # 32
        total += _be16(f, 40, r.cargoBayAnalogSignal)  # 33
        total += _put(f, 42, r.chargingSourcesAvailable)  # 34
        total += _put(f, 43, r.oiMode)  # 35
        total += _put(f, 44, r.songNumber)  # 36
        total += _put(f, 45, r.songPlaying)  # 37
        total += _put(f, 46, r.numberOfStreamPackets)  # 38
        total += _be16(f, 47, r.requestedVelocity)  # 39
        total += _be16(f, 49, r.requestedRadius)  # 40
        total += _be16(f, 51, r.requestedRightVelocity)  # 41
        total += _be16(f, 53, r.requestedLeftVelocity)  # 42
        f[FRAME_SIZE - 1] = (256 - total % 256) % 256


def encode_plan(raw: np.ndarray, frames: np.ndarray) -> None:
    """The frames of the record bytes ``raw`` (n, itemsize) by the byte-move tables of the field
    declarations (:data:`sim.interface.SENSOR_FIELDS` with :data:`PACKET_OFFSETS`, :data:`BITS`,
    :data:`BYTE_BOOLS`): the definition :func:`encode_frames` is checked against (tests)."""
    moves, bools, bits = _PLAN
    for i in range(raw.shape[0]):
        r, f = raw[i], frames[i]
        f[0], f[1], f[2] = FRAME_HEADER, FRAME_COUNT, FRAME_PACKET_ID
        f[moves[:, 1]] = r[moves[:, 0]]
        f[bools[:, 1]] = r[bools[:, 0]] != 0
        f[bits[:, 1]] = 0
        for src, at, weight in bits:
            if r[src] != 0:
                f[at] |= weight
        f[FRAME_SIZE - 1] = (256 - int(f[:FRAME_SIZE - 1].sum(dtype=np.int64)) % 256) % 256


class FrameEncoder:
    """Encodes the same ``(n,)`` INPUTS_DTYPE buffer into one preallocated ``(n, 56)`` frame buffer
    every tick (no allocation per call): the stream path of :class:`generator.controller.CController`.

    :param records: the contiguous records buffer the caller refills in place.
    """

    def __init__(self, records: np.ndarray) -> None:
        rec = _records(records)
        if not rec.flags.c_contiguous:
            raise HillclimbError("the records buffer must be contiguous", field="records")
        self.records = rec
        self.frames = np.zeros((rec.shape[0], FRAME_SIZE), dtype=np.uint8)

    @property
    def kernel_args(self) -> tuple[np.ndarray, ...]:
        """The arguments of :func:`encode_frames` for this buffer (for a numba loop that encodes)."""
        return (self.records, self.frames)

    def encode(self) -> np.ndarray:
        """Re-encode the records as they are now; returns :attr:`frames` (overwritten next call)."""
        encode_frames(*self.kernel_args)
        return self.frames


def encode_group6_batch(records: np.ndarray) -> np.ndarray:
    """Encode ``(n,)`` INPUTS_DTYPE records as an ``(n, 56)`` uint8 array of frames (odometry and the
    accelerometer are not part of the stream). Booleans are encoded as 0/1 whatever non-zero value
    they hold, exactly as the C parser reads them back."""
    return FrameEncoder(np.ascontiguousarray(_records(records))).encode()


def encode_group6(record: np.ndarray | np.void) -> bytes:
    """Encode one INPUTS_DTYPE record as a 56-byte frame."""
    rec = _records(record)
    if rec.shape[0] != 1:
        raise HillclimbError(f"expected one record, got {rec.shape[0]}", field="record")
    return encode_group6_batch(rec)[0].tobytes()


def frame_status(frame: bytes | bytearray | np.ndarray) -> int:
    """The C parser's status code for ``frame`` (0 when it is well formed)."""
    data = np.frombuffer(bytes(frame), dtype=np.uint8) if not isinstance(frame, np.ndarray) else frame
    data = np.asarray(data, dtype=np.uint8).reshape(-1)
    if data.size != FRAME_SIZE:
        return STATUS_SIZE
    if data[0] != FRAME_HEADER:
        return STATUS_HEADER
    if data[1] != FRAME_COUNT:
        return STATUS_COUNT
    if data[2] != FRAME_PACKET_ID:
        return STATUS_PACKET_ID
    if int(data.sum(dtype=np.uint32)) % 256 != 0:
        return STATUS_CHECKSUM
    return STATUS_OK


def decode_group6(frame: bytes | bytearray | np.ndarray) -> np.void:
    """Decode a 56-byte frame into one INPUTS_DTYPE record (``netDistance``, ``netAngle`` and the
    accelerometer are 0: they are not in the stream).

    :raises StreamError: the frame is malformed; the message says which byte and what was expected.
    """
    data = np.asarray(np.frombuffer(bytes(frame), dtype=np.uint8) if not isinstance(frame, np.ndarray)
                      else frame, dtype=np.uint8).reshape(-1)
    status = frame_status(data)
    if status != STATUS_OK:
        if status == STATUS_SIZE:
            found = f"{data.size} bytes"
        elif status == STATUS_CHECKSUM:
            found = f"sum {int(data.sum(dtype=np.uint32)) % 256}"
        else:
            found = f"byte {status - STATUS_HEADER} = {data[status - STATUS_HEADER]}"
        raise StreamError(f"{STATUS_MESSAGES[status]} (got {found})", code=status)
    rec = np.zeros(1, dtype=INPUTS_DTYPE)
    for name, kind, _c, packet in SENSOR_FIELDS:
        assert packet is not None
        at = PACKET_OFFSETS[packet]
        if name in BITS:
            rec[name] = (int(data[at]) >> BITS[name]) & 1
        elif name in BYTE_BOOLS:
            rec[name] = data[at] != 0
        elif PACKET_SIZES[packet] == 1:
            rec[name] = data[at:at + 1].view(kind)[0]
        else:
            rec[name] = data[at:at + 2].view(">" + kind)[0]
    return rec[0]
