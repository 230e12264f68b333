"""After a push to a simulator, the FLASH advice fits the simulator: only p2cfg's own boots
from an image (sim://MODEL?flash=FILE); AMRISim and MobileSim (serial number "SIM") do not."""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.sim.robot import SimRobot
from p2cfg.sim.server import ServerThread, SimServer


@pytest.fixture
def served() -> Iterator[object]:
    server = SimServer()

    def serve(**kwargs: str) -> str:
        host, port = server.add_tcp(SimRobot("p3dx-sh", **kwargs), "127.0.0.1", 0)
        return f"socket://{host}:{port}"

    with ServerThread(server):
        yield serve


def _push(url: str, tmp_path: Path, *extra: str) -> object:
    image = tmp_path / "r.flash.yaml"
    r = CliRunner().invoke(cli, ["--port", url, "robot", "pull", str(image), "--force"])
    assert r.exit_code == 0, r.output
    image.write_text(re.sub(r"(?m)^(  TransVelMax: *)\d+", r"\g<1>900", image.read_text()))
    return CliRunner().invoke(cli, ["--port", url, "robot", "push", str(image), *extra])


def test_push_to_amrisim_does_not_advise_sim_flash(served, tmp_path: Path) -> None:
    url = served(name="AMRISim", serial="SIM")
    r = _push(url, tmp_path)
    assert r.exit_code == 0, r.output
    assert "sim://" not in r.stdout
    assert ("This is a simulator, not p2cfg's: it has no FLASH that p2cfg or a vendor cf tool "
            "writes; to keep\nthese values, change its robot's defaults the way its own "
            "documentation says. The values:\n  TransVelMax              900\n") in r.stdout
    doc = json.loads(_push(url, tmp_path, "-o", "json").stdout)
    assert "sim://" not in doc["flash_tool"] and "not p2cfg's" in doc["flash_tool"]


def test_push_to_p2cfg_sim_over_tcp_advises_booting_from_an_image(served, tmp_path: Path) -> None:
    r = _push(served(name="Rover"), tmp_path)
    assert r.exit_code == 0, r.output
    assert "boot it from a file that holds them (sim://MODEL?flash=FILE)" in r.stdout.replace("\n", " ")
