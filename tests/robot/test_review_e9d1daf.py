"""Review e9d1daf, issue 21 class 7 for one robot: push states say what happened; exit codes
match each command's help."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli

SIM = "sim://p3dx-sh?pace=0"
ROP = Path(__file__).resolve().parents[1] / "data" / "rop"


def _invoke(*args: str) -> object:
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def _image(tmp_path: Path, **values: int) -> Path:
    image = tmp_path / "dr.flash.yaml"
    assert _invoke("--port", SIM, "robot", "pull", str(image)).exit_code == 0
    text = image.read_text()
    for key, value in values.items():
        text = re.sub(rf"(?m)^(  {key}: *)\d+", rf"\g<1>{value}", text)
    image.write_text(text)
    return image


def test_review_27_a_flash_only_difference_is_named_so_and_a_dry_run_is_no_push(
        tmp_path: Path) -> None:
    image = _image(tmp_path, StallVal=350, TransVelMax=800)
    flash_only = "flash-only (no client command sets it; the vendor's cf tool does): StallVal"
    dry = _invoke("--port", SIM, "robot", "push", str(image), "--dry-run")
    assert dry.exit_code == 1
    assert dry.stderr == ("p2cfg: error: dry run, nothing sent; a push would leave values "
                          f"different: {flash_only}\n")
    pushed = _invoke("--port", SIM, "robot", "push", str(image), "-o", "json")
    assert pushed.exit_code == 1
    assert json.loads(pushed.stdout)["error"] == {
        "code": "flash-only", "message": f"push incomplete: {flash_only}", "exit": 1}


def test_review_27_read_only_and_refused_are_named_so(tmp_path: Path) -> None:
    factory = _invoke("--port", "sim://p3at-sh?pace=0", "robot", "push", str(ROP / "p3at-factory.rop"),
                      "-o", "json")
    assert factory.exit_code == 1
    error = json.loads(factory.stdout)["error"]
    assert error["code"] == "read-only"
    assert error["message"].startswith("push incomplete: read-only (fixed at the factory or by the "
                                       "firmware): SerialNumber; flash-only")
    image = _image(tmp_path, TransVelMax=800)
    ignored = _invoke("--port", SIM + "&fault=ignore:SETV", "robot", "push", str(image))
    assert ignored.exit_code == 1
    assert ignored.stderr == ("p2cfg: error: push incomplete: refused by the robot (the read-back "
                              "differs): TransVelMax\n")


def test_review_39_robot_convert_exits_2_for_no_direction_or_an_invalid_in(tmp_path: Path) -> None:
    good = tmp_path / "B.ROP"
    shutil.copy(ROP / "p3at-factory.rop", good)
    assert _invoke("robot", "convert", str(good), str(tmp_path / "y.txt")).exit_code == 2
    bom = tmp_path / "bom.rop"
    bom.write_bytes(b"\xef\xbb\xbf" + good.read_bytes())
    assert _invoke("robot", "convert", str(bom), str(tmp_path / "bom.flash.yaml")).exit_code == 2
    params = tmp_path / "p.yaml"
    params.write_text("kind: robot-name\nname: X\n")
    assert _invoke("robot", "convert", str(params), str(tmp_path / "p.rop")).exit_code == 2
    # an upper-case .ROP is a .rop file; OUT exists is still 1
    out = tmp_path / "b.flash.yaml"
    assert _invoke("robot", "convert", str(good), str(out)).exit_code == 0
    assert _invoke("robot", "convert", str(good), str(out)).exit_code == 1


def test_review_39_robot_pull_exits_2_for_a_bad_or_missing_base(tmp_path: Path) -> None:
    bom = tmp_path / "bom.rop"
    bom.write_bytes(b"\xef\xbb\xbf" + (ROP / "p3at-factory.rop").read_bytes())
    target = str(tmp_path / "x.rop")
    bad = _invoke("--port", SIM, "robot", "pull", target, "--base", str(bom))
    missing = _invoke("--port", SIM, "robot", "pull", target, "--base", str(tmp_path / "no.rop"),
                      "-o", "json")
    assert (bad.exit_code, missing.exit_code) == (2, 2)
    assert json.loads(missing.stdout)["error"]["exit"] == 2
    assert not Path(target).exists()
