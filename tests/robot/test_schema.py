"""The FLASH image schema agrees with the protocol core and is self-consistent."""

from __future__ import annotations

import json

import jsonschema
import pytest

from p2cfg.flash import field_specs, image_schema
from p2cfg.protocol import CONFIG_FIELDS, Command
from p2cfg.resources import schemas_dir

WIRE_RANGES = {"u8": (0, 255), "s8": (-128, 127), "u16": (0, 65535), "s16": (-32768, 32767),
               "u32": (0, 2**32 - 1)}


def test_schema_is_valid_draft_2020_12():
    data = json.loads((schemas_dir() / "flash-image.schema.json").read_text())
    assert data["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    jsonschema.Draft202012Validator.check_schema(data)


def test_fields_and_wire_types_agree_with_the_protocol():
    specs = field_specs()
    assert [(s.name, s.wire) for s in specs.values()] == list(CONFIG_FIELDS)
    assert [s.index for s in specs.values()] == list(range(1, 68))
    assert image_schema()["x-config-order"] == [n for n, _ in CONFIG_FIELDS]
    flash = image_schema()["properties"]["flash"]
    assert list(flash["properties"]) == [n for n, _ in CONFIG_FIELDS]
    assert flash["additionalProperties"] is False


@pytest.mark.parametrize("name,wire", CONFIG_FIELDS)
def test_ranges_fit_the_wire_width(name, wire):
    spec = field_specs()[name]
    if wire == "str":
        assert spec.max_length is not None and spec.max_length <= 199
        return
    lo, hi = WIRE_RANGES[wire]
    assert lo <= spec.minimum <= spec.maximum <= hi
    assert spec.group in dict(image_schema()["x-groups"])


EXPECTED_COMMANDS = {
    "TransAccel": (5, "positive"), "TransDecel": (5, "negative"),
    "RotAccel": (23, "positive"), "RotDecel": (23, "negative"),
    "TransVelMax": (6, "positive"), "RotVelMax": (10, "positive"),
    "RotKP": (82, "positive"), "RotKV": (83, "positive"), "RotKI": (84, "positive"),
    "TransKP": (85, "positive"), "TransKV": (86, "positive"), "TransKI": (87, "positive"),
    "RevCount": (88, "positive"), "DriftFactor": (89, "signed"), "TicksMM": (93, "positive"),
    "SonarCycle": (48, "positive"), "Aux1Baud": (51, "positive"), "Aux2Baud": (52, "positive"),
    "Aux3Baud": (53, "positive"), "GyroCW": (38, "positive"), "GyroCCW": (39, "positive"),
    "LowBattery": (54, "positive"), "GyroRateLimit": (25, "positive"),
    "LatAccel": (113, "positive"), "LatDecel": (113, "negative"),
}


def test_settable_fields_and_their_commands():
    specs = field_specs()
    settable = {n: (s.command, s.arg) for n, s in specs.items() if s.settable}
    assert settable == EXPECTED_COMMANDS
    for name, spec in specs.items():
        if spec.settable:
            assert Command(spec.command).name == spec.command_name, name
            assert spec.push_minimum is not None and spec.push_maximum is not None
            assert spec.push_maximum <= 32767  # the int argument's limit
            assert spec.minimum <= spec.push_minimum <= spec.push_maximum <= spec.maximum
            if spec.top:
                assert specs[spec.top].read_only
        else:
            assert spec.arg is None


def test_hostbaud_is_not_pushed_and_identity_is_read_only():
    specs = field_specs()
    assert not specs["HostBaud"].settable and specs["HostBaud"].command == 50
    assert "baud" in specs["HostBaud"].not_settable.lower()
    for name in ("Type", "SubType", "SerialNumber", "FirmwareVersion", "TransVelTop", "RotVelTop",
                 "TransAccelTop", "RotAccelTop", "LatVelTop", "LatAccelTop"):
        assert specs[name].read_only and not specs[name].settable
    assert specs["Name"].max_length == 19
    assert specs["DriftFactor"].push_minimum < 0  # signed


def test_firmware_eras():
    specs = field_specs()
    assert specs["ShutdownVoltage"].firmware == "all"
    assert specs["FirmwareVersion"].firmware.startswith("newer ARCOS")
    assert specs["PDBPort"].firmware.startswith("very recent")
    assert specs["GyroFWVersion"].firmware.startswith("very recent")


def test_push_commands_never_move_the_robot_or_touch_the_link():
    """Every command a push may send is a change-working-value command in the command table."""
    from p2cfg.commandtable import BY_NUMBER

    for name, spec in field_specs().items():
        if not spec.settable:
            continue
        cmd = BY_NUMBER[spec.command]
        assert cmd.name == spec.command_name, name
        assert not cmd.moves and not cmd.danger, (name, cmd.name)
        assert name in cmd.working, (name, cmd.name)


def test_lateral_velocity_limit_is_not_pushed():
    # command 110 is ARIA's LATVEL ("sets the lateral velocity": it drives a Seekur sideways);
    # ARIA's SETLATV, the max lateral velocity, has no command number ("not available yet")
    spec = field_specs()["LatVelMax"]
    assert not spec.settable and spec.command is None and spec.arg is None
    assert "LATVEL" in spec.not_settable and "sideways" in spec.not_settable


def test_reported_values_whose_meaning_is_unknown_validate():
    from p2cfg.flash import image_problems

    # CONFIG byte 4: ARIA skips it, AMR calls it the P2OS AT flag, its meaning on ARCOS is unknown
    assert image_problems({"kind": "flash-image", "flash": {"FourMotors": 2}}) == []


def test_units_claim_only_what_is_known():
    # StallCount: ARIA says 10 ms units, the manual and AMRISim say ms
    spec = field_specs()["StallCount"]
    assert spec.unit is None
    assert "10 ms" in spec.description and "ms" in spec.description


def test_grouped_names_lists_every_group_in_order_and_each_given_field_once():
    from p2cfg.flash import grouped_names, groups

    specs = field_specs()
    values = {name: 0 for name in list(specs)[::3]}
    values["NotAField"] = 1
    grouped = grouped_names(values)
    assert [(gid, title) for gid, title, _ in grouped] == groups()
    listed = [name for _, _, names in grouped for name in names]
    assert sorted(listed) == sorted(n for n in values if n in specs)
    for gid, _, names in grouped:
        assert names == [n for n in specs if n in values and specs[n].group == gid]
