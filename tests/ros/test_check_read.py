"""Reading hand-written descriptions for ``ros check``: URDF poses, broken trees, hostile XML,
xacro, Nav2 YAML."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from p2cfg.ros.read import (
    MAX_XML_BYTES,
    DescriptionError,
    footprint_points,
    read_description,
    rot_rpy,
    rpy_of,
)

try:
    import xacro  # noqa: F401

    HAVE_XACRO = True
except ImportError:
    HAVE_XACRO = False
needs_xacro = pytest.mark.skipif(not HAVE_XACRO, reason="the xacro package is not installed "
                                 "(pip install 'p2cfg[ros]')")


def urdf(tmp_path: Path, body: str, name: str = "robot.urdf") -> str:
    path = tmp_path / name
    path.write_text(f'<?xml version="1.0"?>\n<robot name="r">\n{body}</robot>\n')
    return str(path)


def joint(name: str, parent: str, child: str, xyz: str = "0 0 0", rpy: str = "0 0 0",
          kind: str = "fixed") -> str:
    return (f'  <joint name="{name}" type="{kind}">\n    <parent link="{parent}"/>\n'
            f'    <child link="{child}"/>\n    <origin xyz="{xyz}" rpy="{rpy}"/>\n  </joint>\n')


def links(*names: str) -> str:
    return "".join(f'  <link name="{n}"/>\n' for n in names)


def test_poses_chain_joint_origins_in_base_link(tmp_path: Path) -> None:
    body = (links("base_footprint", "base_link", "mast", "laser")
            + joint("base_joint", "base_footprint", "base_link", "0 0 0.1")
            + joint("mast_joint", "base_link", "mast", "0.1 0 0.2", "0 0 1.5707963267948966")
            + joint("laser_joint", "mast", "laser", "0.05 0 0.1", "3.141592653589793 0 0"))
    doc = read_description(urdf(tmp_path, body))
    laser = doc.frames["laser"]
    # the mast turns 90 degrees left: its x (0.05) is base_link's +y
    assert laser.xyz == pytest.approx((0.1, 0.05, 0.3), abs=1e-12)
    assert laser.rpy == pytest.approx((math.pi, 0, math.pi / 2), abs=1e-9)
    # base_footprint sits 0.1 below base_link: poses are relative to base_link, not the root
    assert doc.frames["base_footprint"].xyz == pytest.approx((0, 0, -0.1))
    assert doc.frames["laser"].where.line == 17  # the laser joint's line


@pytest.mark.parametrize("rpy", [(0.3, -0.4, 2.0), (math.pi, 0, math.pi / 3), (0.1, 1.2, -2.9)])
def test_rpy_round_trips(rpy: tuple[float, float, float]) -> None:
    back = rot_rpy(*rpy_of(rot_rpy(*rpy)))
    assert sum(back, ()) == pytest.approx(sum(rot_rpy(*rpy), ()), abs=1e-12)


def test_rpy_is_fixed_axis_roll_then_pitch_then_yaw() -> None:
    # URDF: R = Rz(yaw) Ry(pitch) Rx(roll); roll 90 then yaw 90 takes y to z... x to y
    r = rot_rpy(math.pi / 2, 0, math.pi / 2)
    x_axis = [r[i][0] for i in range(3)]
    assert [r[i][2] for i in range(3)] == pytest.approx([1, 0, 0], abs=1e-12)
    y_axis = [r[i][1] for i in range(3)]
    assert x_axis == pytest.approx([0, 1, 0], abs=1e-12)
    assert y_axis == pytest.approx([0, 0, 1], abs=1e-12)


@pytest.mark.parametrize("body, message", [
    (links("base_link") + joint("j", "base_link", "nowhere"),
     "joint 'j': its child link 'nowhere' does not exist"),
    (links("base_link", "a") + joint("j1", "base_link", "a") + joint("j2", "base_link", "a"),
     "link 'a' is the child of two joints ('j1' and 'j2')"),
    (links("base_link", "a", "b"), "the links do not make one tree: 3 root links (base_link, a, b)"),
    (links("base_link", "a") + joint("j1", "base_link", "a") + joint("j2", "a", "base_link"),
     "no root link (the joints make a cycle)"),
    (links("base_link", "base_link"), "two <link>s named 'base_link'"),
    (links("base_link", "a") + joint("j", "base_link", "a", kind="hinge"), "joint 'j' has type 'hinge'"),
    (links("base_link", "a") + joint("j", "base_link", "a", xyz="1 2"), "xyz='1 2' is not three finite numbers"),
    (links("base_link", "a") + joint("j", "base_link", "a", rpy="0 nan 0"), "is not three finite numbers"),
    (links("base_link", "a") + joint("j", "base_link", "a", xyz="1e300 0 0"), "no robot is that large"),
    (links("root", "a") + joint("j", "root", "a"), "no link named 'base_link'"),
    ("", "the <robot> has no <link>"),
])
def test_broken_trees_are_refused_with_their_line(tmp_path: Path, body: str, message: str) -> None:
    with pytest.raises(DescriptionError, match="robot.urdf:[0-9]+: ") as info:
        read_description(urdf(tmp_path, body))
    assert message in str(info.value)


def test_not_a_urdf(tmp_path: Path) -> None:
    path = tmp_path / "x.urdf"
    path.write_text("<sdf><model/></sdf>")
    with pytest.raises(DescriptionError, match="the root element is <sdf>, not <robot>"):
        read_description(str(path))
    path.write_text("<robot><link name='a'>")
    with pytest.raises(DescriptionError, match=r"x.urdf:1:\d+: not well-formed XML: no element found"):
        read_description(str(path))


BILLION_LAUGHS = """<?xml version="1.0"?>
<!DOCTYPE robot [
 <!ENTITY a "aaaaaaaaaa">
 <!ENTITY b "&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;">
 <!ENTITY c "&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;">
]>
<robot name="&c;"><link name="base_link"/></robot>
"""
EXTERNAL = """<?xml version="1.0"?>
<!DOCTYPE robot [<!ENTITY secret SYSTEM "file:///etc/passwd">]>
<robot name="r"><link name="&secret;"/></robot>
"""


@pytest.mark.parametrize("text", [BILLION_LAUGHS, EXTERNAL, '<!DOCTYPE robot SYSTEM "x.dtd"><robot/>'])
def test_hostile_xml_is_refused_before_any_expansion(tmp_path: Path, text: str) -> None:
    path = tmp_path / "evil.urdf"
    path.write_text(text)
    with pytest.raises(DescriptionError) as info:
        read_description(str(path))
    assert "a document type declaration (<!DOCTYPE ...>) is not accepted" in str(info.value)
    assert "billion laughs" in info.value.hint


def test_undeclared_entity_is_refused(tmp_path: Path) -> None:
    path = urdf(tmp_path, '<link name="&x;"/>')
    with pytest.raises(DescriptionError, match="undefined entity"):
        read_description(path)


def test_huge_and_overcrowded_files_are_refused(tmp_path: Path) -> None:
    big = tmp_path / "big.urdf"
    big.write_bytes(b"<robot>" + b" " * MAX_XML_BYTES + b"</robot>")
    with pytest.raises(DescriptionError, match="too large"):
        read_description(str(big))
    many = tmp_path / "many.urdf"
    many.write_text("<robot>" + "<a/>" * 200_001 + "</robot>")
    with pytest.raises(DescriptionError, match="more than 200000 elements"):
        read_description(str(many))


def test_a_large_text_is_not_kept(tmp_path: Path) -> None:
    path = tmp_path / "text.urdf"
    path.write_text('<robot><link name="base_link"/><gazebo>' + "x" * (MAX_XML_BYTES - 100) + "</gazebo></robot>")
    assert list(read_description(str(path)).frames) == ["base_link"]


def test_deeply_nested_xml_does_not_recurse(tmp_path: Path) -> None:
    deep = tmp_path / "deep.urdf"
    deep.write_text('<robot><link name="base_link"/>' + "<g>" * 50_000 + "</g>" * 50_000 + "</robot>")
    assert list(read_description(str(deep)).frames) == ["base_link"]


def test_gazebo_wheel_separation_is_read(tmp_path: Path) -> None:
    body = links("base_link") + ('<gazebo><plugin name="d" filename="libdiff.so">'
                                 "\n<wheelSeparation> 0.158 </wheelSeparation></plugin></gazebo>\n")
    doc = read_description(urdf(tmp_path, body))
    assert [(s.key, s.value, s.where.line) for s in doc.separations] == [("wheelSeparation", 0.158, 5)]


NAV2 = """\
local_costmap:
  local_costmap:
    ros__parameters:
      robot_radius: 0.26
      footprint: "[[0.26, 0.165], [0.26, -0.165], [-0.2485, -0.165], [-0.2485, 0.165]]"
global_costmap:
  global_costmap:
    ros__parameters:
      footprint: [[0.21, 0.2125], [0.21, -0.2125], [-0.301, -0.2125], [-0.301, 0.2125]]
diff_drive_controller:
  ros__parameters:
    wheel_separation: 0.33
"""


def test_nav2_yaml_at_any_depth(tmp_path: Path) -> None:
    path = tmp_path / "nav2.yaml"
    path.write_text(NAV2)
    doc = read_description(str(path))
    assert [(f.key, f.where.line) for f in doc.footprints] == [
        ("local_costmap.local_costmap.ros__parameters.footprint", 5),
        ("global_costmap.global_costmap.ros__parameters.footprint", 9)]
    assert footprint_points(doc.footprints[0].value) == [(0.26, 0.165), (0.26, -0.165),
                                                         (-0.2485, -0.165), (-0.2485, 0.165)]
    assert footprint_points(doc.footprints[1].value)[2] == (-0.301, -0.2125)
    assert [(r.value, r.where.line) for r in doc.radii] == [(0.26, 4)]
    assert [(s.value, s.where.line) for s in doc.separations] == [(0.33, 12)]


@pytest.mark.parametrize("text, points", [
    ("[]", []), ("[[1, 2], [3, 4], [5, 6]]", [(1, 2), (3, 4), (5, 6)]),
    ("[[1e-1,-2.],[.3,4],[5,6],]", [(0.1, -2), (0.3, 4), (5, 6)]),
    ("[[1, 2], [3]]", None), ("[[1, 2]; [3, 4]]", None), ("__import__('os')", None),
    ([[1, 2], [3, True]], None), ([[1, 2], [3, float("inf")], [0, 0]], None), ([[1, 2], [3, 4.5]], [(1, 2), (3, 4.5)]), (0.3, None),
])
def test_footprint_forms(text: object, points: object) -> None:
    assert footprint_points(text) == points


def test_yaml_that_does_not_read(tmp_path: Path) -> None:
    path = tmp_path / "bad.yaml"
    path.write_text("a: [1, 2\n")
    with pytest.raises(DescriptionError, match="bad.yaml"):
        read_description(str(path))


XACRO = """<?xml version="1.0"?>
<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="laser_x" value="0.055"/>
  <link name="base_link"/>
  <link name="laser"/>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/>
    <child link="laser"/>
    <origin xyz="${laser_x} 0 ${0.1 + 0.2}" rpy="${pi} 0 0"/>
  </joint>
</robot>
"""


@needs_xacro
def test_xacro_is_expanded_and_points_at_its_own_lines(tmp_path: Path) -> None:
    path = tmp_path / "robot.urdf.xacro"
    path.write_text(XACRO)
    doc = read_description(str(path))
    assert doc.kind == "xacro"
    assert doc.frames["laser"].xyz == pytest.approx((0.055, 0, 0.3))
    assert doc.frames["laser"].rpy == pytest.approx((math.pi, 0, 0))
    assert doc.frames["laser"].where.line == 6


@needs_xacro
def test_xacro_includes_are_refused_like_urdf(tmp_path: Path) -> None:
    (tmp_path / "evil.xacro").write_text(BILLION_LAUGHS)
    path = tmp_path / "robot.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    f'<xacro:include filename="{tmp_path / "evil.xacro"}"/><link name="base_link"/></robot>')
    with pytest.raises(DescriptionError, match="evil.xacro:2: a document type declaration"):
        read_description(str(path))


@needs_xacro
def test_xacro_that_does_not_expand(tmp_path: Path) -> None:
    path = tmp_path / "robot.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<link name="${nosuch}"/></robot>')
    with pytest.raises(DescriptionError, match="xacro could not expand it"):
        read_description(str(path))


def test_xacro_absent_is_a_clear_error(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    from p2cfg.ros.read import XacroMissing

    monkeypatch.setitem(sys.modules, "xacro", None)  # import xacro fails, as when not installed
    path = tmp_path / "robot.xacro"
    path.write_text(XACRO)
    with pytest.raises(XacroMissing, match="robot.xacro: xacro files are expanded with the 'xacro' "
                                           "package, which is not installed") as info:
        read_description(str(path))
    assert "pip install 'p2cfg[ros]'" in info.value.hint


@needs_xacro
@pytest.mark.parametrize("body, hint", [
    ('<xacro:include filename="$(find p3dx_description)/urdf/base.xacro"/>', "$(find PKG) needs a ROS package index"),
    ('<link name="x_$(arg side)"/>', "$(arg NAME) needs a value: give --xacro-arg NAME:=VALUE"),
])
def test_xacro_that_needs_ros_or_arguments_says_so(tmp_path: Path, body: str, hint: str) -> None:
    path = tmp_path / "robot.xacro"
    path.write_text(f'<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">{body}'
                    '<link name="base_link"/></robot>')
    with pytest.raises(DescriptionError, match="xacro could not expand it") as info:
        read_description(str(path))
    assert info.value.hint.startswith(hint)

_PIECES = st.sampled_from(['<robot name="r">', "</robot>", '<link name="base_link"/>', '<link name="a"/>',
                           '<joint name="j" type="fixed">', '<joint name="j" type="continuous">', "</joint>",
                           '<parent link="base_link"/>', '<child link="a"/>', '<child link="base_link"/>',
                           '<origin xyz="1 2 3" rpy="0 0 1"/>', '<origin xyz="x"/>', "<!DOCTYPE r>",
                           "&amp;", "&x;", "<![CDATA[", "]]>", "<?pi?>", "\x00", "\u00e9", "<", ">"])


@settings(max_examples=300, deadline=None)
@given(st.lists(_PIECES, max_size=14) | st.binary(max_size=200).map(lambda b: b.decode("latin-1")))
def test_any_text_is_read_or_refused_with_a_description_error(text: str) -> None:
    from p2cfg.ros.read import read_urdf_text

    try:
        doc = read_urdf_text("".join(text) if isinstance(text, list) else text, "fuzz.urdf")
    except DescriptionError as exc:
        assert str(exc).startswith("fuzz.urdf")
    else:
        assert "base_link" in doc.frames
