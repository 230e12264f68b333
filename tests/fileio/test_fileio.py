"""The one write mechanism (p2cfg.fileio): no lost updates, no replaced read-only files."""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from p2cfg import editing, fileio, reading
from p2cfg.errors import EXIT_USAGE, ParamFileError
from p2cfg.fileio import FileBusy, WriteRefused, locked
from tests.loadsafe import LOADED

from . import concurrency
from .concurrency import ENV, KEYS

# these tests are about the mechanism, not the kinds: a file p2cfg does not recognise
# ("other") replaced by another (the write guard's rules are in tests/reliability/test_write_matrix.py)


def write_text(path: str | os.PathLike[str], text: str, **kw: object) -> None:
    kw.setdefault("kind", "other")
    fileio.write_text(path, text, **kw)  # type: ignore[arg-type]


def update_text(path: str | os.PathLike[str], transform: object, **kw: object) -> str:
    kw.setdefault("kind", "other")
    return fileio.update_text(path, transform, **kw)  # type: ignore[arg-type]



def _run(*args: str, cwd: Path) -> tuple[int, str, str]:
    return concurrency.run(*args, cwd=cwd)


# -- concurrency -------------------------------------------------------------------------


def test_concurrent_params_set_processes_lose_nothing(tmp_path: Path) -> None:
    """8 `params set` runs started at once on one file: all exit 0 and every key is there."""
    for i in range(concurrency.TEST_ROUNDS):
        result = concurrency.concurrent_round(tmp_path / str(i))
        assert result.exits == [0] * concurrency.WRITERS, result.errors
        assert (result.keys_written, result.lost, result.leftovers) == (concurrency.WRITERS, 0, [])


@pytest.mark.parametrize("case", concurrency.CASES, ids=lambda c: c.name)
def test_permission_cases(case: concurrency.Case, tmp_path: Path) -> None:
    result = concurrency.run_case(case, tmp_path)
    assert result.ok, (result.code, result.problem, result.err)


def test_concurrent_set_values_threads_lose_nothing(tmp_path: Path) -> None:
    target = tmp_path / "conc.yaml"
    target.write_text("kind: robot-name\nname: conc\n")
    start = threading.Barrier(len(KEYS))
    errors: list[BaseException] = []

    def worker(key: str) -> None:
        start.wait(timeout=30)
        try:
            editing.set_values(target, [f"{key}=100"])
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=worker, args=(key,)) for key in KEYS]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert not errors
    data = reading.read_checked(target).data
    got = {**data.get("General settings", {}), **data.get("Movement control parameters", {})}
    assert sorted(got) == sorted(KEYS)


def test_update_text_serializes_read_modify_write(tmp_path: Path) -> None:
    """A transform that yields mid-update: 6 threads x 20 increments all count."""
    target = tmp_path / "counter"
    n_threads, n_rounds = 6, 20

    def bump(old: str | None) -> str:
        value = int(old or "0")
        time.sleep(0)  # let another thread run between the read and the write
        return str(value + 1)

    def worker() -> None:
        for _ in range(n_rounds):
            update_text(target, bump)

    threads = [threading.Thread(target=worker) for _ in range(n_threads)]
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=60)
    assert target.read_text() == str(n_threads * n_rounds)


def test_lock_is_reentrant_in_one_thread(tmp_path: Path) -> None:
    with locked(tmp_path / "a"), locked(tmp_path / "b"):
        write_text(tmp_path / "a", "one\n")
        update_text(tmp_path / "b", lambda old: "two\n")
    assert (tmp_path / "a").read_text() == "one\n" and (tmp_path / "b").read_text() == "two\n"


HOLDER = """
import sys
from p2cfg.fileio import locked
with locked(sys.argv[1]):
    print("locked", flush=True)
    sys.stdin.readline()
"""


def test_a_held_lock_makes_a_writer_wait_then_give_up(tmp_path: Path, monkeypatch) -> None:
    target = tmp_path / "a.yaml"
    target.write_text("old\n")
    holder = subprocess.Popen([sys.executable, "-c", HOLDER, str(target)], env=ENV, text=True,
                              stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    try:
        assert holder.stdout is not None and holder.stdout.readline() == "locked\n"
        monkeypatch.setattr(fileio, "LOCK_TIMEOUT", 0.3)
        t0 = time.monotonic()
        with pytest.raises(FileBusy, match=r"could not get the write lock within 0.3 s; nothing written"):
            write_text(target, "new\n")
        assert 0.3 <= time.monotonic() - t0 < 0.3 + LOADED  # waited for the lock, then gave up
        assert target.read_text() == "old\n"
    finally:
        holder.communicate("\n", timeout=30)
    write_text(target, "new\n")  # released with the process
    assert target.read_text() == "new\n"


def test_lock_file_fallback_without_flock(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setattr(fileio, "fcntl", None)
    target = tmp_path / "a.yaml"
    update_text(target, lambda old: "one\n")
    assert target.read_text() == "one\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.yaml"]  # the lock file is gone
    (tmp_path / ".a.yaml.lock").write_text("")  # a stale lock file from a killed run
    monkeypatch.setattr(fileio, "LOCK_TIMEOUT", 0.1)
    with pytest.raises(FileBusy) as info:
        write_text(target, "two\n")
    assert "remove the stale lock file" in info.value.hint
    assert target.read_text() == "one\n"


# -- permissions and kinds of file -----------------------------------------------------------


def test_read_only_file_is_refused_unless_force(tmp_path: Path) -> None:
    target = tmp_path / "a.yaml"
    target.write_text("old\n")
    target.chmod(0o444)
    with pytest.raises(WriteRefused, match="is read-only") as info:
        write_text(target, "new\n")
    assert info.value.exit_code == EXIT_USAGE == 2
    assert "--force" in info.value.hint
    with pytest.raises(WriteRefused, match="is read-only"):
        update_text(target, lambda old: "new\n")
    assert target.read_text() == "old\n"
    write_text(target, "new\n", force=True)
    assert target.read_text() == "new\n"
    assert stat.S_IMODE(target.stat().st_mode) == 0o444


def test_a_file_the_user_may_not_write_is_refused(tmp_path: Path, monkeypatch) -> None:
    """Someone else's 0644 file in the user's directory (os.access says no)."""
    target = tmp_path / "a.yaml"
    target.write_text("old\n")
    real_access = os.access
    monkeypatch.setattr(fileio.os, "access",
                        lambda p, m, **k: False if Path(p) == target else real_access(p, m, **k))
    with pytest.raises(WriteRefused, match="is read-only"):
        write_text(target, "new\n")
    assert target.read_text() == "old\n"


def test_unchanged_update_of_a_read_only_file_succeeds(tmp_path: Path) -> None:
    target = tmp_path / "a.yaml"
    target.write_text("same\n")
    target.chmod(0o444)
    assert update_text(target, lambda old: old or "") == "same\n"


@pytest.mark.skipif(os.geteuid() != 0, reason="only root may give a file to another owner")
def test_owner_and_group_are_kept(tmp_path: Path) -> None:
    target = tmp_path / "a.yaml"
    target.write_text("old\n")
    os.chown(target, 4321, 4322)
    write_text(target, "new\n")
    st = target.stat()
    assert (st.st_uid, st.st_gid) == (4321, 4322)


def test_not_regular_files_are_refused(tmp_path: Path) -> None:
    (tmp_path / "d.yaml").mkdir()
    with pytest.raises(WriteRefused, match="is a directory, not a regular file"):
        write_text(tmp_path / "d.yaml", "x\n", force=True)
    os.mkfifo(tmp_path / "f.yaml")
    with pytest.raises(WriteRefused, match=r"is a FIFO \(named pipe\)"):
        update_text(tmp_path / "f.yaml", lambda old: "x\n", force=True)  # and does not block reading it
    (tmp_path / "real.yaml").write_text("real\n")
    (tmp_path / "l.yaml").symlink_to(tmp_path / "real.yaml")
    with pytest.raises(WriteRefused, match="is a symbolic link"):
        update_text(tmp_path / "l.yaml", lambda old: "x\n", force=True)
    assert (tmp_path / "real.yaml").read_text() == "real\n"


def test_new_only_refuses_an_existing_file(tmp_path: Path) -> None:
    target = tmp_path / "a.yaml"
    write_text(target, "one\n", new_only=True, mode=0o600)
    assert stat.S_IMODE(target.stat().st_mode) == 0o600
    with pytest.raises(ParamFileError, match="already exists; not overwriting it"):
        write_text(target, "two\n", new_only=True)
    assert target.read_text() == "one\n"


def test_missing_directory(tmp_path: Path) -> None:
    with pytest.raises(ParamFileError, match="the directory does not exist"):
        write_text(tmp_path / "nope" / "a.yaml", "x\n")


def test_bytes_that_are_not_utf8_survive_an_update(tmp_path: Path) -> None:
    target = tmp_path / "a.p"
    target.write_bytes(b"Name caf\xe9\n")
    update_text(target, lambda old: (old or "") + "RobotRadius 300\n", kind="aria-p")
    assert target.read_bytes() == b"Name caf\xe9\nRobotRadius 300\n"


# -- the commands ------------------------------------------------------------------------------


def test_params_set_refuses_a_read_only_file(tmp_path: Path) -> None:
    target = tmp_path / "Rover.yaml"
    target.write_text("kind: robot-name\nname: Rover\n")
    target.chmod(0o444)
    code, out, err = _run("params", "set", "Rover.yaml", "RobotRadius=260", cwd=tmp_path)
    assert (code, out) == (2, "")
    assert err == ("p2cfg: error: Rover.yaml: is read-only: you may not write it, and p2cfg does not "
                   "replace it behind your back\n  hint: make it writable (chmod u+w), or use --force "
                   "to replace it\n")
    assert target.read_text() == "kind: robot-name\nname: Rover\n"
    code, out, err = _run("params", "set", "Rover.yaml", "RobotRadius=260", "--force", cwd=tmp_path)
    assert code == 0, err
    assert "RobotRadius: 260" in target.read_text()
    assert stat.S_IMODE(target.stat().st_mode) == 0o444


def test_name_refuses_a_read_only_image(tmp_path: Path) -> None:
    from p2cfg.flash import pull_text
    from p2cfg.link import identify_robot

    info = identify_robot("sim://p3dx-sh", timeout=5.0)
    text, _ = pull_text(info, info.config, date="2026-01-01T00:00:00Z", tool="test")
    image = tmp_path / "R.flash.yaml"
    image.write_text(text)
    image.chmod(0o444)
    pdir = tmp_path / "p"
    pdir.mkdir()
    code, out, err = _run("name", "Rover2", "--image", str(image), "--params-dir", str(pdir), cwd=tmp_path)
    assert code == 2 and "is read-only" in err, err
    assert image.read_text() == text
    assert list(pdir.iterdir()) == []  # no override file created for a rename that did not happen


def test_locked_all_takes_each_directory_once_in_one_order(tmp_path):
    from p2cfg.fileio import _held, locked_all

    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    with locked_all(b / "x", a / "y", b / "z"):
        held = [k for k, entry in _held.items() if entry[1]]
        assert sorted(held) == sorted({(os.stat(d).st_dev, os.stat(d).st_ino) for d in (a, b)})
        assert all(_held[k][1] == 1 for k in held)
        write_text(b / "x", "inside\n")  # a write inside re-enters the lock it holds
    assert (b / "x").read_text() == "inside\n"
    assert not any(entry[1] for entry in _held.values())


def test_two_renames_across_two_directories_in_opposite_orders_both_finish(tmp_path, monkeypatch):
    """Run 1: image in A, name files in B.  Run 2: image in B, name files in A.  Each waits,
    holding its image's lock, until the other holds its own: taken one inside the other the
    two locks deadlocked until LOCK_TIMEOUT and one run failed as busy."""
    import importlib
    import shutil
    import threading

    import p2cfg.fileio as fileio

    rename_mod = importlib.import_module("p2cfg.flash.rename")
    from p2cfg.flash import read_image

    monkeypatch.setattr(fileio, "LOCK_TIMEOUT", 3.0 + LOADED)
    a, b = tmp_path / "a", tmp_path / "b"
    a.mkdir()
    b.mkdir()
    from click.testing import CliRunner

    from p2cfg.cli import cli

    source = tmp_path / "Rover.flash.yaml"
    r = CliRunner().invoke(cli, ["--port", "sim://p3dx-sh?name=Rover&pace=0", "robot", "pull",
                                 str(source)])
    assert r.exit_code == 0, r.output
    shutil.copy(source, a / "one.flash.yaml")
    shutil.copy(source, b / "two.flash.yaml")
    meet = threading.Barrier(2, timeout=0.5)
    real = rename_mod._rename_override

    def slow_override(*args, **kwargs):
        try:
            meet.wait()  # both runs inside their image's lock at once, if the locks allow it
        except threading.BrokenBarrierError:
            pass
        return real(*args, **kwargs)

    monkeypatch.setattr(rename_mod, "_rename_override", slow_override)
    errors: list[BaseException] = []

    def run(image, new, pdir):
        try:
            rename_mod.rename(image, new, pdir)
        except BaseException as exc:  # noqa: BLE001 - reported below
            errors.append(exc)

    threads = [threading.Thread(target=run, args=(a / "one.flash.yaml", "One", b)),
               threading.Thread(target=run, args=(b / "two.flash.yaml", "Two", a))]
    start = time.monotonic()
    for t in threads:
        t.start()
    for t in threads:
        t.join(timeout=20)
    assert not errors, errors
    assert time.monotonic() - start < fileio.LOCK_TIMEOUT  # neither waited for a lock to time out
    assert read_image(a / "one.flash.yaml").values["Name"] == "One"
    assert read_image(b / "two.flash.yaml").values["Name"] == "Two"
    assert (b / "One.yaml").is_file() and (a / "Two.yaml").is_file()


def test_review_50_a_lock_file_a_killed_run_left_on_this_host_is_removed(tmp_path: Path,
                                                                          monkeypatch) -> None:
    """The lock-file fallback: the lock of a dead process on this host is stale and removed."""
    import socket

    monkeypatch.setattr(fileio, "fcntl", None)
    monkeypatch.setattr(fileio, "LOCK_TIMEOUT", 0.1)
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True).stdout.strip()
    target = tmp_path / "a.yaml"
    (tmp_path / ".a.yaml.lock").write_text(f"{socket.gethostname()} {dead}\n")
    write_text(target, "one\n")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.yaml"]
    (tmp_path / ".a.yaml.lock").write_text(f"another-host {dead}\n")  # NFS: not ours to remove
    with pytest.raises(FileBusy):
        write_text(target, "two\n")
    (tmp_path / ".a.yaml.lock").write_text(f"{socket.gethostname()} {os.getpid()}\n")  # alive
    with pytest.raises(FileBusy):
        write_text(target, "two\n")
    assert target.read_text() == "one\n"
