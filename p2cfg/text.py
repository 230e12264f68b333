"""Making untrusted text safe to print.

Strings that come from a robot (its name, class, subclass, serial number,
firmware version) or from a file are untrusted: a control character or an
escape sequence must never reach a terminal raw.
"""

from __future__ import annotations


def safe(text: str, *, keep_newlines: bool = False) -> str:
    """Escape control characters (C0, DEL, C1) as ``\\xNN``; keep everything else."""
    out = []
    for ch in text:
        code = ord(ch)
        if keep_newlines and ch == "\n":
            out.append(ch)
        elif code < 0x20 or code == 0x7F or 0x80 <= code < 0xA0:
            out.append(f"\\x{code:02x}")
        else:
            out.append(ch)
    return "".join(out)


def decode_robot_string(raw: bytes) -> str:
    """Decode bytes the robot sent as text without ever failing.

    Robot strings are ASCII by specification; anything else is kept visible
    as ``\\xNN`` escapes rather than guessed at.
    """
    return raw.decode("ascii", errors="backslashreplace")


def unset_or(value: object) -> str:
    """A value in a ``OLD -> NEW`` line: ``(unset)`` for a key the file did not have."""
    return "(unset)" if value is None else str(value)
