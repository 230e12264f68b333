"""Framing and argument encodings: the spec's 25 vectors, whole, split and byte by byte."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from p2cfg.errors import LocalProtocolError, ProtocolError
from p2cfg.protocol import (
    NEED_DATA,
    CorruptFrame,
    Frame,
    FrameDecoder,
    Garbage,
    checksum,
    decode_command,
    encode_command,
    encode_frame,
    encode_two_bytes,
    parse_identity,
)

DATA = Path(__file__).resolve().parents[1] / "data"
VECTORS = json.loads((DATA / "golden_vectors.json").read_text())["vectors"]
IDS = [f"v{v['n']}" for v in VECTORS]
# bookkeeping of the test data, not a test (it was counted as one): the file transcribes
# the spec's 25 vectors; the rules they cannot tell apart are in test_golden_rules.py
assert len(VECTORS) == 25, "tests/data/golden_vectors.json must hold the spec's 25 vectors"


def drain(decoder: FrameDecoder) -> list[object]:
    out = []
    while (item := decoder.next()) is not NEED_DATA:
        out.append(item)
    return out


def frames_of(items: list[object]) -> list[bytes]:
    return [i.body for i in items if isinstance(i, Frame)]


@pytest.mark.parametrize("vector", VECTORS, ids=IDS)
def test_vector_encodes(vector: dict) -> None:
    wire = bytes.fromhex(vector["hex"])
    if "command" not in vector:
        pytest.skip("robot-to-client vector; covered by test_sync2_reply_vector")
    arg = bytes.fromhex(vector["arg_hex"]) if "arg_hex" in vector else vector.get("arg")
    if "two_bytes" in vector:
        assert encode_two_bytes(*vector["two_bytes"]) == vector["arg"]
    assert encode_frame(encode_command(vector["command"], arg, nul=vector.get("nul", False))) == wire


@pytest.mark.parametrize("vector", VECTORS, ids=IDS)
@pytest.mark.parametrize("split", ["whole", "every-offset", "byte-by-byte", "in-garbage"])
def test_vector_decodes(vector: dict, split: str) -> None:
    wire = bytes.fromhex(vector["hex"])
    body = wire[3:-2]
    if split == "whole":
        chunks = [[wire]]
    elif split == "every-offset":
        chunks = [[wire[:i], wire[i:]] for i in range(1, len(wire))]
    elif split == "byte-by-byte":
        chunks = [[bytes((b,)) for b in wire]]
    else:
        chunks = [[b"\x00\xfa\x13garbage\xfb\xfa", wire, b"\xfa\xfb\x02junk"]]
    for parts in chunks:
        decoder = FrameDecoder()
        items: list[object] = []
        for part in parts:
            decoder.feed(part)
            items += drain(decoder)
        assert frames_of(items) == [body]
        if split == "in-garbage":
            assert any(isinstance(i, Garbage) for i in items)


def test_checksum_odd_rule_vector_21() -> None:
    assert checksum(bytes.fromhex("2A2B026162")) == 0x2CEE
    assert checksum(b"\x00") == 0 and checksum(b"\x05") == 5


@pytest.mark.parametrize("vector", VECTORS, ids=IDS)
def test_command_args_decode(vector: dict) -> None:
    if "command" not in vector:
        pytest.skip("robot-to-client vector")
    decoded = decode_command(bytes.fromhex(vector["hex"])[3:-2])
    assert decoded.command == vector["command"]
    if "arg_hex" in vector:
        assert decoded.arg == bytes.fromhex(vector["arg_hex"])
    else:
        assert decoded.arg == vector.get("arg")


def test_sync2_reply_vector() -> None:
    v = next(v for v in VECTORS if v["n"] == 25)
    decoder = FrameDecoder()
    decoder.feed(bytes.fromhex(v["hex"]))
    (frame,) = drain(decoder)
    assert isinstance(frame, Frame) and frame.type == 2
    ident = parse_identity(frame.data)
    assert (ident.name, ident.robot_class, ident.subclass) == ("AMRISim", "Pioneer", "p3dx")


def test_wrong_checksum_with_nonzero_last_byte_is_rejected() -> None:
    # A driver that compares only the high byte and ORs in the low one would accept these.
    good = bytes.fromhex("FA FB 06 06 3B EE 02 F4 3D")
    for bad_lo in (0x3C, 0x3F, 0xFF, 0x01, 0x7D):
        bad = good[:-1] + bytes((bad_lo,))
        decoder = FrameDecoder()
        decoder.feed(bad)
        items = drain(decoder)
        assert not frames_of(items)
        assert isinstance(items[0], CorruptFrame) and items[0].reason == "bad checksum"
    bad_hi = bytes.fromhex("FA FB 06 06 3B EE 02 F5 3D")
    decoder = FrameDecoder()
    decoder.feed(bad_hi)
    assert not frames_of(drain(decoder))


def test_bad_count_and_resync() -> None:
    good = bytes.fromhex("FA FB 03 00 00 00")
    decoder = FrameDecoder()
    decoder.feed(b"\xfa\xfb\x01" + b"\xfa\xfb\xff" + good)
    items = drain(decoder)
    assert [i.reason for i in items if isinstance(i, CorruptFrame)] == ["bad count", "bad count"]
    assert frames_of(items) == [b"\x00"]


def test_false_header_does_not_swallow_the_real_packet() -> None:
    # garbage that looks like the start of a long packet, then a real packet
    good = bytes.fromhex("FA FB 06 12 3B 01 00 13 3B")
    stream = b"\xfa\xfb\x40" + b"\x00" * 10 + good + b"\x00" * 60
    decoder = FrameDecoder()
    decoder.feed(stream)
    assert frames_of(drain(decoder)) == [good[3:-2]]


def test_truncated_frame_then_next_frame() -> None:
    a = bytes.fromhex("FA FB 06 12 3B 01 00 13 3B")
    b = bytes.fromhex("FA FB 03 01 00 01")
    decoder = FrameDecoder()
    decoder.feed(a[:5] + b + b * 3)
    assert frames_of(drain(decoder)) == [b[3:-2]] * 4


def test_200_byte_limit() -> None:
    assert len(encode_frame(b"\x2a" + b"x" * 194)) == 200
    with pytest.raises(LocalProtocolError):
        encode_frame(b"\x2a" + b"x" * 195)
    decoder = FrameDecoder()
    decoder.feed(b"\xfa\xfb\xc6" + b"\x00" * 200)  # COUNT 198 -> 201 bytes
    assert isinstance(decoder.next(), CorruptFrame)


def test_argument_ranges() -> None:
    assert encode_command(6, 0) == b"\x06\x3b\x00\x00"
    assert encode_command(6, 32767)[1:] == b"\x3b\xff\x7f"
    assert encode_command(6, -32767)[1:] == b"\x1b\xff\x7f"
    assert encode_command(30, -32768)[1:] == b"\x1b\x00\x80"  # DIGOUT 0x80,0x00, as ARIA's comInt
    for bad in (32768, -32769, 10**6):
        with pytest.raises(LocalProtocolError):
            encode_command(6, bad)
    with pytest.raises(LocalProtocolError):
        encode_command(42, b"x" * 200)
    with pytest.raises(LocalProtocolError):
        encode_command(256)


def test_protocol_error_is_abstract() -> None:
    with pytest.raises(TypeError):
        ProtocolError("x")


@settings(max_examples=200, deadline=None)
@given(st.lists(st.binary(max_size=300), max_size=8))
def test_arbitrary_bytes_yield_only_events(chunks: list[bytes]) -> None:
    decoder = FrameDecoder()
    total = 0
    for chunk in chunks:
        decoder.feed(chunk)
        total += len(chunk)
        for item in drain(decoder):
            assert isinstance(item, (Frame, CorruptFrame, Garbage))
            if isinstance(item, Frame):
                assert checksum(item.body) == int.from_bytes(item.wire[-2:], "big")
    assert decoder.pending <= min(total, 200)


@settings(max_examples=200, deadline=None)
@given(
    st.integers(0, 255),
    st.one_of(st.none(), st.integers(-32767, 32767), st.binary(max_size=190)),
    st.binary(max_size=40),
    st.binary(max_size=40),
)
def test_round_trip_in_noise(command: int, arg: object, before: bytes, after: bytes) -> None:
    body = encode_command(command, arg)  # type: ignore[arg-type]
    wire = encode_frame(body)
    decoder = FrameDecoder()
    # the stream goes on after the noise (zero bytes never start a header): noise ending in a
    # false header (FA FB 07) holds the real frame until the false one's 7 bytes have come
    for b in before + wire + after + bytes(256):
        decoder.feed(bytes((b,)))
    frames = frames_of(drain(decoder))
    assert body in frames
    decoded = decode_command(body)
    assert decoded.command == command and decoded.arg == arg
