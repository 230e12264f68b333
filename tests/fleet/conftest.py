"""A lab of simulated robots on TCP ports (one selectors loop in a thread), and fleet files for it."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli


@dataclass
class Lab:
    """Robots served on 127.0.0.1, one port each; ``ports[name]`` is the robot's URL."""

    robots: dict[str, Any] = field(default_factory=dict)
    ports: dict[str, str] = field(default_factory=dict)

    def fleet(self, path: Path, names: list[str] | None = None, *, params: str | None = None,
              extra: dict[str, str] | None = None, simulator: bool = True) -> Path:
        """Write a fleet file for the robots ``names`` (all by default)."""
        lines = ["kind: fleet"]
        defaults = [f"simulator: {'true' if simulator else 'false'}"]
        if params is not None:
            defaults.append(f"params: {params}")
        lines.append("defaults: {" + ", ".join(defaults) + "}")
        lines.append("robots:")
        for name in names or list(self.ports):
            lines.append(f"  - name: {name}")
            lines.append(f"    port: \"{self.ports[name]}\"")
            for line in (extra or {}).get(name, "").splitlines():
                lines.append(f"    {line}")
        path.write_text("\n".join(lines) + "\n")
        return path


@pytest.fixture
def lab_factory() -> Iterator[Any]:
    """``make({name: (model, fault spec, robot name on the wire)})`` -> a running :class:`Lab`."""
    from p2cfg.sim.robot import SimRobot
    from p2cfg.sim.server import ServerThread, SimServer

    threads: list[ServerThread] = []

    def make(spec: dict[str, tuple[str, str, str | None]]) -> Lab:
        server = SimServer()
        lab = Lab()
        for i, (name, (model, fault, wire_name)) in enumerate(spec.items()):
            robot = SimRobot(model, name=wire_name or name, faults=fault or None,
                             serial=f"SIM{i + 1:04d}", seed=i)
            host, port = server.add_tcp(robot, "127.0.0.1", 0)
            lab.robots[name] = robot
            lab.ports[name] = f"socket://{host}:{port}"
        thread = ServerThread(server)
        thread.__enter__()
        threads.append(thread)
        return lab

    yield make
    for thread in threads:
        thread.__exit__(None, None, None)


@pytest.fixture
def run() -> Any:
    runner = CliRunner()

    def invoke(*args: str, timeout: float = 2.0) -> Any:
        return runner.invoke(cli, ["--timeout", str(timeout), *args], catch_exceptions=False)

    return invoke
