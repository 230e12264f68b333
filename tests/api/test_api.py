"""The Python API exported from ``p2cfg`` (docs/api.md), against the simulator."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

import p2cfg
from p2cfg.cli import cli

ROOT = Path(__file__).resolve().parents[2]
PARAMS = ROOT / "params"
CASES = ROOT / "tests" / "validation" / "cases"
SIM = "sim://p3dx-sh?name=Rover&pace=0"


def test_every_exported_name_resolves_and_is_documented() -> None:
    for name in p2cfg.__all__:
        value = getattr(p2cfg, name)
        assert value is not None
        if name != "__version__":
            assert value.__doc__, f"p2cfg.{name} has no docstring"
    assert {"connect", "lookup", "validate", "load_params", "P2cfgError"} <= set(p2cfg.__all__)
    assert set(p2cfg.__all__) <= set(dir(p2cfg))
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        p2cfg.nope  # noqa: B018


def test_every_exception_is_exported_and_a_p2cfg_error() -> None:
    import importlib
    import pkgutil

    exported = {n for n in p2cfg.__all__ if isinstance(getattr(p2cfg, n), type)
                and issubclass(getattr(p2cfg, n), BaseException)}
    # every P2cfgError subclass the library defines (the CLI translates them; it defines none)
    defined: set[str] = set()
    for info in pkgutil.walk_packages(p2cfg.__path__, "p2cfg."):
        if info.name.startswith("p2cfg.cli") or info.name == "p2cfg.__main__":
            continue
        module = importlib.import_module(info.name)
        defined |= {n for n, v in vars(module).items() if isinstance(v, type)
                    and issubclass(v, p2cfg.P2cfgError) and v.__module__ == info.name}
    assert exported == defined and len(defined) >= 18
    for name in exported:
        assert issubclass(getattr(p2cfg, name), p2cfg.P2cfgError)


def test_import_p2cfg_imports_nothing_heavy() -> None:
    code = ("import sys, p2cfg\n"
            "print(' '.join(sorted(m for m in sys.modules if m.split('.')[0] in "
            "('serial', 'yaml', 'jsonschema', 'click') or m.startswith('p2cfg.'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, timeout=60).stdout.split()
    assert out == []


def test_connect_identity_config_push_command() -> None:
    with p2cfg.connect(SIM, timeout=5) as robot:
        ident = robot.identity
        assert (ident.name, ident.robot_class, ident.subclass) == ("Rover", "Pioneer", "p3dx-sh")
        assert (ident.serial, ident.firmware, ident.port) == ("SIM0001", "SIM-1.0", SIM)
        assert ident.simulator is True and ident.baud == 9600
        before = robot.config()
        assert before["TransVelMax"] == 750 and before["Name"] == "Rover"
        report = robot.push({"TransVelMax": 900, "RotVelMax": before["RotVelMax"]})
        assert report.changed == ("TransVelMax",)
        assert report.unchanged == ("RotVelMax",)
        assert report.refused == () and report.ok and report.sent == ("TransVelMax",)
        assert robot.config()["TransVelMax"] == 900  # re-read, not cached
        sent = robot.command("SAY", b"\x01\x06\x02\x45")
        assert sent.frame.hex(" ").upper() == "FA FB 09 0F 2B 04 01 06 02 45 19 6B"
        assert robot.is_open
    assert not robot.is_open
    robot.close()  # twice is fine


def test_push_dry_run_sends_nothing() -> None:
    with p2cfg.connect(SIM) as robot:
        report = robot.push({"TransVelMax": 900}, dry_run=True)
        assert report.dry_run and report.sent == () and report.ok
        assert [f.status for f in report.fields] == ["would-send"]
        assert report.fields[0].command == "SETV"
        assert robot.config()["TransVelMax"] == 750


def test_push_a_value_the_robot_ignores_is_refused() -> None:
    with p2cfg.connect(SIM + "&fault=ignore:SETV") as robot:
        report = robot.push({"TransVelMax": 900})
    assert report.refused == ("TransVelMax",) and not report.ok
    field = report.fields[0]
    assert (field.old, field.wanted, field.readback, field.status) == (750, 900, 750, "refused")
    assert "ignored SETV" in field.note


def test_push_out_of_range_or_unknown_sends_nothing() -> None:
    with p2cfg.connect(SIM) as robot:
        with pytest.raises(p2cfg.RefusedCommand, match="nothing was sent") as exc:
            robot.push({"TransVelMax": 90000})
        assert exc.value.exit_code == 1
        with pytest.raises(p2cfg.SettingError, match="unknown CONFIG field"):
            robot.push({"NoSuchField": 1})
        assert robot.config()["TransVelMax"] == 750


def test_motion_needs_allow_motion() -> None:
    with p2cfg.connect(SIM) as robot:
        with pytest.raises(p2cfg.RefusedCommand) as exc:
            robot.command("VEL", 100)
        assert "allow_motion=True" in exc.value.hint
        robot.command("STOP")  # always allowed
        with pytest.raises(p2cfg.RefusedCommand, match="needs --raw"):
            robot.command("RESET")
    with p2cfg.connect(SIM, allow_motion=True) as robot:
        assert robot.command("VEL", 100).arg == 100
        assert robot.command("VEL2", (10, 20)).name == "VEL2"


def test_silent_robot_raises_the_exit_3_class() -> None:
    with pytest.raises(p2cfg.HandshakeError) as exc:
        p2cfg.connect("sim://p3dx-sh?fault=silent&pace=0", timeout=0.3)
    assert isinstance(exc.value, p2cfg.LinkError) and exc.value.exit_code == 3
    assert "no robot connection" in str(exc.value) and exc.value.hint


def test_bad_port_and_bad_baud() -> None:
    with pytest.raises(p2cfg.PortURLError) as exc:  # a malformed URL is a usage error
        p2cfg.connect("nosuch://x")
    assert exc.value.exit_code == 2
    with pytest.raises(p2cfg.SettingError, match="baud"):
        p2cfg.connect(SIM, baud=0)


def test_a_closed_robot_says_so() -> None:
    robot = p2cfg.connect(SIM)
    robot.close()
    with pytest.raises(p2cfg.ConnectionLost, match="closed"):
        robot.config()


def _cli_json(*args: str) -> object:
    result = CliRunner().invoke(cli, list(args), env={"P2CFG_PORT": None, "P2CFG_PARAMS": None})
    assert result.exit_code in (0, 1), result.output
    return json.loads(result.stdout)


def test_identify_json_is_the_api_identity() -> None:
    data = _cli_json("--port", SIM, "identify", "-o", "json")
    with p2cfg.connect(SIM) as robot:
        ident, hs = robot.identity, robot.handshake
    assert isinstance(data, dict)
    assert {k: data[k] for k in ("name", "class", "subclass", "serial", "firmware", "port", "baud",
                                 "simulator", "simulator_reason", "config_received", "tries")} == {
        "name": ident.name, "class": ident.robot_class, "subclass": ident.subclass,
        "serial": ident.serial, "firmware": ident.firmware, "port": ident.port,
        "baud": ident.baud, "simulator": ident.simulator,
        "simulator_reason": ident.simulator_reason, "config_received": hs.config_received,
        "tries": hs.tries,
    }


@pytest.mark.parametrize("args", [
    dict(subclass="p3dx-sh", name="Rover"),
    dict(subclass="P3AT-SH", robot_class="Pioneer"),
    dict(subclass="researchPB", name="nobody"),
])
def test_lookup_json_is_the_api_result(args: dict[str, str]) -> None:
    flags = [f for k, v in args.items() for f in (f"--{'class' if k == 'robot_class' else k}", v)]
    assert _cli_json("lookup", *flags, "-o", "json") == p2cfg.lookup(**args).to_dict()


def test_lookup_from_the_live_robot_matches() -> None:
    data = _cli_json("--port", SIM, "lookup", "-o", "json")
    assert data == p2cfg.lookup(subclass="p3dx-sh", name="Rover", robot_class="Pioneer").to_dict()


def test_validate_json_is_the_api_result() -> None:
    paths = [str(CASES / "invalid"), str(CASES / "valid")]
    data = _cli_json("validate", "--format", "json", *paths)
    problems = p2cfg.validate(paths)
    assert isinstance(data, dict)
    assert data["problems"] == [vars(p) for p in problems]
    assert len(problems) > 10 and data["valid"] is problems.ok is False
    assert data["files_checked"] == problems.files_checked
    first = problems[0]
    assert str(first).startswith(f"{first.file}:{first.line}:{first.column}: ")


def test_validate_takes_one_path_too() -> None:
    one = p2cfg.validate(PARAMS / "p3dx-sh.yaml")
    assert one == [] and one.ok and one.files_checked == 1


def test_load_params_is_params_show_effective(tmp_path: Path) -> None:
    rover = tmp_path / "Rover.yaml"
    rover.write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260\n")
    data = _cli_json("params", "show", "--effective", str(PARAMS / "p3dx-sh.yaml"), str(rover),
                     "-o", "json")
    params = p2cfg.load_params(PARAMS / "p3dx-sh.yaml", rover)
    assert params == data
    assert params["General settings"]["RobotRadius"] == 260
    assert params.files == [str(PARAMS / "p3dx-sh.yaml"), str(rover)]


def test_load_params_refuses_what_validate_refuses(tmp_path: Path) -> None:
    bad = tmp_path / "Rover.yaml"
    bad.write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: yes\n")
    with pytest.raises(p2cfg.InvalidParams, match=r"Rover.yaml:4:16: General settings") as exc:
        p2cfg.load_params(PARAMS / "p3dx-sh.yaml", bad)
    assert exc.value.problems == list(p2cfg.validate([PARAMS / "p3dx-sh.yaml", bad]))
    assert exc.value.exit_code == 1
    loose = p2cfg.load_params(PARAMS / "p3dx-sh.yaml", bad, check=False)
    assert loose["General settings"]["RobotRadius"] == "yes"
    with pytest.raises(p2cfg.SettingError):
        p2cfg.load_params()
    with pytest.raises(p2cfg.ParamFileError):
        p2cfg.load_params(tmp_path / "missing.yaml", check=False)


def test_all_lists_exactly_the_lazy_names() -> None:
    assert set(p2cfg.__all__) == set(p2cfg._LAZY) | {"__version__"}
    assert len(p2cfg.__all__) == len(set(p2cfg.__all__))


def test_pull_writes_an_image_and_never_replaces_one_unasked(tmp_path: Path) -> None:
    target = tmp_path / "Rover.flash.yaml"
    with p2cfg.connect(SIM) as robot:
        saved = robot.pull(target)
        assert (saved.path, saved.fields, saved.ok) == (str(target), 67, True)
        first = target.read_text()
        with pytest.raises(p2cfg.ParamFileError, match="already exists"):
            robot.pull(target)
        assert target.read_text() == first
        robot.pull(target, force=True)
        (tmp_path / "dir.flash.yaml").mkdir()
        with pytest.raises(p2cfg.P2cfgError):
            robot.pull(tmp_path / "dir.flash.yaml", force=True)
    assert p2cfg.validate(target).ok


def test_pull_to_a_rop_writes_the_vendor_file_never_yaml(tmp_path: Path) -> None:
    from p2cfg.flash.rop import parse

    target = tmp_path / "Rover.rop"
    base = Path(__file__).resolve().parents[1] / "data" / "rop" / "p3at-factory.rop"
    with p2cfg.connect(SIM) as robot:
        partial = robot.pull(target)
        assert set(partial.sources.values()) == {"robot"}
        assert partial.absent and "FreeSpace" in partial.absent
        assert "ARCOScf" in partial.vendor_step
        assert parse(target.read_text()).values["Name"] == "Rover"
        full = robot.pull(target, base=base, force=True)
    rop = parse(target.read_text())
    assert full.absent == () and full.fields == len(rop.entries) == 109
    assert full.sources["Name"] == "robot" and full.sources["FreeSpace"] == "base"
    assert p2cfg.validate(target).ok
    with p2cfg.connect(SIM) as robot, pytest.raises(p2cfg.SettingError, match="base= goes with"):
        robot.pull(tmp_path / "x.flash.yaml", base=base)
