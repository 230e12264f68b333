"""The shared leak check (tests/conftest.py) notices what the simulator leaves open."""

from __future__ import annotations

import gc

import pytest
import serial

from p2cfg.sim import install
from p2cfg.sim.protocol_sim import Serial
from p2cfg.sim.robot import SimRobot
from p2cfg.sim.server import SimServer
from tests.conftest import find_leaks, snapshot

install()


def test_open_sim_port_is_a_leak_until_closed() -> None:
    before = snapshot()
    port = serial.serial_for_url("sim://p3dx-sh")
    try:
        problems = find_leaks(before, grace=0.05)
        assert any("simulator resource still open" in p for p in problems)
    finally:
        port.close()
    assert find_leaks(before, grace=0.5) == []


def test_server_sockets_and_ptys_are_leaks_until_closed() -> None:
    before = snapshot()
    server = SimServer()
    try:
        server.add_tcp(SimRobot(), "127.0.0.1", 0)
        server.add_pty(SimRobot())
        problems = find_leaks(before, grace=0.05)
        assert any("socket:" in p for p in problems)
        assert any("/dev/ptmx" in p or "/dev/pts/" in p for p in problems)
        assert any("simulator resource still open" in p for p in problems)
    finally:
        server.close()
    assert find_leaks(before, grace=0.5) == []


def test_shared_dir_fixture(shared_dir) -> None:
    assert (shared_dir / "spec" / "p2os-protocol.md").is_file()


@pytest.mark.allow_leaks
def test_allow_leaks_marker_exists() -> None:
    pass


def test_a_leak_at_the_address_of_collected_garbage_is_still_a_leak() -> None:
    """The check runs a collection only when something looks open, so an open port that
    only a collection frees (a reference cycle) can still be in the next test's snapshot;
    when the collection comes during that test and a new port lands at the freed address,
    the snapshot must not take the new port for the old one."""
    gc.disable()
    opened: list[serial.SerialBase] = []
    fillers: list[serial.SerialBase] = []
    try:
        old = serial.serial_for_url("sim://p3dx-sh")
        old.cycle = old  # type: ignore[attr-defined]  # garbage that only a collection frees
        addr = id(old)
        del old
        before = snapshot()
        gc.collect()
        # the freed block comes back once the blocks of its size before it are taken: take
        # them with closed ports, then open the one at the freed address
        for _ in range(50000):
            port = Serial()
            if id(port) == addr:
                port.port = "sim://p3dx-sh"
                port.open()
                opened.append(port)
                break
            fillers.append(port)
        if not opened:
            pytest.skip("the allocator did not reuse the freed address")
        assert any("simulator resource still open" in p for p in find_leaks(before, grace=0.05))
    finally:
        gc.enable()
        for port in opened:
            port.close()


def test_a_port_only_a_collection_frees_is_collected_not_reported() -> None:
    """The check collects garbage when something looks open, so a dropped port in a
    reference cycle (closed when collected) is not a leak, as before."""
    gc.disable()
    try:
        before = snapshot()
        port = serial.serial_for_url("sim://p3dx-sh")
        port.cycle = port  # type: ignore[attr-defined]
        del port
        assert find_leaks(before, grace=0.5) == []
    finally:
        gc.enable()
