"""SCIP 2.0: the character encodings, checksums, block joining, geometry and the stream decoder."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from pico.robotio import scip
from pico.robotio.scip_device import DeviceParams, ScipDevice


def _streaming_device() -> tuple[ScipDevice, scip.ScipStreamDecoder, scip.SensorParams]:
    dev, dec = ScipDevice(), scip.ScipStreamDecoder()
    replies = dec.feed(dev.feed(scip.cmd_pp() + scip.cmd_md(0, 1080)))
    params = scip.SensorParams.from_reply(
        next(r for r in replies if isinstance(r, scip.ScipReply) and r.command == "PP")
    )
    assert params is not None
    return dev, dec, params


def test_the_encodings_match_the_spec_examples() -> None:
    # The worked examples of the SCIP 2.0 specification.
    assert scip.decode_values(b"CB", 2).tolist() == [1234]  # type: ignore[union-attr]
    assert scip.decode_values(b"1Dh", 3).tolist() == [5432]  # type: ignore[union-attr]
    assert scip.decode_values(b"m2@0", 4).tolist() == [16000000]  # type: ignore[union-attr]
    assert scip.encode_value(5432, 3) == b"1Dh"
    assert scip.encode_values(np.array([1234, 0]), 2) == b"CB00"


def test_the_checksums_match_known_lines() -> None:
    assert scip.status_line("00") == b"00P"
    assert scip.status_line("99") == b"99b"
    assert chr(scip.checksum(b"DMIN:20")) == "4"


def test_commands_are_encoded_as_the_sensor_expects() -> None:
    assert scip.cmd_md(0, 1080) == b"MD0000108001000\n"
    assert scip.cmd_md(44, 725, cluster=2, interval=1, scans=5) == b"MD0044072502105\n"
    assert [scip.cmd_vv(), scip.cmd_pp(), scip.cmd_ii(), scip.cmd_bm(), scip.cmd_qt(), scip.cmd_rs()] == [
        b"VV\n", b"PP\n", b"II\n", b"BM\n", b"QT\n", b"RS\n",
    ]  # fmt: skip


def test_a_full_scan_round_trips_with_values_straddling_block_edges() -> None:
    dev, dec, _ = _streaming_device()
    ranges = np.random.default_rng(1).integers(0, 60001, 1081)
    wire = dev.scan(ranges, 0xABCDEF)
    data_lines = wire.split(b"\n")[3:-2]
    # 3243 characters in 64-character lines: 64 is not a multiple of 3.
    assert len(data_lines) == 51 and all(len(line) == 65 for line in data_lines[:-1])
    (scan,) = dec.feed(wire)
    assert isinstance(scan, scip.ScipScan)
    assert scan.timestamp_ms == 0xABCDEF
    assert np.array_equal(scan.ranges_mm, ranges)


def test_pp_geometry_maps_onto_laser_scan_with_the_simulators_miss() -> None:
    dev, dec, params = _streaming_device()
    ranges = np.full(1081, 1500)
    ranges[[0, 10]] = [1, 22]  # error codes below DMIN=23
    ranges[20] = 60001  # beyond DMAX
    (scan,) = dec.feed(dev.scan(ranges, 5))
    assert isinstance(scan, scip.ScipScan)
    for miss in (0.0, math.inf):
        ls = scip.to_laser_scan(scan, params, miss, timestamp=7.0)
        assert ls.range_min == 0.023 and ls.range_max == 60.0 and ls.timestamp == 7.0
        # Step i points at (i - AFRT) * 2 pi / ARES: step 540 straight ahead, 0 at -135 degrees.
        assert math.isclose(ls.angles[540], 0.0, abs_tol=1e-12)
        assert math.isclose(ls.angle_min, -0.75 * math.pi) and math.isclose(ls.angle_max, 0.75 * math.pi)
        assert ls.ranges[1] == np.float32(1.5)
        assert all(ls.ranges[i] == np.float32(miss) for i in (0, 10, 20))
        assert not ls.valid()[[0, 10, 20]].any() and ls.valid().sum() == 1078


def test_a_clustered_value_stands_for_the_middle_of_its_steps() -> None:
    params = scip.SensorParams.from_reply(
        scip.ScipReply("PP", b"PP", "00", DeviceParams(amin=0, amax=1080).as_pp())
    )
    assert params is not None
    scan = scip.ScipScan(
        start=539, end=542, cluster=2, remaining=0, timestamp_ms=0, ranges_mm=np.array([100, 100])
    )
    ls = scip.to_laser_scan(scan, params, 0.0, 0.0)
    step = 2 * math.pi / 1440
    assert math.isclose(ls.angle_min, -0.5 * step) and math.isclose(ls.angle_increment, 2 * step)


def test_the_decoder_reassembles_any_chunking_and_resyncs_after_damage() -> None:
    dev, dec, _ = _streaming_device()
    ranges = np.arange(1081) * 7
    good = dev.scan(ranges, 100)
    flipped = bytearray(dev.scan(ranges, 101))
    flipped[500] ^= 0x04  # a bit flip in a data line
    cut = dev.scan(ranges, 102)
    mid_line = cut[:1700] + b"\n\n"  # the device stopped mid-line
    at_line_end = cut[: cut.rindex(b"\n", 0, 1700)] + b"\n\n"  # ... or between two lines
    stream = b"\x07garbage\xff\n\n" + good + bytes(flipped) + mid_line + at_line_end + dev.scan(ranges, 103)
    out: list[scip.ScipReply | scip.ScipScan] = []
    for i in range(0, len(stream), 37):
        out += dec.feed(stream[i : i + 37])
    assert [m.timestamp_ms for m in out if isinstance(m, scip.ScipScan)] == [100, 103]
    assert dec.stats.dropped == {"truncated reply": 1, "data line checksum": 2, "truncated scan": 1}


def test_a_status_error_is_reported_with_its_meaning() -> None:
    dec = scip.ScipStreamDecoder()
    (reply,) = dec.feed(ScipDevice().feed(b"MD0000200001000\n"))
    assert isinstance(reply, scip.ScipReply)
    assert reply.status == "04" and not reply.ok and reply.meaning == "end step out of range"


def test_a_buffer_without_end_of_reply_is_dropped_not_kept() -> None:
    dec = scip.ScipStreamDecoder()
    dec.feed(b"x" * (scip.MAX_REPLY_BYTES + 1))
    assert dec.stats.dropped == {"no end of reply": 1}
    dev, _, _ = _streaming_device()
    dev_scan = dev.scan(np.full(1081, 1000), 9)
    assert len(dec.feed(b"\n\n" + dev_scan)) == 1


@settings(max_examples=100, deadline=None)
@given(st.lists(st.binary(max_size=400), max_size=8), st.integers(0, 3))
def test_fuzz_no_byte_string_makes_the_decoder_raise(chunks: list[bytes], where: int) -> None:
    dev, dec, _ = _streaming_device()
    good = dev.scan(np.full(1081, 2000), 42)
    chunks.insert(min(where, len(chunks)), good)
    out = []
    for c in chunks:
        out += dec.feed(c)
    # Whatever came before, the decoder is in step again after the next LF LF:
    # a good scan after it is decoded whole.
    out += dec.feed(b"\n\n" + good)
    scans = [m for m in out if isinstance(m, scip.ScipScan)]
    assert scans and scans[-1].timestamp_ms == 42 and int(scans[-1].ranges_mm.sum()) == 2000 * 1081


def _flipped_stream(flips: list[tuple[int, int]]) -> tuple[list[scip.ScipReply | scip.ScipScan], np.ndarray]:
    dev, dec, _ = _streaming_device()
    ranges = np.full(1081, 1234)
    wire = bytearray(dev.feed(scip.cmd_ii()) + dev.scan(ranges, 77))
    for pos, bit in flips:
        wire[pos % len(wire)] ^= 1 << bit
    return dec.feed(bytes(wire)), ranges


@settings(max_examples=100, deadline=None)
@given(st.tuples(st.integers(0, 3500), st.integers(0, 7)))
@example(flip=(3, 7))  # bit 7 of the II reply's status: the checksum cannot see it
@example(flip=(200, 7))  # ... nor in a scan's data
def test_fuzz_one_bit_flip_never_passes_as_other_data(flip: tuple[int, int]) -> None:
    # One flip changes a line's byte sum by a power of two below 256, which the
    # 6-bit checksum sees for bits 0-5; bits 6 and 7 take a byte out of SCIP's
    # character range, which the decoder must refuse.
    decoded, ranges = _flipped_stream([flip])
    for m in decoded:
        assert isinstance(m, scip.ScipReply) or (m.timestamp_ms == 77 and np.array_equal(m.ranges_mm, ranges))


@settings(max_examples=100, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 3500), st.integers(0, 7)), min_size=2, max_size=4))
@example(flips=[(183, 1), (184, 1)])  # +2 and -2 in one line: the byte sum and so the checksum unchanged
def test_fuzz_several_bit_flips_never_raise(flips: list[tuple[int, int]]) -> None:
    # Flips that cancel in a line's byte sum pass SCIP's checksum and read as
    # other ranges: no decoder can refuse them. Perception's spike rule is what
    # stands between such a reading and the controller; here only: no exception,
    # and what comes out is a well-formed message.
    for m in _flipped_stream(flips)[0]:
        assert isinstance(m, scip.ScipReply) or (m.ranges_mm.shape == (1081,) and m.timestamp_ms >= 0)


# Random bytes seldom hold an LF LF or a valid reply head; replies with real
# heads and random lines make hypothesis reach every branch of the decoder.
HEADS = st.sampled_from(
    [b"PP\n00P\n", b"II\n00P\n", b"MD0000000201000\n99b\n", b"MD0000000201000\n99b\n0N90W\n"]
)
LINES = st.lists(st.binary(max_size=70).map(lambda b: b.replace(b"\n", b"")), max_size=4)
REPLIES = st.builds(lambda head, lines: head + b"\n".join(lines) + b"\n\n", HEADS, LINES)


@settings(max_examples=100, deadline=None)
@given(st.lists(st.one_of(st.binary(max_size=40), REPLIES), max_size=12))
def test_fuzz_random_bytes_and_replies_never_raise(pieces: list[bytes]) -> None:
    dec = scip.ScipStreamDecoder()
    for m in dec.feed(b"".join(pieces)):
        assert isinstance(m, scip.ScipReply | scip.ScipScan)
