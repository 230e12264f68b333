"""Hostile bytes from a robot: the corpus in tests/data/hostile/wire.yaml, truncated CONFIGs,
1 MB of garbage, and end to end against a fake robot (``hostile://CASE``)."""

from __future__ import annotations

import random
import time
import tracemalloc
from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any

import pytest

from p2cfg.errors import P2cfgError
from p2cfg.protocol import (
    NEED_DATA,
    ConfigReply,
    Connection,
    FrameDecoder,
    Role,
    build_config,
    encode_frame,
    parse_config,
)
from tests.loadsafe import LOADED
from tests.reliability import hostile, matrix
from tests.reliability.make_corpus import DATA, expected_wire_text

CASES = hostile.wire_cases()
WIRE = [c for c in CASES if c["kind"] == "wire"]
ROBOT = [c for c in CASES if c["kind"] == "robot"]


def test_corpus_is_up_to_date() -> None:
    assert (DATA / "wire.yaml").read_text() == expected_wire_text(), (
        "tests/data/hostile/wire.yaml differs from what p2cfg makes of the hostile wire cases "
        "today. If p2cfg changed on purpose, check every changed expectation by hand against "
        "the protocol spec before running python -m tests.reliability.make_corpus; otherwise "
        "this is a regression in p2cfg: fix the code, not the corpus")


def events_of(data: bytes, chunks: list[int] | None = None) -> tuple[list[str], Connection]:
    """Feed ``data`` (in ``chunks``) to a host-role Connection; event kinds, Garbage runs merged."""
    conn = Connection(Role.HOST)
    kinds: list[str] = []
    pieces = [data] if chunks is None else []
    if chunks is not None:
        pos = 0
        for n in chunks:
            pieces.append(data[pos:pos + n])
            pos += n
        pieces.append(data[pos:])
    for piece in pieces:
        conn.receive_data(piece)
        while True:
            ev = conn.next_event()
            if ev is NEED_DATA:
                break
            name = type(ev).__name__
            if not (name == "Garbage" and kinds and kinds[-1] == "Garbage"):
                kinds.append(name)
    return kinds, conn


def _check(case: dict[str, Any], kinds: list[str], conn: Connection) -> None:
    if "events" in case:
        assert kinds == case["events"], case["what"]
    if "only" in case:
        assert set(kinds) <= set(case["only"]), case["what"]
    if "min_frames" in case:
        assert conn.frames_in >= case["min_frames"], case["what"]
    if "pending" in case:
        assert conn._decoder.pending == case["pending"]
    assert conn._decoder.pending <= 200, "the decoder holds more than one packet's worth of bytes"


@pytest.mark.parametrize("case", WIRE, ids=[c["name"] for c in WIRE])
def test_wire_case_whole(case: dict[str, Any]) -> None:
    kinds, conn = events_of(hostile.unhex(case["hex"]))
    _check(case, kinds, conn)


@pytest.mark.parametrize("case", WIRE, ids=[c["name"] for c in WIRE])
def test_wire_case_byte_by_byte(case: dict[str, Any]) -> None:
    data = hostile.unhex(case["hex"])
    kinds, conn = events_of(data, [1] * len(data))
    _check(case, kinds, conn)


@pytest.mark.parametrize("case", WIRE, ids=[c["name"] for c in WIRE])
def test_wire_case_random_chunks(case: dict[str, Any]) -> None:
    data = hostile.unhex(case["hex"])
    rng = random.Random(case["name"])
    chunks = []
    left = len(data)
    while left > 0:
        n = rng.randint(1, 17)
        chunks.append(n)
        left -= n
    kinds, conn = events_of(data, chunks)
    _check(case, kinds, conn)


FULL_CONFIG = {
    "Type": "Pioneer", "SubType": "p3dx-sh", "SerialNumber": "X1", "FourMotors": 0, "RotVelTop": 300,
    "TransVelTop": 1500, "RotAccelTop": 100, "TransAccelTop": 100, "PwmMax": 1000, "Name": "Full",
}


def _full_config_bytes() -> bytes:
    from p2cfg.protocol import CONFIG_FIELDS

    values: dict[str, Any] = {}
    for name, kind in CONFIG_FIELDS:
        values[name] = FULL_CONFIG.get(name, "S" if kind == "str" else 1)
    return build_config(values)


def test_every_truncated_config_length() -> None:
    """CONFIG data cut at every length 0..N parses without raising; fields before the cut are whole."""
    full = _full_config_bytes()
    whole = parse_config(full)
    assert not whole.absent and not whole.warnings
    for n in range(len(full) + 1):
        cfg = parse_config(full[:n])
        for name, value in cfg.values.items():
            if not any(name in w for w in cfg.warnings):
                assert value == whole.values[name], (n, name)
        assert set(cfg.values) | set(cfg.absent) == set(whole.values)
        # and framed, through the connection (a frame holds at most 195 body bytes)
        if n <= 194:
            kinds, conn = events_of(encode_frame(b"\x20" + full[:n]))
            assert kinds == ["ConfigReply"]


def test_truncated_config_framed_events() -> None:
    full = _full_config_bytes()[:194]
    conn = Connection(Role.HOST)
    conn.receive_data(encode_frame(b"\x20" + full))
    ev = conn.next_event()
    assert isinstance(ev, ConfigReply)


def test_one_megabyte_of_garbage_is_bounded() -> None:
    data = random.Random(1).randbytes(1_000_000)
    tracemalloc.start()
    t0 = time.perf_counter()
    try:
        for chunks in (None, [4096] * 244):
            kinds, conn = events_of(data, chunks)
            assert set(kinds) <= {"Garbage", "CorruptFrame", "OtherPacket", "SyncEcho", "SipReceived",
                                  "ConfigReply", "IdentityReply", "MalformedPacket"}
            assert conn._decoder.pending <= 200
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    elapsed = time.perf_counter() - t0
    assert elapsed < 20.0 + LOADED, f"1 MB of garbage took {elapsed:.1f} s"  # linear, not quadratic
    assert peak < 64 * 1024 * 1024, f"peak memory {peak} bytes"


def test_garbage_of_fa_fb_with_max_counts_is_bounded() -> None:
    """The worst case for the hunt: a false header at every other byte, each claiming 197 bytes."""
    data = b"\xfa\xfb\xc5" * 100_000
    t0 = time.perf_counter()
    kinds, conn = events_of(data)
    assert set(kinds) <= {"Garbage", "CorruptFrame"}
    assert time.perf_counter() - t0 < 30.0 + LOADED  # linear, not quadratic


def test_frame_decoder_alone_never_raises_on_corpus() -> None:
    for case in WIRE:
        d = FrameDecoder()
        d.feed(hostile.unhex(case["hex"]))
        for _ in range(100_000):
            if d.next() is NEED_DATA:
                break
        else:  # pragma: no cover
            pytest.fail(f"{case['name']}: the decoder did not settle")


# ------------------------------------------------------------------ end to end


E2E_COMMANDS = ("identify", "lookup")


def expectation(case: dict[str, Any], command: str) -> dict[str, Any]:
    want = case.get(command)
    if want is None:
        if command == "lookup" and case["identify"]["exit"] == 3:
            return {"exit": 3}
        return {"exit": (0, 1)} if command == "lookup" else {"exit": 0}
    return want


@pytest.fixture(scope="module")
def e2e_results() -> Iterator[dict[tuple[str, str], Future[hostile.Result]]]:
    """Every end-to-end case, run as subprocesses a few at a time (failures wait for --timeout),
    started in the background: each test waits for its own case only."""
    with ThreadPoolExecutor(max_workers=6) as pool:
        futures = {(c["name"], cmd): pool.submit(hostile.run_fake_robot, c["name"], cmd)
                   for c in ROBOT for cmd in E2E_COMMANDS}
        yield futures
        for fut in futures.values():
            fut.cancel()


@pytest.mark.slow  # the cases wait for --timeout (one module fixture): started first
@pytest.mark.parametrize("case", ROBOT, ids=[c["name"] for c in ROBOT])
@pytest.mark.parametrize("command", E2E_COMMANDS)
def test_fake_robot_end_to_end(case: dict[str, Any], command: str,
                               e2e_results: dict[tuple[str, str], Future[hostile.Result]]) -> None:
    want = expectation(case, command)
    res = e2e_results[(case["name"], command)].result()
    assert res.code is not None, f"hung: killed after {max(hostile.LIMIT, matrix.KILL_LIMIT)} s"
    assert "Traceback" not in res.stderr, res.stderr
    assert "\x1b" not in res.stdout and "\x1b" not in res.stderr, "raw ESC reached the terminal"
    assert "\x07" not in res.stdout and "\x07" not in res.stderr, "raw BEL reached the terminal"
    codes = want["exit"] if isinstance(want["exit"], (list, tuple)) else (want["exit"],)
    assert res.code in codes, (res.code, res.stdout, res.stderr)
    if res.code:
        assert "p2cfg: error:" in res.stderr
    for text in want.get("stdout", []):
        assert text in res.stdout, (text, res.stdout)
    for text in want.get("stderr", []):
        assert text in res.stderr, (text, res.stderr)
    assert res.seconds < hostile.TIMEOUT + matrix.suite_slack()  # never waits --timeout twice


def test_in_process_link_only_raises_p2cfg_errors() -> None:
    """Every robot case through the library: a result or a P2cfgError, nothing else."""
    from p2cfg.link import identify_robot

    hostile.install()
    for case in ROBOT:
        if case["name"] == "robot-flood":
            continue
        try:
            identify_robot(f"hostile://{case['name']}", timeout=1.0)
        except P2cfgError:
            pass


@pytest.mark.parametrize("sub", ["show", "pull"])
def test_robot_without_config(sub: str, tmp_path: Any) -> None:
    """A robot that never sends CONFIG: robot show/pull fail cleanly (exit 3), pull writes nothing."""
    from tests.reliability import matrix

    why = matrix.command_available(f"robot {sub}")
    if why:
        pytest.skip(why)
    target = tmp_path / "image.yaml"
    extra = [str(target)] if sub == "pull" else []
    res = hostile.run_fake_robot("robot-no-config", "robot", sub, *extra)
    assert res.code == 3, (res.code, res.stdout, res.stderr)
    assert "Traceback" not in res.stderr and "p2cfg: error:" in res.stderr and "CONFIG" in res.stderr
    assert not target.exists() and list(tmp_path.iterdir()) == []
