"""The write guard's rules as a table: names and kinds, identities in any case."""

from __future__ import annotations

import pytest

from p2cfg import kinds as _kinds  # noqa: F401  # the guard needs the kinds (a test run alone, too)
from p2cfg import writeguard as wg

# the kinds' names as files say them (kind: ...), spelled out: the same in every layout
ROBOT_NAME, FLASH, ROP, SVG, ARIA = "robot-name", "flash-image", "rop", "svg", "aria-p"


@pytest.mark.parametrize(("name", "kind", "allowed"), [
    ("rover.yaml", ROBOT_NAME, True),
    ("rover.yaml", FLASH, True),
    ("rover.yaml", ROP, False),       # a .rop is never written under a YAML name
    ("rover.yml", SVG, False),
    ("rover.yaml", ARIA, False),
    ("rover.flash.yaml", FLASH, True),
    ("rover.flash.yaml", ROBOT_NAME, False),
    ("rover.rop", ROP, True),
    ("rover.rop", FLASH, False),
    ("rover", ROP, True),             # no suffix says nothing
])
def test_which_kind_a_name_allows(name: str, kind: str, allowed: bool) -> None:
    assert wg.name_allows(name, kind) is allowed


@pytest.mark.parametrize(("mine", "theirs", "other"), [
    ({"subclass": "p3dx-sh"}, {"subclass": "P3DX-SH"}, False),     # ARIA lower-cases subclasses
    ({"serial": "SIM0001"}, {"serial": "sim0001"}, False),
    ({"name": "Rover"}, {"name": "ROVER"}, False),
    ({"subclass": "p3dx-sh"}, {"subclass": "p3at-sh"}, True),
    ({"serial": "SIM0001", "name": "Rover"}, {"serial": "SIM0002", "name": "Rover"}, True),
    ({"serial": "SIM0001", "name": "Rover"}, {"serial": "SIM0001", "name": "Scout"}, False),
    ({"name": "Rover"}, {"name": "Scout"}, True),
])
def test_which_identity_is_another_robot(mine: dict, theirs: dict, other: bool) -> None:
    assert (wg.other_robot(mine, theirs) is not None) is other
