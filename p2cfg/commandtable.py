"""The client command table, as data, and what it takes to send one command safely.

Every command p2cfg knows has a :class:`CommandSpec`: its number, name and
aliases, the argument it takes (none, an integer, a string, or two bytes
packed into an integer), what it does, which firmware families have it,
whether it can move the robot or one of its mechanisms, and which CONFIG
fields read back the working (RAM) value it changes.

:func:`prepare` turns what a user typed (a name or number, an argument) into
the exact frame to send, after every check: argument syntax and range,
motion safety, and commands that are dangerous in other ways (HOSTBAUD,
RESET, MAINTENANCE, SKRMAINT).  Nothing here does I/O; the CLI's ``command``
and ``console`` call it before anything reaches the robot.

The facts come from the public command tables (ARIA's ``ArCommands.h``, the
ARCOS manual's one-line descriptions, Player's ``p2os.h``); the wording here
is ours.  The reply packets those commands trigger (CONFIG, SIP, ENCODER, IO,
...) are decoded for display in :mod:`p2cfg.replies`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from enum import Enum
from typing import Any

from p2cfg.errors import EXIT_USAGE, LocalProtocolError, P2cfgError, RefusedCommand
from p2cfg.protocol.commands import (
    INT_MAX,
    INT_MIN,
    STR_MAX,
    Arg,
    encode_command,
    encode_two_bytes,
)
from p2cfg.protocol.framing import encode_frame


class ArgumentSyntaxError(P2cfgError, ValueError):
    """A command name or argument that cannot be read at all (a usage error, exit 2).

    The CLI turns it into ``click.BadParameter``; the console prints it.
    Range and safety problems are :class:`p2cfg.errors.RefusedCommand` (exit 1).
    """

    exit_code = EXIT_USAGE


class Motion(Enum):
    """Whether a command can move the robot or one of its mechanisms."""

    NO = "no"
    #: moves (or lets something move) when its argument is not zero
    IF_NONZERO = "if the argument is not zero"
    #: moves whatever its argument (an absolute heading, a gripper or servo command)
    ALWAYS = "yes"


# firmware families (see the protocol spec's family table)
PSOS, P2OS, AMIGOS, AROS, ARCOS, UARCS, SEEKUR = (
    "PSOS", "P2OS", "AmigOS", "AROS", "ARCOS", "uARCS", "Seekur",
)
FAMILIES = (PSOS, P2OS, AMIGOS, AROS, ARCOS, UARCS, SEEKUR)
ALL = FAMILIES
P2_ON = (P2OS, AROS, ARCOS, UARCS, SEEKUR)  # Pioneer 2 firmware and later
SH = (ARCOS, UARCS, SEEKUR)  # SH controllers (ARCOS and its relatives)


@dataclass(frozen=True)
class CommandSpec:
    number: int
    name: str
    arg: Arg
    meaning: str
    families: tuple[str, ...] = ALL
    #: a note on the firmware (versions, robots), shown in help
    firmware_note: str = ""
    aliases: tuple[str, ...] = ()
    #: a NONE command that also accepts an integer (ARIA sends OPEN 1, CLOSE 1, CONFIG 1)
    int_optional: bool = False
    #: the argument sent when none is given (CONFIG: 1, as ARIA sends it)
    default_arg: int | None = None
    motion: Motion = Motion.NO
    #: STOP and E_STOP: always allowed, never asked about
    stops: bool = False
    #: CONFIG fields that read back the working value this command changes
    working: tuple[str, ...] = ()
    #: (low, high) for integer arguments the firmware defines a range for
    arg_range: tuple[int, int] | None = None
    #: longest string argument that makes sense (SAY: 20 byte pairs)
    max_len: int | None = None
    #: why this command needs --raw (it is dangerous in a way other than motion)
    danger: str = ""
    #: the packet type this command makes the robot send
    reply: str | None = None

    @property
    def moves(self) -> bool:
        return self.motion is not Motion.NO

    @property
    def arg_kind(self) -> str:
        return _ARG_KIND[self.arg]

    @property
    def firmware(self) -> str:
        text = "all" if set(self.families) == set(ALL) else ", ".join(self.families)
        return f"{text} ({self.firmware_note})" if self.firmware_note else text

    def moves_with(self, arg: int | bytes | None) -> bool:
        """Whether sending this command with ``arg`` can move something."""
        if self.motion is Motion.ALWAYS:
            return True
        if self.motion is Motion.IF_NONZERO:
            return arg is not None and arg != 0 and arg != b""
        return False

    def working_for(self, arg: int | bytes | None) -> tuple[str, ...]:
        """The working values this command changes when sent with ``arg``.

        SETA, SETRA and LATACCEL name two fields, (accel, decel): a value >= 0
        (zero is sent as positive) sets the first, a negative one the second.
        """
        if len(self.working) == 2 and isinstance(arg, int):
            return self.working[:1] if arg >= 0 else self.working[1:]
        return self.working

    def as_dict(self) -> dict[str, Any]:
        return {
            "number": self.number,
            "name": self.name,
            "aliases": list(self.aliases),
            "arg": self.arg_kind,
            "int_optional": self.int_optional,
            "meaning": self.meaning,
            "firmware": list(self.families),
            "firmware_note": self.firmware_note,
            "motion": self.motion.name.lower(),
            "working": list(self.working),
            "range": list(self.arg_range) if self.arg_range else None,
            "danger": self.danger or None,
            "reply": self.reply,
        }


_ARG_KIND = {Arg.NONE: "none", Arg.INT: "int", Arg.STR: "str", Arg.TWO_BYTES: "two-bytes"}

N, I, S, B = Arg.NONE, Arg.INT, Arg.STR, Arg.TWO_BYTES  # noqa: E741
_AUX_READ = "read 1..200 bytes waiting on {} (reply: {} packet); 0 flushes its buffer"
_HOSTBAUD_DANGER = (
    "HOSTBAUD changes the baud rate of the very link p2cfg is talking on; p2cfg does not "
    "follow it, so the session goes deaf until the robot falls back (about 0.5 s of "
    "silence) or is power-cycled"
)
_RESET_DANGER = (
    "it resets the microcontroller as at power-on: the session ends and the robot reboots"
)
_MAINT_DANGER = (
    "it puts the microcontroller into its maintenance stub (the mode the factory cf tool "
    "uses); the robot stops answering the normal protocol until it is power-cycled"
)

#: every command p2cfg knows, by number
COMMANDS: tuple[CommandSpec, ...] = (
    CommandSpec(0, "PULSE", N, "keep-alive: resets the watchdog, does nothing else",
                aliases=("SYNC0",)),
    CommandSpec(1, "OPEN", N, "start the servers and the SIP stream (connecting already did)",
                aliases=("SYNC1",), int_optional=True),
    CommandSpec(2, "CLOSE", N, "stop the servers and end the client session",
                aliases=("SYNC2",), int_optional=True),
    CommandSpec(3, "POLLING", S, "set the sonar polling sequence: one byte per transducer, "
                "in firing order"),
    CommandSpec(4, "ENABLE", I, "enable (1) or disable (0) the drive motors",
                motion=Motion.IF_NONZERO, arg_range=(0, 1)),
    CommandSpec(5, "SETA", I, "working translational acceleration (+) or deceleration (-), "
                "mm/s^2", working=("TransAccel", "TransDecel")),
    CommandSpec(6, "SETV", I, "working maximum translational velocity, mm/s (the speed MOVE "
                "uses)", working=("TransVelMax",), arg_range=(0, INT_MAX)),
    CommandSpec(7, "SETO", N, "reset the odometry to 0,0,0 (the position estimate only; "
                "nothing moves)", int_optional=True),
    CommandSpec(8, "MOVE", I, "drive forward (+) or back (-) this many mm",
                motion=Motion.IF_NONZERO),
    CommandSpec(9, "ROTATE", I, "rotate at this many deg/s (ARIA: the same as RVEL)",
                motion=Motion.IF_NONZERO),
    CommandSpec(10, "SETRV", I, "working maximum rotational velocity, deg/s",
                working=("RotVelMax",), arg_range=(0, INT_MAX)),
    CommandSpec(11, "VEL", I, "drive at this translational velocity, mm/s (- is backwards)",
                motion=Motion.IF_NONZERO),
    CommandSpec(12, "HEAD", I, "turn to this absolute heading, degrees (0 included: it turns)",
                motion=Motion.ALWAYS),
    CommandSpec(13, "DHEAD", I, "turn by this many degrees from the current heading "
                "(+ counter-clockwise)", motion=Motion.IF_NONZERO),
    CommandSpec(15, "SAY", S, "play tones on the piezo: up to 20 byte pairs of (duration in "
                "20 ms units, tone); send binary pairs with --bytes", max_len=40),
    CommandSpec(17, "JOYREQUEST", I, "ask for joystick packets: 0 stop, 1 once, >1 every "
                "cycle", aliases=("JOYINFO",), reply="JOYSTICK"),
    CommandSpec(18, "CONFIG", N, "ask for the CONFIG packet (FLASH and working values)",
                int_optional=True, default_arg=1, reply="CONFIG"),
    CommandSpec(19, "ENCODER", I, "ask for encoder packets: 0 stop, 1 once, >1 every cycle",
                families=SH, firmware_note="SH controllers", reply="ENCODER"),
    CommandSpec(20, "SETRVDIR", I, "limit rotation per direction: + the counter-clockwise "
                "maximum, - the clockwise one, 0 off", families=SH,
                firmware_note="ARIA's number; the ARCOS README calls it 14"),
    CommandSpec(21, "RVEL", I, "rotate at this rotational velocity, deg/s "
                "(+ counter-clockwise)", motion=Motion.IF_NONZERO),
    CommandSpec(22, "DCHEAD", I, "turn by this many degrees from the current heading "
                "setpoint (Colbert)", motion=Motion.ALWAYS),
    CommandSpec(23, "SETRA", I, "working rotational acceleration (+) or deceleration (-), "
                "deg/s^2", working=("RotAccel", "RotDecel")),
    CommandSpec(24, "GYRORANGE", I, "gyro sensitivity range 0..3; back to the FLASH value on "
                "disconnect", families=SH, firmware_note="ARCOS 2.x", arg_range=(0, 3)),
    CommandSpec(25, "GYRORATELIMIT", I, "gyro rate limit, deg/s x10", families=SH,
                firmware_note="ARCOS 2.3", working=("GyroRateLimit",)),
    CommandSpec(26, "IMUREQUEST", I, "ask for IMU packets: 0 stop, 1 once, >1 every cycle",
                families=(ARCOS, SEEKUR), firmware_note="ARCOS 2.x", reply="IMU"),
    CommandSpec(27, "IMUCOMMAND", B, "a command for the IMU device itself",
                families=(ARCOS, SEEKUR), firmware_note="ARCOS 2.x"),
    CommandSpec(28, "SONAR", I, "all sonar on (1) or off (0); bits 1-3 pick one array 1-4"),
    CommandSpec(29, "STOP", N, "stop the robot (decelerating); motors stay enabled",
                stops=True),
    CommandSpec(30, "DIGOUT", B, "set the digital outputs: high byte = which bits (mask), "
                "low byte = their values"),
    CommandSpec(32, "VEL2", B, "drive each wheel: high byte = left, low byte = right, signed, "
                "x Vel2Divisor (about 20 mm/s)", motion=Motion.IF_NONZERO),
    CommandSpec(33, "GRIPPER", I, "a gripper server command (see the gripper manual): moves "
                "the gripper", motion=Motion.ALWAYS),
    CommandSpec(35, "ADSEL", I, "select the analog port the SIP reports"),
    CommandSpec(36, "GRIPPERVAL", I, "a value for the next gripper server command"),
    CommandSpec(37, "GRIPREQUEST", I, "ask for gripper packets: 0 stop, 1 once, >1 every "
                "cycle", aliases=("GRIPPERPACREQUEST",), reply="GRIPPER"),
    CommandSpec(38, "GYROCALCW", I, "gyro calibration value, clockwise", families=SH,
                working=("GyroCW",)),
    CommandSpec(39, "GYROCALCCW", I, "gyro calibration value, counter-clockwise", families=SH,
                working=("GyroCCW",)),
    CommandSpec(40, "IOREQUEST", I, "ask for IO packets: 0 stop, 1 once, >1 every cycle",
                families=P2_ON, reply="IO"),
    CommandSpec(41, "PTUPOS", B, "position an RC servo (pan/tilt): high byte = port, "
                "low byte = pulse width", motion=Motion.ALWAYS),
    CommandSpec(42, "TTY2", S, "send the bytes out of the AUX1 serial port",
                firmware_note="AmigOS from 1.2"),
    CommandSpec(43, "GETAUX", I, _AUX_READ.format("AUX1", "SERAUX"), arg_range=(0, 200),
                reply="SERAUX"),
    CommandSpec(44, "BUMPSTALL", I, "stall on bumper hits: 0 none, 1 front, 2 rear, 3 both "
                "(overrides FLASH for the session)", arg_range=(0, 3)),
    CommandSpec(45, "TCM2", I, "TCM2 compass mode 0..7", arg_range=(0, 7), reply="TCM2"),
    CommandSpec(47, "JOYDRIVE", I, "1 lets the joystick on the robot drive it while a client "
                "is connected, 0 stops that", motion=Motion.IF_NONZERO, arg_range=(0, 1)),
    CommandSpec(48, "SONARCYCLE", I, "sonar cycle time, ms", working=("SonarCycle",)),
    CommandSpec(49, "MOVINGBLINK", I, "1 blinks the lamp quickly before moving (PatrolBot)",
                families=(UARCS,)),
    CommandSpec(50, "HOSTBAUD", I, "set the HOST port's baud: 0=9600 1=19200 2=38400 "
                "3=57600 4=115200", families=(AROS, ARCOS, UARCS, SEEKUR),
                firmware_note="AROS from 1.9", arg_range=(0, 4), danger=_HOSTBAUD_DANGER),
    CommandSpec(51, "AUX1BAUD", I, "set the AUX1 port's baud (same index as HOSTBAUD)",
                arg_range=(0, 4), working=("Aux1Baud",)),
    CommandSpec(52, "AUX2BAUD", I, "set the AUX2 port's baud (same index as HOSTBAUD)",
                families=SH, arg_range=(0, 4), working=("Aux2Baud",)),
    CommandSpec(53, "AUX3BAUD", I, "set the AUX3 port's baud (same index as HOSTBAUD)",
                families=SH, arg_range=(0, 4), working=("Aux3Baud",)),
    CommandSpec(54, "LOWBATTERY", I, "low-battery alarm level, volts x10; 0 or a disconnect "
                "goes back to FLASH", families=SH, firmware_note="ARCOS 2.3",
                working=("LowBattery",)),
    CommandSpec(55, "E_STOP", N, "emergency stop: stop at once, ignoring the deceleration",
                aliases=("ESTOP",), stops=True),
    CommandSpec(56, "M_STALL", I, "1: switching the motors off with the MOTORS button "
                "raises a stall", aliases=("ESTALL",)),
    CommandSpec(58, "GYRO", I, "gyro: client gyro 0 stop, 1 once, >1 every cycle; "
                "firmware gyro 0 off, 1 on", families=(AROS, ARCOS, UARCS, SEEKUR),
                firmware_note="AROS from 1.8", reply="GYRO"),
    CommandSpec(59, "LCDWRITE", S, "write text on the LCD", families=SH),
    CommandSpec(60, "TTY4", S, "send the bytes out of the AUX3 serial port", families=SH),
    CommandSpec(61, "GETAUX3", I, _AUX_READ.format("AUX3", "SERAUX3"), families=SH,
                arg_range=(0, 200), reply="SERAUX3"),
    CommandSpec(62, "BATTERYINFO", I, "ask for battery packets: 0 stop, 1 once, >1 every "
                "cycle", families=SH, reply="BATTERY"),
    CommandSpec(65, "CALCOMP", I, "compass calibration command (see the compass manual)"),
    CommandSpec(66, "TTY3", S, "send the bytes out of the AUX2 serial port",
                firmware_note="AmigOS from 1.3"),
    CommandSpec(67, "GETAUX2", I, _AUX_READ.format("AUX2", "SERAUX2"), arg_range=(0, 200),
                reply="SERAUX2"),
    CommandSpec(68, "CHARGE", I, "deploy (1) or release (0) the docking/charging mechanism",
                families=SH, motion=Motion.ALWAYS),
    CommandSpec(70, "ARM_INFO", N, "ask for the P2 arm's info packet", families=(P2OS, AROS),
                int_optional=True),
    CommandSpec(71, "ARM_STATUS", N, "ask for the P2 arm's status packet",
                families=(P2OS, AROS), int_optional=True),
    CommandSpec(82, "ROTKP", I, "working rotation PID proportional gain", families=P2_ON,
                firmware_note="P2OS from 1.M", working=("RotKP",)),
    CommandSpec(83, "ROTKV", I, "working rotation PID derivative gain", families=P2_ON,
                firmware_note="P2OS from 1.M", working=("RotKV",)),
    CommandSpec(84, "ROTKI", I, "working rotation PID integral gain", families=P2_ON,
                firmware_note="P2OS from 1.M", working=("RotKI",)),
    CommandSpec(85, "TRANSKP", I, "working translation PID proportional gain", families=P2_ON,
                firmware_note="P2OS from 1.M", working=("TransKP",)),
    CommandSpec(86, "TRANSKV", I, "working translation PID derivative gain", families=P2_ON,
                firmware_note="P2OS from 1.M", working=("TransKV",)),
    CommandSpec(87, "TRANSKI", I, "working translation PID integral gain", families=P2_ON,
                firmware_note="P2OS from 1.M", working=("TransKI",)),
    CommandSpec(88, "REVCOUNT", I, "working differential encoder count for a 180 degree "
                "turn, as the ARCOS manual defines it (CONFIG RevCount; not TicksMM)", families=P2_ON, working=("RevCount",)),
    CommandSpec(89, "DRIFTFACTOR", I, "working drift factor (differential wheel correction)",
                families=P2_ON, working=("DriftFactor",)),
    CommandSpec(90, "SOUND", I, "play the stored sound with this number", families=(AMIGOS,),
                firmware_note="AmigoBot H8"),
    CommandSpec(91, "PLAYLIST", I, "ask for the name of sound N (0: all of them)",
                families=(AMIGOS,), firmware_note="AmigoBot H8"),
    CommandSpec(92, "SOUNDTOG", I, "sound/piezo off (0) or on (1)", arg_range=(0, 1)),
    CommandSpec(93, "TICKSMM", I, "working encoder ticks per mm", families=P2_ON,
                working=("TicksMM",)),
    CommandSpec(102, "FREESPACE", I, "a value for the LCD's display (ARCOS 2.2; little "
                "documented)", families=SH, firmware_note="ARCOS 2.2"),
    CommandSpec(110, "LATVEL", I, "drive sideways at this lateral velocity, mm/s (not "
                "ARIA's SETLATV, the max lateral velocity, which has no command number)",
                families=(SEEKUR,), motion=Motion.IF_NONZERO),
    CommandSpec(113, "LATACCEL", I, "working lateral acceleration (+) or deceleration (-), "
                "mm/s^2", families=(SEEKUR,), working=("LatAccel", "LatDecel")),
    CommandSpec(116, "SEEKURPDB", B, "switch a Seekur power-distribution port: high byte = "
                "port, low byte = state", families=(SEEKUR,)),
    CommandSpec(117, "SKRMAINT", N, "put the Seekur microcontroller into maintenance mode "
                "(factory use only)", families=(SEEKUR,), danger=_MAINT_DANGER),
    CommandSpec(250, "BATTEST", I, "pretend the battery is at this many volts x10 (testing); "
                "0 goes back to the real value", families=SH),
    CommandSpec(251, "DIGTEMPTEST", I, "pretend the digital temperature sensor reads this; "
                "0 goes back", families=SH),
    CommandSpec(252, "ANTEMPTEST", I, "pretend the analog temperature sensor reads this; "
                "0 goes back", families=SH),
    CommandSpec(253, "RESET", N, "reset the microcontroller as at power-on",
                aliases=("POWERONLIKE_RESET",), families=SH, danger=_RESET_DANGER),
    CommandSpec(255, "MAINTENANCE", N, "put the microcontroller into its maintenance "
                "(ARSHstub) mode", families=SH, danger=_MAINT_DANGER),
)

BY_NUMBER: dict[int, CommandSpec] = {spec.number: spec for spec in COMMANDS}
BY_NAME: dict[str, CommandSpec] = {}
for _spec in COMMANDS:
    for _name in (_spec.name, *_spec.aliases):
        BY_NAME[_name.upper()] = _spec
del _spec, _name


def names() -> list[str]:
    """Every name and alias (for completion), upper case, sorted by number."""
    out: list[str] = []
    for spec in COMMANDS:
        out.append(spec.name)
        out.extend(spec.aliases)
    return out


# ---------------------------------------------------------------- parsing


def parse_int(text: str, what: str = "argument") -> int:
    """An integer as typed: decimal, ``0x`` hex, ``0o``/``0b``; a sign allowed."""
    t = text.strip().replace("_", "")
    try:
        if t.lower().lstrip("+-").startswith(("0x", "0o", "0b")):
            return int(t, 0)
        return int(t, 10)
    except ValueError:
        raise ArgumentSyntaxError(f"{what} {text!r} is not an integer") from None


def lookup(token: str) -> tuple[int, CommandSpec | None]:
    """A command by name (case-insensitive, aliases too) or number (0..255).

    Returns the number and its spec, or ``None`` for a number the table
    does not know.  An unknown name or a number out of 0..255 raises
    :class:`ArgumentSyntaxError`.
    """
    t = token.strip()
    if not t:
        raise ArgumentSyntaxError("no command given")
    if t[0].isdigit() or t[0] in "+-":
        number = parse_int(t, "command number")
        if not 0 <= number <= 255:
            raise ArgumentSyntaxError(f"command number {number} is not 0..255")
        return number, BY_NUMBER.get(number)
    spec = BY_NAME.get(t.upper().replace("-", "_"))
    if spec is None:
        close = [n for n in BY_NAME if n.startswith(t.upper()[:3])][:5]
        hint = f" (did you mean {', '.join(sorted(close))}?)" if close else ""
        raise ArgumentSyntaxError(
            f"unknown command {t!r}{hint}; 'p2cfg command --list' shows the table"
        )
    return spec.number, spec


_SIMPLE_ESCAPES = {
    "\\": 0x5C, "'": 0x27, '"': 0x22, "?": 0x3F, "a": 0x07, "b": 0x08, "f": 0x0C,
    "n": 0x0A, "r": 0x0D, "t": 0x09, "v": 0x0B, "e": 0x1B,
}
_HEX = "0123456789abcdefABCDEF"


def parse_bytes(text: str) -> bytes:
    """Bytes from C-style escapes, or from hex after ``0x``.

    ``\\1\\6\\2\\105`` (octal, 1-3 digits), ``\\x45`` (1-2 hex digits), ``\\n``,
    ``\\t``, ``\\\\``... and plain ASCII characters; or ``0x01060245`` (hex digits,
    spaces, ``:`` or ``,`` between them allowed).  Anything else is an
    :class:`ArgumentSyntaxError`.
    """
    if text[:2].lower() == "0x":
        digits = "".join(ch for ch in text[2:] if ch not in " :,_")
        if digits and len(digits) % 2 == 0 and all(ch in _HEX for ch in digits):
            return bytes.fromhex(digits)
        raise ArgumentSyntaxError(
            f"{text!r} is not hex bytes: after 0x give an even number of hex digits"
        )
    out = bytearray()
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch != "\\":
            code = ord(ch)
            if code > 0x7E or code < 0x20:
                raise ArgumentSyntaxError(
                    f"character {ch!r} at {i} is not printable ASCII; write it as \\xNN"
                )
            out.append(code)
            i += 1
            continue
        i += 1
        if i >= n:
            raise ArgumentSyntaxError(f"{text!r} ends with a lone backslash")
        ch = text[i]
        if ch in "01234567":
            j = i
            while j < n and j < i + 3 and text[j] in "01234567":
                j += 1
            value = int(text[i:j], 8)
            if value > 0xFF:
                raise ArgumentSyntaxError(f"octal escape \\{text[i:j]} is over 255")
            out.append(value)
            i = j
        elif ch == "x":
            j = i + 1
            while j < n and j < i + 3 and text[j] in _HEX:
                j += 1
            if j == i + 1:
                raise ArgumentSyntaxError(f"\\x at {i - 1} has no hex digits")
            out.append(int(text[i + 1 : j], 16))
            i = j
        elif ch in _SIMPLE_ESCAPES:
            out.append(_SIMPLE_ESCAPES[ch])
            i += 1
        else:
            raise ArgumentSyntaxError(f"unknown escape \\{ch} at {i - 1}")
    return bytes(out)


def parse_two_bytes(text: str) -> tuple[int, int, int]:
    """``HI,LO`` (each -128..255, decimal or 0x hex) -> (hi, lo, the int sent)."""
    parts = text.split(",")
    if len(parts) != 2:
        raise ArgumentSyntaxError(
            f"{text!r} is not HI,LO: give two bytes separated by a comma, e.g. 0xFF,0x0F"
        )
    values = []
    for label, part in zip(("high", "low"), parts, strict=False):
        v = parse_int(part, f"{label} byte")
        if not -128 <= v <= 255:
            raise RefusedCommand(f"{label} byte {v} is not -128..255")
        values.append(v & 0xFF)
    hi, lo = values
    return hi, lo, encode_two_bytes(hi, lo)


# ---------------------------------------------------------------- preparing a command


@dataclass(frozen=True)
class Prepared:
    """A command checked and encoded, ready to send."""

    number: int
    spec: CommandSpec | None
    arg: int | bytes | None
    nul: bool
    #: the whole frame, header and checksum included
    frame: bytes
    #: (hi, lo) for two-byte commands
    two_bytes: tuple[int, int] | None = None

    @property
    def name(self) -> str:
        return self.spec.name if self.spec else f"#{self.number}"

    @property
    def moves(self) -> bool:
        """Whether it can move something; a number the table does not know may."""
        return self.spec.moves_with(self.arg) if self.spec else True

    @property
    def frame_hex(self) -> str:
        return self.frame.hex(" ").upper()

    def describe(self) -> str:
        from p2cfg.text import safe

        if self.arg is None:
            arg = ""
        elif self.two_bytes is not None:
            arg = f" 0x{self.two_bytes[0]:02X},0x{self.two_bytes[1]:02X}"
        elif isinstance(self.arg, bytes):
            arg = " " + safe(repr(self.arg)[1:])
        else:
            arg = f" {self.arg}"
        return f"{self.name}{arg}"

    def as_dict(self) -> dict[str, Any]:
        arg: Any = self.arg
        if isinstance(arg, bytes):
            arg = {"bytes": arg.hex(" ").upper(), "length": len(arg)}
        out: dict[str, Any] = {
            "command": self.name,
            "number": self.number,
            "arg": arg,
            "frame": self.frame_hex,
        }
        if self.two_bytes is not None:
            out["two_bytes"] = list(self.two_bytes)
        return out


def _check_int(value: int, spec: CommandSpec | None, raw: bool) -> None:
    if not INT_MIN <= value <= INT_MAX:
        raise RefusedCommand(
            f"integer argument {value} is outside {INT_MIN}..{INT_MAX}, the protocol's range"
        )
    if spec is not None and spec.arg_range is not None and not raw:
        low, high = spec.arg_range
        if not low <= value <= high:
            raise RefusedCommand(
                f"{spec.name} takes {low}..{high}, not {value}",
                hint="--raw sends it anyway",
            )


def _check_str(data: bytes, spec: CommandSpec | None, raw: bool) -> None:
    if len(data) > STR_MAX:
        raise RefusedCommand(
            f"string argument of {len(data)} bytes is over the protocol's limit of {STR_MAX}"
        )
    if spec is not None and spec.max_len is not None and len(data) > spec.max_len and not raw:
        raise RefusedCommand(
            f"{spec.name} takes at most {spec.max_len} bytes, not {len(data)}",
            hint="--raw sends it anyway",
        )


def _check_working_value(spec: CommandSpec, arg: int) -> None:
    """A change-working-value command is held to the safe range ``robot push`` uses."""
    from p2cfg.flash.fields import working_value_problems

    problems = working_value_problems(spec.number, arg)
    if problems:
        raise RefusedCommand(
            f"{spec.name} {arg} refused, nothing was sent: " + "; ".join(problems),
            hint="robot push refuses the same value (the safe ranges are in "
            "schemas/flash-image.schema.json); --raw sends it anyway",
        )


def _text_bytes(text: str) -> bytes:
    try:
        data = text.encode("ascii")
    except UnicodeEncodeError:
        raise ArgumentSyntaxError(
            f"{text!r} is not ASCII; send binary or non-ASCII data with --bytes and \\xNN escapes"
        ) from None
    return data


def _refuse_unknown_number(number: int) -> None:
    """A number the table does not know is sent only with ``--raw``."""
    raise RefusedCommand(
        f"command number {number} is not in p2cfg's command table",
        hint="--raw sends a number the table does not know (you take responsibility "
        "for what it does)",
    )


def _bytes_argument(data: bytes, spec: CommandSpec | None, label: str, raw: bool) -> bytes:
    """``--bytes`` data, for a string-typed command (or any, with ``raw``)."""
    kind = spec.arg if spec is not None else None
    if kind not in (Arg.STR, None) and not raw:
        raise ArgumentSyntaxError(
            f"{label} takes {_ARG_KIND[kind].replace('none', 'no argument')}, "  # type: ignore[index]
            "not bytes (--bytes is for string-typed commands)"
        )
    _check_str(data, spec, raw)
    return data


def _missing_argument(spec: CommandSpec | None, label: str) -> int | None:
    """The argument sent when none was typed: the command's default, or none at all."""
    kind = spec.arg if spec is not None else None
    if kind in (Arg.INT, Arg.STR, Arg.TWO_BYTES):
        what = {Arg.INT: "an integer", Arg.STR: "a string (or --bytes)",
                Arg.TWO_BYTES: "two bytes as HI,LO"}[kind]
        raise ArgumentSyntaxError(f"{label} needs an argument: {what}")
    if spec is not None and spec.default_arg is not None:
        return spec.default_arg
    return None


def _checked_int(arg_text: str, spec: CommandSpec | None, raw: bool) -> int:
    """An integer argument, read and range-checked."""
    arg = parse_int(arg_text)
    _check_int(arg, spec, raw)
    return arg


def _two_bytes_argument(
    arg_text: str, spec: CommandSpec | None, raw: bool
) -> tuple[int, tuple[int, int]]:
    """A two-byte argument as ``HI,LO`` or as the packed integer -> (int sent, (hi, lo))."""
    if "," in arg_text:
        hi, lo, arg = parse_two_bytes(arg_text)
        return arg, (hi, lo)
    arg = _checked_int(arg_text, spec, raw)
    return arg, ((arg >> 8) & 0xFF, arg & 0xFF)


def _raw_argument(
    arg_text: str, spec: CommandSpec | None, raw: bool
) -> tuple[int | bytes, tuple[int, int] | None]:
    """With ``raw``, an argument the table does not type: an integer, ``HI,LO`` or text."""
    two: tuple[int, int] | None = None
    arg: int | bytes
    try:
        arg = parse_int(arg_text)
    except ArgumentSyntaxError:
        if "," in arg_text:
            hi, lo, arg = parse_two_bytes(arg_text)
            two = (hi, lo)
        else:
            arg = _text_bytes(arg_text)
    if isinstance(arg, bytes):
        _check_str(arg, spec, raw)
    elif two is None:
        _check_int(arg, spec, raw)
    return arg, two


#: a backslash escape as C writes one: octal digits, \\xNN, or one of the letter escapes
_C_ESCAPE = re.compile(r"\\(?:[0-7]|x[0-9A-Fa-f]|[abfnrtv\\])")


def _refuse_c_escapes(arg_text: str, label: str) -> None:
    """Text that looks like C escapes is refused: it would go out as backslashes and digits.

    The manuals write string commands as C strings (``"\\1\\6\\2\\105"``); typed as a
    plain argument, those are ten literal characters, not the four bytes meant.
    """
    if _C_ESCAPE.search(arg_text) is None:
        return
    import shlex

    typed = shlex.quote(arg_text)
    raise ArgumentSyntaxError(
        f"{label}: {typed} looks like C escapes, but a text argument is sent as typed "
        f"({len(arg_text.encode('ascii', 'replace'))} characters, backslashes included); "
        f"for the bytes the escapes mean give --bytes {typed} "
        "(or --raw to send the characters as typed)"
    )


def _typed_argument(
    arg_text: str, spec: CommandSpec | None, label: str, raw: bool
) -> tuple[int | bytes, tuple[int, int] | None]:
    """An argument as typed, read as the command's table entry says -> (arg, (hi, lo) or None)."""
    kind = spec.arg if spec is not None else None
    if kind is Arg.INT or (kind is Arg.NONE and spec is not None and spec.int_optional):
        return _checked_int(arg_text, spec, raw), None
    if kind is Arg.TWO_BYTES:
        return _two_bytes_argument(arg_text, spec, raw)
    if kind is Arg.STR:
        if not raw:
            _refuse_c_escapes(arg_text, label)
        data = _text_bytes(arg_text)
        _check_str(data, spec, raw)
        return data, None
    if kind is Arg.NONE and not raw:
        raise ArgumentSyntaxError(f"{label} takes no argument (got {arg_text!r})")
    # raw: an unknown number, or an argument where the table says none
    return _raw_argument(arg_text, spec, raw)


def _argument(
    spec: CommandSpec | None, label: str, arg_text: str | None, data: bytes | None, raw: bool
) -> tuple[int | bytes | None, tuple[int, int] | None]:
    """The argument to send, from ``arg_text`` or ``data`` -> (arg, (hi, lo) or None)."""
    if arg_text is not None and data is not None:
        raise ArgumentSyntaxError("give either an argument or --bytes, not both")
    if data is not None:
        return _bytes_argument(data, spec, label, raw), None
    if arg_text is None:
        return _missing_argument(spec, label), None
    return _typed_argument(arg_text, spec, label, raw)


def _check_safety(
    number: int,
    spec: CommandSpec | None,
    arg: int | bytes | None,
    two: tuple[int, int] | None,
    *,
    allow_motion: bool,
    raw: bool,
) -> None:
    """Refuse an unsafe working value, a dangerous command, or motion not allowed."""
    if spec is not None and spec.working and isinstance(arg, int) and two is None and not raw:
        _check_working_value(spec, arg)
    if spec is not None and spec.danger and not raw:
        raise RefusedCommand(
            f"{spec.name} ({spec.number}) needs --raw: {spec.danger}",
            hint="add --raw if you really mean it",
        )
    if spec is not None and spec.moves_with(arg) and not allow_motion:
        raise RefusedCommand(
            f"{spec.name} ({spec.number}) can move the robot or enable its motors; "
            "nothing was sent",
            hint="add --allow-motion if the robot has room to move and someone is watching; "
            "STOP and E_STOP are always allowed",
        )
    if spec is None and not allow_motion:
        # ARIA alone knows commands outside this table that move something (RECENTERWHEELS
        # 120, the P2 arm's 72-81, SIM_SET_POSE 224) or cut power (POWER_PC 95)
        raise RefusedCommand(
            f"command number {number} is not in p2cfg's command table, so p2cfg cannot tell "
            "whether it moves the robot; nothing was sent",
            hint="add --allow-motion as well as --raw if the robot has room to move and "
            "someone is watching",
        )


def _encode(number: int, arg: int | bytes | None, nul: bool, label: str) -> bytes:
    """The whole frame for one command; what cannot be encoded is refused."""
    try:
        return encode_frame(encode_command(number, arg, nul=nul))
    except LocalProtocolError as exc:
        raise RefusedCommand(f"{label} cannot be encoded: {exc}") from exc


def prepare(
    token: str,
    arg_text: str | None = None,
    *,
    data: bytes | None = None,
    allow_motion: bool = False,
    raw: bool = False,
    nul: bool = False,
) -> Prepared:
    """Check and encode one command as typed.  Nothing is sent.

    ``token`` is a name or a number; ``arg_text`` the argument as typed (an
    integer, ``HI,LO`` for two-byte commands, text for string commands);
    ``data`` raw bytes for a string argument (``--bytes``).  Raises
    :class:`ArgumentSyntaxError` (exit 2) for what cannot be read and
    :class:`~p2cfg.errors.RefusedCommand` (exit 1) for what must not be sent:
    out of range, an unknown number without ``raw``, a motion command (or an
    unknown number, which may be one) without ``allow_motion``, a dangerous
    command without ``raw``.
    """
    number, spec = lookup(token)
    if spec is None and not raw:
        _refuse_unknown_number(number)
    label = spec.name if spec is not None else f"command {number}"
    arg, two = _argument(spec, label, arg_text, data, raw)
    _check_safety(number, spec, arg, two, allow_motion=allow_motion, raw=raw)
    nul = nul and isinstance(arg, bytes)
    return Prepared(number, spec, arg, nul, _encode(number, arg, nul, label), two)


def help_text(spec: CommandSpec) -> str:
    """Several lines about one command, for ``help NAME`` and ``command --list NAME``."""
    arg = {
        Arg.NONE: "none" + (" (an integer is accepted)" if spec.int_optional else ""),
        Arg.INT: "integer (-32767..32767)",
        Arg.STR: "string (length byte + bytes; text, or --bytes for binary)",
        Arg.TWO_BYTES: "two bytes, HI,LO (packed into an integer)",
    }[spec.arg]
    if spec.arg_range:
        arg += f", {spec.arg_range[0]}..{spec.arg_range[1]}"
    if spec.max_len:
        arg += f", at most {spec.max_len} bytes"
    if spec.default_arg is not None:
        arg += f"; sent as {spec.name} {spec.default_arg} when none is given"
    lines = [
        f"{spec.name} ({spec.number})" + (f"  aliases: {', '.join(spec.aliases)}"
                                          if spec.aliases else ""),
        f"  argument: {arg}",
        f"  meaning:  {spec.meaning}",
        f"  firmware: {spec.firmware}",
    ]
    if spec.stops:
        lines.append("  motion:   stops the robot; always allowed")
    elif spec.moves:
        lines.append(f"  motion:   moves the robot or a mechanism ({spec.motion.value}); "
                     "needs --allow-motion")
    if spec.working:
        lines.append(f"  working value: changes {', '.join(spec.working)} (RAM, not FLASH; "
                     "read back with CONFIG)")
    if spec.reply:
        lines.append(f"  reply:    {spec.reply} packet")
    if spec.danger:
        lines.append(f"  needs --raw: {spec.danger}")
    return "\n".join(lines)


def table_rows() -> list[tuple[str, str, str, str]]:
    """(number, name, argument kind, flags + meaning) for the whole table."""
    rows = []
    for spec in COMMANDS:
        flags = []
        if spec.moves:
            flags.append("MOTION")
        if spec.danger:
            flags.append("RAW")
        if spec.working:
            flags.append("working")
        text = (f"[{' '.join(flags)}] " if flags else "") + spec.meaning
        rows.append((str(spec.number), spec.name, spec.arg_kind, text))
    return rows
