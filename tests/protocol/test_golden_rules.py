"""Golden vectors worked by hand from the P2OS rules, where a plausible wrong rule differs.

The spec's 25 vectors (tests/data/golden_vectors.json) came out of ARIA's own code, but
its one odd-length vector (21, TTY2 "ab") gives the same checksum whether the odd last
byte is XOR-ed (the rule) or added: 0x2C8C ^ 0x62 == 0x2C8C + 0x62.  The vectors below
are worked by hand from the rule as ARIA's ``ArRobotPacket::calcCheckSum`` states it
(big-endian words added modulo 65536, an odd last byte XOR-ed into the low byte, sent
high byte first) and chosen so that the wrong rules give other answers.  A failing test
here is a bug in p2cfg: never "fix" it by changing the expected bytes.
"""

from __future__ import annotations

import pytest

from p2cfg.protocol import NEED_DATA, CorruptFrame, Frame, FrameDecoder, checksum, encode_frame
from p2cfg.protocol.framing import MAX_PACKET

# body hex, checksum, (what "add the odd byte" gives, what little-endian words give)
HAND_WORKED = [
    # TTY2 "ad" without NUL: 0x2A2B + 0x0261 = 0x2C8C; 0x2C8C ^ 0x64 = 0x2CE8 (adding: 0x2CF0)
    ("2A 2B 02 61 64", 0x2CE8, "add-gives-0x2CF0"),
    # 0x01FF ^ 0xFF = 0x0100 (adding: 0x02FE, a carry into the high byte)
    ("01 FF FF", 0x0100, "add-carries-0x02FE"),
    # words wrap: 0xFFFF + 0x0002 = 0x10001 -> 0x0001 (little-endian words: 0xFFFF + 0x0200 -> 0x01FF)
    ("FF FF 00 02", 0x0001, "wraps-mod-65536"),
    # one byte: 0 ^ 0x12 = 0x0012 (a sum that forgot the odd byte: 0x0000)
    ("12", 0x0012, "one-byte"),
    # 0x1234 + 0x5678 = 0x68AC; ^ 0x9A = 0x6836 (adding: 0x6946; little-endian words: 0x9068 ^ 0x9A)
    ("12 34 56 78 9A", 0x6836, "add-gives-0x6946"),
]


@pytest.mark.parametrize(("body", "want", "why"), HAND_WORKED, ids=[w for *_, w in HAND_WORKED])
def test_checksum_of_hand_worked_bodies(body: str, want: int, why: str) -> None:
    assert checksum(bytes.fromhex(body)) == want


@pytest.mark.parametrize(("body", "want", "why"), HAND_WORKED, ids=[w for *_, w in HAND_WORKED])
def test_hand_worked_frame_goes_out_high_byte_first_and_decodes(body: str, want: int, why: str) -> None:
    raw = bytes.fromhex(body)
    wire = encode_frame(raw)
    assert wire == b"\xfa\xfb" + bytes((len(raw) + 2,)) + raw + bytes((want >> 8, want & 0xFF))
    dec = FrameDecoder()
    dec.feed(wire)
    assert dec.next() == Frame(raw)
    assert dec.next() is NEED_DATA


def test_the_golden_file_has_an_odd_vector_that_tells_xor_from_add() -> None:
    """The corpus itself must be able to catch the odd-byte rule being wrong."""
    def added(body: bytes) -> int:
        even = checksum(body[:-1]) if len(body) % 2 else checksum(body)
        return (even + body[-1]) & 0xFFFF if len(body) % 2 else even

    telling = [b for b, _, _ in HAND_WORKED
               if len(bytes.fromhex(b)) % 2 and added(bytes.fromhex(b)) != checksum(bytes.fromhex(b))]
    assert len(telling) >= 2


def test_the_largest_legal_packet_is_200_bytes_on_the_wire() -> None:
    """COUNT 197 (200 bytes with header and COUNT) is legal; COUNT 198 is over the limit."""
    body = bytes(range(195))  # type byte + 194 data bytes: COUNT = 197
    wire = encode_frame(body)
    assert len(wire) == MAX_PACKET == 200
    dec = FrameDecoder()
    dec.feed(wire)
    assert dec.next() == Frame(body)
    over = b"\xfa\xfb\xc6" + bytes(198)
    dec.feed(over)
    assert isinstance(dec.next(), CorruptFrame)


def test_a_real_packet_inside_a_rejected_frame_is_still_found() -> None:
    """After a bad checksum the hunt resumes one byte after the false header, not after
    the whole false frame: a packet that starts inside it is found."""
    good = encode_frame(b"\x00")  # FA FB 03 00 00 00
    false = b"\xfa\xfb\x06\x01\x02" + good[:1]  # claims 6 bytes: its tail overlaps the real packet
    dec = FrameDecoder()
    dec.feed(false + good[1:] + b"\x00\x00\x00")
    events = []
    while (e := dec.next()) is not NEED_DATA:
        events.append(e)
    assert Frame(b"\x00") in events


@pytest.mark.parametrize(("high", "low", "want"), [
    (0x80, 0x00, -32768),  # ARIA's com2Bytes: ((high << 8) | low) as a signed short
    (0x7F, 0xFF, 32767),
    (0xFF, 0xFF, -1),
    (0x00, 0x05, 5),
])
def test_two_bytes_are_a_signed_short(high: int, low: int, want: int) -> None:
    from p2cfg.protocol import encode_two_bytes

    assert encode_two_bytes(high, low) == want
