"""``p2cfg doctor`` end to end on the simulator: exact output, JSON, exit codes, no motion."""

from __future__ import annotations

import json
from typing import Any

import pytest
from click.testing import CliRunner

import p2cfg.doctor as doctor
from p2cfg.cli import cli
from p2cfg.commandtable import BY_NUMBER
from p2cfg.doctor import CHECKS, FAIL, WARN

SIM = "sim://p3dx-sh?clock=virtual"


def invoke(*args: str, port: str = SIM) -> Any:
    return CliRunner().invoke(cli, ["--port", port, "doctor", *args])


def test_a_healthy_default_sim_passes_every_check() -> None:
    result = invoke()
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert [line.split()[0] for line in lines[:-1]] == list(CHECKS)
    report = doctor.run(SIM)
    assert not [c.name for c in report.checks if c.verdict in (WARN, FAIL)]
    assert report.ok and report.exit_code() == 0


def test_exact_text_of_a_failing_robot() -> None:
    result = invoke(port=SIM + "&ShutdownVoltage=140")
    assert result.exit_code == 1, result.output
    assert result.stdout.splitlines() == [
        "link         ok           10 SIPs at 10.0/s; CONFIG of 159 bytes: fine for the robot, but "
        "some ARIA builds reject packets of 128 bytes or more",
        "battery      fail         13.0 V: at or below the shutdown voltage 14.0 V",
        "    battery system 12 V (subclass p3dx-sh, built-in)",
        "    BATTERYX10 13.0 V (threshold warn 11.5 V, LowBattery 115, CONFIG)",
        "    BATTERYX10 13.0 V (threshold fail 14.0 V, ShutdownVoltage 140, CONFIG)",
        "    FAULTFLAGS bit 3 (undervoltage shutdown) 0 (SIP)",
        "    CHARGESTATE 0 (not charging)",
        "    STATEOFCHARGE 0 % (SIP)",
        "    hint: charge the battery now; the controller shuts the PC down at this voltage",
        "motors       ok           motors off, no e-stop (ENABLE or the motors button turns them on; "
        "doctor sends none)",
        "estop        ok           not pressed",
        "stall        ok           no wheel stalled at rest",
        "bumpers      ok           no bumper pressed at rest",
        "sonar        ok           16 of 16 discs fired",
        "gyro         ok           no gyro (GyroType 0)",
        "temperature  not reported TEMPERATURE -127 (no sensor)",
        "faults       ok           no fault bits set",
        "config       ok           the parameter file and CONFIG agree",
        "p2cfg-sim (p3dx-sh) on sim://p3dx-sh?clock=virtual&ShutdownVoltage=140: 9 ok, 0 warn, "
        "1 fail, 1 not reported (1.0 s, 10 SIPs)",
    ]


def test_json_is_one_document_also_on_failure() -> None:
    result = invoke("-o", "json", port=SIM + "&ShutdownVoltage=140&TransVelTop=1500")
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    assert doc["ok"] is False
    assert doc["error"] == {"code": "unhealthy", "message": "failed: battery", "exit": 1}
    checks = {c["name"]: c for c in doc["checks"]}
    assert list(checks) == list(CHECKS)
    assert checks["config"]["verdict"] == "warn"
    battery = checks["battery"]
    assert battery["verdict"] == "fail"
    assert {"field": "BATTERYX10", "value": "13.0 V", "threshold": "fail 14.0 V",
            "source": "ShutdownVoltage 140, CONFIG", "note": None} in battery["evidence"]
    assert doc["robot"]["subclass"] == "p3dx-sh" and doc["counts"]["fail"] == 1


def test_github_annotations() -> None:
    result = invoke("--format", "github", port=SIM + "&ShutdownVoltage=140")
    assert result.exit_code == 1
    errors = [line for line in result.stdout.splitlines() if line.startswith("::")]
    assert len(errors) == 1
    assert errors[0].startswith("::error title=doctor battery::p2cfg-sim: battery: 13.0 V: at or "
                                "below the shutdown voltage 14.0 V; battery system 12 V")


def test_an_unreachable_robot_exits_3_with_a_json_document() -> None:
    result = invoke("-o", "json", port="socket://127.0.0.1:1")
    assert result.exit_code == 3
    doc = json.loads(result.stdout)
    assert doc["ok"] is False and doc["error"]["exit"] == 3
    assert doc["error"]["code"] == "port-open-error"


def test_seconds_sets_the_watch() -> None:
    report = doctor.run(SIM, seconds=2.5)
    assert 2.4 <= report.seconds <= 2.7 and report.sips >= 20
    with pytest.raises(doctor_errors().SettingError):
        doctor.run(SIM, seconds=0)


def doctor_errors() -> Any:
    import p2cfg.errors

    return p2cfg.errors


@pytest.mark.parametrize("extra", ["", "&GyroType=1", "&stale_close=1", "&estop=1&stall=left"])
def test_no_motion_command_is_sent_without_allow_motion(sent: list[tuple[int, Any]],
                                                         extra: str) -> None:
    result = invoke(port=SIM + extra)
    assert result.exit_code in (0, 1), result.output
    assert sent, "the recorder saw nothing"
    moving = [(n, a) for n, a in sent if n in BY_NUMBER and BY_NUMBER[n].moves_with(a)]
    assert moving == []
    names = {BY_NUMBER[n].name for n, _ in sent if n in BY_NUMBER}
    assert "IOREQUEST" in names and "CLOSE" in names


def test_the_guard_refuses_a_motion_command() -> None:
    from p2cfg.doctor.collect import _guarded
    from p2cfg.errors import RefusedCommand

    class Nothing:
        def send(self, *_: Any) -> None:
            raise AssertionError("sent")

    with pytest.raises(RefusedCommand):
        _guarded(Nothing(), 11, 100)  # VEL 100


def test_an_image_shows_working_values_changed_this_session(tmp_path: Any) -> None:
    import p2cfg

    image = tmp_path / "Rover.flash.yaml"
    with p2cfg.connect("sim://p3dx-sh?StallVal=300&clock=virtual") as robot:
        robot.pull(str(image))
    result = invoke("--image", str(image))
    assert result.exit_code == 0, result.output
    config = next(line for line in result.stdout.splitlines() if line.startswith("config"))
    assert config.split()[1] == "warn" and "StallVal" in config


def test_a_missing_image_is_refused_before_connecting(sent: list[tuple[int, Any]]) -> None:
    result = invoke("--image", "/nonexistent/x.flash.yaml")
    assert result.exit_code == 1
    assert sent == []


def test_a_stale_session_is_closed_waited_for_and_retried(monkeypatch: pytest.MonkeyPatch) -> None:
    from p2cfg.doctor import collect
    from p2cfg.errors import HandshakeError
    from p2cfg.link import Link

    monkeypatch.setattr(collect, "STALE_WAIT", 0.01)
    real = Link.connect
    calls: list[int] = []

    def connect(self: Link) -> Any:
        calls.append(1)
        if len(calls) == 1:
            raise HandshakeError("no robot connection: handshake failed; received: SIPs")
        return real(self)

    monkeypatch.setattr(Link, "connect", connect)
    said: list[str] = []
    report = doctor.run(SIM, say=said.append)
    assert len(calls) == 2
    assert any("stale session" in s and "sending CLOSE" in s for s in said)
    link = report.check("link")
    assert link.verdict == WARN and "stale session" in link.summary


def test_the_api_returns_the_checks_the_cli_prints() -> None:
    import p2cfg

    port = SIM + "&battery=11.2&sonar_dead=4"
    with p2cfg.connect(port) as robot:
        api = robot.doctor(seconds=1)
    cli_doc = json.loads(invoke("-o", "json", "--seconds", "1", port=port).stdout)
    assert [(c.name, c.verdict, c.summary) for c in api.checks] == [
        (c["name"], c["verdict"], c["summary"]) for c in cli_doc["checks"]]


def test_the_default_watch_lets_every_disc_fire_twice() -> None:
    from p2cfg.doctor.collect import default_seconds

    assert default_seconds({"SonarCycle": 40, "SipCycle": 100}, None) == 1.0  # 0.64 s + 2 SIPs
    assert default_seconds({"SonarCycle": 120, "SipCycle": 100}, None) == 2.12  # 2 x 8 x 120 ms
    assert default_seconds(None, None) == 1.0
    report = doctor.run(SIM + "&SonarCycle=120")
    assert 2.0 <= report.seconds <= 2.3
    assert report.check("sonar").verdict == "ok"


@pytest.mark.parametrize("kwargs", [{"timeout": -1}, {"allow_motion": "yes"}, {"image": 3},
                                    {"seconds": float("nan")}, {"baud_rates": ["fast"]}])
def test_the_api_refuses_bad_arguments_before_connecting(kwargs: dict[str, Any],
                                                          sent: list[tuple[int, Any]]) -> None:
    from p2cfg.errors import SettingError

    with pytest.raises(SettingError):
        doctor.run(SIM, **kwargs)
    assert sent == []
