"""Every file p2cfg writes goes through here: atomic, locked, and polite about permissions.

* :func:`write_text` replaces (or creates) a file atomically: a temporary file
  in the same directory is written, fsynced and renamed over the target, and
  the directory is fsynced, so readers see the old file or the new one, whole.
* :func:`locked_all` holds the locks of several directories, in one order for
  every run, for a change that writes in more than one.
* :func:`update_text` is the read-modify-write: under the lock it re-reads the
  file's latest content, calls ``transform`` on it and writes the result before
  letting go, so concurrent updaters serialize and none of their changes is lost.

Both take an advisory lock on the target's directory (``fcntl.flock`` on the
directory itself, so no lock files are left beside the user's files).  Where
``flock`` is missing or the file system refuses it, an ``O_EXCL`` lock file
``.NAME.lock`` beside the target is used instead, with a bounded wait; it holds
its owner (host and process id), and one whose owner on this host is gone is removed.

Refused (exit code 2, :class:`WriteRefused`): a target that is a directory,
FIFO, device or socket; a symbolic link (the link would be replaced by a file);
and, unless ``force``, a file the user may not write: ``os.access`` says no, or
it has no write bit at all (which also holds for root, whom ``os.access`` never
refuses).  A replaced file keeps its permission bits and, where the user may
set them, its owner and group.

Every writer says the kind of file it writes (``kind=``); what is at the target
is judged by :func:`p2cfg.writeguard.guard_target` under the lock, before
anything is written: another kind, another robot's file, or a file of the
kind that does not read is not replaced (some not even with ``force``).

Temporary files are named ``.NAME.p2cfg-PID-XXXXXXXX.tmp``; one a killed run
left behind is removed by the next run that takes the directory's lock
(:func:`clean_stale`).
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
import tempfile
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from p2cfg.errors import ParamFileError
from p2cfg.writeguard import WriteRefused as WriteRefused

try:  # pragma: no cover - present on every POSIX system
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]

#: how long a writer waits for another run's lock before giving up (seconds)
LOCK_TIMEOUT = 30.0
#: in the name of every temporary file: ``.NAME.p2cfg-PID-XXXXXXXX.tmp`` (see :func:`clean_stale`)
TMP_MARK = ".p2cfg-"
#: the largest file :func:`update_text` reads back (bytes)
MAX_READ = 64 * 1024 * 1024


class FileBusy(ParamFileError):
    """Another run held the file's lock for longer than :data:`LOCK_TIMEOUT`."""


def write_text(path: str | os.PathLike[str], text: str | bytes, *, kind: str,
               identity: dict[str, str] | None = None, force: bool = False,
               new_only: bool = False, mode: int | None = None) -> None:
    """Write ``text``, a file of ``kind``, to ``path`` atomically, under the lock.

    What is there is judged by :func:`p2cfg.writeguard.guard_target` first
    (``identity``: the robot the file is for).  ``new_only`` refuses an existing
    file; ``force`` replaces a read-only one (and what the guard lets it replace);
    ``mode`` is the permission bits of a new file (default: 0o666 less the umask).
    """
    target = Path(path)
    with locked(target):
        check_target(target, kind=kind, identity=identity, force=force, new_only=new_only)
        _write_locked(target, _encode(text), force=force, mode=mode)


def update_text(path: str | os.PathLike[str], transform: Callable[[str | None], str], *,
                kind: str, identity: dict[str, str] | None = None, force: bool = False,
                edit: bool = False, force_robot: bool | None = None) -> str:
    """Apply ``transform`` to the latest content of ``path`` and write the result.

    ``transform`` gets the file's text (``None`` when it does not exist; bytes
    that are not UTF-8 arrive as surrogate escapes and are written back as they
    were) and returns the new text.  It runs while the lock is held, so it sees
    every change an earlier updater made; it may raise to write nothing.  An
    unchanged result is not written.  Returns the new text.

    ``kind``, ``identity``, ``force`` and ``force_robot`` are the guard's (see
    :func:`write_text`, :func:`p2cfg.writeguard.guard_target`),
    judged before ``transform`` runs; ``edit``: ``transform`` changes the file
    that is there, whatever its kind (a new file is of ``kind``).
    """
    from p2cfg.writeguard import guard_target

    target = Path(path)
    with locked(target):
        check_writable(target, force=True)  # before reading: a FIFO would block; no links
        old = _read_locked(target)
        guard_target(target, None if old is None else _encode(old), kind=kind, identity=identity,
                     force=force, edit=edit, force_robot=force_robot)
        new = transform(old)
        if new != old:
            _write_locked(target, _encode(new), force=force, mode=None)
        return new


def check_target(path: str | os.PathLike[str], *, kind: str,
                 identity: dict[str, str] | None = None, force: bool = False,
                 new_only: bool = False) -> None:
    """Raise unless a file of ``kind`` may be written to ``path`` (what :func:`write_text` checks).

    A command calls it before it connects or drives, so a refusal costs nothing;
    the write checks again under the lock.
    """
    from p2cfg.writeguard import guard_target

    target = Path(path)
    st = _lstat(target)
    if st is not None:
        _check_stat(target, st, force=force)
    old = _read_existing(target) if st is not None else None
    # new_only: what even --force would not replace is said as such; the rest "exists"
    guard_target(target, old, kind=kind, identity=identity, force=force or new_only)
    if new_only and st is not None:
        raise ParamFileError("already exists; not overwriting it", path=str(target),
                             hint="give --force to replace it, or another file name")


def _read_existing(target: Path) -> bytes:
    """The bytes of a file about to be replaced; one that cannot be read is refused."""
    try:
        with open(target, "rb") as fh:
            return fh.read(MAX_READ)
    except OSError as exc:
        raise WriteRefused(f"cannot be read ({exc.strerror or exc}), so p2cfg cannot tell what "
                           "replacing it would lose", path=str(target), reason="unreadable",
                           hint="make it readable (chmod u+r) to let p2cfg judge it") from exc


def check_writable(path: str | os.PathLike[str], *, force: bool = False) -> None:
    """Raise :class:`WriteRefused` if ``path`` exists and p2cfg would not replace it."""
    target = Path(path)
    st = _lstat(target)
    if st is not None:
        _check_stat(target, st, force=force)


def _lstat(target: Path) -> os.stat_result | None:
    try:
        return os.lstat(target)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise ParamFileError(f"cannot write: {exc.strerror or exc}", path=str(target)) from exc


def _check_stat(target: Path, st: os.stat_result, *, force: bool) -> None:
    """Refuse links and non-regular files always, read-only files unless ``force``."""
    if stat.S_ISLNK(st.st_mode):
        raise WriteRefused(
            "is a symbolic link; p2cfg does not write through links (the link would be replaced "
            "by a file)",
            path=str(target), reason="link",
            hint=f"edit the file it points to: {os.path.realpath(target)}",
        )
    if not stat.S_ISREG(st.st_mode):
        raise WriteRefused(f"is {_kind(st.st_mode)}, not a regular file; not writing it",
                           path=str(target), hint="give the path of a file", reason="not-regular")
    if force:
        return
    if not st.st_mode & 0o222 or not os.access(target, os.W_OK):
        raise WriteRefused(
            "is read-only: you may not write it, and p2cfg does not replace it behind your back",
            path=str(target), reason="read-only",
            hint="make it writable (chmod u+w), or use --force to replace it",
        )


def _kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    return "not a regular file"  # pragma: no cover


def _encode(text: str | bytes) -> bytes:
    return text.encode("utf-8", "surrogateescape") if isinstance(text, str) else text


def _read_locked(target: Path) -> str | None:
    try:
        with open(target, "rb") as fh:
            raw = fh.read(MAX_READ + 1)
    except FileNotFoundError:
        return None
    except OSError as exc:
        raise ParamFileError(f"cannot read: {exc.strerror or exc}", path=str(target)) from exc
    if len(raw) > MAX_READ:
        raise ParamFileError(f"is larger than {MAX_READ // (1024 * 1024)} MiB; not editing it",
                             path=str(target))
    return raw.decode("utf-8", "surrogateescape")


# -- the write ---------------------------------------------------------------------


def _write_locked(target: Path, data: bytes, *, force: bool, mode: int | None) -> None:
    directory = target.parent if str(target.parent) else Path(".")
    st = _lstat(target)
    if st is not None:
        _check_stat(target, st, force=force)
        bits = stat.S_IMODE(st.st_mode)
    elif mode is not None:
        bits = mode
    else:
        umask = os.umask(0)
        os.umask(umask)
        bits = 0o666 & ~umask
    tmp = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{target.name}{TMP_MARK}{os.getpid()}-", suffix=".tmp",
                                   dir=directory)
        try:
            _write_all(fd, data)
            os.fchmod(fd, bits)
            if st is not None:
                _keep_owner(fd, st)
            os.fsync(fd)
        finally:
            os.close(fd)
        os.replace(tmp, target)
        tmp = None
        _fsync_dir(directory)
    except OSError as exc:
        raise ParamFileError(f"cannot write: {exc.strerror or exc}", path=str(target)) from exc
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def clean_stale(directory: Path, target: Path | None = None) -> list[str]:
    """Remove the temporary files a killed run left in ``directory``; the names removed.

    Called with the directory's lock held.  Only p2cfg's own marked temporary
    files (``.NAME.p2cfg-PID-XXXXXXXX.tmp``) whose run (PID) is no longer running
    on this host are removed (``target``: only its own, for the lock-file
    fallback, where runs on other files of the directory go on).  An unmarked
    ``.NAME.XXXXXXXX.tmp`` is never touched: it may be the user's (attack #1).
    """
    now = time.time()
    removed: list[str] = []
    try:
        entries = list(os.scandir(directory))
    except OSError:
        return removed
    for entry in entries:
        name = entry.name
        if not (name.startswith(".") and name.endswith(".tmp")):
            continue
        owner = _temp_owner(name)
        if owner is None or (target is not None and owner != target.name):
            continue
        with contextlib.suppress(OSError):
            if entry.is_file(follow_symlinks=False) and entry.stat(follow_symlinks=False).st_mtime <= now:
                os.unlink(entry.path)
                removed.append(name)
    return removed


def _temp_owner(name: str) -> str | None:
    """The file a temporary file named ``name`` was for, if p2cfg made it (``.NAME.p2cfg-PID-XXXXXXXX.tmp``)
    and the run that made it (PID, on this host) is no longer running; else ``None``.

    Never an unmarked name: ``.thesis.tex.20261221.tmp`` is the user's (attack #1).
    """
    owner, mark, tail = name[1:-len(".tmp")].rpartition(TMP_MARK)
    pid, dash, rand = tail.partition("-")
    if not (owner and mark and pid.isdigit() and dash and len(rand) == 8
            and rand.replace("_", "").isalnum()):
        return None
    return owner if _dead(int(pid)) else None


def _dead(pid: int) -> bool:
    """Whether no process ``pid`` runs on this host (this process counts as running)."""
    if pid == os.getpid() or pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except (OSError, OverflowError):
        return False
    return False


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        n = os.write(fd, view)
        view = view[n:]


def _keep_owner(fd: int, st: os.stat_result) -> None:
    """Give the new file the old one's owner and group, as far as the user may."""
    fchown = getattr(os, "fchown", None)
    if fchown is None:  # pragma: no cover - Windows
        return
    try:
        fchown(fd, st.st_uid, st.st_gid)
    except OSError:
        with contextlib.suppress(OSError):  # not root: the group, if the user is in it
            fchown(fd, -1, st.st_gid)


def _fsync_dir(directory: Path) -> None:
    try:
        dfd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except OSError:  # pragma: no cover - e.g. Windows
        return
    try:
        os.fsync(dfd)
    except OSError:  # pragma: no cover
        pass
    finally:
        os.close(dfd)


# -- the lock ----------------------------------------------------------------------


_guard = threading.Lock()
#: per directory (st_dev, st_ino): [the threads' lock, how deep the owner holds it, flock fd]
_held: dict[tuple[int, int], list[Any]] = {}


@contextlib.contextmanager
def locked(path: str | os.PathLike[str], *, timeout: float | None = None) -> Iterator[None]:
    """Hold the advisory write lock for ``path`` (its directory's lock) while the block runs.

    Re-entrant within a thread; other threads and other processes wait for it.
    """
    target = Path(path)
    directory = target.parent if str(target.parent) else Path(".")
    wait = LOCK_TIMEOUT if timeout is None else timeout
    deadline = time.monotonic() + wait
    try:
        dst = os.stat(directory)
    except FileNotFoundError as exc:
        raise ParamFileError("the directory does not exist", path=str(directory)) from exc
    except OSError as exc:
        raise ParamFileError(f"cannot lock: {exc.strerror or exc}", path=str(directory)) from exc
    with _guard:
        entry = _held.setdefault((dst.st_dev, dst.st_ino), [threading.RLock(), 0, None])
    if not entry[0].acquire(timeout=max(wait, 0.0)):
        raise _busy(target, wait)
    try:
        if entry[1] == 0:
            entry[2] = _os_lock(directory, target, deadline, wait)
            clean_stale(directory, None if isinstance(entry[2], int) else target)
        entry[1] += 1
        try:
            yield
        finally:
            entry[1] -= 1
            if entry[1] == 0:
                _os_unlock(entry[2])
                entry[2] = None
    finally:
        entry[0].release()


@contextlib.contextmanager
def locked_all(*paths: str | os.PathLike[str], timeout: float | None = None) -> Iterator[None]:
    """Hold the write locks of several paths, taken in one fixed order.

    A run that writes in two directories (``p2cfg name`` writes the image and
    the params directory's name file) takes both locks before it starts: taken
    one inside the other, two runs that met the directories in opposite orders
    would each hold one lock and wait for the other until :data:`LOCK_TIMEOUT`.
    The order is by directory identity (device, inode), the same for every run;
    paths in one directory take its lock once.  The writes inside re-enter the
    locks already held.
    """
    keyed: dict[tuple[int, int], Path] = {}
    for path in paths:
        target = Path(path)
        directory = target.parent if str(target.parent) else Path(".")
        try:
            st = os.stat(directory)
        except OSError:
            continue  # the write itself reports a missing or unreadable directory
        keyed.setdefault((st.st_dev, st.st_ino), target)
    with contextlib.ExitStack() as stack:
        for key in sorted(keyed):
            stack.enter_context(locked(keyed[key], timeout=timeout))
        yield


def _os_lock(directory: Path, target: Path, deadline: float, wait: float) -> int | Path:
    """The lock other processes see: the directory's descriptor, flocked, or a lock file."""
    fd = _flock_dir(directory, deadline, target, wait) if fcntl is not None else None
    return fd if fd is not None else _lock_file(target, deadline, wait)


def _os_unlock(held: int | Path | None) -> None:
    if isinstance(held, int):
        os.close(held)  # closing the descriptor releases the flock
    elif held is not None:
        with contextlib.suppress(OSError):
            os.unlink(held)


def _flock_dir(directory: Path, deadline: float, target: Path, wait: float) -> int | None:
    """The directory's descriptor, locked; ``None`` when flock cannot be used here."""
    try:
        fd = os.open(directory, os.O_RDONLY | getattr(os, "O_DIRECTORY", 0))
    except FileNotFoundError as exc:
        raise ParamFileError("the directory does not exist", path=str(directory)) from exc
    except OSError:
        return None
    delay = 0.002
    while True:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            return fd
        except BlockingIOError:
            pass
        except OSError as exc:
            os.close(fd)
            if exc.errno in (errno.ENOLCK, errno.EOPNOTSUPP, errno.EBADF, errno.EINVAL):
                return None  # e.g. NFS: fall back to a lock file
            raise ParamFileError(f"cannot lock: {exc.strerror or exc}", path=str(directory)) from exc
        if time.monotonic() >= deadline:
            os.close(fd)
            raise _busy(target, wait)
        time.sleep(delay)
        delay = min(delay * 2, 0.05)


def _lock_file(target: Path, deadline: float, wait: float) -> Path:
    lock = target.with_name(f".{target.name}.lock")
    delay = 0.002
    while True:
        try:
            fd = os.open(lock, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        except FileExistsError:
            if _stale_lock(lock):
                continue
            if time.monotonic() >= deadline:
                raise _busy(target, wait, lock) from None
            time.sleep(delay)
            delay = min(delay * 2, 0.05)
            continue
        except OSError as exc:
            raise ParamFileError(f"cannot lock: {exc.strerror or exc}", path=str(lock)) from exc
        try:
            _write_all(fd, _lock_owner().encode())
        finally:
            os.close(fd)
        return lock


def _lock_owner() -> str:
    import socket

    return f"{socket.gethostname()} {os.getpid()}\n"


def _stale_lock(lock: Path) -> bool:
    """Remove ``lock`` if a run on this host that is no longer running left it (kill -9)."""
    try:
        host, _, pid = lock.read_text(encoding="utf-8", errors="replace").strip().rpartition(" ")
    except OSError:
        return False
    if host != _lock_owner().rpartition(" ")[0] or not pid.isdigit():
        return False  # another host's (NFS), or not p2cfg's: only its owner may remove it
    try:
        os.kill(int(pid), 0)
        return False
    except ProcessLookupError:
        pass
    except (OSError, OverflowError):
        return False  # alive (another user's), or a pid that cannot be
    with contextlib.suppress(OSError):
        os.unlink(lock)
    return True


def _busy(target: Path, wait: float, lock: Path | None = None) -> FileBusy:
    hint = "another p2cfg run is writing there; try again when it is done"
    if lock is not None:
        hint += f" (if none is running, remove the stale lock file {lock})"
    return FileBusy(f"could not get the write lock within {wait:g} s; nothing written",
                    path=str(target), hint=hint)
