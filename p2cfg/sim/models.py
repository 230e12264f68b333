"""Robot models for the simulator: identity and FLASH values from a subclass name.

The built-in table (:data:`MODELS`) covers every robot type ARIA ships a
parameter file for; its numbers (top speeds, sonar count, bumper segments,
whether HOSTBAUD switching is supported) were taken from those files once and
are kept here as data, so nothing reads reference material at run time.  When
p2cfg's own ``params/<subclass>.yaml`` exists, its ``MaxVelocity``,
``MaxRVelocity`` and ``MaxLatVelocity`` win over the table.

The other FLASH values are simulator defaults chosen to look like an ARCOS
controller while making it obvious that this is a simulator: serial number
``SIM0001``, firmware ``SIM-1.0``, name ``p2cfg-sim``.

A FLASH image file (:func:`load_flash_image`) is YAML mapping CONFIG field
names (:data:`p2cfg.protocol.CONFIG_FIELD_NAMES`) to values, either flat or
under a top-level ``flash:`` key (``kind: flash-image``, optional
``identity: {name, class, subclass}``).
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import LookupFailed, ParamFileError, SettingError

Value = int | str

DEFAULT_MODEL = "p3dx-sh"
DEFAULT_NAME = "p2cfg-sim"
DEFAULT_SERIAL = "SIM0001"
FIRMWARE_VERSION = "SIM-1.0"

#: HOSTBAUD / AUXnBAUD index -> bits per second (ArCommands.h)
BAUD_RATES: tuple[int, ...] = (9600, 19200, 38400, 57600, 115200)


def baud_index(rate: int) -> int | None:
    """The HOSTBAUD index of a rate, or None if the controller has no such index."""
    try:
        return BAUD_RATES.index(int(rate))
    except ValueError:
        return None


@dataclass(frozen=True)
class ModelSpec:
    """What the simulator needs to know about one robot type."""

    subclass: str
    robot_class: str
    max_vel: int  # mm/s  -> TransVelTop
    max_rvel: int  # deg/s -> RotVelTop
    max_lat_vel: int  # mm/s  -> LatVelTop
    sonar_num: int
    front_bumps: int
    rear_bumps: int
    baud_switch: bool  # ResetBaud 2 (HOSTBAUD supported); False for Pioneer 1 PSOS
    source: str = "built-in table"

    @property
    def four_motors(self) -> bool:
        """Skid-steer ATs (the obsolete "4MOTS" CONFIG byte)."""
        return "at" in self.subclass.split("-")[0][2:] or self.subclass.startswith("pionat")


def _m(subclass: str, cls: str, vel: int, rvel: int, lat: int, sonar: int, fb: int, rb: int,
       baud_switch: bool) -> tuple[str, ModelSpec]:
    return subclass.lower(), ModelSpec(subclass, cls, vel, rvel, lat, sonar, fb, rb, baud_switch)


#: subclass (lower case) -> ModelSpec, one per ARIA robot type
MODELS: dict[str, ModelSpec] = dict((
    _m("amigo-sh-tim3xx", "Pioneer", 1000, 300, 0, 8, 0, 0, True),
    _m("amigo-sh", "Pioneer", 1000, 300, 0, 8, 0, 0, True),
    _m("amigo", "Pioneer", 1000, 300, 0, 8, 0, 0, True),
    _m("mt400", "Pioneer", 2200, 500, 0, 16, 6, 6, True),
    _m("p2at", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p2at8+", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p2at8", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p2ce", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p2d8+", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p2d8", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p2de", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p2df", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p2dx", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p2it", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p2pb", "Pioneer", 2200, 500, 0, 24, 5, 5, True),
    _m("p2pp", "Pioneer", 2200, 500, 0, 24, 5, 5, True),
    _m("p3at-sh-lms1xx", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p3at-sh-lms500", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p3at-sh", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p3at", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p3atiw-sh", "Pioneer", 1200, 300, 0, 16, 0, 0, True),
    _m("p3dx-sh-lms1xx", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p3dx-sh-lms500", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p3dx-sh", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("p3dx", "Pioneer", 2200, 500, 0, 16, 0, 0, True),
    _m("patrolbot-sh", "Pioneer", 2200, 500, 0, 16, 6, 6, True),
    _m("peoplebot-sh-lms1xx", "Pioneer", 2200, 500, 0, 32, 5, 5, True),
    _m("peoplebot-sh-lms500", "Pioneer", 2200, 500, 0, 32, 5, 5, True),
    _m("peoplebot-sh", "Pioneer", 2200, 500, 0, 32, 5, 5, True),
    _m("perfpb+", "Pioneer", 2200, 500, 0, 32, 5, 5, True),
    _m("perfpb", "Pioneer", 2200, 500, 0, 32, 5, 5, True),
    _m("pion1m", "Pioneer", 400, 100, 0, 7, 0, 0, False),
    _m("pion1x", "Pioneer", 400, 100, 0, 7, 0, 0, False),
    _m("pionat", "Pioneer", 500, 100, 0, 7, 0, 0, False),
    _m("pioneer-lx-ld", "MTX", 2500, 180, 0, 4, 3, 3, True),
    _m("pioneer-lx", "MTX", 2500, 180, 0, 4, 3, 3, True),
    _m("powerbot-sh-lms500", "Pioneer", 2000, 360, 0, 32, 7, 5, True),
    _m("powerbot-sh-uarcs", "Pioneer", 2000, 360, 0, 16, 7, 5, True),
    _m("powerbot-sh", "Pioneer", 2000, 360, 0, 32, 7, 5, True),
    _m("powerbot", "Pioneer", 2000, 360, 0, 32, 7, 5, True),
    _m("psos1m", "Pioneer", 400, 100, 0, 7, 0, 0, False),
    _m("psos1x", "Pioneer", 400, 100, 0, 7, 0, 0, False),
    _m("psos43m", "Pioneer", 400, 100, 0, 7, 0, 0, False),
    _m("researchPB-lms500", "Pioneer", 2200, 500, 0, 16, 6, 6, True),
    _m("researchPB", "Pioneer", 2200, 500, 0, 16, 6, 6, True),
    _m("seekur", "Pioneer", 2200, 190, 2200, 0, 5, 3, True),
    _m("seekurjr", "Pioneer", 1200, 80, 0, 0, 4, 4, True),
    _m("wheelchair-sh", "Pioneer", 2000, 360, 0, 0, 4, 3, True),))

#: aliases ARIA knows for some subclasses
ALIASES = {"marc_devel": "pioneer-lx", "lx": "pioneer-lx", "lynx": "pioneer-lx",
           "amigo-sh-tim5xx": "amigo-sh-tim3xx"}


def known_models() -> list[str]:
    return sorted(spec.subclass for spec in MODELS.values())


def _from_params_file(spec: ModelSpec) -> ModelSpec:
    """Override the table's top speeds from p2cfg's params/<subclass>.yaml, if present."""
    try:
        from p2cfg.resources import default_params_dir

        path = default_params_dir() / f"{spec.subclass}.yaml"
        if not path.is_file():
            path = default_params_dir() / f"{spec.subclass.lower()}.yaml"
            if not path.is_file():
                return spec
        from p2cfg.yamlio import read_yaml

        doc = read_yaml(path)
    except Exception:  # noqa: BLE001 - the table is a complete fallback
        return spec
    if not isinstance(doc.data, dict):
        return spec
    found: dict[str, Any] = {}
    for section in doc.data.values():
        if isinstance(section, dict):
            for key in ("MaxVelocity", "MaxRVelocity", "MaxLatVelocity", "SonarNum"):
                value = section.get(key)
                if isinstance(value, (int, float)) and not isinstance(value, bool) and key not in found:
                    found[key] = int(value)
    if not found:
        return spec
    return ModelSpec(
        spec.subclass, spec.robot_class,
        found.get("MaxVelocity", spec.max_vel), found.get("MaxRVelocity", spec.max_rvel),
        found.get("MaxLatVelocity", spec.max_lat_vel), found.get("SonarNum", spec.sonar_num),
        spec.front_bumps, spec.rear_bumps, spec.baud_switch, source=str(path),
    )


def model_spec(model: str) -> ModelSpec:
    """The spec of a robot subclass (case-insensitive).  Unknown -> LookupFailed."""
    key = (model or DEFAULT_MODEL).strip().lower()
    key = ALIASES.get(key, key)
    spec = MODELS.get(key)
    if spec is None:
        raise LookupFailed(
            f"unknown simulator model {model!r}; known models: {', '.join(known_models())}",
            hint="give a robot subclass such as p3dx-sh, p3at-sh, amigo-sh or powerbot-sh",
        )
    return _from_params_file(spec)


def flash_defaults(spec: ModelSpec, *, name: str = DEFAULT_NAME,
                   serial: str = DEFAULT_SERIAL) -> dict[str, Value]:
    """All 67 CONFIG fields as the simulated controller's FLASH holds them."""
    sonar = spec.sonar_num
    lat = spec.max_lat_vel
    values: dict[str, Value] = {
        "Type": spec.robot_class,
        "SubType": spec.subclass,
        "SerialNumber": serial,
        "FourMotors": 1 if spec.four_motors else 0,
        "RotVelTop": spec.max_rvel,
        "TransVelTop": spec.max_vel,
        "RotAccelTop": 500,
        "TransAccelTop": 2000,
        "PwmMax": 1000,
        "Name": name,
        "SipCycle": 100,
        "HostBaud": 0,
        "Aux1Baud": 0,
        "HasGripper": 0,
        "FrontSonar": 1 if sonar > 0 else 0,
        "RearSonar": 1 if sonar > 8 else 0,
        "LowBattery": 115,
        "RevCount": 16570,
        "Watchdog": 2000,
        "NormalMPacs": 0,
        "StallVal": 400,
        "StallCount": 100,
        "JoyVel": min(400, spec.max_vel),
        "JoyRotVel": min(50, spec.max_rvel),
        "RotVelMax": min(100, spec.max_rvel),
        "TransVelMax": min(750, spec.max_vel),
        "RotAccel": 100,
        "RotDecel": 100,
        "RotKP": 40,
        "RotKV": 20,
        "RotKI": 0,
        "TransAccel": 300,
        "TransDecel": 300,
        "TransKP": 30,
        "TransKV": 20,
        "TransKI": 0,
        "FrontBumps": spec.front_bumps,
        "RearBumps": spec.rear_bumps,
        "HasCharger": 0,
        "SonarCycle": 40,
        "ResetBaud": 2 if spec.baud_switch else 0,
        "GyroType": 0,
        "DriftFactor": 0,
        "Aux2Baud": 0,
        "Aux3Baud": 0,
        "TicksMM": 128,
        "ShutdownVoltage": 110,
        "FirmwareVersion": FIRMWARE_VERSION,
        "GyroCW": 0,
        "GyroCCW": 0,
        "KinematicsDelay": 0,
        "LatVelTop": lat,
        "LatAccelTop": 2000 if lat else 0,
        "LatVelMax": min(750, lat),
        "LatAccel": 300 if lat else 0,
        "LatDecel": 300 if lat else 0,
        "PowerbotChargeThreshold": 0,
        "PDBPort": 0,
        "GyroRateLimit": 0,
        "HighTemperatureShutdown": 80,
        "PowerBits": 0,
        "BatteryType": 0,
        "StateOfChargeLow": 0,
        "StateOfChargeShutdown": 0,
        "FirmwareBootloaderVersion": FIRMWARE_VERSION,
        "ConfigFlags": 0,
        "GyroFWVersion": 0,
    }
    return values


# ---------------------------------------------------------------- value checking

_RANGES = {"u8": (0, 0xFF), "s8": (-0x80, 0x7F), "u16": (0, 0xFFFF), "s16": (-0x8000, 0x7FFF),
           "u32": (0, 0xFFFFFFFF)}


def field_name(key: str) -> str | None:
    """The CONFIG field called ``key`` (case-insensitive), or None."""
    from p2cfg.protocol import CONFIG_FIELD_NAMES

    lowered = key.lower()
    for name in CONFIG_FIELD_NAMES:
        if name.lower() == lowered:
            return name
    return None


def coerce_field(name: str, value: Any) -> Value:
    """Check and convert one CONFIG field value (SettingError when it does not fit)."""
    from p2cfg.protocol import CONFIG_FIELD_TYPES

    kind = CONFIG_FIELD_TYPES[name]
    if kind == "str":
        text = str(value)
        if "\x00" in text or not text.isascii():
            raise SettingError(f"{name}: {text!r} must be ASCII text without NUL")
        return text
    if isinstance(value, bool):
        value = int(value)
    if isinstance(value, str):
        try:
            value = int(value.strip(), 0)
        except ValueError:
            raise SettingError(f"{name}: {value!r} is not an integer") from None
    if not isinstance(value, int):
        raise SettingError(f"{name}: {value!r} is not an integer")
    lo, hi = _RANGES[kind]
    if not lo <= value <= hi:
        raise SettingError(f"{name}: {value} does not fit a {kind} field ({lo}..{hi})")
    return value


def apply_overrides(values: dict[str, Value], overrides: dict[str, Any]) -> dict[str, Value]:
    """``values`` with ``overrides`` (CONFIG field names, any case) applied."""
    from p2cfg.protocol import CONFIG_FIELD_NAMES

    out = dict(values)
    for key, value in overrides.items():
        name = field_name(key)
        if name is None:
            raise SettingError(
                f"unknown CONFIG field {key!r}",
                hint="CONFIG fields: " + ", ".join(CONFIG_FIELD_NAMES),
            )
        out[name] = coerce_field(name, value)
    return out


# ---------------------------------------------------------------- FLASH image files


@dataclass
class FlashImage:
    """What a FLASH image file says: CONFIG values and (optionally) identity."""

    values: dict[str, Value] = field(default_factory=dict)
    name: str | None = None
    robot_class: str | None = None
    subclass: str | None = None
    path: str = ""


def load_flash_image(path: str | os.PathLike[str]) -> FlashImage:
    """Read a FLASH image file (YAML, or a vendor ``.rop`` file).  Problems raise ParamFileError.

    Accepted forms (the final format is defined elsewhere; both are read here)::

        # flat
        TransVelMax: 900
        Name: Rover

        # wrapped
        kind: flash-image
        identity: {name: Rover, class: Pioneer, subclass: p3dx-sh}
        flash:
          TransVelMax: 900
    """
    from p2cfg.flash.rop import is_rop
    from p2cfg.yamlio import read_yaml

    where = str(path)
    if is_rop(path):
        return _flash_from_rop(path)
    doc = read_yaml(path)
    if not doc.ok or not isinstance(doc.data, dict):
        first = next((p for p in doc.problems if p.severity == "error"), None)
        if first is not None:
            raise ParamFileError(first.message, path=where, line=first.line, column=first.column)
        raise ParamFileError("not a FLASH image (expected a mapping)", path=where)
    data: dict[str, Any] = doc.data
    image = FlashImage(path=where)
    if "flash" in data or "kind" in data or "identity" in data:
        kind = data.get("kind", "flash-image")
        if kind != "flash-image":
            raise ParamFileError(f"kind is {kind!r}, expected 'flash-image'", path=where)
        flash = data.get("flash", {})
        if not isinstance(flash, dict):
            raise ParamFileError("'flash' must be a mapping of CONFIG field names to values",
                                 path=where)
        identity = data.get("identity") or {}
        if not isinstance(identity, dict):
            raise ParamFileError("'identity' must be a mapping (name, class, subclass)", path=where)
        for key in identity:
            if key not in ("name", "class", "subclass"):
                raise ParamFileError(f"identity: unknown key {key!r} (name, class, subclass)",
                                     path=where)
        image.name = _opt_str(identity.get("name"), "identity.name", where)
        image.robot_class = _opt_str(identity.get("class"), "identity.class", where)
        image.subclass = _opt_str(identity.get("subclass"), "identity.subclass", where)
        # rop: holds what a .rop has beyond CONFIG (robot convert writes it); the simulator,
        # like a controller's CONFIG, has no use for it, as for a .rop file's FLASH-only keys
        extra = set(data) - {"kind", "flash", "identity", "format", "version", "source",
                             "comment", "rop"}
        if not isinstance(data.get("rop", {}), dict):
            raise ParamFileError("'rop' must be a mapping (values, comments), as robot convert "
                                 "writes it", path=where)
        if extra:
            raise ParamFileError(f"unknown top-level keys: {', '.join(sorted(extra))}", path=where)
    else:
        flash = data
    try:
        image.values = apply_overrides({}, flash)
    except SettingError as exc:
        raise ParamFileError(str(exc), path=where, hint=exc.hint) from exc
    return image


def _flash_from_rop(path: str | os.PathLike[str]) -> FlashImage:
    """A vendor ``.rop`` file as the simulator's FLASH: the keys CONFIG carries."""
    from p2cfg.flash.rop import read_valid, wanted_from_rop

    values, _notes = wanted_from_rop(read_valid(path))
    try:
        image_values = apply_overrides({}, values)
    except SettingError as exc:
        raise ParamFileError(str(exc), path=str(path), hint=exc.hint) from exc
    return FlashImage(values=image_values, path=str(path))


def _opt_str(value: Any, what: str, where: str) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str):
        raise ParamFileError(f"{what} must be a string", path=where)
    return value
