"""``ros check`` on ``ros urdf``'s and ``ros nav2``'s own output agrees, for every shipped type."""

from __future__ import annotations

from pathlib import Path

import pytest

from p2cfg import ros
from p2cfg.ros import check

SHIPPED = Path(__file__).resolve().parents[2] / "params"
TYPES = sorted(SHIPPED.glob("*.yaml"))

try:
    import xacro  # noqa: F401

    HAVE_XACRO = True
except ImportError:
    HAVE_XACRO = False


def test_there_are_48_shipped_types() -> None:
    assert len(TYPES) == 48


@pytest.mark.parametrize("params", TYPES, ids=[p.stem for p in TYPES])
def test_generated_urdf_and_nav2_agree(tmp_path: Path, params: Path) -> None:
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(ros.urdf(str(params)).text)
    nav2 = tmp_path / "nav2.yaml"
    nav2.write_text(ros.nav2(str(params)).text)
    result = check([str(urdf), str(nav2)], str(params))
    assert result.ok, [str(m) for m in result.mismatches]
    expected = ros.describe_inputs(str(params))
    sensors = [f.name for f in expected.frames if f.kind in ("laser", "sonar")]
    assert set(sensors) <= set(result.compared)
    assert "wheel sides" in result.compared and any("footprint" in c for c in result.compared)


@pytest.mark.skipif(not HAVE_XACRO, reason="the xacro package is not installed (pip install 'p2cfg[ros]')")
@pytest.mark.parametrize("name", ["p3dx-sh-lms1xx", "patrolbot-sh", "powerbot-sh", "p3at-sh"])
def test_generated_xacro_agrees(tmp_path: Path, name: str) -> None:
    path = tmp_path / "robot.urdf.xacro"
    path.write_text(ros.urdf(str(SHIPPED / f"{name}.yaml"), xacro=True).text)
    result = check(str(path), str(SHIPPED / f"{name}.yaml"))
    assert result.ok, [str(m) for m in result.mismatches]
    from p2cfg.ros.read import read_description

    doc = read_description(str(path))  # each frame points at the xacro line naming its joint
    lines = path.read_text().splitlines()
    for frame in ("sonar_0", "laser"):
        line = doc.frames[frame].where.line
        assert line and f'name="{frame}_joint"' in lines[line - 1]


def test_the_command_exits_0_on_its_own_output(tmp_path: Path) -> None:
    from click.testing import CliRunner

    from p2cfg.cli import cli

    urdf = tmp_path / "robot.urdf"
    runner = CliRunner()
    assert runner.invoke(cli, ["ros", "urdf", "powerbot-sh", "--out", str(urdf)]).exit_code == 0
    result = runner.invoke(cli, ["ros", "check", str(urdf), "--params", "powerbot-sh"])
    assert result.exit_code == 0 and result.stdout.startswith("ok: ")


def test_a_generated_urdf_checked_against_another_type_mismatches(tmp_path: Path) -> None:
    urdf = tmp_path / "robot.urdf"
    urdf.write_text(ros.urdf(str(SHIPPED / "p3at-sh.yaml")).text)
    result = check(str(urdf), str(SHIPPED / "p3dx-sh.yaml"))
    assert not result.ok and {"laser-pose", "sonar-pose"} <= {m.code for m in result.mismatches}
    # changed rule: against p3dx-sh's derived 2/DiffConvFactor the P3-AT's track is a note
    assert "wheel-separation" not in {m.code for m in result.mismatches}
    assert any("not a mismatch: 2/DiffConvFactor is a derivation" in n for n in result.notes)
