#!/usr/bin/env python3
"""Generate schemas/robot-type.schema.json and schemas/robot-name.schema.json.

Run by a developer, not by the tests or the package:

    python tools/gen_schemas.py ../shared/spec/aria-params-keys.json [--out schemas]

The input is the key catalog of ARIA's ArRobotParams (section, key, ARIA type,
default, bounds, ARIA's comment text, list fields, registration order).  The
output schemas carry, next to the JSON Schema keywords, the annotations the
ARIA importer/exporter in p2cfg.params needs:

* ``x-aria-order``   (top level: section order; per section: key order)
* ``x-aria-section`` (the section name), ``x-aria-comment`` (ARIA's comment text)
* ``x-aria-type``    (INT, DOUBLE, BOOL, STRING, CPPSTRING, FUNCTOR)
* ``x-aria-range``   ([min, max] ARIA enforces, null for an open end)
* ``x-aria-fields``  (list keys: YAML field names in ARIA's field order)
* ``x-unit``         (unit of the value, for people and for the YAML comments)
* ``x-pattern-message`` (what a ``pattern`` allows, in words, for validation messages)
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

INT32_MIN = -(2**31)
INT32_MAX = 2**31 - 1

# -- own-words descriptions and units, per key name ------------------------------------
# "{n}" is replaced by the instance number of templated sections.

DESCRIPTIONS: dict[str, str] = {
    "Class": "Family name of the robot as recorded in the file (ARIA does not use it to pick files).",
    "Subclass": "Robot model identifier; the parameter file is named after it.",
    "RobotRadius": "Radius of the circle that encloses the robot.",
    "RobotDiagonal": "Distance from the centre to the corner of the robot's octagonal outline.",
    "RobotWidth": "Overall width of the robot.",
    "RobotLength": "Overall length of the robot, front to back.",
    "RobotLengthFront": "Distance from the centre of rotation to the front edge; 0 means half of RobotLength.",
    "RobotLengthRear": "Distance from the centre of rotation to the rear edge; 0 means half of RobotLength.",
    "Holonomic": "Whether the robot can turn in place.",
    "MaxRVelocity": "Top rotational speed, used only when the robot sends no CONFIG packet.",
    "MaxVelocity": "Top forward speed, used only when the robot sends no CONFIG packet.",
    "MaxLatVelocity": "Top sideways speed, used only when the robot sends no CONFIG packet.",
    "HasMoveCommand": "Whether the firmware implements MOVE/HEAD itself (otherwise ARIA controls distance and heading).",
    "RequestIOPackets": "Ask the robot for IO packets after connecting.",
    "RequestEncoderPackets": "Ask the robot for encoder packets after connecting.",
    "SwitchToBaudRate": "Serial rate to switch to after connecting, if the robot allows it; 0 keeps the current rate.",
    "AngleConvFactor": "Radians per firmware heading unit.",
    "DistConvFactor": "Millimetres per firmware distance unit.",
    "VelConvFactor": "Millimetres per second per firmware velocity unit.",
    "RangeConvFactor": "Millimetres per firmware sonar range unit.",
    "DiffConvFactor": "Rotational speed per wheel-speed difference; only used when the firmware does not report rotational speed.",
    "Vel2Divisor": "Divisor applied to wheel speeds in VEL2 commands.",
    "GyroScaler": "Multiplier applied to raw gyro readings.",
    "TableSensingIR": "Whether upward-facing table-sensing IR sensors are fitted.",
    "NewTableSensingIR": "Whether table-sensing IR states arrive in the IO packet.",
    "FrontBumpers": "Whether a front bumper ring is fitted.",
    "NumFrontBumpers": "How many front bumper segments there are.",
    "RearBumpers": "Whether a rear bumper ring is fitted.",
    "NumRearBumpers": "How many rear bumper segments there are.",
    "IRNum": "How many IR sensors the robot has.",
    "IRUnit": "Position and type of each IR sensor, one entry per sensor.",
    "SettableVelMaxes": "Whether ARIA may send the velocity limits (TransVelMax, RotVelMax) to the robot.",
    "TransVelMax": "Forward speed limit ARIA sets; 0 or 1 means take it from the robot's FLASH.",
    "RotVelMax": "Rotational speed limit ARIA sets; 0 or 1 means take it from the robot's FLASH.",
    "SettableAccsDecs": "Whether ARIA may send acceleration and deceleration values to the robot.",
    "TransAccel": "Forward acceleration ARIA sets; 0 or 1 means take it from FLASH.",
    "TransDecel": "Forward deceleration ARIA sets; 0 or 1 means take it from FLASH.",
    "RotAccel": "Rotational acceleration ARIA sets; 0 or 1 means take it from FLASH.",
    "RotDecel": "Rotational deceleration ARIA sets; 0 or 1 means take it from FLASH.",
    "HasLatVel": "Whether the robot can move sideways.",
    "LatVelMax": "Sideways speed limit (ARIA reads TransVelMax instead: this value has no effect).",
    "LatAccel": "Sideways acceleration (ARIA reads TransAccel instead: this value has no effect).",
    "LatDecel": "Sideways deceleration (ARIA reads TransDecel instead: this value has no effect).",
    "GPSPX": "Forward offset of the GPS antenna from the robot centre.",
    "GPSPY": "Leftward offset of the GPS antenna from the robot centre.",
    "GPSType": "GPS receiver model, such as standard, novatel or trimble.",
    "GPSPort": "Serial port the GPS receiver is connected to.",
    "GPSBaud": "Serial rate of the GPS receiver.",
    "CompassType": "Compass source: robot (read through the microcontroller) or serialTCM (on a host serial port).",
    "CompassPort": "Host serial port of the compass, when CompassType is serialTCM.",
    "SonarNum": "How many sonar transducers the robot has (slots 0 to SonarNum-1).",
    "SonarUnit": "Position, heading and (on MTX boards) wiring of each sonar transducer, one entry per transducer.",
    "SonarAutoConnect": "Connect to sonar board {n} automatically at start-up.",
    "SonarBoardType": "Model of sonar board {n}.",
    "SonarBoardPortType": "Kind of port sonar board {n} is connected to.",
    "SonarBoardPort": "Port sonar board {n} is connected to.",
    "SonarBoardPowerOutput": "Power output that switches sonar board {n} on and off.",
    "SonarBaud": "Serial rate of sonar board {n}; 0 for the default.",
    "SonarDelay": "Delay between sonar firings on board {n}.",
    "SonarGain": "Default receiver gain of sonar board {n}.",
    "SonarDetectionThreshold": "Default echo detection threshold of sonar board {n}.",
    "SonarMaxRange": "Default maximum range of sonar board {n}.",
    "LaserAutoConnect": "Connect to laser {n} automatically at start-up.",
    "LaserX": "Forward offset of laser {n} from the centre of rotation (negative is behind).",
    "LaserY": "Leftward offset of laser {n} from the centre of rotation (negative is to the right).",
    "LaserTh": "Mounting angle of laser {n}, counter-clockwise positive.",
    "LaserZ": "Mounting height of laser {n} above the floor; 0 if not known.",
    "LaserIgnore": "Bearings whose readings laser {n} discards, separated by spaces; a-b gives a range.",
    "LaserFlipped": "Whether laser {n} is mounted upside down.",
    "LaserType": "Model of laser {n} (for example lms2xx, lms1XX, urg); empty if there is none.",
    "LaserPortType": "Kind of port laser {n} is connected to (serial, tcp, ...).",
    "LaserPort": "Port or address of laser {n}.",
    "LaserPowerOutput": "Power output that switches laser {n} on and off.",
    "LaserStartingBaudChoice": "Serial rate to try first when connecting to laser {n}; empty for the default.",
    "LaserAutoBaudChoice": "Whether to search for the serial rate of laser {n}; empty for the default.",
    "LaserPowerControlled": "Whether the serial port's control line switches the power of laser {n}.",
    "LaserMaxRange": "Shorter maximum range to use for laser {n}; 0 for the sensor's own.",
    "LaserCumulativeBufferSize": "Size of the cumulative reading buffer of laser {n}; 0 for the default.",
    "LaserStartDegrees": "First bearing laser {n} should scan (fractions allowed); empty for the default.",
    "LaserEndDegrees": "Last bearing laser {n} should scan (fractions allowed); empty for the default.",
    "LaserDegreesChoice": "Scan width choice of laser {n}; empty for the default.",
    "LaserIncrement": "Angle between readings of laser {n} (fractions allowed); empty for the default.",
    "LaserIncrementChoice": "Reading spacing choice of laser {n}; empty for the default.",
    "LaserUnitsChoice": "Range units choice of laser {n}; empty for the default.",
    "LaserReflectorBitsChoice": "Reflector bits choice of laser {n}; empty for the default.",
    "BatteryAutoConnect": "Connect to battery {n} automatically at start-up.",
    "BatteryType": "Model of battery {n}.",
    "BatteryPortType": "Kind of port battery {n} is connected to.",
    "BatteryPort": "Port battery {n} is connected to.",
    "BatteryBaud": "Serial rate of battery {n}; 0 for the default.",
    "LCDAutoConnect": "Connect to LCD {n} automatically at start-up.",
    "LCDDisconnectOnConnectFailure": "Treat LCD {n} as essential: restart the robot if talking to it fails.",
    "LCDType": "Model of LCD {n}.",
    "LCDPortType": "Kind of port LCD {n} is connected to.",
    "LCDPort": "Port LCD {n} is connected to.",
    "LCDPowerOutput": "Power output that switches LCD {n} on and off.",
    "LCDBaud": "Serial rate of LCD {n}; 0 for the default.",
    "PTZAutoConnect": "Connect to pan/tilt unit {n} by default.",
    "PTZType": "Model of pan/tilt unit {n} (for example vcc4, sony, vapix); unknown if there is none.",
    "PTZInverted": "Whether pan/tilt unit {n} is mounted upside down.",
    "PTZSerialPort": "Host serial port of pan/tilt unit {n}; none if it is not on one.",
    "PTZRobotAuxSerialPort": "Robot auxiliary serial port of pan/tilt unit {n}; -1 if it is not on one.",
    "PTZAddress": "Network address of pan/tilt unit {n}; none if it is not on the network.",
    "PTZTCPPort": "TCP port for HTTP control of pan/tilt unit {n}.",
    "PTZUsername": "User name for pan/tilt unit {n}, if it asks for one.",
    "PTZPassword": "Password for pan/tilt unit {n}, if it asks for one.",
    "VideoAutoConnect": "Connect to video device {n} by default.",
    "VideoType": "Kind of video device {n} (for example v4l, vapix); unknown if there is none.",
    "VideoInverted": "Whether images from video device {n} should be turned upside down.",
    "VideoWidth": "Image width wanted from video device {n}; -1 for the default.",
    "VideoHeight": "Image height wanted from video device {n}; -1 for the default.",
    "VideoDeviceIndex": "Index of video device {n}; -1 for the default.",
    "VideoDeviceName": "Name of video device {n}; takes precedence over the index.",
    "VideoChannel": "Input channel of video device {n}; -1 for the default.",
    "VideoAnalogSignalFormat": "Analog signal format (NTSC or PAL) of video device {n}; empty for the default.",
    "VideoAddress": "Network address of video device {n}; none if it is not on the network.",
    "VideoTCPPort": "TCP port for HTTP access to video device {n}.",
    "VideoUsername": "User name for video device {n}, if it asks for one.",
    "VideoPassword": "Password for video device {n}, if it asks for one.",
}

UNITS: dict[str, str] = {
    "RobotRadius": "mm",
    "RobotDiagonal": "mm",
    "RobotWidth": "mm",
    "RobotLength": "mm",
    "RobotLengthFront": "mm",
    "RobotLengthRear": "mm",
    "MaxRVelocity": "deg/s",
    "MaxVelocity": "mm/s",
    "MaxLatVelocity": "mm/s",
    "SwitchToBaudRate": "baud",
    "AngleConvFactor": "rad/unit",
    "DistConvFactor": "mm/unit",
    "VelConvFactor": "(mm/s)/unit",
    "RangeConvFactor": "mm/unit",
    "TransVelMax": "mm/s",
    "RotVelMax": "deg/s",
    "TransAccel": "mm/s^2",
    "TransDecel": "mm/s^2",
    "RotAccel": "deg/s^2",
    "RotDecel": "deg/s^2",
    "LatVelMax": "mm/s",
    "LatAccel": "mm/s^2",
    "LatDecel": "mm/s^2",
    "GPSPX": "mm",
    "GPSPY": "mm",
    "GPSBaud": "baud",
    "SonarBaud": "baud",
    "SonarDelay": "ms",
    "SonarMaxRange": "mm",
    "LaserX": "mm",
    "LaserY": "mm",
    "LaserTh": "deg",
    "LaserZ": "mm",
    "LaserIgnore": "deg",
    "LaserMaxRange": "mm",
    "LaserStartDegrees": "deg",
    "LaserEndDegrees": "deg",
    "LaserIncrement": "deg",
    "BatteryBaud": "baud",
    "LCDBaud": "baud",
}

# the largest robot size (mm): 100 m, what params plot draws (p2cfg.params.plot.MAX_MM);
# anything beyond is a broken file (1e23 typed by mistake), not a robot
MAX_SIZE_MM = 100_000

# Physical-sense bounds where ARIA gives none: (minimum, maximum, exclusive_minimum)
PHYSICAL: dict[str, tuple[float | None, float | None, bool]] = {
    "RobotRadius": (0, MAX_SIZE_MM, True),
    "RobotWidth": (0, MAX_SIZE_MM, True),
    "RobotLength": (0, MAX_SIZE_MM, True),
    "RobotDiagonal": (0, MAX_SIZE_MM, False),
    "RobotLengthFront": (0, MAX_SIZE_MM, False),
    "RobotLengthRear": (0, MAX_SIZE_MM, False),
    "MaxRVelocity": (0, None, False),
    "MaxVelocity": (0, None, False),
    "MaxLatVelocity": (0, None, False),
    "AngleConvFactor": (0, None, True),
    "DistConvFactor": (0, None, True),
    "VelConvFactor": (0, None, True),
    "RangeConvFactor": (0, None, True),
    "DiffConvFactor": (0, None, True),
    "Vel2Divisor": (0, None, True),
    "NumFrontBumpers": (0, 32, False),
    "NumRearBumpers": (0, 32, False),
    "IRNum": (0, 255, False),
    "SonarNum": (0, 255, False),
    "TransVelMax": (0, None, False),
    "RotVelMax": (0, None, False),
    "TransAccel": (0, None, False),
    "TransDecel": (0, None, False),
    "RotAccel": (0, None, False),
    "RotDecel": (0, None, False),
    "LatVelMax": (0, None, False),
    "LatAccel": (0, None, False),
    "LatDecel": (0, None, False),
    "GPSBaud": (0, None, False),
    "SonarBaud": (0, None, False),
    "BatteryBaud": (0, None, False),
    "LCDBaud": (0, None, False),
    "LaserMaxRange": (0, None, False),
    "LaserCumulativeBufferSize": (0, None, False),
    "PTZRobotAuxSerialPort": (-1, 3, False),
    "PTZTCPPort": (0, 65535, False),
    "VideoTCPPort": (0, 65535, False),
    "VideoWidth": (-1, None, False),
    "VideoHeight": (-1, None, False),
    "VideoDeviceIndex": (-1, None, False),
    "VideoChannel": (-1, None, False),
}

BAUD_ENUM = [0, 9600, 19200, 38400, 57600, 115200]

# ARIA strings: no ';' '#' or line breaks (a comment would cut them), no leading,
# trailing or doubled spaces (ARIA's tokenizer would normalise them), no backslash
# before a space (ARIA's tokenizer reads it as a plain space), printable ASCII.
# "(?!.*\n)": Python's "$" also matches before a final line break, ECMA's does not.
STRING_PATTERN = r'^(?!.*\n)(?!.*\\ )(?:[!-"$-:<-~]+(?: [!-"$-:<-~]+)*)?$'
#: what STRING_PATTERN means, for validation messages (x-pattern-message)
STRING_PATTERN_MESSAGE = (
    "an ARIA string holds printable ASCII only, without ';', '#' or line breaks (ARIA reads "
    "them as the start of a comment or the end of the line), leading, trailing or doubled "
    "spaces, or a backslash before a space (ARIA's reader would change them)")

# Robot names (file stems), as p2cfg.params.names.check_name refuses them: path
# separators and characters Windows forbids, control characters, invisible
# formatting characters (bidi overrides, zero-width, BOM), line/paragraph
# separators, surrogates, look-alike slashes, and Windows device names.
NAME_CHAR_REFUSED = (
    '/\\\\<>:"|?*'
    r"\u0000-\u001f\u007f-\u009f\u00ad\u0600-\u0605\u061c\u06dd\u070f\u180e"
    r"\u200b-\u200f\u2028-\u202e\u2044\u2060-\u2064\u2066-\u206f\u2215\u2216"
    r"\u29f5\u29f8\u29f9\ufe68\ufeff\uff0f\uff3c\ufff9-\ufffb\ud800-\udfff"
)
WINDOWS_DEVICE = (
    r"(?:[Cc][Oo][Nn]|[Pp][Rr][Nn]|[Aa][Uu][Xx]|[Nn][Uu][Ll]|[Cc][Oo][Nn][Ii][Nn]\$"
    r"|[Cc][Oo][Nn][Oo][Uu][Tt]\$|(?:[Cc][Oo][Mm]|[Ll][Pp][Tt])[1-9\u00b9\u00b2\u00b3]) *(?:\.|$)"
)
NAME_PATTERN = f"^(?!.*\\n)(?!{WINDOWS_DEVICE})[^{NAME_CHAR_REFUSED}]+$"
NAME_PATTERN_MESSAGE = (
    "a robot name is also a file name: no path separators, no characters Windows refuses in "
    "file names (< > : \" | ? *), no control or invisible characters, and not a Windows "
    "device name (CON, NUL, COM1, ...)")

SONAR_FIELDS = [
    ("index", "Sonar number (slot) this entry describes.", None),
    ("x", "Forward position of the transducer.", "mm"),
    ("y", "Leftward position of the transducer.", "mm"),
    ("th", "Heading of the transducer, counter-clockwise positive.", "deg"),
    ("mtxBoard", "MTX sonar board (SonarBoard_N) the transducer is wired to.", None),
    ("mtxBoardUnitPosition", "Position of the transducer on its MTX board.", None),
    ("mtxGain", "Receiver gain of this transducer on its MTX board.", None),
    ("mtxDetectionThreshold", "Echo detection threshold of this transducer.", None),
    ("mtxMaxRange", "Maximum range of this transducer.", "mm"),
    ("useForAutonomousDriving", "Whether this transducer is used for autonomous driving.", None),
]
IR_FIELDS = [
    ("index", "IR sensor number this entry describes.", None),
    ("irType", "Kind of IR sensor.", None),
    ("persistenceCycles", "Cycles a reading persists.", None),
    ("x", "Forward position of the sensor.", "mm"),
    ("y", "Leftward position of the sensor.", "mm"),
]


def slug(section: str) -> str:
    return "section-" + re.sub(r"[^a-z0-9]+", "-", section.lower()).strip("-")


def int_schema(lo: int | None = None, hi: int | None = None) -> dict:
    return {
        "type": "integer",
        "minimum": INT32_MIN if lo is None else lo,
        "maximum": INT32_MAX if hi is None else hi,
    }


def sonar_unit_def() -> dict:
    props: dict[str, dict] = {}
    bounds = {
        "index": (0, 255),
        "x": (None, None),
        "y": (None, None),
        "th": (-360, 360),
        "mtxBoard": (1, 255),
        "mtxBoardUnitPosition": (1, 255),
        "mtxGain": (0, 31),
        "mtxDetectionThreshold": (0, 65535),
        "mtxMaxRange": (0, 4335),
    }
    for name, desc, unit in SONAR_FIELDS:
        if name == "useForAutonomousDriving":
            prop = {"type": "boolean"}
        else:
            prop = int_schema(*bounds[name])
        prop["description"] = desc
        if unit:
            prop["x-unit"] = unit
        props[name] = prop
    mtx = [n for n, _, _ in SONAR_FIELDS[4:]]
    return {
        "type": "object",
        "description": "One sonar transducer: classic form {index, x, y, th}, or MTX form with all six mtx* fields as well.",
        "required": ["index", "x", "y", "th"],
        "properties": props,
        "dependentRequired": {name: [m for m in mtx if m != name] for name in mtx},
        "additionalProperties": False,
        "x-aria-fields": [n for n, _, _ in SONAR_FIELDS],
    }


def ir_unit_def() -> dict:
    props: dict[str, dict] = {}
    bounds = {
        "index": (0, 255),
        "irType": (0, None),
        "persistenceCycles": (0, None),
        "x": (None, None),
        "y": (None, None),
    }
    for name, desc, unit in IR_FIELDS:
        prop = int_schema(*bounds[name])
        prop["description"] = desc
        if unit:
            prop["x-unit"] = unit
        props[name] = prop
    return {
        "type": "object",
        "description": "One IR sensor.",
        "required": [n for n, _, _ in IR_FIELDS],
        "properties": props,
        "additionalProperties": False,
        "x-aria-fields": [n for n, _, _ in IR_FIELDS],
    }


def key_schema(entry: dict) -> dict:
    name = entry["key"]
    atype = entry["aria_type"]
    instance = entry.get("instance")
    desc = DESCRIPTIONS[name].replace("{n}", str(instance if instance is not None else 1))
    lo, hi = entry.get("min"), entry.get("max")
    schema: dict = {}
    if atype == "INT":
        plo, phi, _excl = PHYSICAL.get(name, (None, None, False))
        schema = int_schema(
            int(lo) if lo is not None else (int(plo) if plo is not None else None),
            int(hi) if hi is not None else (int(phi) if phi is not None else None),
        )
        if name == "SwitchToBaudRate":
            schema = {"type": "integer", "enum": BAUD_ENUM}
    elif atype == "DOUBLE":
        schema = {"type": "number"}
        plo, phi, excl = PHYSICAL.get(name, (None, None, False))
        if lo is not None:
            schema["minimum"] = lo
        elif plo is not None:
            schema["exclusiveMinimum" if excl else "minimum"] = plo
        if hi is not None:
            schema["maximum"] = hi
        elif phi is not None:
            schema["maximum"] = phi
    elif atype == "BOOL":
        schema = {"type": "boolean"}
    elif atype in ("STRING", "CPPSTRING"):
        schema = {"type": "string", "pattern": STRING_PATTERN, "x-pattern-message": STRING_PATTERN_MESSAGE}
        if atype == "STRING":
            # ARIA keeps the value in a char[N] buffer and rejects N-1 characters or more
            schema["maxLength"] = int(entry["max_length"]) - 1
    elif atype == "FUNCTOR":
        item = "sonar-unit" if name == "SonarUnit" else "ir-unit"
        schema = {
            "type": "array",
            "items": {"$ref": f"#/$defs/{item}"},
            "uniqueItems": True,
            "maxItems": 256,
            # ARIA keeps one unit per number (a map): a repeated index overwrites the earlier one
            "x-unique-by": "index",
        }
    else:  # pragma: no cover - the catalog has only these types
        raise SystemExit(f"unknown ARIA type {atype} for {name}")
    schema["description"] = desc
    if name in UNITS:
        schema["x-unit"] = UNITS[name]
    schema["x-aria-type"] = atype
    schema["x-aria-comment"] = entry["description"]
    if lo is not None or hi is not None:
        schema["x-aria-range"] = [lo, hi]
    if atype != "FUNCTOR" and entry.get("default") is not None:
        schema["default"] = entry["default"]
    return schema


def build(catalog: list[dict]) -> tuple[dict, dict]:
    catalog = sorted(catalog, key=lambda e: e["order"])
    sections: dict[str, dict] = {}
    for entry in catalog:
        sec = sections.setdefault(
            entry["section"],
            {
                "type": "object",
                "x-aria-section": entry["section"],
                "x-aria-comment": entry.get("section_comment"),
                "x-aria-order": [],
                "properties": {},
                "additionalProperties": False,
            },
        )
        sec["x-aria-order"].append(entry["key"])
        sec["properties"][entry["key"]] = key_schema(entry)
    order = list(sections)
    defs: dict[str, dict] = {}
    for name, sec in sections.items():
        if sec["x-aria-comment"] is None:
            del sec["x-aria-comment"]
        sec["description"] = f"ARIA section '{name}'."
        defs[slug(name)] = sec
    defs["sonar-unit"] = sonar_unit_def()
    defs["ir-unit"] = ir_unit_def()

    def required_keys(name: str) -> list[str]:
        return [k for k, v in sections[name]["properties"].items() if v["x-aria-type"] != "FUNCTOR"]

    common = {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "type": "object",
        "additionalProperties": False,
        "x-aria-order": order,
        "x-aria-header-comment": "Robot parameter file",
        "x-aria-config-version": "2.0",
    }
    type_schema = {
        **{k: common[k] for k in ("$schema",)},
        "$id": "urn:p2cfg:schema:robot-type",
        "title": "p2cfg robot type parameters",
        "description": (
            "All ARIA robot parameters of one robot type (the YAML form of an ARIA params/<subclass>.p file). "
            "Generated by tools/gen_schemas.py; see docs/params-format.md."
        ),
        **{k: v for k, v in common.items() if k != "$schema"},
        "required": ["kind", *order],
        "properties": {
            "kind": {"const": "robot-type", "description": "File kind: a robot type."},
            **{
                name: {"$ref": f"#/$defs/{slug(name)}", "required": required_keys(name)}
                for name in order
            },
        },
        "$defs": defs,
    }
    name_schema = {
        "$schema": common["$schema"],
        "$id": "urn:p2cfg:schema:robot-name",
        "title": "p2cfg robot name parameters (per-robot overrides)",
        "description": (
            "ARIA robot parameters for one robot by name, applied on top of its type: any subset of sections "
            "and keys (the YAML form of an ARIA params/<name>.p file). Generated by tools/gen_schemas.py; "
            "see docs/params-format.md."
        ),
        **{k: v for k, v in common.items() if k != "$schema"},
        "required": ["kind", "name"],
        "properties": {
            "kind": {
                "const": "robot-name",
                "description": "File kind: overrides for one robot by name.",
            },
            "name": {
                "type": "string",
                "minLength": 1,
                "maxLength": 128,
                "pattern": NAME_PATTERN,
                "x-pattern-message": NAME_PATTERN_MESSAGE,
                "not": {"enum": [".", "..", "\uff0e", "\uff0e\uff0e", "\u2024", "\u2025", "\ufe52", "\ufe52\ufe52"]},
                "description": "The robot's name exactly as the robot reports it (case matters).",
            },
            **{name: {"$ref": f"#/$defs/{slug(name)}"} for name in order},
        },
        "$defs": defs,
    }
    return type_schema, name_schema


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("catalog", help="path to aria-params-keys.json")
    parser.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "schemas"))
    args = parser.parse_args(argv)
    catalog = json.loads(Path(args.catalog).read_text(encoding="utf-8"))
    missing = sorted({e["key"] for e in catalog} - set(DESCRIPTIONS))
    if missing:
        print(f"gen_schemas: no description for {missing}", file=sys.stderr)
        return 1
    type_schema, name_schema = build(catalog)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for fname, schema in (
        ("robot-type.schema.json", type_schema),
        ("robot-name.schema.json", name_schema),
    ):
        text = json.dumps(schema, indent=1, ensure_ascii=True) + "\n"
        (out / fname).write_text(text, encoding="utf-8")
        print(f"wrote {out / fname} ({len(text)} bytes)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
