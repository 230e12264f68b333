"""The doctor's collector: connect, watch the SIPs, read the files, close; an Observation.

Nothing here moves the robot: the only commands sent are the handshake's,
CONFIG, IOREQUEST 1 (one IOpac), GYRO 1 and GYRO 0 (a client-side gyro's
packets, GyroType 1 only), PULSE and CLOSE; every command goes through
:func:`_guarded`, which refuses one that can move something (the motion
checks are in :mod:`p2cfg.doctor.motion`, run only with ``allow_motion``).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from typing import Any

from p2cfg.doctor.model import IoSample, LinkStats, Observation, SipSample
from p2cfg.errors import HandshakeError, LinkError, RefusedCommand

Say = Callable[[str], None]

#: ARCOS's close loop: how long to wait after CLOSE before connecting again to a stale session
STALE_WAIT = 1.0
IOREQUEST = 40
IO_PACKET, ENCODER_PACKET, GYRO_PACKET = 0xF0, 0x90, 0x98
GYRO = 58
#: the watch is never shorter than this (seconds)
MIN_WATCH = 1.0


def default_seconds(config: dict[str, Any] | None, sonar_num: int | None) -> float:
    """Long enough for every sonar disc to fire twice at the robot's SonarCycle (and two SIPs)."""
    from p2cfg.doctor.checks import BUILTIN_SIP_CYCLE, BUILTIN_SONAR_CYCLE, DISCS_PER_ARRAY

    cfg = config or {}
    sonar = cfg.get("SonarCycle") or BUILTIN_SONAR_CYCLE
    sip = cfg.get("SipCycle") or BUILTIN_SIP_CYCLE
    discs = min(DISCS_PER_ARRAY, sonar_num if isinstance(sonar_num, int) and sonar_num > 0
                else DISCS_PER_ARRAY)
    return max(MIN_WATCH, round(2 * sonar * discs / 1000.0 + 2 * sip / 1000.0, 2))


def _guarded(link: Any, command: int, arg: int | None = None) -> None:
    """Send ``command`` unless it can move something (never without allow_motion)."""
    from p2cfg.commandtable import BY_NUMBER

    spec = BY_NUMBER.get(command)
    if spec is not None and spec.moves_with(arg):
        raise RefusedCommand(f"doctor does not send {spec.name} without allow_motion")
    link.send(command, arg)


# ---------------------------------------------------------------- connecting


def open_link(url: str, *, baud_rates: list[int] | None, timeout: float,
              trace: Callable[[str], None] | None = None, log: Say | None = None,
              clock: Callable[[], float] | None = None, say: Say | None = None) -> tuple[Any, Any, str]:
    """A connected link, its RobotInfo, and the first handshake's error when a stale session
    was retried ("" when the first handshake worked: the report keeps what the retry hid).

    A handshake that fails (ARCOS refusing a new connection until its close loop ran
    after the last client left) is retried once on the same port: CLOSE at every rate,
    a wait of STALE_WAIT s, the handshake again; then once on a new connection (the
    transport may be gone).  ``say`` is told before the retry.
    """
    from p2cfg.link import Link

    def make() -> Any:
        if clock is None:
            return Link(url, baud_rates=baud_rates, timeout=timeout, trace=trace, log=log)
        return Link(url, baud_rates=baud_rates, timeout=timeout, trace=trace, log=log, clock=clock)

    link = make()
    try:
        return link, link.connect(), ""
    except HandshakeError as exc:
        first = exc
    if say is not None:
        say(f"note: the handshake failed ({first}); a stale session? sending CLOSE, waiting "
            f"{STALE_WAIT:g} s for the robot's close loop, then connecting again")
    try:
        _close_stale(link)
        return link, link.connect(), str(first) or "handshake failed"
    except LinkError:
        link.close()
    link = make()  # the transport itself may be gone (a TCP server that dropped us)
    try:
        return link, link.connect(), str(first) or "handshake failed"
    except LinkError as exc:
        link.close()
        exc.args = (f"{exc} (a second try after CLOSE and a {STALE_WAIT:g} s wait failed too)",)
        raise


def _close_stale(link: Any) -> None:
    """CLOSE at every rate the handshake may have left the port at, then wait STALE_WAIT s
    on the link's own clock (simulated time on a virtual-clock sim://)."""
    from p2cfg.protocol import Command

    if link.port is None:
        link.open()
    for rate in link.bauds or (None,):
        if rate is not None:
            link.port.baudrate = rate
        link.send(Command.CLOSE, 1)
    if link.bauds:
        link.port.baudrate = link.bauds[0]
    for _ in link.events(STALE_WAIT):
        pass


# ---------------------------------------------------------------- watching


def watch(link: Any, seconds: float, obs: Observation, *, start: float | None = None) -> None:
    """Collect SIPs and IOpacs for ``seconds`` on the link's clock from ``start`` (default now;
    the end of the handshake: the SIPs since OPEN wait in the port), asking for one IOpac."""
    start = link.clock() if start is None else start
    _guarded(link, IOREQUEST, 1)
    client_gyro = (obs.config or {}).get("GyroType") == 1
    if client_gyro:  # a client-side gyro sends GYROpacs after GYRO 1 (as ARIA asks on connect)
        _guarded(link, GYRO, 1)
        obs.gyro_packets = 0
    try:
        _collect(link, start, seconds, obs)
    finally:
        if client_gyro:
            _guarded(link, GYRO, 0)
    # a read may end up to one read slice after the watch: what came after it is not counted
    obs.seconds = min(link.clock() - start, seconds)


def _collect(link: Any, start: float, seconds: float, obs: Observation) -> None:
    from p2cfg.protocol import OtherPacket, SipReceived

    for event in link.events(max(0.0, start + seconds - link.clock())):
        t = link.clock() - start
        if t > seconds:
            continue
        if isinstance(event, SipReceived):
            sip = event.sip
            obs.sips.append(SipSample(round(t, 4), dict(sip.fields), tuple(sip.sonar), sip.moving))
        elif isinstance(event, OtherPacket) and event.type == IO_PACKET:
            obs.io.append(parse_io(t, event.data))
        elif isinstance(event, OtherPacket) and event.type == ENCODER_PACKET and len(event.data) >= 8:
            left = int.from_bytes(event.data[0:4], "little", signed=True)
            right = int.from_bytes(event.data[4:8], "little", signed=True)
            obs.encoders.append((round(t, 4), left, right))
        elif isinstance(event, OtherPacket) and event.type == GYRO_PACKET and obs.gyro_packets is not None:
            obs.gyro_packets += 1


def parse_io(t: float, data: bytes) -> IoSample:
    """An IOpac in the manual's layout: nDigIn, DIGIN, FRONTBUMPS, REARBUMPS, IRS, nDigOut,
    DIGOUT, nAn, then u16 analogs.  A packet that does not fit it keeps only ``raw``."""
    if len(data) < 8:
        return IoSample(round(t, 4), raw=bytes(data))
    n_an = data[7]
    if data[0] < 1 or data[5] < 1 or len(data) != 8 + 2 * n_an:
        return IoSample(round(t, 4), raw=bytes(data))
    return IoSample(round(t, 4), front_bumps=data[2], rear_bumps=data[3], digin=data[1],
                    raw=bytes(data))


def sip_count_byte(sample: SipSample) -> int:
    """The count byte of the SIP a sample came from (type, data and checksum bytes)."""
    from p2cfg.protocol import build_sip

    tail = "battery_x10" in sample.fields
    return len(build_sip(sample.fields, list(sample.sonar), moving=sample.moving, tail=tail)) + 2


def config_count_byte(config: Any) -> int:
    """The count byte of a CONFIG packet (type, data, checksum)."""
    from p2cfg.protocol.packets import build_config

    return len(build_config(config.values)) + len(config.extra) + 3


def link_stats(link: Any, info: Any, obs: Observation, stale: bool | str) -> LinkStats:
    stats = LinkStats(corrupt_frames=link.conn.corrupt_frames - info.corrupt_frames,
                      garbage_bytes=link.conn.garbage_bytes - info.garbage_bytes,
                      handshake_corrupt=info.corrupt_frames, handshake_garbage=info.garbage_bytes,
                      handshake_tries=info.tries, stale_retry=bool(stale),
                      stale_error=stale if isinstance(stale, str) else "", notes=list(info.notes))
    if info.config is not None:
        stats.config_count = config_count_byte(info.config)
    if obs.sips:
        stats.largest_sip_count = max(sip_count_byte(s) for s in obs.sips)
    if any("still connected" in n for n in info.notes):
        stats.stale_retry = True
    return stats


# ---------------------------------------------------------------- files


@contextlib.contextmanager
def in_background(func: Callable[..., None], *args: Any) -> Iterator[None]:
    """Run ``func(*args)`` in a thread while the block runs; its exception is raised after."""
    import threading

    failure: list[BaseException] = []

    def target() -> None:
        try:
            func(*args)
        except BaseException as exc:  # noqa: BLE001 - raised in the caller's thread
            failure.append(exc)

    thread = threading.Thread(target=target, name="p2cfg-doctor-files", daemon=True)
    thread.start()
    try:
        yield
    finally:
        thread.join()
    if failure:
        raise failure[0]


def read_image_values(path: str) -> dict[str, Any]:
    """A FLASH image's values by CONFIG name, and a ``.rop``'s own keys (BattConv, Sonar1...)."""
    from p2cfg.flash import read_image
    from p2cfg.flash.rop import is_rop, read_valid

    values: dict[str, Any] = {}
    if is_rop(path):
        values.update(read_valid(path).values)
    values.update(read_image(path).values)
    return values


def params_for(obs: Observation, params_dir: str | None) -> None:
    """The robot's parameter files, found as ARIA would (:func:`p2cfg.params.lookup`)."""
    from p2cfg.errors import P2cfgError
    from p2cfg.params.lookup import lookup

    try:
        found = lookup(obs.robot_class or None, obs.subclass, obs.name or None, params_dir)
    except P2cfgError as exc:
        obs.params_error = f"no parameter file: {exc}"
        return
    obs.params = found.effective
    obs.params_files = [_shown_path(str(f.path)) for f in found.files if f.exists]
    if not found.known_subclass and not obs.params_files:
        obs.params_error = (f"no parameter file for subclass {obs.subclass!r}: ARIA would use "
                            "its generic defaults")


def _shown_path(path: str) -> str:
    """``path`` relative to the current directory when it lies below it."""
    import os

    try:
        rel = os.path.relpath(path)
    except ValueError:  # another drive (Windows)
        return path
    return path if rel.startswith("..") else rel
