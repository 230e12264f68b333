"""Push plans: which commands, which signs, what is refused before anything is sent."""

from __future__ import annotations

import pytest

from p2cfg.errors import ParamFileError, RefusedCommand, SchemaError
from p2cfg.flash import cf_tool, plan_push, run_push, wanted_from_params
from p2cfg.sim.models import flash_defaults, model_spec

LIVE = flash_defaults(model_spec("p3dx-sh"), name="Rover")


def sends(wanted):
    plan = plan_push(wanted, LIVE)
    return [(s.name, s.command, s.arg, s.frame.hex(" ").upper()) for s in plan.to_send]


def test_signs_and_argument_encodings():
    assert sends({"TransAccel": 400, "TransDecel": 500, "RotAccel": 110, "RotDecel": 120,
                  "DriftFactor": -12, "TransVelMax": 900}) == [
        ("TransVelMax", 6, 900, "FA FB 06 06 3B 84 03 8A 3E"),
        ("RotAccel", 23, 110, "FA FB 06 17 3B 6E 00 85 3B"),
        ("RotDecel", 23, -120, "FA FB 06 17 1B 78 00 8F 1B"),
        ("TransAccel", 5, 400, "FA FB 06 05 3B 90 01 95 3C"),
        ("TransDecel", 5, -500, "FA FB 06 05 1B F4 01 F9 1C"),
        ("DriftFactor", 89, -12, "FA FB 06 59 1B 0C 00 65 1B"),
    ]


def test_only_differences_are_sent_and_statuses_are_planned():
    wanted = dict(LIVE, TransVelMax=900, Watchdog=1000, HostBaud=2)
    plan = plan_push(wanted, LIVE)
    status = {s.name: s.status or ("send" if s.sends else "") for s in plan.steps}
    assert status["TransVelMax"] == "send"
    assert status["Watchdog"] == "not-settable"
    assert status["HostBaud"] == "not-settable"  # never pushed: it moves the link's own baud
    assert status["RotVelMax"] == "unchanged"
    assert [s.name for s in plan.to_send] == ["TransVelMax"]


def test_absent_fields_are_not_sent():
    live = {k: v for k, v in LIVE.items() if k != "GyroRateLimit"}
    plan = plan_push({"GyroRateLimit": 50}, live)
    assert plan.to_send == [] and plan.steps[0].status == "absent"


@pytest.mark.parametrize("wanted,message", [
    ({"TransVelMax": 2201}, "above the robot's TransVelTop of 2200"),
    ({"RotAccel": 501}, "above the robot's RotAccelTop of 500"),
    ({"TransDecel": 2001}, "TransAccelTop of 2000"),
    ({"TicksMM": 0}, "TicksMM: 0 ticks/mm is below the minimum"),
    ({"RevCount": 40000}, "above the maximum of 32767"),
    ({"TransDecel": 0}, "below the minimum"),
    ({"Aux1Baud": 7}, "above the maximum of 4"),
    ({"LowBattery": 2000}, "above the maximum of 1000"),
    ({"LatAccel": 10}, "LatAccelTop of 0"),
])
def test_out_of_range_refuses_the_whole_push(wanted, message):
    wanted = dict(wanted, TransVelMax=wanted.get("TransVelMax", 900))
    with pytest.raises(RefusedCommand) as info:
        plan_push(wanted, LIVE)
    assert message in str(info.value)
    assert "nothing was sent" in str(info.value)


def test_ticksmm_equal_to_revcount_warns():
    plan = plan_push({"TicksMM": 16570}, dict(LIVE, RevCount=16570))
    assert any("RevCount" in w for w in plan.warnings)


def test_params_movement_as_aria_applies_it():
    data = {"kind": "robot-name", "name": "Rover", "Movement control parameters": {
        "TransVelMax": 900, "RotVelMax": 1, "TransAccel": 0, "TransDecel": 450, "RotAccel": -200,
        "RotDecel": 0.5}}
    wanted = wanted_from_params(data, "Rover.yaml")
    # ARIA's setRotAccel (and the other setters) ignore a value <= 0: -200 is never sent
    assert wanted.values == {"TransVelMax": 900, "TransDecel": 450}
    assert len(wanted.notes) == 4
    assert any("RotAccel -200" in n and "ignores" in n for n in wanted.notes)


def test_params_pid_zero_means_flash():
    # "if these are 0 the parameters from robot flash will be used" (ARIA's .p section comment)
    data = {"kind": "robot-type", "Movement control parameters": {"RotKP": 0, "TransKP": 30,
                                                                  "TransKI": -1}}
    wanted = wanted_from_params(data, "x.yaml")
    assert wanted.values == {"TransKP": 30}
    assert any("RotKP 0" in n for n in wanted.notes)


def test_lateral_velocity_limit_is_never_sent():
    # command 110 is LATVEL: it drives a Seekur sideways; it must never come out of a push
    live = flash_defaults(model_spec("seekur"), name="Skr")
    plan = plan_push({"LatVelMax": live["LatVelMax"] - 100, "LatAccel": live["LatAccel"] + 50}, live)
    assert [s.command for s in plan.to_send] == [113]
    step = next(s for s in plan.steps if s.name == "LatVelMax")
    assert step.status == "not-settable" and step.command is None


def test_plan_refuses_a_motion_command_even_if_the_schema_allows_it(monkeypatch):
    import dataclasses

    import p2cfg.flash.push as flash

    specs = dict(flash.field_specs())
    specs["TransVelMax"] = dataclasses.replace(specs["TransVelMax"], command=11,
                                               command_name="VEL")  # VEL drives the robot
    monkeypatch.setattr(flash, "field_specs", lambda: specs)
    with pytest.raises(SchemaError, match="VEL .*move"):
        plan_push({"TransVelMax": 900}, LIVE)


class FakeLink:
    """A connected link whose robot clamps SETV to 800 and ignores ROTKP."""

    def __init__(self, live):
        self.values = dict(live)
        self.sent = []

    def send(self, command, arg=None, *, nul=False):
        self.sent.append((command, arg))
        if command == 6:
            self.values["TransVelMax"] = min(arg, 800)
        elif command == 10:
            self.values["RotVelMax"] = arg

    def request_config(self, timeout):
        return dict(self.values)


def test_readback_says_whether_the_robot_ignored_or_altered_a_value():
    plan = plan_push({"TransVelMax": 900, "RotKP": 50, "RotVelMax": 120}, LIVE)
    link = FakeLink(LIVE)
    report = run_push(link, plan)
    assert not report.ok and report.verified
    steps = {s.name: s for s in report.steps}
    assert steps["RotVelMax"].status == "changed"
    clamped, ignored = steps["TransVelMax"], steps["RotKP"]
    assert clamped.status == ignored.status == "refused"
    assert clamped.readback == 800
    assert "800" in clamped.note and "not 900" in clamped.note and "clamp" in clamped.note
    assert ignored.readback == LIVE["RotKP"] and "kept" in ignored.note


@pytest.mark.parametrize("subclass,tool,not_tool", [
    ("p3dx-sh", "ARCOScf", "uARCScf"),
    ("powerbot-sh-uarcs", "uARCScf", "ARCOScf ("),
    ("patrolbot-sh", "uARCScf", "ARCOScf ("),  # PatrolBot runs uARCS (spec, firmware families)
    ("seekur", "not documented", "AROScf"),
    ("seekurjr", "not documented", "AROScf"),
    ("pioneer-lx", "not documented", "AROScf"),
    ("p2dx", "AROScf", "uARCScf"),
])
def test_cf_tool_names_only_what_is_known(subclass, tool, not_tool):
    text = cf_tool(subclass)
    assert tool in text and not_tool not in text


def test_params_settable_flags():
    data = {"kind": "robot-type", "Movement control parameters": {
        "SettableVelMaxes": False, "TransVelMax": 900, "SettableAccsDecs": False, "TransAccel": 400}}
    wanted = wanted_from_params(data, "x.yaml")
    assert wanted.values == {}
    assert any("SettableVelMaxes" in n for n in wanted.notes)
    with pytest.raises(ParamFileError):
        wanted_from_params({"kind": "robot-type", "Movement control parameters": {"TransVelMax": "x"}}, "x")


def test_values_to_enter_in_the_cf_tool_leave_out_read_only_fields():
    from p2cfg.flash import PushReport

    wanted = dict(LIVE, TransVelMax=900, Watchdog=1000, TransVelTop=1800, SerialNumber="X1",
                  FirmwareVersion="9.9")
    plan = plan_push(wanted, LIVE)
    report = run_push(None, plan, dry_run=True)
    assert isinstance(report, PushReport)
    assert [s.name for s in report.cf_values()] == ["Watchdog", "TransVelMax"]  # CONFIG order
    statuses = {s.name: s.status for s in report.steps}
    assert statuses["TransVelTop"] == statuses["SerialNumber"] == "not-settable"


def test_plan_refuses_a_decel_sent_with_the_accel_sign(monkeypatch):
    import dataclasses

    import p2cfg.flash.push as flash

    specs = dict(flash.field_specs())
    specs["TransDecel"] = dataclasses.replace(specs["TransDecel"], arg="positive")  # SETA +: accel
    monkeypatch.setattr(flash, "field_specs", lambda: specs)
    with pytest.raises(SchemaError, match="SETA .* does not change TransDecel"):
        plan_push({"TransDecel": 450}, LIVE)
