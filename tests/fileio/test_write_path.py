"""The atomic write measured where it matters: the temporary's directory, fsync, mode.

"Atomic" holds only if the temporary sits in the target's own directory (a rename
within one directory; any temporary on the same file system would pass a test that
only looks at the result), the temporary's bytes are fsynced before the rename and the
directory after it.  These tests watch the calls themselves.
"""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from p2cfg import fileio
from p2cfg import kinds as _kinds  # noqa: F401  # the write guard needs the kinds (alone, too)

TEXT = "kind: robot-name\nname: Rover\n"


@pytest.fixture
def calls(monkeypatch: pytest.MonkeyPatch) -> list[tuple[str, str]]:
    """Record os.replace, os.fsync (with what the fd is) and mkstemp's directory, in order."""
    seen: list[tuple[str, str]] = []
    real_replace, real_fsync = os.replace, os.fsync

    def replace(src, dst, *a, **k):
        seen.append(("replace", f"{os.fspath(src)} -> {os.fspath(dst)}"))
        return real_replace(src, dst, *a, **k)

    def fsync(fd):
        target = os.readlink(f"/proc/self/fd/{fd}") if os.path.exists("/proc/self/fd") else str(fd)
        seen.append(("fsync", target))
        return real_fsync(fd)

    monkeypatch.setattr(fileio.os, "replace", replace)
    monkeypatch.setattr(fileio.os, "fsync", fsync)
    return seen


def test_the_temporary_is_in_the_targets_directory_and_renamed_over_it(tmp_path: Path, calls) -> None:
    d = tmp_path / "robots"
    d.mkdir()
    target = d / "rover.yaml"
    fileio.write_text(target, TEXT, kind="robot-name")
    assert target.read_text() == TEXT
    renames = [c[1] for c in calls if c[0] == "replace"]
    assert len(renames) == 1
    src, dst = renames[0].split(" -> ")
    assert Path(dst) == target
    assert Path(src).parent == d, "the temporary must be written in the target's directory"
    assert Path(src).name.startswith(".rover.yaml" + fileio.TMP_MARK)


def test_the_temporary_is_fsynced_before_the_rename_and_the_directory_after(tmp_path: Path,
                                                                            calls) -> None:
    if not os.path.exists("/proc/self/fd"):
        pytest.skip("needs /proc to tell which file an fd is")
    target = tmp_path / "rover.yaml"
    fileio.write_text(target, TEXT, kind="robot-name")
    kinds = [k for k, _ in calls]
    at = kinds.index("replace")
    src = calls[at][1].split(" -> ")[0]
    before = [t for k, t in calls[:at] if k == "fsync"]
    after = [t for k, t in calls[at:] if k == "fsync"]
    assert src in before, "the temporary's bytes must reach the disk before the rename"
    assert str(tmp_path) in after, "the directory must be fsynced after the rename"


def test_a_new_file_gets_0o666_less_the_umask(tmp_path: Path) -> None:
    """With umask 077 a new file is 0600 (a fixed 0644 would pass under the usual 022)."""
    old = os.umask(0o077)
    try:
        fileio.write_text(tmp_path / "a.yaml", TEXT, kind="robot-name")
    finally:
        os.umask(old)
    assert stat.S_IMODE((tmp_path / "a.yaml").stat().st_mode) == 0o600
