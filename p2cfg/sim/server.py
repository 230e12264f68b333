"""Serving simulated robots on TCP ports and pseudo-terminals, in one event loop.

One :class:`SimServer` runs any number of robots with a single
``selectors`` loop (no thread per robot): each robot is an endpoint, a TCP
listening socket (one client at a time, as AMRISim does: a second client is
accepted and closed at once) or a pty master.  The loop sleeps until the
next socket event or the earliest robot deadline (SIP cycle, delayed reply,
watchdog, baud fall-back).

With ``relisten_delay`` the TCP port stops listening for that long after a
client leaves, as AMRISim does (about 80 ms): a client connecting then is
refused, and must retry.

TCP links have no baud rate (as in AMRISim).  On a pty, the client's baud is
read from the terminal settings (termios) each time bytes move; when it
differs from the rate the robot listens at, bytes are garbled both ways.

:meth:`SimServer.stop` may be called from another thread or a signal
handler; :meth:`SimServer.close` closes every socket and pty.
"""

from __future__ import annotations

import errno
import os
import selectors
import socket
import threading
import time
from collections.abc import Callable

from p2cfg.errors import PortOpenError
from p2cfg.sim import track
from p2cfg.sim.robot import SimRobot, garble

LogFn = Callable[[str], None]

#: bytes kept for a slow TCP client before the oldest output is dropped
MAX_BACKLOG = 64 * 1024


def _termios_baud(fd: int) -> int | None:
    """The rate the client set on the pty (``None``: none known, e.g. no termios).

    A rate without a ``B`` constant (``--baud 12345``: pyserial sets it with
    Linux's BOTHER) is read with TCGETS2; failing that it is 1, a rate no
    robot listens at, so the bytes garble as they would on a real line."""
    try:
        import termios

        attrs = termios.tcgetattr(fd)
    except (ImportError, OSError):
        return None
    speed = attrs[5]  # ospeed
    for name in dir(termios):
        if name.startswith("B") and name[1:].isdigit() and getattr(termios, name) == speed:
            rate = int(name[1:])
            return rate or None
    return _custom_baud(fd) or 1


def _custom_baud(fd: int) -> int | None:
    """The output rate of a Linux termios2 (custom) speed, or ``None``."""
    try:
        import array
        import fcntl

        buf = array.array("I", [0] * 64)
        fcntl.ioctl(fd, 0x802C542A, buf)  # TCGETS2
    except (ImportError, OSError):
        return None
    # struct termios2: 4 flag words, c_line and c_cc[19] (5 words), c_ispeed, c_ospeed
    return int(buf[10]) or None


class _Endpoint:
    def __init__(self, server: SimServer, robot: SimRobot, label: str) -> None:
        self.server = server
        self.robot = robot
        self.label = label

    # the I/O fd the robot talks on (None when no client)
    def send(self, data: bytes) -> None:
        raise NotImplementedError

    def client_baud(self) -> int | None:
        return None

    def deliver(self, data: bytes, now: float) -> None:
        robot = self.robot
        baud = self.client_baud()
        out = robot.receive(data, now, baud=baud)
        if out:
            self.send(out)
        self.check_link()

    def tick(self, now: float) -> None:
        out = self.robot.poll(now)
        if out:
            self.send(out)
        self.check_link()

    def check_link(self) -> None:
        """React to a robot that dropped the link (disconnect fault)."""

    def close(self) -> None:
        raise NotImplementedError


class TcpEndpoint(_Endpoint):
    def __init__(self, server: SimServer, robot: SimRobot, listener: socket.socket) -> None:
        host, port = listener.getsockname()[:2]
        super().__init__(server, robot, f"{host}:{port}")
        self.address = (host, port)
        self.listener: socket.socket | None = listener
        #: when the listener closed for --relisten-delay opens again (monotonic time)
        self.relisten_at: float | None = None
        self.client: socket.socket | None = None
        self.peer = ""
        self.outbuf = bytearray()
        robot.serial_line = False
        server.sel.register(listener, selectors.EVENT_READ, (self, "accept"))

    def on_accept(self) -> None:
        if self.listener is None:
            return
        try:
            sock, addr = self.listener.accept()
        except (BlockingIOError, InterruptedError):
            return
        peer = f"{addr[0]}:{addr[1]}"
        if self.client is not None:
            self.server.log(f"{self.label}: refused {peer}: a client is already connected")
            sock.close()
            return
        sock.setblocking(False)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.client = sock
        self.peer = peer
        self.outbuf.clear()
        now = time.monotonic()
        if self.robot._started and not self.robot.is_open:
            self.robot.link_reset(now)
        self.robot.start(now)
        self.server.sel.register(sock, selectors.EVENT_READ, (self, "client"))
        self.server.log(f"{self.label}: client {peer} connected")

    def on_client(self, mask: int) -> None:
        sock = self.client
        if sock is None:
            return
        if mask & selectors.EVENT_READ:
            try:
                data = sock.recv(65536)
            except (BlockingIOError, InterruptedError):
                data = None
            except OSError:
                data = b""
            if data == b"":
                self.drop_client("disconnected")
                return
            if data:
                self.deliver(data, time.monotonic())
        if mask & selectors.EVENT_WRITE and self.client is not None:
            self._flush()

    def send(self, data: bytes) -> None:
        if self.client is None:
            return  # nobody listening: the bytes go nowhere
        self.outbuf += data
        if len(self.outbuf) > MAX_BACKLOG:
            del self.outbuf[: len(self.outbuf) - MAX_BACKLOG]
        self._flush()

    def _flush(self) -> None:
        sock = self.client
        if sock is None:
            return
        while self.outbuf:
            try:
                n = sock.send(self.outbuf)
            except (BlockingIOError, InterruptedError):
                break
            except OSError:
                self.drop_client("connection lost")
                return
            del self.outbuf[:n]
        events = selectors.EVENT_READ | (selectors.EVENT_WRITE if self.outbuf else 0)
        self.server.sel.modify(sock, events, (self, "client"))

    def check_link(self) -> None:
        if self.client is not None and self.robot.link_down:
            self._flush()
            if self.client is not None:
                self.drop_client(f"dropped by the robot ({self.robot.disconnect_reason} fault)")

    def drop_client(self, why: str) -> None:
        sock = self.client
        if sock is None:
            return
        self.client = None
        self.outbuf.clear()
        try:
            self.server.sel.unregister(sock)
        except (KeyError, ValueError):
            pass
        sock.close()
        self.server.log(f"{self.label}: client {self.peer} {why}")
        # AMRISim ends the session when the client goes away
        self.robot.link_reset(time.monotonic())
        delay = self.server.relisten_delay
        if delay > 0 and self.server.is_open and self.listener is not None:
            # ... and, like AMRISim, stops listening for a moment
            self._close_listener()
            self.relisten_at = time.monotonic() + delay
            self.server.log(f"{self.label}: not listening for {delay:g} s")

    def relisten(self, now: float) -> None:
        """Listen again after --relisten-delay (later again if the port was taken meanwhile)."""
        try:
            sock = _listen(*self.address)
        except ListenError as exc:
            self.server.log(f"{self.label}: {exc}; trying again")
            self.relisten_at = now + max(self.server.relisten_delay, 0.05)
            return
        self.relisten_at = None
        self.listener = sock
        self.server.sel.register(sock, selectors.EVENT_READ, (self, "accept"))
        self.server.log(f"{self.label}: listening again")

    def _close_listener(self) -> None:
        listener, self.listener = self.listener, None
        if listener is None:
            return
        try:
            self.server.sel.unregister(listener)
        except (KeyError, ValueError):
            pass
        listener.close()

    def close(self) -> None:
        if self.client is not None:
            self.drop_client("closed (server stopping)")
        self.relisten_at = None
        self._close_listener()


class PtyEndpoint(_Endpoint):
    def __init__(self, server: SimServer, robot: SimRobot) -> None:
        import tty

        master, slave = os.openpty()
        try:
            tty.setraw(slave)
            os.set_blocking(master, False)
            self.path = os.ttyname(slave)
        except OSError:
            os.close(master)
            os.close(slave)
            raise
        super().__init__(server, robot, self.path)
        self.master = master
        # keep the slave open so the master never reads EIO between clients
        self.slave = slave
        robot.serial_line = True
        robot.start(time.monotonic())
        server.sel.register(master, selectors.EVENT_READ, (self, "pty"))

    def client_baud(self) -> int | None:
        return _termios_baud(self.slave)

    def on_pty(self, mask: int) -> None:
        try:
            data = os.read(self.master, 65536)
        except (BlockingIOError, InterruptedError):
            return
        except OSError as exc:
            if exc.errno == errno.EIO:
                return
            raise
        if data:
            self.deliver(data, time.monotonic())

    def send(self, data: bytes) -> None:
        baud = self.client_baud()
        if baud is not None and baud != self.robot.baud:
            data = garble(data, self.robot.baud, baud)
        try:
            os.write(self.master, data)
        except (BlockingIOError, InterruptedError):
            pass  # nobody reads: a serial line just loses the bytes
        except OSError:
            pass

    def check_link(self) -> None:
        if self.robot.link_down:
            # a pty cannot be "unplugged": reset the session instead
            self.server.log(f"{self.label}: link dropped by the robot ({self.robot.disconnect_reason} fault)")
            self.robot.link_reset(time.monotonic())

    def close(self) -> None:
        try:
            self.server.sel.unregister(self.master)
        except (KeyError, ValueError):
            pass
        for fd in (self.master, self.slave):
            try:
                os.close(fd)
            except OSError:
                pass


class ListenError(PortOpenError):
    """A TCP address cannot be listened on."""

    def __init__(self, message: str, *, hint: str = "", in_use: bool = False) -> None:
        super().__init__(message, hint=hint)
        self.in_use = in_use


def _listen(host: str, port: int) -> socket.socket:
    """A non-blocking listening socket on ``host:port``."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    sock = socket.socket(family, socket.SOCK_STREAM)
    try:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((host, port))
        sock.listen(4)
        sock.setblocking(False)
    except (OSError, OverflowError) as exc:
        sock.close()
        where = f"[{host}]:{port}" if ":" in host else f"{host}:{port}"
        if isinstance(exc, OSError) and exc.errno == errno.EADDRINUSE:
            raise ListenError(
                f"cannot listen on {where}: the address is already in use",
                hint="another simulator or program serves there: stop it, pick another "
                "--listen port (0 picks a free one), or give --next-free to serve on the next "
                "free port", in_use=True) from exc
        reason = exc.strerror if isinstance(exc, OSError) and exc.strerror else str(exc)
        raise ListenError(f"cannot listen on {where}: {reason}",
                          hint="give an address of this machine (127.0.0.1 for this "
                          "machine only, 0.0.0.0 for every interface) and a port 0..65535") from exc
    return sock


class SimServer:
    """Robots on TCP ports and ptys, served by one event loop."""

    def __init__(self, *, log: LogFn | None = None, relisten_delay: float = 0.0) -> None:
        self.sel = selectors.DefaultSelector()
        #: seconds a TCP port stops listening after its client leaves (AMRISim: about 0.08)
        self.relisten_delay = relisten_delay
        self.endpoints: list[_Endpoint] = []
        self._log = log
        self._stop = threading.Event()
        self._wake_r, self._wake_w = socket.socketpair()
        self._wake_r.setblocking(False)
        self._wake_w.setblocking(False)
        self.sel.register(self._wake_r, selectors.EVENT_READ, (None, "wake"))
        self.is_open = True
        track(self)

    def log(self, text: str) -> None:
        if self._log:
            self._log(text)

    # ------------------------------------------------------------ endpoints

    def add_tcp(self, robot: SimRobot, host: str = "127.0.0.1", port: int = 8101,
                *, search: int = 1) -> tuple[str, int]:
        """Serve ``robot`` on a TCP port.

        A busy port is an error, unless ``search`` > 1: then the next ``search - 1``
        ports are tried too (as AMRISim does).  Port 0 picks a free port.
        """
        tries = 1 if port == 0 else max(1, min(search, 65536 - port))
        last: ListenError | None = None
        for candidate in range(port, port + tries):
            try:
                sock = _listen(host, candidate)
            except ListenError as exc:
                last = exc
                if not exc.in_use:
                    break
                continue
            return self._serve(robot, sock)
        assert last is not None
        raise last

    def add_tcp_block(self, robots: list[SimRobot], host: str, port: int, *,
                      next_free: bool = False) -> list[tuple[str, int]]:
        """Serve ``robots`` on consecutive ports from ``port`` (0: any free ports).

        A busy port in the block is an error, unless ``next_free``: then the
        block moves past it, so the ports stay consecutive.
        """
        if port == 0:
            if len(robots) == 1:
                return [self.add_tcp(robots[0], host, 0)]
            return self._serve_block(robots, self._free_block(host, len(robots)))
        base = port
        while True:
            if base + len(robots) - 1 > 65535:
                raise PortOpenError(
                    f"cannot listen on {len(robots)} consecutive ports from {host}:{port}: "
                    "no free block below 65536",
                    hint="pick another --listen port")
            socks: list[socket.socket] = []
            try:
                for i in range(len(robots)):
                    socks.append(_listen(host, base + i))
            except ListenError as exc:
                for sock in socks:
                    sock.close()
                if not (next_free and exc.in_use):
                    raise
                base += len(socks) + 1
                continue
            return [self._serve(robot, sock) for robot, sock in zip(robots, socks, strict=True)]

    def _serve_block(self, robots: list[SimRobot], socks: list[socket.socket]) -> list[tuple[str, int]]:
        return [self._serve(robot, sock) for robot, sock in zip(robots, socks, strict=True)]

    @staticmethod
    def _free_block(host: str, n: int, tries: int = 50) -> list[socket.socket]:
        """Listening sockets on ``n`` consecutive free ports: the first one the system picks."""
        for _ in range(tries):
            socks = [_listen(host, 0)]
            first = socks[0].getsockname()[1]
            try:
                if first + n - 1 > 65535:
                    raise ListenError("no room above", in_use=True)
                for i in range(1, n):
                    socks.append(_listen(host, first + i))
                return socks
            except ListenError as exc:
                if not exc.in_use:
                    raise
            finally:
                if len(socks) < n:
                    for sock in socks:
                        sock.close()
        raise PortOpenError(f"cannot find {n} consecutive free ports on {host}",
                            hint="give a --listen port to start the block at")

    def _serve(self, robot: SimRobot, sock: socket.socket) -> tuple[str, int]:
        ep = TcpEndpoint(self, robot, sock)
        if not robot.label:
            robot.label = f"[{ep.label}]"
        self.endpoints.append(ep)
        return ep.address

    def add_pty(self, robot: SimRobot) -> str:
        """Serve ``robot`` on a new pseudo-terminal; returns the slave device path."""
        try:
            ep = PtyEndpoint(self, robot)
        except OSError as exc:
            raise PortOpenError(f"cannot create a pseudo-terminal: {exc}") from exc
        if not robot.label:
            robot.label = f"[{ep.label}]"
        self.endpoints.append(ep)
        return ep.path

    # ------------------------------------------------------------ loop

    def stop(self) -> None:
        """Ask :meth:`serve_forever` to return (thread- and signal-safe)."""
        self._stop.set()
        try:
            self._wake_w.send(b"x")
        except OSError:
            pass

    def serve_forever(self) -> None:
        while not self._stop.is_set():
            self.run_once()

    def run_once(self, max_wait: float = 0.5) -> None:
        now = time.monotonic()
        deadline = now + max_wait
        for ep in self.endpoints:
            for d in (ep.robot.next_deadline(), getattr(ep, "relisten_at", None)):
                if d is not None and d < deadline:
                    deadline = d
        timeout = max(0.0, deadline - now)
        for key, mask in self.sel.select(timeout):
            ep, what = key.data
            if what == "wake":
                try:
                    while self._wake_r.recv(512):
                        pass
                except OSError:
                    pass
            elif what == "accept":
                ep.on_accept()
            elif what == "client":
                ep.on_client(mask)
            elif what == "pty":
                ep.on_pty(mask)
        now = time.monotonic()
        for ep in self.endpoints:
            d = ep.robot.next_deadline()
            if d is not None and d <= now:
                ep.tick(now)
            if isinstance(ep, TcpEndpoint) and ep.relisten_at is not None and ep.relisten_at <= now:
                ep.relisten(now)

    def close(self) -> None:
        if not self.is_open:
            return
        self.is_open = False
        for ep in self.endpoints:
            ep.close()
        self.endpoints.clear()
        try:
            self.sel.unregister(self._wake_r)
        except (KeyError, ValueError):
            pass
        self._wake_r.close()
        self._wake_w.close()
        self.sel.close()

    def __enter__(self) -> SimServer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class ServerThread:
    """A :class:`SimServer` running in a background thread (for tests and demos)."""

    def __init__(self, server: SimServer) -> None:
        self.server = server
        self.thread = threading.Thread(target=self._run, name="p2cfg-sim-server", daemon=True)
        self.error: BaseException | None = None

    def _run(self) -> None:
        try:
            self.server.serve_forever()
        except BaseException as exc:  # noqa: BLE001 - reported by stop()
            self.error = exc

    def __enter__(self) -> SimServer:
        self.thread.start()
        return self.server

    def __exit__(self, *exc: object) -> None:
        self.server.stop()
        self.thread.join(5)
        self.server.close()
        if self.error is not None:
            raise self.error
