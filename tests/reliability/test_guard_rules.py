"""The write guard's rules as a table: names and kinds, identities in any case."""

from __future__ import annotations

import pytest

from p2cfg import writeguard as wg


@pytest.mark.parametrize(("name", "kind", "allowed"), [
    ("rover.yaml", wg.ROBOT_NAME, True),
    ("rover.yaml", wg.FLASH, True),
    ("rover.yaml", wg.ROP, False),       # a .rop is never written under a YAML name
    ("rover.yml", wg.SVG, False),
    ("rover.yaml", wg.ARIA, False),
    ("rover.flash.yaml", wg.FLASH, True),
    ("rover.flash.yaml", wg.ROBOT_NAME, False),
    ("rover.rop", wg.ROP, True),
    ("rover.rop", wg.FLASH, False),
    ("rover", wg.ROP, True),             # no suffix says nothing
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
