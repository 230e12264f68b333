"""Reply packets decoded for display: what ``p2cfg command`` and ``console`` print for each
packet a command triggers (CONFIG, SIP, ENCODER, IO, ...), as text lines or as JSON, and
the packet types ``--expect`` names.  Nothing here does I/O.
"""

from __future__ import annotations

from typing import Any

from p2cfg.commandtable import ArgumentSyntaxError, parse_int
from p2cfg.protocol.commands import PacketType


def packet_type_of(event: object) -> int | None:
    """The packet type byte behind a received event, or None for non-packets."""
    from p2cfg.protocol.connection import ConfigReply, MalformedPacket, OtherPacket, SipReceived

    if isinstance(event, ConfigReply):
        return int(PacketType.CONFIG)
    if isinstance(event, SipReceived):
        return 0x33 if event.sip.moving else 0x32
    if isinstance(event, (OtherPacket, MalformedPacket)):
        return event.type
    return None




def parse_packet_type(text: str) -> tuple[str, frozenset[int]]:
    """A packet type by PacketType name (``CONFIG``, ``ENCODER``, ``IO``...), ``SIP``, or number.

    Returns a display name and the set of type bytes that match.
    """
    t = text.strip().upper().replace("-", "_")
    if t in ("SIP", "SIPS"):
        return "SIP", frozenset(range(0x30, 0x40))
    if t in PacketType.__members__ and t not in ("SYNC0", "SYNC1", "SYNC2"):
        code = int(PacketType[t])
        if t in ("SIP_STOPPED", "SIP_MOVING"):
            return "SIP", frozenset(range(0x30, 0x40))
        return t, frozenset((code,))
    if t and (t[0].isdigit()):
        code = parse_int(t, "packet type")
        if not 0 <= code <= 255:
            raise ArgumentSyntaxError(f"packet type {code} is not 0..255")
        if 0x30 <= code <= 0x3F:
            return "SIP", frozenset(range(0x30, 0x40))
        try:
            return PacketType(code).name, frozenset((code,))
        except ValueError:
            return f"0x{code:02X}", frozenset((code,))
    known = ", ".join(["SIP"] + [n for n in PacketType.__members__
                                 if not n.startswith(("SYNC", "SIP_"))])
    raise ArgumentSyntaxError(f"unknown packet type {text!r}; give a number or one of {known}")


def _encoder(data: bytes) -> dict[str, Any]:
    if len(data) < 8:
        return {"raw": data.hex(" ").upper(), "warning": "shorter than 8 bytes"}
    return {
        "left": int.from_bytes(data[0:4], "little", signed=True),
        "right": int.from_bytes(data[4:8], "little", signed=True),
    }


def _io(data: bytes) -> dict[str, Any]:
    out: dict[str, Any] = {}
    pos = 0
    for key in ("digin", "digout"):
        if pos >= len(data):
            return out
        count = data[pos]
        out[key] = list(data[pos + 1 : pos + 1 + count])
        pos += 1 + count
    if pos < len(data):
        count = data[pos]
        pos += 1
        out["analog"] = [
            int.from_bytes(data[pos + 2 * k : pos + 2 * k + 2], "little")
            for k in range(count)
            if pos + 2 * k + 2 <= len(data)
        ]
    return out


def event_to_dict(event: object) -> dict[str, Any]:
    """A received event as plain data (JSON), decoded where p2cfg knows the layout."""
    from p2cfg.protocol.commands import packet_type_name
    from p2cfg.protocol.connection import ConfigReply, MalformedPacket, OtherPacket, SipReceived
    from p2cfg.protocol.framing import CorruptFrame, Garbage

    if isinstance(event, ConfigReply):
        cfg = event.config
        return {
            "type": "CONFIG",
            "code": int(PacketType.CONFIG),
            "fields": dict(cfg.values),
            "absent": list(cfg.absent),
            "warnings": list(cfg.warnings),
        }
    if isinstance(event, SipReceived):
        sip = event.sip
        return {
            "type": "SIP",
            "code": packet_type_of(event),
            "moving": sip.moving,
            "motors_enabled": sip.motors_enabled,
            "battery_volts": sip.battery_volts,
            "fields": dict(sip.fields),
            "sonar": [list(r) for r in sip.sonar],
            "complete": sip.complete,
        }
    if isinstance(event, OtherPacket):
        out: dict[str, Any] = {"type": packet_type_name(event.type), "code": event.type}
        if event.type == PacketType.ENCODER:
            out.update(_encoder(event.data))
        elif event.type == PacketType.IO:
            out.update(_io(event.data))
        out["data"] = event.data.hex(" ").upper()
        return out
    if isinstance(event, MalformedPacket):
        return {"type": packet_type_name(event.type), "code": event.type,
                "malformed": event.reason, "data": event.data.hex(" ").upper()}
    if isinstance(event, CorruptFrame):
        return {"type": "corrupt", "reason": event.reason, "wire": event.wire.hex(" ").upper()}
    if isinstance(event, Garbage):
        return {"type": "garbage", "length": len(event.data)}
    return {"type": type(event).__name__}


def sip_summary(fields: dict[str, Any], sip: Any) -> str:
    f = fields
    volts = sip.battery_volts
    return (
        f"SIP{' moving' if sip.moving else ''}: x={f.get('x')} y={f.get('y')} th={f.get('th')} "
        f"vel={f.get('left_vel')}/{f.get('right_vel')} "
        f"battery={'?' if volts is None else f'{volts:.1f}'}V "
        f"motors={'on' if sip.motors_enabled else 'off'} sonar={len(sip.sonar)}"
    )


def event_lines(event: object) -> list[str]:
    """A received event as text lines (strings from the robot made safe)."""
    from p2cfg.protocol.connection import ConfigReply, OtherPacket, SipReceived
    from p2cfg.text import safe

    if isinstance(event, ConfigReply):
        cfg = event.config
        lines = [f"CONFIG ({len(cfg.values)} fields"
                 + (f", {len(cfg.absent)} absent)" if cfg.absent else ")")]
        width = max((len(k) for k in cfg.values), default=0) + 1
        for key, value in cfg.values.items():
            lines.append(f"  {key + ':':<{width}} {safe(str(value))}")
        for warning in cfg.warnings:
            lines.append(f"  warning: {safe(warning)}")
        return lines
    if isinstance(event, SipReceived):
        return [sip_summary(event.sip.fields, event.sip)]
    d = event_to_dict(event)
    if isinstance(event, OtherPacket):
        extra = " ".join(f"{k}={v}" for k, v in d.items() if k not in ("type", "code", "data"))
        data = d["data"] if len(event.data) <= 32 else event.data[:32].hex(" ").upper() + " ..."
        return [f"{d['type']} (0x{event.type:02X})" + (f": {extra}" if extra else "")
                + f"  [{data}]"]
    if d["type"] == "corrupt":
        return [f"corrupt frame ({d['reason']})"]
    if d["type"] == "garbage":
        return [f"line garbage ({d['length']} bytes)"]
    if "malformed" in d:
        return [f"malformed {d['type']}: {safe(d['malformed'])}"]
    return [str(d["type"])]
