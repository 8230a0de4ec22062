"""The base protocol: framing, CRC, sequence numbers, the decoder's resync, the firmware's timeout."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from pico.robotio import base_protocol as bp
from pico.robotio.base_device import COMMAND_TIMEOUT_MS, BaseDevice

ALL: list[bp.Message] = [
    bp.Velocity(1, 0.25, -0.5, 1.0),
    bp.OpenDoor(2),
    bp.Heartbeat(3, 123456, from_base=False),
    bp.Heartbeat(4, 7, from_base=True),
    bp.OdometryReport(5, 1.5, -2.25, -3.0, 0xFFFFFFFF, 200),
    bp.ErrorReport(6, bp.E_MOTOR_FAULT, "left wheel"),
]


def test_the_crc_is_ccitt_false_with_its_check_value() -> None:
    assert bp.crc16(b"123456789") == 0x29B1


def test_every_message_round_trips_and_no_frame_holds_the_delimiter() -> None:
    wire = b"".join(bp.encode(m) for m in ALL)
    assert wire.count(b"\x00") == len(ALL)
    assert bp.FrameDecoder().feed(wire) == ALL  # the floats above are exact in float32


def _crc_ccitt_false_bitwise(data: bytes) -> int:
    # The textbook definition, bit by bit, to check the library call against.
    crc = 0xFFFF
    for byte in data:
        crc ^= byte << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021 if crc & 0x8000 else crc << 1) & 0xFFFF
    return crc


def test_a_velocity_frame_has_the_documented_layout() -> None:
    # docs/protocol.md: COBS(type seq vx vy va crc16be) 00; zero floats are twelve 00 bytes,
    # which COBS writes as a block 03 01 10, eleven empty blocks 01, and the CRC block.
    body = bytes([0x01, 0x10]) + bytes(12)
    crc = _crc_ccitt_false_bitwise(body).to_bytes(2, "big")
    assert (
        bp.encode(bp.Velocity(0x10, 0.0, 0.0, 0.0))
        == b"\x03\x01\x10" + b"\x01" * 11 + b"\x03" + crc + b"\x00"
    )


def test_damage_is_dropped_and_the_next_frame_decodes() -> None:
    dec = bp.FrameDecoder()
    good = [bp.encode(bp.Velocity(s, 0.1, 0, 0)) for s in range(1, 6)]
    flipped = bytearray(good[1])
    flipped[4] ^= 0x01
    stream = b"\x13\x37junk\x00" + good[0] + bytes(flipped) + good[2][:5] + good[3] + good[4]
    msgs = dec.feed(stream)
    assert [m.seq for m in msgs] == [1, 5]
    # the junk and the cut frame glued to the next one break the COBS structure; the flip the CRC
    assert dec.stats.dropped == {"cobs": 2, "crc": 1}
    assert dec.lost == 3  # sequence numbers 2, 3 and 4 never arrived whole


def test_the_sequence_wraps_without_counting_a_loss() -> None:
    dec = bp.FrameDecoder()
    dec.feed(b"".join(bp.encode(bp.OpenDoor(s & 0xFF)) for s in range(250, 262)))
    assert dec.lost == 0 and dec.stats.messages == 12


def test_the_base_stops_by_itself_when_commands_stop() -> None:
    base = BaseDevice()
    base.feed(bp.encode(bp.Velocity(9, 0.5, 0.0, 0.0)), now_ms=0)
    base.step(0)
    before = bp.FrameDecoder().feed(base.step(COMMAND_TIMEOUT_MS - 1))
    assert base.command == (0.5, 0.0, 0.0)
    assert isinstance(before[0], bp.OdometryReport) and before[0].ack_seq == 9
    after = bp.FrameDecoder().feed(base.step(COMMAND_TIMEOUT_MS))
    assert base.command == (0.0, 0.0, 0.0) and base.timed_out
    assert isinstance(after[0], bp.ErrorReport) and after[0].code == bp.E_COMMAND_TIMEOUT


def test_a_non_finite_command_is_a_stop() -> None:
    base = BaseDevice()
    base.feed(bp.encode(bp.Velocity(1, math.nan, 0.0, 0.0)), now_ms=0)
    assert base.command == (0.0, 0.0, 0.0)


@settings(max_examples=100, deadline=None)
@given(st.integers(0, 255), st.integers(0, 255), st.text(max_size=40))
def test_fuzz_any_error_text_round_trips_cut_to_32_bytes(seq: int, code: int, text: str) -> None:
    (msg,) = bp.FrameDecoder().feed(bp.encode(bp.ErrorReport(seq, code, text)))
    assert isinstance(msg, bp.ErrorReport) and (msg.seq, msg.code) == (seq, code)
    sent = text.encode("utf-8")[: bp.MAX_ERROR_TEXT]
    assert msg.text == sent.decode("utf-8", "replace")  # a character cut in two is replaced, not an error


def _flipped(frame: bytes, pos: int, bit: int) -> bytes:
    b = bytearray(frame)
    b[pos % (len(b) - 1)] ^= 1 << bit  # not the delimiter
    return bytes(b)


FRAMES = st.sampled_from(ALL).map(bp.encode)
FLIPPED = st.builds(_flipped, FRAMES, st.integers(0, 63), st.integers(0, 7))


@settings(max_examples=100, deadline=None)
@given(st.lists(st.one_of(st.binary(max_size=12), st.just(b"\x00"), FRAMES, FLIPPED), max_size=30))
def test_fuzz_no_byte_string_makes_the_decoder_raise(chunks: list[bytes]) -> None:
    dec = bp.FrameDecoder()
    for c in chunks:
        for m in dec.feed(c):
            assert isinstance(
                m, bp.Velocity | bp.OpenDoor | bp.Heartbeat | bp.OdometryReport | bp.ErrorReport
            )
    # in step again after the next delimiter
    assert dec.feed(b"\x00" + bp.encode(bp.OpenDoor(77))) == [bp.OpenDoor(77)]
    base = BaseDevice()
    for c in chunks:
        base.feed(c, now_ms=0)
        base.step(10)
