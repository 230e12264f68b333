"""One table of safe working-value ranges: ``command``, ``console`` and ``robot push`` agree.

The ranges come from the FLASH schema (x-push-minimum/x-push-maximum, else minimum/maximum);
the field a command sets from its x-command/x-arg.  ``--raw`` bypasses the table for
``command`` and ``console`` only.
"""

from __future__ import annotations

import io

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.commandtable import prepare
from p2cfg.errors import RefusedCommand
from p2cfg.flash import field_specs, plan_push, safe_range
from p2cfg.sim.models import flash_defaults, model_spec

LIVE = flash_defaults(model_spec("p3dx-sh"), name="Rover")


@pytest.mark.parametrize("argv,message", [
    (["TICKSMM", "0"], "TICKSMM 0 refused, nothing was sent: TicksMM: 0 ticks/mm is below the minimum p2cfg sends (1)"),
    (["TICKSMM", "-5"], "TICKSMM -5 refused, nothing was sent: TicksMM: -5 ticks/mm is below the minimum p2cfg sends (1)"),
    (["SETV", "0"], "SETV 0 refused, nothing was sent: TransVelMax: 0 mm/s is below the minimum p2cfg sends (1)"),
    (["REVCOUNT", "0"], "REVCOUNT 0 refused, nothing was sent: RevCount: 0 ticks is below the minimum p2cfg sends (1)"),
    (["SETA", "0"], "SETA 0 refused, nothing was sent: TransAccel: 0 mm/s^2 is below the minimum p2cfg sends (1)"),
    (["LOWBATTERY", "2000"], "LOWBATTERY 2000 refused, nothing was sent: LowBattery: 2000 V/10 is above the maximum of 1000"),
])
def test_command_refuses_what_push_refuses(argv: list[str], message: str) -> None:
    r = CliRunner().invoke(cli, ["command", *argv, "--dry-run"])
    assert r.exit_code == 1
    assert r.stdout == ""
    assert r.stderr == (f"p2cfg: error: {message}\n  hint: robot push refuses the same value (the safe "
                        "ranges are in schemas/flash-image.schema.json); --raw sends it anyway\n")


def test_raw_bypasses_the_table_for_command() -> None:
    r = CliRunner().invoke(cli, ["command", "TICKSMM", "0", "--raw", "--dry-run"])
    assert r.exit_code == 0
    assert r.stdout == "FA FB 06 5D 3B 00 00 5D 3B\n"


def test_in_range_values_are_sent() -> None:
    assert prepare("SETA", "-100").arg == -100  # TransDecel 100
    assert prepare("DRIFTFACTOR", "-12").arg == -12


def _console_says(line: str, raw: bool = False) -> str:
    from p2cfg.cli.console import Console

    out = io.StringIO()
    console = Console(None, raw=raw, out=out)
    sent: list[object] = []
    console.send = lambda job: sent.append(job) or True  # type: ignore[method-assign]
    assert console.handle(line, lambda prompt: "") is True
    return out.getvalue() + (f"queued {len(sent)}" if sent else "")


def test_console_refuses_what_push_refuses() -> None:
    assert _console_says("REVCOUNT 0") == (
        "error: REVCOUNT 0 refused, nothing was sent: RevCount: 0 ticks is below the minimum p2cfg "
        "sends (1)\n  hint: robot push refuses the same value (the safe ranges are in "
        "schemas/flash-image.schema.json); --raw sends it anyway\n")
    assert _console_says("REVCOUNT 0", raw=True) == "queued 1"
    assert _console_says("REVCOUNT 16570") == "queued 1"


def _push_refuses(name: str, value: int) -> bool:
    try:
        plan_push({name: value}, LIVE)
    except RefusedCommand:
        return True
    return False


def _command_refuses(name: str, value: int) -> bool:
    spec = field_specs()[name]
    arg = spec.encode(value)
    if spec.arg == "positive" and value < 0:
        arg = value  # what a user types: SETV -5
    try:
        prepare(str(spec.command), str(arg))
    except RefusedCommand:
        return True
    return False


SETTABLE = [n for n, s in field_specs().items() if s.settable and n in LIVE]


@pytest.mark.parametrize("name", SETTABLE)
def test_the_bounds_are_the_same_for_command_and_push(name: str) -> None:
    lo, hi = safe_range(field_specs()[name])
    assert lo is not None and hi is not None
    top = field_specs()[name].top
    for value in (lo - 1, lo, hi, hi + 1):
        if field_specs()[name].arg == "negative" and value <= 0:
            continue  # SETA 0 / SETA +N set the accel field, not this one
        if top and value > LIVE[top]:
            continue  # the robot's Top limit: push checks it against the live values
        if value == LIVE[name]:
            continue  # unchanged: push sends nothing
        if abs(value) > 32767:
            continue  # outside the protocol's integer: both refuse (command before the table)
        assert _command_refuses(name, value) == _push_refuses(name, value), (name, value)
        assert _push_refuses(name, value) == (not lo <= value <= hi), (name, value)
