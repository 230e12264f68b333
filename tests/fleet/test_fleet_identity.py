"""identity_state as a table: who answered against what the fleet file says."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from p2cfg.fleet.ops import identity_state


def _robot(**kw):
    base = dict(name="Rover", robot_class=None, subclass=None, serial=None, simulator=False)
    base.update(kw)
    return SimpleNamespace(**base)


def _info(sim: bool = False, **kw):
    ident = dict(name="Rover", robot_class="Pioneer", subclass="p3dx-sh")
    ident.update(kw)
    return SimpleNamespace(identity=SimpleNamespace(**ident), serial="SIM0001",
                           simulator=(sim, "its firmware says so" if sim else ""))


@pytest.mark.parametrize(("robot", "info", "state"), [
    (_robot(subclass="P3DX-SH"), _info(), "ok"),           # ARIA lower-cases subclasses
    (_robot(subclass="p3at-sh"), _info(), "different"),
    (_robot(name="Scout"), _info(), "different"),
    (_robot(serial="SIM0002"), _info(), "different"),
    (_robot(), _info(sim=True), "simulator"),               # a simulator where a robot was expected
    (_robot(simulator=True), _info(sim=True), "ok"),
    (_robot(simulator=True), _info(), "different"),         # a real controller where sim was said
])
def test_identity_state(robot, info, state: str) -> None:
    assert identity_state(robot, info)[0] == state
