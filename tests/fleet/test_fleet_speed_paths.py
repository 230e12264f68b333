"""What made a fleet audit of 32 robots cost 2.6x one robot, each pinned as behaviour.

* pyserial's ``socket://`` handler says 1 byte is waiting whatever has arrived,
  so reading ``in_waiting`` bytes took a read per byte pair: a handshake over
  TCP took about 105 reads.  A socket link now takes what has arrived at once.
* every robot's lookup parsed the same type file again:
  :func:`p2cfg.params.io.load_param_file_shared` parses a file once per version.
* the audit merged every robot's files only to learn which exist:
  :func:`p2cfg.params.lookup.locate` finds them from the listing alone.
"""

from __future__ import annotations

import os
import shutil
import time
from pathlib import Path

import pytest

from p2cfg.errors import LookupFailed, ParamFileError
from p2cfg.link import Link
from p2cfg.params.io import load_param_file_shared
from p2cfg.params.lookup import locate, lookup
from p2cfg.sim.robot import SimRobot
from p2cfg.sim.server import ServerThread, SimServer

REPO = Path(__file__).resolve().parents[2]


class _CountingPort:
    """Wraps a pyserial port and counts its reads."""

    def __init__(self, port):
        self.__dict__["_port"] = port
        self.__dict__["reads"] = 0

    def read(self, size=1):
        self.__dict__["reads"] += 1
        return self._port.read(size)

    def __getattr__(self, name):
        return getattr(self._port, name)

    def __setattr__(self, name, value):
        setattr(self._port, name, value)


def test_a_tcp_handshake_reads_whole_frames_not_byte_pairs() -> None:
    server = SimServer()
    host, port = server.add_tcp(SimRobot("p3dx-sh", name="Rover"), "127.0.0.1", 0)
    with ServerThread(server):
        link = Link(f"socket://{host}:{port}", timeout=5)
        link.open()
        link.port = counting = _CountingPort(link.port)
        try:
            info = link.connect()
        finally:
            link.close()
    assert info.identity.name == "Rover" and info.config is not None
    # SYNC0, SYNC1, SYNC2 with its strings and CONFIG (~170 bytes): a read of the first
    # byte and one of the rest per arrival, and a few silent slices; it was ~210 reads
    assert link.bytes_in > 150
    assert counting.reads <= 24, f"{counting.reads} reads for {link.bytes_in} bytes"


def test_a_socket_link_keeps_its_read_slice_after_draining() -> None:
    from p2cfg.link import READ_SLICE

    server = SimServer()
    host, port = server.add_tcp(SimRobot("p3dx-sh"), "127.0.0.1", 0)
    with ServerThread(server):
        with Link(f"socket://{host}:{port}", timeout=5) as link:
            link.connect()
            assert link.port.timeout == READ_SLICE
            assert any(True for _ in link.events(0.25))  # SIPs still arrive whole
            assert link.port.timeout == READ_SLICE


def _aged(path: Path, seconds: float = 60.0) -> Path:
    """``path`` with its mtime ``seconds`` in the past (out of the racy window)."""
    old = time.time() - seconds
    os.utime(path, (old, old))
    return path


@pytest.fixture
def parses(monkeypatch) -> list[str]:
    """The paths load_param_file_shared actually parses."""
    from p2cfg.params import io

    seen: list[str] = []
    real = io.load_param_file

    def counting(path):
        seen.append(str(path))
        return real(path)

    monkeypatch.setattr(io, "load_param_file", counting)
    io._load_version.cache_clear()
    return seen


def test_shared_reads_parse_a_settled_file_once(tmp_path: Path, parses) -> None:
    path = tmp_path / "p3dx-sh.yaml"
    shutil.copy(REPO / "params" / "p3dx-sh.yaml", path)
    _aged(path)
    assert load_param_file_shared(path) == load_param_file_shared(path)
    assert parses == [str(path)]


def test_shared_reads_give_each_caller_its_own_copy(tmp_path: Path, parses) -> None:
    path = _aged(Path(shutil.copy(REPO / "params" / "p3dx-sh.yaml", tmp_path / "p3dx-sh.yaml")))
    first = load_param_file_shared(path)
    first["kind"] = "changed"
    next(iter(v for v in first.values() if isinstance(v, dict))).clear()
    second = load_param_file_shared(path)
    assert second["kind"] == "robot-type"
    assert all(second[k] for k in second if isinstance(second[k], dict))
    assert len(parses) == 1


def test_shared_reads_see_a_rewritten_file(tmp_path: Path, parses) -> None:
    path = tmp_path / "Rover.yaml"
    path.write_text("kind: robot-name\nname: Rover\n")
    _aged(path)
    assert load_param_file_shared(path)["name"] == "Rover"
    new = tmp_path / "new.yaml"
    new.write_text("kind: robot-name\nname: Rove2\n")
    os.replace(new, path)  # as p2cfg's writers do: a new inode
    assert load_param_file_shared(path)["name"] == "Rove2"
    # in place, same size, and (as a coarse file-system clock would) the same mtime as before
    before = os.stat(path)
    path.write_text("kind: robot-name\nname: Rove3\n")
    os.utime(path, ns=(before.st_atime_ns, before.st_mtime_ns))
    assert load_param_file_shared(path)["name"] == "Rove3"  # recent: read afresh
    assert os.stat(path).st_mtime_ns == before.st_mtime_ns


def test_shared_reads_report_what_load_param_file_reports(tmp_path: Path) -> None:
    with pytest.raises(ParamFileError, match="no such file"):
        load_param_file_shared(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: robot-name\nname: [\n")
    with pytest.raises(ParamFileError):
        load_param_file_shared(bad)
    with pytest.raises(ParamFileError):  # an error is not remembered as a value
        load_param_file_shared(bad)


NAMED = "the robot's name 'p3dx-sh' is also a subclass name, so its name file is a type file"


@pytest.mark.parametrize("subclass,name,files,warnings", [
    ("p3dx-sh", "Rover", [("subclass", "p3dx-sh.yaml", True), ("name", "Rover.yaml", True)], []),
    ("P3DX-SH", None, [("subclass", "p3dx-sh.yaml", True)], []),  # lower-cased, as ARIA does
    ("p3at-sh", "p3dx-sh", [("subclass", "p3at-sh.yaml", False), ("name", "p3dx-sh.yaml", True)],
     [NAMED]),
    ("p3dx-sh", "rover", [("subclass", "p3dx-sh.yaml", True), ("name", "rover.yaml", False)], []),
])
def test_locate_finds_the_files_aria_loads_without_opening_any(tmp_path: Path, monkeypatch,
                                                               subclass, name, files,
                                                               warnings) -> None:
    from p2cfg.params import io

    shutil.copy(REPO / "params" / "p3dx-sh.yaml", tmp_path)
    (tmp_path / "Rover.yaml").write_text("kind: robot-name\nname: Rover\n")

    def no_reading(*_args, **_kwargs):
        raise AssertionError("locate read a file")

    monkeypatch.setattr(io, "read_bounded", no_reading)
    found = locate("Pioneer", subclass, name, tmp_path)
    assert [(e.role, Path(e.path).name, e.exists) for e in found.files] == files
    assert found.warnings == warnings
    monkeypatch.undo()
    full = lookup("Pioneer", subclass, name, tmp_path)  # the same files, then merged
    assert [e.to_dict() for e in full.files] == [e.to_dict() for e in found.files]


def test_locate_refuses_what_lookup_refuses(tmp_path: Path) -> None:
    for call in (locate, lookup):
        with pytest.raises(LookupFailed, match="unknown subclass"):
            call("Pioneer", "no-such-bot", "Rover", tmp_path)
        with pytest.raises(LookupFailed, match="no subclass"):
            call("Pioneer", "", "Rover", tmp_path)
