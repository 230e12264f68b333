"""Naming never replaces a type file; push judges a file as validate does; image keys."""

from __future__ import annotations

import json
import shutil

from p2cfg.resources import default_params_dir

from .conftest import sha


def pull(run, tmp_path, name="Rover"):
    target = tmp_path / f"{name}.flash.yaml"
    assert run("robot", "pull", str(target), port=f"sim://p3dx-sh?name={name}&pace=0").exit_code == 0
    return target


# -- name: a robot-type file is never replaced by a name file ------------------------------------


def test_name_refuses_the_robots_own_subclass_even_with_force(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "p2"
    pdir.mkdir()
    shutil.copy(default_params_dir() / "p3dx-sh.yaml", pdir)
    before = sha(pdir / "p3dx-sh.yaml"), sha(image)
    result = run("name", "p3dx-sh", "--image", str(image), "--params-dir", str(pdir), "--force")
    assert result.exit_code == 1
    assert result.stderr == (
        f"p2cfg: error: refusing the name 'p3dx-sh': {pdir / 'p3dx-sh.yaml'} is a robot-type file; "
        "it is this robot's own subclass, so ARIA would load params/p3dx-sh.p as both its type file "
        "and its name file, leaving no place for this robot's own values. A robot-type file is never "
        "replaced by a name file, --force or not\n"
        "  hint: choose a robot name that is not a subclass name (e.g. add a suffix: p3dx-sh-1)\n")
    assert (sha(pdir / "p3dx-sh.yaml"), sha(image)) == before


def test_name_refuses_another_subclass_name(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "p2"
    pdir.mkdir()
    result = run("name", "P3AT-SH", "--image", str(image), "--params-dir", str(pdir))
    assert result.exit_code == 1
    assert ("'P3AT-SH' is the name of a robot type (subclass); ARIA loads params/<subclass>.p and "
            "then params/P3AT-SH.p as the robot's name file, so that whole type file would be applied "
            "on top of this robot's p3dx-sh parameters") in result.stderr
    assert list(pdir.iterdir()) == []


def test_name_never_replaces_a_type_file_of_any_name(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "p2"
    pdir.mkdir()
    (pdir / "Custom.yaml").write_text("kind: robot-type\n")
    result = run("name", "Custom", "--image", str(image), "--params-dir", str(pdir), "--force")
    assert result.exit_code == 1 and f"{pdir / 'Custom.yaml'} is a robot-type file" in result.stderr
    assert (pdir / "Custom.yaml").read_text() == "kind: robot-type\n"


def test_rename_keeps_the_comment_on_the_name_line_and_line_endings(run, tmp_path):
    image = pull(run, tmp_path)
    pdir = tmp_path / "params"
    pdir.mkdir()
    (pdir / "Rover.yaml").write_bytes(
        b"# p2cfg robot parameters: Rover (robot name)\r\nkind: robot-name\r\n"
        b"name: \"Rover\"   # the lab's first robot\r\nGeneral settings:\r\n  RobotRadius: 260.0\r\n")
    result = run("name", "Scout", "--image", str(image), "--params-dir", str(pdir))
    assert result.exit_code == 0, result.output
    assert (pdir / "Scout.yaml").read_bytes() == (
        b"# p2cfg robot parameters: Scout (robot name)\r\nkind: robot-name\r\n"
        b"name: Scout   # the lab's first robot\r\nGeneral settings:\r\n  RobotRadius: 260.0\r\n")


# -- push and show --diff judge a file as validate does ---------------------------------------------


def test_push_and_diff_refuse_a_file_validate_rejects(run, tmp_path):
    f = tmp_path / "Neg.yaml"
    f.write_text("kind: robot-name\nname: Neg\nMovement control parameters:\n  RotDecel: -50\n")
    assert run("validate", str(f)).exit_code == 1
    said = (f"p2cfg: error: {f}:4:13: does not validate: Movement control parameters.RotDecel: -50 is "
            "less than the minimum 0 (deg/s^2); nothing was sent\n"
            f"  hint: fix the file; p2cfg validate {f} lists every problem\n")
    for args in (["robot", "push", str(f)], ["robot", "push", "--dry-run", str(f)],
                 ["robot", "show", "--diff", str(f)]):
        result = run(*args, port="sim://p3dx-sh?pace=0")
        assert (result.exit_code, result.stdout, result.stderr) == (1, "", said), args
    js = run("robot", "push", str(f), "-o", "json", port="sim://p3dx-sh?pace=0")
    assert js.exit_code == 1 and json.loads(js.stdout)["error"]["code"] == "param-file-error"


def test_push_of_an_image_with_a_negative_decel_is_refused_as_validate_does(run, tmp_path):
    image = pull(run, tmp_path)
    text = image.read_text()
    bad = tmp_path / "Bad.flash.yaml"
    lines = [("  RotDecel: -50" + line[line.index("#") - 14:] if line.startswith("  RotDecel:") else line)
             for line in text.splitlines(keepends=True)]
    bad.write_text("".join(lines))
    assert "RotDecel: -50" in bad.read_text()
    assert run("validate", str(bad)).exit_code == 1
    result = run("robot", "push", str(bad), port="sim://p3dx-sh?pace=0")
    assert result.exit_code == 1
    assert "does not validate: flash.RotDecel: -50 is less than the minimum 0" in result.stderr


# -- keys in a FLASH image resolve inside flash first ----------------------------------------------


def test_image_keys_resolve_inside_flash_first(run, tmp_path):
    image = pull(run, tmp_path)
    assert run("params", "get", str(image), "Name").stdout == "Rover\n"
    assert run("params", "get", str(image), "name", "kind").stdout == "flash.Name: Rover\nkind: flash-image\n"
    result = run("params", "set", str(image), "Name=Scout")
    assert result.exit_code == 0, result.output
    assert result.stderr == f"{image}: flash.Name: Rover -> Scout\n"
    assert run("params", "get", str(image), "flash.Name").stdout == "Scout\n"
    assert run("validate", str(image)).exit_code == 0
