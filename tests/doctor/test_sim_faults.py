"""Each of the simulator's health faults is found by the check the issue names, end to end
(``sim://...?OPTION``, through a real link; the options are p2cfg/sim/health.py's)."""

from __future__ import annotations

import pytest

import p2cfg.doctor as doctor
from p2cfg.doctor import CHECKS, FAIL, NOT_REPORTED, OK, WARN

SIM = "sim://{model}?clock=virtual{query}"

#: (model, query, check, verdict, words of its summary)
FAULTS = [
    ("p3dx-sh", "battery=10.4", "battery", FAIL, "at or below the shutdown voltage 11.0 V"),
    ("p3dx-sh", "battery=10.4", "battery", FAIL, "undervoltage shutdown (FAULTFLAGS bit 3)"),
    ("p3dx-sh", "battery=11.3", "battery", WARN, "11.3 V: at or below the low-battery warning"),
    ("powerbot-sh", "battery=22.5", "battery", WARN, "22.5 V: at or below the low-battery warning 23.0 V"),
    ("p3dx-sh", "estop=1", "estop", FAIL, "the e-stop is pressed"),
    ("p3dx-sh", "estop=1", "motors", FAIL, "motors off because the e-stop is pressed"),
    ("p3dx-sh", "stall=left", "stall", FAIL, "the left wheel reports a stall at rest"),
    ("p3dx-sh", "stall=right", "stall", FAIL, "the right wheel reports a stall at rest"),
    ("patrolbot-sh", "bumpers=1000", "bumpers", FAIL, "bit 12 held for the whole watch"),
    ("patrolbot-sh", "bumpers=1000", "bumpers", FAIL, "the front raw inputs read triggered too: "
     "the switch or its wiring, not the polarity"),
    ("p3dx-sh", "bumpers=0400", "bumpers", FAIL, "front bumper bit 10 set where FrontBumps 0 says"),
    ("patrolbot-sh", "invert_bumps=1", "bumpers", FAIL, "raw inputs read idle where the SIP says "
     "pressed: inverted polarity"),
    ("p3dx-sh", "sonar_dead=3,9", "sonar", FAIL, "discs 3,9 never fired"),
    ("p3dx-sh", "sonar_stuck=5", "sonar", WARN, "disc 5 the same reading throughout"),
    ("p3dx-sh", "open_space=1", "sonar", WARN, "every disc always at maximum range"),
    ("p3dx-sh", "gyro_fault=1&GyroType=2", "gyro", FAIL, "gyro fault"),
    ("p3dx-sh", "gyro_fault=1&GyroType=1", "gyro", FAIL, "client-side gyro (GyroType 1): no gyro "
     "packets"),
    ("p3dx-sh", "temperature=75", "temperature", WARN, "75 C: within 10 C"),
    ("p3dx-sh", "temperature=90", "temperature", FAIL, "high temperature"),
    ("p3dx-sh", "faultflags=0200", "faults", FAIL, "FAULTFLAGS bit 9: drive fault"),
    ("p3dx-sh", "faultflags=0080", "faults", WARN, "FAULTFLAGS bit 7: encoder degradation"),
    ("p3dx-sh", "stale_close=1", "link", WARN, "stale session"),
]


@pytest.mark.parametrize(("model", "query", "check", "verdict", "words"), FAULTS,
                         ids=[f"{m}-{q}-{c}" for m, q, c, _, _ in FAULTS])
def test_each_fault_is_found_by_its_check(model: str, query: str, check: str, verdict: str,
                                          words: str) -> None:
    report = doctor.run(SIM.format(model=model, query="&" + query), timeout=3)
    found = report.check(check)
    assert (found.verdict, words in found.summary) == (verdict, True), found
    others = [c.name for c in report.checks
              if c.verdict in (WARN, FAIL) and c.name != check and not _related(query, c.name)]
    assert others == []


def _related(query: str, name: str) -> bool:
    """The checks a fault also shows in (explained together, as the issue asks)."""
    return (query.startswith("estop") and name in ("motors", "estop")
            or query.startswith("temperature=9") and name == "temperature"
            or query.startswith(("bumpers", "invert")) and name == "bumpers")


@pytest.mark.parametrize("model", ["p3dx-sh", "p3at-sh", "amigo-sh", "powerbot-sh", "peoplebot-sh",
                                   "patrolbot-sh", "pioneer-lx"])
def test_a_healthy_default_sim_passes_every_check(model: str) -> None:
    report = doctor.run(SIM.format(model=model, query=""))
    assert [c.name for c in report.checks] == list(CHECKS)
    bad = {c.name: c.summary for c in report.checks if c.verdict in (WARN, FAIL)}
    assert bad == {}
    assert report.check("battery").verdict == OK


def test_a_healthy_24v_powerbot_is_ok_at_25_5_v() -> None:
    report = doctor.run(SIM.format(model="powerbot-sh", query="&battery=25.5"))
    battery = report.check("battery")
    assert (battery.verdict, battery.summary) == (OK, "25.5 V on a 24 V system")


def test_big_packets_are_named_by_the_link_check() -> None:
    big = doctor.run(SIM.format(model="p3dx-sh", query="&big_packets=1")).check("link")
    small = doctor.run(SIM.format(model="p3dx-sh", query="&big_packets=0")).check("link")
    assert big.verdict == small.verdict == OK
    assert "some ARIA builds reject packets of 128 bytes or more" in big.summary
    assert "128" not in small.summary
    assert any(e.field == "CONFIG packet size" and e.value < 128 for e in small.evidence)


def test_the_raw_bumper_bits_come_from_the_iopac() -> None:
    report = doctor.run(SIM.format(model="patrolbot-sh", query=""))
    evidence = {e.field: e.value for e in report.check("bumpers").evidence}
    assert evidence["IOpac FRONTBUMPS/REARBUMPS (raw, idle high)"] != "not reported"


def test_temperature_is_reported_when_the_robot_sends_one() -> None:
    report = doctor.run(SIM.format(model="p3dx-sh", query="&temperature=40"))
    assert report.check("temperature").verdict == OK
    assert doctor.run(SIM.format(model="p3dx-sh", query="")).check("temperature").verdict == NOT_REPORTED


@pytest.mark.parametrize("wheel", ["left", "right"])
def test_a_dead_encoder_is_found_with_allow_motion(wheel: str) -> None:
    report = doctor.run(SIM.format(model="p3dx-sh", query=f"&encoder_dead={wheel}"),
                        allow_motion=True)
    encoders = report.check("encoders")
    assert encoders.verdict == FAIL and f"the {wheel} encoder did not count" in encoders.summary


def test_a_client_side_gyro_is_asked_for_its_packets() -> None:
    report = doctor.run(SIM.format(model="p3dx-sh", query="&GyroType=1"))
    gyro = report.check("gyro")
    assert gyro.verdict == OK and "gyro packets" in gyro.summary


def test_a_stale_session_over_tcp_is_closed_waited_for_and_retried() -> None:
    """``p2cfg sim --stale-close`` on TCP: the first connection is refused until CLOSE and the
    close loop; doctor says so and checks the robot."""
    from p2cfg.sim.health import Health
    from p2cfg.sim.robot import SimRobot
    from p2cfg.sim.server import ServerThread, SimServer

    server = SimServer()
    host, port = server.add_tcp(SimRobot("p3dx-sh", health=Health(stale_close=True)), "127.0.0.1", 0)
    said: list[str] = []
    with ServerThread(server):
        report = doctor.run(f"socket://{host}:{port}", timeout=1.5, seconds=1, say=said.append)
    assert any("a stale session? sending CLOSE" in s for s in said)
    link = report.check("link")
    assert link.verdict == WARN and "stale session" in link.summary
    assert report.check("battery").verdict == OK


def test_checksum_errors_while_watching_are_a_link_warning() -> None:
    report = doctor.run(SIM.format(model="p3dx-sh", query="&fault=badchecksum:0.5"))
    link = report.check("link")
    assert link.verdict == WARN and "checksum errors in" in link.summary
    rate = next(e.value for e in link.evidence if e.field == "checksum errors/s")
    assert rate > 0


def test_a_robot_without_config_is_checked_with_built_in_thresholds() -> None:
    """Old PSOS firmware sends no CONFIG: what needs it is not reported, the rest is checked."""
    report = doctor.run(SIM.format(model="p3dx-sh", query="&fault=ignore:CONFIG"))
    assert report.check("config").verdict == NOT_REPORTED
    assert report.check("gyro").verdict == NOT_REPORTED
    battery = report.check("battery")
    assert battery.verdict == OK
    assert any(e.source == "LowBattery 115, built-in" for e in battery.evidence)
    assert report.sips >= 8 and report.ok
