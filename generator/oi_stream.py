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


def _gather_plan() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, list[tuple[int, np.ndarray,
                                                                                        np.ndarray]]]:
    """Byte moves from an INPUTS_DTYPE record to a frame: plain bytes (multi-byte values reordered to
    big-endian), one-byte booleans, and per bit packet the source bytes and their bit weights."""
    fields = INPUTS_DTYPE.fields
    assert fields is not None
    little = sys.byteorder == "little"
    src: list[int] = []
    dst: list[int] = []
    bool_src: list[int] = []
    bool_dst: list[int] = []
    bits: dict[int, list[tuple[int, int]]] = {}
    for name, _kind, _c, packet in SENSOR_FIELDS:
        assert packet is not None
        offset, size, at = fields[name][1], PACKET_SIZES[packet], PACKET_OFFSETS[packet]
        if name in BITS:
            bits.setdefault(at, []).append((offset, 1 << BITS[name]))
        elif name in BYTE_BOOLS:
            bool_src.append(offset)
            bool_dst.append(at)
        else:
            for k in range(size):
                src.append(offset + (size - 1 - k if little else k))
                dst.append(at + k)
    packed = [(at, np.array([o for o, _w in items]), np.array([w for _o, w in items], dtype=np.uint8))
              for at, items in bits.items()]
    return np.array(src), np.array(dst), np.array(bool_src), np.array(bool_dst), packed


_PLAN = _gather_plan()


def encode_group6_batch(records: np.ndarray) -> np.ndarray:
    """Encode ``(n,)`` INPUTS_DTYPE records as an ``(n, 56)`` uint8 array of frames (odometry and the
    accelerometer are not part of the stream). Booleans are encoded as 0/1 whatever non-zero value
    they hold, exactly as the C parser reads them back."""
    rec = np.ascontiguousarray(_records(records))
    n = rec.shape[0]
    raw = rec.view(np.uint8).reshape(n, INPUTS_DTYPE.itemsize)
    src, dst, bool_src, bool_dst, packed = _PLAN
    frames = np.zeros((n, FRAME_SIZE), dtype=np.uint8)
    frames[:, 0], frames[:, 1], frames[:, 2] = FRAME_HEADER, FRAME_COUNT, FRAME_PACKET_ID
    frames[:, dst] = raw[:, src]
    frames[:, bool_dst] = raw[:, bool_src] != 0
    for at, offsets, weights in packed:
        frames[:, at] = ((raw[:, offsets] != 0) * weights).sum(axis=1, dtype=np.uint8)
    total = frames[:, :-1].sum(axis=1, dtype=np.uint32)
    frames[:, -1] = ((256 - total % 256) % 256).astype(np.uint8)
    return frames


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
