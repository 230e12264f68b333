"""Each check's verdicts on synthetic observations (the pure core: no robot, no clock)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest

from p2cfg.doctor import FAIL, NOT_REPORTED, OK, WARN, IoSample, LinkStats, Observation, SipSample
from p2cfg.doctor.checks import CHECK_FUNCTIONS, diagnose

HEALTHY_SIP = {"x": 0, "y": 0, "th": 0, "battery": 130, "stall_bumpers": 0, "flags": 0x1F,
               "battery_x10": 130, "charge_state": 0, "fault_flags": 0, "temperature": 35}
CONFIG = {"SipCycle": 100, "SonarCycle": 40, "LowBattery": 115, "ShutdownVoltage": 105,
          "StallVal": 400, "StallCount": 100, "FrontBumps": 5, "RearBumps": 5, "GyroType": 0,
          "HighTemperatureShutdown": 80, "TransVelTop": 2200, "RotVelTop": 500,
          "FrontSonar": 1, "RearSonar": 1}
PARAMS = {"General settings": {"MaxVelocity": 2200, "MaxRVelocity": 500},
          "Sonar parameters": {"SonarNum": 16, "SonarUnit": [{"index": i} for i in range(16)]}}


def sonar_round(k: int) -> tuple[tuple[int, int], ...]:
    return tuple((d, 1000 + 10 * d + (k % 3)) for d in range(16))


def observe(sip: dict[str, Any] | None = None, *, n: int = 10, config: dict[str, Any] | None = None,
            params: dict[str, Any] | None = None, **kw: Any) -> Observation:
    fields = {**HEALTHY_SIP, **(sip or {})}
    sips = [SipSample(i * 0.1, dict(fields), sonar_round(i)) for i in range(n)]
    base = dict(name="Rover", robot_class="Pioneer", subclass="p3dx-sh", port="sim://",
                config={**CONFIG, **(config or {})}, sips=sips, seconds=n * 0.1,
                params=PARAMS if params is None else params)
    base.update(kw)
    return Observation(**base)


def verdict(name: str, obs: Observation) -> str:
    return CHECK_FUNCTIONS[name](obs).verdict


def test_a_healthy_observation_passes_every_check() -> None:
    checks = diagnose(observe())
    assert {c.name: c.verdict for c in checks} == {n: OK for n in (
        "link", "battery", "motors", "estop", "stall", "bumpers", "sonar", "gyro", "temperature",
        "faults", "config")}


def test_every_check_says_not_reported_without_sips() -> None:
    obs = observe(n=0)
    for name in ("battery", "motors", "estop", "stall", "bumpers", "temperature", "faults"):
        assert verdict(name, obs) == NOT_REPORTED, name
    assert verdict("link", obs) == FAIL


# ---------------------------------------------------------------- link


def test_link_damage_and_stale_session_warn() -> None:
    assert verdict("link", observe(link=LinkStats(corrupt_frames=3))) == WARN
    assert verdict("link", observe(link=LinkStats(garbage_bytes=12))) == WARN
    check = CHECK_FUNCTIONS["link"](observe(link=LinkStats(stale_retry=True)))
    assert check.verdict == WARN and "stale session" in check.summary and "CLOSE" in check.summary


def test_link_slow_sips_warn() -> None:
    obs = observe()
    obs.sips = [SipSample(i * 0.5, dict(HEALTHY_SIP)) for i in range(4)]
    obs.seconds = 2.0
    check = CHECK_FUNCTIONS["link"](obs)
    assert check.verdict == WARN and "2.0/s" in check.summary


def test_link_big_packets_are_said_not_failed() -> None:
    check = CHECK_FUNCTIONS["link"](observe(link=LinkStats(config_count=0x89)))
    assert check.verdict == OK
    assert "128 bytes or more" in check.summary and "c746e1a" in check.hint
    small = CHECK_FUNCTIONS["link"](observe(link=LinkStats(config_count=100)))
    assert "128" not in small.summary


# ---------------------------------------------------------------- battery


@pytest.mark.parametrize(("x10", "expected"), [(130, OK), (115, WARN), (112, WARN), (105, FAIL),
                                               (90, FAIL)])
def test_battery_thresholds_from_config(x10: int, expected: str) -> None:
    assert verdict("battery", observe({"battery_x10": x10})) == expected


def test_battery_falls_back_to_battery_then_builtin() -> None:
    obs = observe({"battery_x10": 0, "battery": 112}, config={"LowBattery": 0, "ShutdownVoltage": 0})
    check = CHECK_FUNCTIONS["battery"](obs)
    assert check.verdict == WARN
    assert any(e.field == "BATTERY" and e.source == "LowBattery 115, built-in" for e in check.evidence)


def test_a_healthy_24v_powerbot_at_25_5_v_is_ok() -> None:
    """ROS p2os hard-codes 12 V thresholds; the real voltage is compared with doubled ones."""
    obs = observe({"battery_x10": 255, "battery": 127}, subclass="powerbot-sh")
    check = CHECK_FUNCTIONS["battery"](obs)
    assert check.verdict == OK
    assert check.summary == "25.5 V on a 24 V system"
    assert any("doubled for 24 V" in e.source for e in check.evidence)
    low = CHECK_FUNCTIONS["battery"](observe({"battery_x10": 225}, subclass="powerbot-sh"))
    assert low.verdict == WARN  # 22.5 V <= 23.0 V; a 12 V reading would call it fine


def test_battery_system_from_the_image_beats_the_subclass() -> None:
    obs = observe({"battery_x10": 0, "battery": 120}, subclass="p3dx-sh", image={"BattConv": 1})
    check = CHECK_FUNCTIONS["battery"](obs)
    assert check.summary.startswith("24.0 V on a 24 V system")
    assert any("BattConv 1, FLASH image" in str(e.source) for e in check.evidence)


def test_battery_undervoltage_fault_bit_fails() -> None:
    assert verdict("battery", observe({"fault_flags": 0x08})) == FAIL


def test_battery_not_reported_without_a_voltage() -> None:
    obs = observe()
    for s in obs.sips:
        del s.fields["battery"], s.fields["battery_x10"]
    assert verdict("battery", obs) == NOT_REPORTED


# ---------------------------------------------------------------- motors, estop, stall


def test_motors_and_estop_are_explained_together() -> None:
    obs = observe({"flags": 0x1E | 0x20})
    motors = CHECK_FUNCTIONS["motors"](obs)
    assert (motors.verdict, motors.summary) == (FAIL, "motors off because the e-stop is pressed")
    assert verdict("estop", obs) == FAIL
    assert verdict("motors", observe({"flags": 0x1E})) == OK  # off, no e-stop: normal at connect
    assert verdict("estop", observe({"flags": 0x1F | 0x40})) == FAIL


@pytest.mark.parametrize(("bits", "wheel"), [(0x0001, "left"), (0x0100, "right")])
def test_stall_at_rest_names_the_wheel(bits: int, wheel: str) -> None:
    check = CHECK_FUNCTIONS["stall"](observe({"stall_bumpers": bits}))
    assert check.verdict == FAIL and wheel in check.summary
    assert any(e.field == "StallVal" and e.value == 400 for e in check.evidence)


# ---------------------------------------------------------------- bumpers


def test_a_bumper_held_for_the_whole_watch_fails() -> None:
    check = CHECK_FUNCTIONS["bumpers"](observe({"stall_bumpers": 0x0400}))
    assert check.verdict == FAIL and "10 held for the whole watch" in check.summary
    assert "bits 9-15 front" in check.evidence[0].note


def test_a_bumper_pressed_at_times_warns() -> None:
    obs = observe()
    obs.sips[3].fields["stall_bumpers"] = 0x0200
    assert verdict("bumpers", obs) == WARN


def test_bumper_bits_beyond_the_fitted_count_fail() -> None:
    obs = observe(config={"FrontBumps": 2})
    obs.sips[0].fields["stall_bumpers"] = 0x2000  # bit 13: the fifth front segment
    check = CHECK_FUNCTIONS["bumpers"](obs)
    assert check.verdict == FAIL and "FrontBumps 2 says no bumper is fitted" in check.summary


def test_bumpers_cross_checked_against_the_raw_inputs() -> None:
    idle = [IoSample(0.0, front_bumps=0xFF, rear_bumps=0xFF, digin=0xFF)]
    inverted = CHECK_FUNCTIONS["bumpers"](observe({"stall_bumpers": 0x3E00}, io=idle,
                                                  image={"InvertBumps": 1}))
    assert "inverted polarity (InvertBumps 1)" in inverted.summary
    pressed = [IoSample(0.0, front_bumps=0xFD, rear_bumps=0xFF, digin=0xFF)]  # bit 1: SIP bit 9
    real = CHECK_FUNCTIONS["bumpers"](observe({"stall_bumpers": 0x0200}, io=pressed))
    assert "not the polarity" in real.summary


def test_moving_sips_do_not_count_as_rest() -> None:
    obs = observe()
    obs.sips = [SipSample(0.1 * i, {**HEALTHY_SIP, "stall_bumpers": 0x0200}, moving=True)
                for i in range(5)]
    assert verdict("bumpers", obs) == NOT_REPORTED


# ---------------------------------------------------------------- sonar


def _drop(obs: Observation, disc: int) -> Observation:
    obs.sips = [SipSample(s.t, s.fields, tuple(r for r in s.sonar if r[0] != disc)) for s in obs.sips]
    return obs


def test_a_disc_that_never_fires_fails() -> None:
    check = CHECK_FUNCTIONS["sonar"](_drop(observe(), 5))
    assert check.verdict == FAIL and "disc 5 never fired" in check.summary


def test_a_disc_missing_from_the_ping_sequence_is_said() -> None:
    obs = _drop(observe(image={"Sonar1": "12345678", "Sonar2": "1234578"}), 13)
    check = CHECK_FUNCTIONS["sonar"](obs)
    assert check.verdict == WARN and "13 not in the ping sequence" in check.summary


def test_a_disc_of_an_array_switched_off() -> None:
    obs = _drop(observe({"flags": 0x1F & ~0x04}), 9)
    check = CHECK_FUNCTIONS["sonar"](obs)
    assert check.verdict == WARN and "disc 9: the array is off" in check.summary


def test_every_array_off_warns() -> None:
    obs = observe({"flags": 0x01})
    obs.sips = [SipSample(s.t, s.fields) for s in obs.sips]
    assert CHECK_FUNCTIONS["sonar"](obs).summary == "every sonar array is off (FLAGS bits 1-4 clear)"


def test_stuck_and_maximum_range_discs_warn() -> None:
    obs = observe()
    obs.sips = [SipSample(s.t, s.fields, tuple((d, 5000 if d == 3 else 700 if d == 4 else r)
                                              for d, r in s.sonar)) for s in obs.sips]
    check = CHECK_FUNCTIONS["sonar"](obs)
    assert check.verdict == WARN
    assert "disc 3 always at maximum range" in check.summary
    assert "disc 4 the same reading throughout" in check.summary


def test_every_disc_at_maximum_range_warns() -> None:
    obs = observe()
    obs.sips = [SipSample(s.t, s.fields, tuple((d, 5000) for d, _ in s.sonar)) for s in obs.sips]
    check = CHECK_FUNCTIONS["sonar"](obs)
    assert check.verdict == WARN and check.summary.startswith("every disc always at maximum range")


def test_discs_beyond_sonarnum_and_unit_count_warn() -> None:
    params = {"Sonar parameters": {"SonarNum": 8, "SonarUnit": [{}] * 7}}
    check = CHECK_FUNCTIONS["sonar"](observe(params=params))
    assert check.verdict == WARN
    assert "7 SonarUnit entries for SonarNum 8" in check.summary
    assert "reported but the parameter file says SonarNum 8" in check.summary


def test_a_watch_too_short_is_not_reported() -> None:
    obs = _drop(observe(n=1), 2)
    obs.seconds = 0.1
    assert verdict("sonar", obs) == NOT_REPORTED


# ---------------------------------------------------------------- gyro, temperature, faults


def test_gyro_verdicts() -> None:
    assert verdict("gyro", observe(config={"GyroType": 2})) == OK
    check = CHECK_FUNCTIONS["gyro"](observe({"fault_flags": 0x10}, config={"GyroType": 2}))
    assert check.verdict == FAIL and "GYRO 1" in check.hint
    obs = observe(config={"GyroType": 3})
    for s in obs.sips:
        del s.fields["fault_flags"]
    assert verdict("gyro", obs) == NOT_REPORTED
    assert verdict("gyro", observe(config={"GyroType": 0}, image={"HasGyro": 2})) == WARN


@pytest.mark.parametrize(("sip", "expected"), [
    ({"temperature": 40}, OK), ({"temperature": 72}, WARN), ({"temperature": 80}, FAIL),
    ({"temperature": -128}, NOT_REPORTED), ({"flags": 0x1F | 0x800}, FAIL),
    ({"fault_flags": 0x02}, FAIL)])
def test_temperature_verdicts(sip: dict[str, int], expected: str) -> None:
    assert verdict("temperature", observe(sip)) == expected


def test_faults_are_decoded_by_name() -> None:
    check = CHECK_FUNCTIONS["faults"](observe({"fault_flags": 0x0200 | 0x0010}))
    assert check.verdict == FAIL and check.summary == "FAULTFLAGS bit 9: drive fault"
    assert verdict("faults", observe({"fault_flags": 0x0040})) == WARN  # balance needed
    flags3 = CHECK_FUNCTIONS["faults"](observe({"flags3": 0x04}))
    assert "silent e-stop" in flags3.summary and "rotation loop not enabled" in flags3.summary


# ---------------------------------------------------------------- config


def test_config_findings() -> None:
    capped = CHECK_FUNCTIONS["config"](observe(config={"TransVelTop": 1200}))
    assert capped.verdict == WARN and "MaxVelocity 2200" in capped.summary
    assert "ARIA silently caps" in capped.summary
    drifted = CHECK_FUNCTIONS["config"](observe(image={"StallVal": 300, "Name": "Rover"}))
    assert drifted.verdict == WARN and "StallVal" in drifted.summary
    missing = CHECK_FUNCTIONS["config"](observe(params_error="no parameter file for subclass 'zz'"))
    assert missing.verdict == FAIL
    rear = CHECK_FUNCTIONS["config"](observe(config={"RearSonar": 0}))
    assert rear.verdict == WARN and "RearSonar 0" in rear.summary


# ---------------------------------------------------------------- the real snapshot


SNAPSHOT = Path(__file__).parent / "data" / "patrolbot-snapshot.json"


def test_the_real_patrolbot_snapshot_decodes_as_the_spec_says() -> None:
    """flags 1029, stall value 4096, fault flags 0, charge state 3 (docked, float)."""
    snap = json.loads(SNAPSHOT.read_text())
    obs = Observation(name="patrolbot", robot_class="Pioneer", subclass=snap["subclass"],
                      config=snap["config"], seconds=1.0,  # the lab's idle reading, held 1 s
                      sips=[SipSample(i / 10, snap["sip"]) for i in range(10)],
                      params={"Sonar parameters": {"SonarNum": 16}})
    got = {c.name: c for c in diagnose(obs)}
    want = snap["findings"]
    for name in ("motors", "estop", "stall", "bumpers", "faults", "gyro", "temperature"):
        assert got[name].verdict == want[name], name
    assert got["motors"].summary == "motors enabled"
    assert "12 held for the whole watch" in got["bumpers"].summary  # second set: ARIA's front
    assert "GyroType 2 says a firmware gyro, HasGyro 0 says none" in got["gyro"].summary
    battery = got["battery"]
    assert "charging (float)" in battery.summary and "on the charger (power good)" in battery.summary
    assert battery.verdict == NOT_REPORTED  # no voltage in the snapshot


def test_damage_during_the_handshake_alone_is_not_a_finding() -> None:
    check = CHECK_FUNCTIONS["link"](observe(link=LinkStats(handshake_corrupt=4, handshake_garbage=90)))
    assert check.verdict == OK
    assert any(e.field == "handshake damage" for e in check.evidence)


def test_an_image_of_another_robot_is_not_compared() -> None:
    check = CHECK_FUNCTIONS["config"](observe(image={"Name": "Scout", "StallVal": 1}))
    assert check.verdict == WARN
    assert "of another robot (Name 'Scout', the robot is 'Rover'): not compared" in check.summary
    assert "StallVal" not in check.summary
    sub = CHECK_FUNCTIONS["config"](observe(image={"SubType": "amigo-sh"}))
    assert "SubType 'amigo-sh'" in sub.summary
