"""Open Interface group-6 frames: the Python encoder/decoder and the C parser agree (SPEC §4)."""

from __future__ import annotations

import ctypes
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from generator.build import build
from generator.c_layout import assemble
from generator.controller import load_library
from generator.oi_stream import (
    BITS,
    BYTE_BOOLS,
    FRAME_SIZE,
    PACKET_OFFSETS,
    StreamError,
    decode_group6,
    encode_frames,
    encode_group6,
    encode_group6_batch,
    encode_plan,
    frame_status,
)
from hillclimb.errors import HillclimbError
from sim.interface import EXTRA_FIELDS, INPUTS_DTYPE, empty_inputs

FIXTURE_CORE = Path(__file__).resolve().parent / "fixtures" / "c"
SENSOR_NAMES = [n for n in INPUTS_DTYPE.names if n not in {e[0] for e in EXTRA_FIELDS}]


@pytest.fixture(scope="module")
def lib(tmp_path_factory: pytest.TempPathFactory) -> ctypes.CDLL:
    src = assemble(FIXTURE_CORE, tmp_path_factory.mktemp("stream-core"))
    return load_library(build(src, cache_dir=tmp_path_factory.getbasetemp() / "hc-cache"))


def _field(name: str) -> st.SearchStrategy[int]:
    if name in BITS or name in BYTE_BOOLS:
        return st.integers(0, 1)
    info = np.iinfo(INPUTS_DTYPE.fields[name][0])
    return st.integers(int(info.min), int(info.max))


records = st.fixed_dictionaries({name: _field(name) for name in SENSOR_NAMES})


def _record(values: dict[str, int]) -> np.ndarray:
    rec = np.zeros(1, dtype=INPUTS_DTYPE)
    for name, value in values.items():
        rec[name] = value
    return rec


def test_frame_of_a_robot_at_rest_byte_by_byte() -> None:
    rec = empty_inputs(1)
    rec["bumpLeft"], rec["wheeldropCaster"], rec["advance"] = 1, 1, 1
    rec["distance"], rec["angle"], rec["wallSignal"] = -2, 300, 4095
    rec["batteryTemperature"], rec["requestedLeftVelocity"] = -5, -500
    frame = encode_group6(rec)
    assert len(frame) == FRAME_SIZE and frame[:3] == bytes([19, 53, 6])
    assert frame[3] == 0b10010  # bit1 bumpLeft, bit4 wheeldropCaster
    assert frame[14] == 0b100  # packet 18: advance is bit 2
    assert frame[15:17] == bytes([0xFF, 0xFE])  # distance -2, big-endian
    assert frame[17:19] == bytes([0x01, 0x2C])  # angle 300
    assert frame[20:22] == bytes([0x3E, 0x80])  # voltage 16000
    assert frame[24] == 0xFB  # battery temperature -5
    assert frame[29:31] == bytes([0x0F, 0xFF])  # wall signal 4095 (packet 27)
    assert frame[43] == 3 and frame[46] == 1  # OI mode, number of stream packets
    assert frame[53:55] == bytes([0xFE, 0x0C])  # requested left velocity -500
    assert sum(frame) % 256 == 0
    assert PACKET_OFFSETS[42] == 53


def test_batch_encoding_equals_single_and_booleans_become_bits() -> None:
    rec = empty_inputs(3)
    rec["bumpRight"] = [0, 1, 7]
    rec["wall"] = [0, 1, 200]
    frames = encode_group6_batch(rec)
    assert frames.shape == (3, FRAME_SIZE) and frames.dtype == np.uint8
    for i in range(3):
        assert frames[i].tobytes() == encode_group6(rec[i:i + 1])
    assert list(frames[:, 3]) == [0, 1, 1] and list(frames[:, 4]) == [0, 1, 1]


@settings(max_examples=200, deadline=None)
@given(st.binary(min_size=3 * INPUTS_DTYPE.itemsize, max_size=3 * INPUTS_DTYPE.itemsize))
def test_encoder_writes_the_bytes_the_field_tables_define(data: bytes) -> None:
    """The written-out encoder against the byte moves derived from the field declarations, on any
    record bytes (booleans and bits holding any value, every integer in range)."""
    rec = np.frombuffer(bytearray(data), dtype=INPUTS_DTYPE).copy()
    fast, plan = np.zeros((3, FRAME_SIZE), dtype=np.uint8), np.zeros((3, FRAME_SIZE), dtype=np.uint8)
    encode_frames(rec, fast)
    encode_plan(rec.view(np.uint8).reshape(3, -1), plan)
    assert fast.tobytes() == plan.tobytes()


@settings(max_examples=200, deadline=None)
@given(records)
def test_decode_inverts_encode(values: dict[str, int]) -> None:
    rec = _record(values)
    assert decode_group6(encode_group6(rec)) == rec[0]


@settings(max_examples=200, deadline=None)
@given(records, st.integers(-2**31, 2**31 - 1), st.floats(allow_nan=False, allow_infinity=False))
def test_c_parser_reads_what_python_encodes(lib: ctypes.CDLL, values: dict[str, int], net: int,
                                            accel: float) -> None:
    rec = _record(values)
    rec["netDistance"], rec["accelX"] = net, accel  # not in the stream: the C debug decode leaves them 0
    frame = np.frombuffer(encode_group6(rec), dtype=np.uint8).copy()
    out = np.ones(1, dtype=INPUTS_DTYPE)
    assert lib.hc_decode_stream(frame.ctypes.data, FRAME_SIZE, out.ctypes.data) == 0
    expected = rec.copy()
    expected["netDistance"], expected["accelX"] = 0, 0.0
    assert out[0] == expected[0]


def _valid_frame() -> bytearray:
    return bytearray(encode_group6(empty_inputs(1)))


def _fix_checksum(frame: bytearray) -> bytearray:
    frame[-1] = (256 - sum(frame[:-1]) % 256) % 256
    return frame


@pytest.mark.parametrize(
    ("mutate", "code"),
    [
        (lambda f: f[:-1], 2),
        (lambda f: f + b"\x00", 2),
        (lambda f: _fix_checksum(bytearray([20]) + f[1:]), 3),
        (lambda f: _fix_checksum(f[:1] + bytearray([52]) + f[2:]), 4),
        (lambda f: _fix_checksum(f[:2] + bytearray([7]) + f[3:]), 5),
        (lambda f: f[:-1] + bytearray([(f[-1] + 1) % 256]), 6),
        (lambda f: f[:10] + bytearray([f[10] ^ 0x40]) + f[11:], 6),
    ],
)
def test_malformed_frames_give_the_same_code_in_python_and_c(lib: ctypes.CDLL, mutate, code: int) -> None:
    frame = bytes(mutate(_valid_frame()))
    assert frame_status(frame) == code
    with pytest.raises(StreamError) as info:
        decode_group6(frame)
    assert info.value.code == code and "sensorStream" in str(info.value)
    buf = ctypes.create_string_buffer(frame, len(frame))
    accel = (ctypes.c_double * 3)(0.0, 0.0, 1.0)
    right, left = ctypes.c_int16(7), ctypes.c_int16(7)
    status = lib.irobotNavigationStatechartSimulation(0, 0, ctypes.addressof(buf), len(frame),
                                                      ctypes.addressof(accel), 3,
                                                      ctypes.addressof(right), ctypes.addressof(left))
    assert status == code
    assert (right.value, left.value) == (0, 0)  # garbage sensors stop the robot


def test_null_pointers_and_bad_accel_size_return_1(lib: ctypes.CDLL) -> None:
    frame = ctypes.create_string_buffer(bytes(_valid_frame()), FRAME_SIZE)
    accel = (ctypes.c_double * 3)(0.0, 0.0, 1.0)
    right, left = ctypes.c_int16(7), ctypes.c_int16(9)
    f, a = ctypes.addressof(frame), ctypes.addressof(accel)
    r, lft = ctypes.addressof(right), ctypes.addressof(left)
    entry = lib.irobotNavigationStatechartSimulation
    assert entry(0, 0, None, FRAME_SIZE, a, 3, r, lft) == 1
    assert entry(0, 0, f, FRAME_SIZE, None, 3, r, lft) == 1
    assert entry(0, 0, f, FRAME_SIZE, a, 2, r, lft) == 1
    assert entry(0, 0, f, FRAME_SIZE, a, 4, r, lft) == 1
    assert entry(0, 0, f, FRAME_SIZE, a, 3, None, lft) == 1
    assert entry(0, 0, f, FRAME_SIZE, a, 3, r, None) == 1
    assert (right.value, left.value) == (7, 9)  # nothing written on argument errors
    assert entry(0, 0, f, -1, a, 3, r, lft) == 2
    assert lib.hc_decode_stream(None, FRAME_SIZE, None) == 1


def test_decode_rejects_wrong_record_type() -> None:
    with pytest.raises(HillclimbError, match="INPUTS_DTYPE"):
        encode_group6_batch(np.zeros(2, dtype=[("x", "u1")]))
