"""The API is as safe as the CLI (issue 21, class 5): review e9d1daf #10, #11, #24, #26, #40.

The 9600-baud tests run the simulator paced at its line rate (the default) on its
virtual clock, so a session of several simulated seconds takes a fraction of a second.
"""

from __future__ import annotations

import math
import threading
from pathlib import Path
from typing import Any

import pytest

import p2cfg
from p2cfg.link import Link
from p2cfg.protocol import Command

#: paced like a 9600-baud line (the SIP stream fills most of it), on simulated time
SLOW = "sim://p3dx-sh?name=Rover&clock=virtual"
FAST = "sim://p3dx-sh?name=Rover&pace=0"


# ---------------------------------------------------------------- #10 stale CONFIG


def test_review_10_config_answers_this_request_not_a_queued_older_one() -> None:
    with p2cfg.connect(SLOW) as robot:
        for _ in range(5):
            assert robot.config()["TransVelMax"] == 750
        for value in (901, 902, 903):
            robot.command("SETV", value)
            assert robot.config()["TransVelMax"] == value


def test_review_10_push_after_several_reads_is_verified_not_refused() -> None:
    with p2cfg.connect(SLOW) as robot:
        for _ in range(5):
            robot.config()
        for value in (900, 880, 860):
            result = robot.push({"TransVelMax": value})
            assert result.ok and result.changed == ("TransVelMax",), result.fields
            assert robot.config()["TransVelMax"] == value


def test_review_10_link_discards_replies_to_requests_sent_before_the_call() -> None:
    """The CLI's Link: three CONFIG requests already on the line, then SETV: the answer
    is the CONFIG asked for after SETV, not one of the three queued replies."""
    with Link(SLOW, timeout=5) as link:
        link.connect()
        for _ in range(3):
            link.send(Command.CONFIG, 1)
        link.send(Command.SETV, 905)
        assert link.request_config(timeout=5)["TransVelMax"] == 905
        link.send(Command.SETV, 906)
        assert link.request_config(timeout=5)["TransVelMax"] == 906


def test_review_10_garbled_replies_are_counted_and_never_give_an_old_answer() -> None:
    """A third of the robot's packets arrive with a bad checksum: a garbled CONFIG reply
    still answers its request (so the next good one is not taken for it), and a request
    whose answer came garbled is asked again."""
    with p2cfg.connect(SLOW + "&fault=badchecksum:0.3") as robot:
        for value in range(900, 910):
            robot.command("SETV", value)
            assert robot.config()["TransVelMax"] == value
        assert robot._link.conn.corrupt_frames > 0


# ---------------------------------------------------------------- #11 threads


def test_review_11_one_robot_from_three_threads_gives_right_answers() -> None:
    """Two threads push (each its own field), a third reads; every call is answered
    correctly, and the final values are the last ones pushed."""
    results: list[Any] = []
    errors: list[BaseException] = []

    def pusher(robot: p2cfg.Robot, field: str, base: int) -> None:
        try:
            for j in range(4):
                results.append((field, base + j, robot.push({field: base + j})))
        except BaseException as exc:  # noqa: BLE001 - reported by the test
            errors.append(exc)

    def reader(robot: p2cfg.Robot) -> None:
        try:
            for _ in range(6):
                values = robot.config()
                assert 750 <= int(values["TransVelMax"]) <= 903
        except BaseException as exc:  # noqa: BLE001
            errors.append(exc)

    with p2cfg.connect(SLOW) as robot:
        threads = [threading.Thread(target=pusher, args=(robot, "TransVelMax", 800)),
                   threading.Thread(target=pusher, args=(robot, "RotVelMax", 200)),
                   threading.Thread(target=reader, args=(robot,))]
        for t in threads:
            t.start()
        for t in threads:
            t.join(60)
        assert not errors, errors
        assert len(results) == 8
        for field, value, result in results:
            assert result.ok and result.changed == (field,), (value, result.fields)
        final = robot.config()
        assert final["TransVelMax"] == 803 and final["RotVelMax"] == 203


# ---------------------------------------------------------------- #24, #26, #40 arguments


@pytest.fixture
def no_io(monkeypatch: pytest.MonkeyPatch) -> None:
    """Opening any port fails the test: the error must come before any I/O."""

    def refuse(self: Link) -> None:
        raise AssertionError("a port was opened")

    monkeypatch.setattr(Link, "open", refuse)


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"url": 123}, "url"),
    ({"url": None}, "url"),
    ({"url": FAST, "timeout": "5"}, "timeout"),
    ({"url": FAST, "timeout": True}, "timeout"),
    ({"url": FAST, "timeout": math.nan}, "timeout"),
    ({"url": FAST, "timeout": math.inf}, "timeout"),
    ({"url": FAST, "timeout": -1}, "timeout"),
    ({"url": FAST, "timeout": 0}, "timeout"),
    ({"url": FAST, "timeout": 601}, "timeout"),
    ({"url": FAST, "allow_motion": "no"}, "allow_motion"),
    ({"url": FAST, "allow_motion": "false"}, "allow_motion"),
    ({"url": FAST, "allow_motion": 1}, "allow_motion"),
    ({"url": FAST, "allow_motion": None}, "allow_motion"),
    ({"url": FAST, "trace": "yes"}, "trace"),
])
def test_review_24_26_40_connect_arguments_are_checked_before_any_io(
        no_io: None, kwargs: dict[str, Any], words: str) -> None:
    with pytest.raises(p2cfg.SettingError) as exc:
        p2cfg.connect(**kwargs)
    assert words in str(exc.value) and isinstance(exc.value, p2cfg.P2cfgError)


def test_review_26_timeout_range_is_the_clis() -> None:
    with pytest.raises(p2cfg.SettingError, match=r"0\.1\.\.600"):
        p2cfg.connect("sim://p3dx-sh?fault=silent", timeout=float("nan"))
    with p2cfg.connect(FAST, timeout=0.1 + 5) as robot:  # the range's inside still connects
        assert robot.is_open


def test_review_40_only_true_enables_motion() -> None:
    with p2cfg.connect(FAST) as robot:
        with pytest.raises(p2cfg.SettingError, match="allow_motion"):
            robot.allow_motion = "yes"  # type: ignore[assignment]
        assert robot.allow_motion is False
        with pytest.raises(p2cfg.RefusedCommand):
            robot.command("VEL", 100)
        robot.allow_motion = True
        assert robot.command("VEL", 100).arg == 100
        robot.command("STOP")


def test_review_24_robot_methods_check_their_arguments_and_send_nothing(tmp_path: Path) -> None:
    with p2cfg.connect(FAST) as robot:
        sent = robot._link.bytes_out
        calls = [
            lambda: robot.command("DIGOUT", (1, 2, 3)),  # type: ignore[arg-type]
            lambda: robot.command("DIGOUT", ("a", 2)),  # type: ignore[arg-type]
            lambda: robot.command("SETV", 1.5),  # type: ignore[arg-type]
            lambda: robot.command(None),  # type: ignore[arg-type]
            lambda: robot.pull(123),  # type: ignore[arg-type]
            lambda: robot.pull(tmp_path / "x.flash.yaml", force="yes"),  # type: ignore[arg-type]
            lambda: robot.push(None),  # type: ignore[arg-type]
            lambda: robot.push({1: 2}),  # type: ignore[dict-item]
            lambda: robot.push({}, dry_run="no"),  # type: ignore[arg-type]
        ]
        for call in calls:
            with pytest.raises(p2cfg.SettingError) as exc:
                call()
            assert str(exc.value)
        assert robot._link.bytes_out == sent
        assert not list(tmp_path.iterdir())


def test_review_24_validate_and_load_params_check_their_paths() -> None:
    for bad in (b"/tmp", 123, None, [b"/tmp"], ["ok.yaml", 5]):
        with pytest.raises(p2cfg.SettingError, match="path"):
            p2cfg.validate(bad)  # type: ignore[arg-type]
    with pytest.raises(p2cfg.SettingError, match="path"):
        p2cfg.load_params(b"/tmp/x.p")  # type: ignore[arg-type]


def test_review_24_fleet_status_takes_a_path_or_says_what_it_needs(tmp_path: Path) -> None:
    from p2cfg import fleet

    path = tmp_path / "fleet.yaml"
    path.write_text('kind: fleet\ndefaults: {simulator: true}\nrobots:\n'
                    '  - name: Rover\n    port: "sim://p3dx-sh?name=Rover&pace=0"\n')
    result = fleet.status(str(path))
    assert [r.state for r in result.robots] == ["ok"]
    assert fleet.status(path).robots[0].state == "ok"
    for bad in (123, None, b"fleet.yaml"):
        with pytest.raises(p2cfg.SettingError, match="fleet"):
            fleet.status(bad)  # type: ignore[arg-type]
