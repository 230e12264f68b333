"""Hostile use of ``p2cfg doctor``: each test pins one problem an attack found (and its fix)."""

from __future__ import annotations

import json
from typing import Any

import pytest
from click.testing import CliRunner

import p2cfg.doctor as doctor
from p2cfg.cli import cli
from p2cfg.commandtable import BY_NUMBER
from p2cfg.doctor import FAIL, OK, WARN, Observation, SipSample
from p2cfg.doctor.checks import check_bumpers, check_sonar

SIM = "sim://p3dx-sh?clock=virtual"


def test_attack_doctor_01_seconds_nan_is_a_usage_error() -> None:
    """click's FloatRange lets nan through (every comparison is False): exit 2, as for 0 or inf."""
    result = CliRunner().invoke(cli, ["--port", SIM, "doctor", "--seconds", "nan", "-o", "json"])
    assert result.exit_code == 2, result.output
    doc = json.loads(result.stdout)
    assert doc["ok"] is False and doc["error"]["exit"] == 2


def test_attack_doctor_02_a_short_watch_does_not_make_a_healthy_link_slow() -> None:
    """0.2 s holds one or two SIPs at 10/s: one SIP is not "under half the rate"."""
    report = doctor.run(SIM, seconds=0.2)
    assert report.check("link").verdict == OK, report.check("link").summary


def _sonar_obs(seconds: float, seen: range) -> Observation:
    sips = [SipSample(round(0.1 * (i + 1), 4), {"flags": 0x1E},
                      tuple((d, 1000 + 10 * d + i) for d in seen))
            for i in range(int(seconds * 10))]
    return Observation(subclass="p3dx-sh", config={"SonarCycle": 40, "SipCycle": 100},
                       sips=sips, seconds=seconds, params={"": {"SonarNum": 8}})


def test_attack_doctor_03_a_disc_is_not_dead_before_it_could_fire_twice() -> None:
    """Disc interval 0.32 s (8 discs x 40 ms): in 0.4 s a healthy disc may have fired once,
    just before the watch began; it is judged dead only after two intervals (docs/doctor.md)."""
    short = check_sonar(_sonar_obs(0.4, range(7)))
    assert short.verdict != FAIL, short.summary
    assert "7" in short.summary
    long = check_sonar(_sonar_obs(1.0, range(7)))
    assert long.verdict == FAIL and "disc 7 never fired" in long.summary


def _bumper_obs(n: int) -> Observation:
    sips = [SipSample(round(0.1 * (i + 1), 4), {"stall_bumpers": 0x0200}) for i in range(n)]
    return Observation(subclass="p3dx-sh", config={"FrontBumps": 5, "RearBumps": 5,
                                                    "SipCycle": 100},
                       sips=sips, seconds=n / 10)


def test_attack_doctor_04_a_bumper_held_briefly_is_not_stuck() -> None:
    """A bumper bit held in the two SIPs of a 0.2 s watch was pressed, not proven stuck."""
    brief = check_bumpers(_bumper_obs(2))
    assert brief.verdict == WARN, brief.summary
    assert "stuck" not in brief.summary
    held = check_bumpers(_bumper_obs(10))
    assert held.verdict == FAIL and "stuck" in held.summary


def test_attack_doctor_05_no_config_means_no_run_at_an_unknown_speed(
        sent: list[tuple[int, Any]], monkeypatch: pytest.MonkeyPatch) -> None:
    """Without CONFIG the speed limit is unknown: it cannot be capped to the announced
    150 mm/s nor put back, so nothing moves and the motion checks say why."""
    import p2cfg.flash.push as push
    from p2cfg.errors import LinkTimeout

    def no_config(link: Any, info: Any, timeout: float) -> Any:
        raise LinkTimeout("no CONFIG packet")

    monkeypatch.setattr(push, "with_config", no_config)
    report = doctor.run(SIM, allow_motion=True)
    moving = [c for c in sent if c[0] in BY_NUMBER and BY_NUMBER[c[0]].moves_with(c[1])]
    assert moving == []
    for name in ("encoders", "stall-motion"):
        check = report.check(name)
        assert check.verdict == "not reported" and "CONFIG" in check.summary, check.summary


def test_attack_doctor_06_a_stale_retry_keeps_the_first_failure(
        monkeypatch: pytest.MonkeyPatch) -> None:
    """The retried handshake's first error is in the report, not only on stderr."""
    from p2cfg.doctor import collect
    from p2cfg.errors import HandshakeError
    from p2cfg.link import Link

    monkeypatch.setattr(collect, "STALE_WAIT", 0.01)
    real = Link.connect
    calls: list[int] = []

    def connect(self: Link) -> Any:
        calls.append(1)
        if len(calls) == 1:
            raise HandshakeError("checksum errors at 9600 baud: a noisy line")
        return real(self)

    monkeypatch.setattr(Link, "connect", connect)
    doc = doctor.run(SIM).as_dict()
    link = next(c for c in doc["checks"] if c["name"] == "link")
    assert link["verdict"] == WARN
    assert any("noisy line" in str(e["value"]) for e in link["evidence"]), link["evidence"]


def test_attack_doctor_07_an_image_of_another_robot_is_read_by_no_check() -> None:
    """Another robot's image (its Name differs) said "not compared", yet its BattConv 1 judged
    a 12 V P3-DX on 24 V thresholds, and its FrontBumps and Sonar1 were used as this robot's."""
    from p2cfg.doctor import diagnose

    sips = [SipSample(i / 10, {"battery": 130, "battery_x10": 130, "flags": 0x1E,
                               "stall_bumpers": 0}) for i in range(10)]
    obs = Observation(name="Rover", subclass="p3dx-sh", sips=sips, seconds=1.0,
                      config={"LowBattery": 115, "ShutdownVoltage": 105},
                      image={"Name": "Scout", "BattConv": 1, "FrontBumps": 5})
    checks = {c.name: c for c in diagnose(obs)}
    battery = checks["battery"]
    assert (battery.verdict, battery.summary) == (OK, "13.0 V on a 12 V system")
    assert not any(e.source == "FLASH image" for c in checks.values() for e in c.evidence)
    assert "of another robot" in checks["config"].summary


def test_attack_doctor_08_fleet_doctor_refuses_bad_seconds_before_any_robot(
        tmp_path: Any, sent: list[tuple[int, Any]]) -> None:
    """--seconds nan (or the API's seconds=-5) connected to every robot and called each one
    "fail", a health verdict for a usage error."""
    from p2cfg.doctor.fleet import fleet_doctor
    from p2cfg.errors import SettingError

    path = tmp_path / "fleet.yaml"
    path.write_text("kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Rover\n"
                    f"    port: \"{SIM}&name=Rover\"\n")
    result = CliRunner().invoke(cli, ["fleet", "doctor", str(path), "--seconds", "nan",
                                      "-o", "json"])
    assert result.exit_code == 2, result.output
    assert json.loads(result.stdout)["error"]["exit"] == 2
    with pytest.raises(SettingError, match="seconds=-5"):
        fleet_doctor(path, seconds=-5)
    assert sent == []


def test_attack_doctor_09_a_healthy_flags3_does_not_make_a_warning_a_failure() -> None:
    """FAULTFLAGS bit 7 (encoder degradation) is a warn; on an MTX robot whose FLAGS3 is
    healthy (bit 4 set: rotation loop on, nothing else) it was a fail."""
    from p2cfg.doctor.checks import check_faults

    sips = [SipSample(i / 10, {"fault_flags": 0x0080, "flags3": 0x10}) for i in range(10)]
    check = check_faults(Observation(subclass="pioneer-lx", sips=sips, seconds=1.0))
    assert (check.verdict, check.summary) == (WARN, "FAULTFLAGS bit 7: encoder degradation")
    bad = [SipSample(i / 10, {"fault_flags": 0x0080, "flags3": 0x12}) for i in range(10)]
    assert check_faults(Observation(sips=bad, seconds=1.0)).verdict == FAIL


def test_attack_doctor_10_a_link_lost_mid_run_is_reconnected_to_stop_and_restore(
        sent: list[tuple[int, Any]]) -> None:
    """The link drops while MOVE runs: doctor connected again to send E_STOP, STOP and the
    speed limit back where it differs (calibrate's recovery), instead of not even trying and
    leaving it to the watchdog; the CLI still exits 3 with one JSON document."""
    from p2cfg.errors import LinkError

    said: list[str] = []
    with pytest.raises(LinkError):
        doctor.run(SIM + "&fault=disconnect:motion", allow_motion=True, say=said.append)
    after = sent[sent.index((8, 200)) + 1:]
    opened = after.index((1, None))  # OPEN of the new connection
    tail = after[opened:]
    # (a new sim:// link is a fresh robot whose CONFIG already says TransVelMax 750: nothing
    # to push back; calibrate's push sends only what differs from the new CONFIG)
    assert (55, None) in tail and (29, None) in tail, after
    assert any("reconnected, stopped the robot" in s for s in said), said
    result = CliRunner().invoke(cli, ["--port", SIM + "&fault=disconnect:motion", "doctor",
                                      "--allow-motion", "-o", "json"])
    assert result.exit_code == 3 and json.loads(result.stdout)["ok"] is False


def test_attack_doctor_11_fleet_doctor_retries_a_stale_session_as_doctor_does(
        tmp_path: Any) -> None:
    """A controller that refuses the first connection (stale_close=1) was "unreachable" (exit 3)
    in fleet doctor, while p2cfg doctor closes, waits, retries and warns."""
    path = tmp_path / "fleet.yaml"
    path.write_text("kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Old\n"
                    f"    port: \"{SIM}&name=Old&stale_close=1\"\n")
    result = CliRunner().invoke(cli, ["fleet", "doctor", str(path), "-o", "json"])
    assert result.exit_code == 0, result.output
    robot = json.loads(result.stdout)["robots"][0]
    assert robot["state"] == WARN
    link = next(c for c in robot["doctor"]["checks"] if c["name"] == "link")
    assert link["verdict"] == WARN and "stale session" in link["summary"]


def test_attack_doctor_12_a_shutdown_temperature_of_0_is_no_threshold() -> None:
    """HighTemperatureShutdown 0 made 30 C a fail ("at or above 0 C") while the controller's own
    flags said not hot; 0 is "not set", as for the battery thresholds (and the simulator)."""
    report = doctor.run(SIM + "&HighTemperatureShutdown=0&temperature=30")
    check = report.check("temperature")
    assert (check.verdict, check.summary) == (OK, "30 C; no HighTemperatureShutdown to compare "
                                              "with, the controller's high-temperature flags are "
                                              "clear")
    hot = doctor.run(SIM + "&temperature=85").check("temperature")
    assert hot.verdict == FAIL


def test_attack_doctor_13_sigterm_during_the_run_stops_and_restores(
        sent: list[tuple[int, Any]], monkeypatch: pytest.MonkeyPatch) -> None:
    """SIGTERM while MOVE runs took the default way out (the process died): no E_STOP, STOP,
    speed limit or CLOSE.  It now takes Ctrl-C's way, as in calibrate: exit 143, one JSON
    document."""
    import os
    import signal

    from p2cfg.calibrate import Session

    def straight(self: Session, mm: int) -> Any:
        self.link.send(8, mm)  # MOVE goes out, then SIGTERM
        os.kill(os.getpid(), signal.SIGTERM)
        for _ in self.link.events(0.2):
            pass
        raise AssertionError("SIGTERM did not stop the run")

    monkeypatch.setattr(Session, "straight", straight)
    unhandled: list[int] = []
    previous = signal.signal(signal.SIGTERM, lambda n, _f: unhandled.append(n))  # not the default
    try:
        result = CliRunner().invoke(cli, ["--port", SIM, "doctor", "--allow-motion", "-o", "json"])
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert unhandled == []
    assert result.exit_code == 143, result.output
    assert json.loads(result.stdout)["error"]["code"] == "terminated"
    after = sent[sent.index((8, 200)):]
    assert (55, None) in after and (29, None) in after and (6, 750) in after, after
    assert after[-1][0] == 2  # CLOSE
