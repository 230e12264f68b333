"""Reading and writing parameter files: the one place that touches YAML and the disk.

:func:`load_param_file` is the only YAML reader of this package; it reads
through :mod:`p2cfg.yamlio`, the project's one reader, so a file loads here
exactly as it validates.
"""

from __future__ import annotations

import os
from typing import Any

from p2cfg.errors import ParamFileError
from p2cfg.memo import once

#: files larger than this are refused before they are parsed
MAX_FILE_BYTES = 4 * 1024 * 1024
#: a file changed this recently is not taken from :func:`load_param_file_shared`'s memo
RACY_SECONDS = 2.0


def read_bounded(path: str | os.PathLike[str], *, limit: int = MAX_FILE_BYTES) -> bytes:
    """The bytes of a file, refusing directories, devices and files over ``limit``."""
    p = str(path)
    try:
        with open(p, "rb") as fh:
            st = os.fstat(fh.fileno())
            import stat

            if not stat.S_ISREG(st.st_mode):
                raise ParamFileError("not a regular file", path=p)
            if st.st_size > limit:
                raise ParamFileError(
                    f"file is too large ({st.st_size} bytes; the limit is {limit} bytes)", path=p
                )
            data = fh.read(limit + 1)
    except FileNotFoundError as exc:
        raise ParamFileError("no such file", path=p) from exc
    except IsADirectoryError as exc:
        raise ParamFileError("is a directory, not a file", path=p) from exc
    except OSError as exc:
        raise ParamFileError(f"cannot read: {exc.strerror or exc}", path=p) from exc
    if len(data) > limit:
        raise ParamFileError(f"file is too large (over {limit} bytes)", path=p)
    return data


def parse_param_text(text: str, path: str = "<string>") -> dict[str, Any]:
    """Parse YAML text into a mapping with :mod:`p2cfg.yamlio`, the project's one reader.

    The first error the reader reports (syntax, duplicate key, ambiguous
    scalar, alias, not a mapping, ...) becomes a :class:`ParamFileError` with
    its line and column; ``p2cfg validate`` reports all of them.
    """
    from p2cfg.yamlio import load_yaml

    if len(text) > MAX_FILE_BYTES:
        raise ParamFileError(f"text is too large (over {MAX_FILE_BYTES} characters)", path=path)
    doc = load_yaml(text, path)
    errors = [p for p in doc.problems if p.severity == "error"]
    if errors:
        first = errors[0]
        where = f"{first.dotted}: " if first.path else ""
        more = f" (and {len(errors) - 1} more problems; run p2cfg validate)" if len(errors) > 1 else ""
        raise ParamFileError(f"{where}{first.message}{more}", path=path, line=first.line,
                             column=first.column)
    if not isinstance(doc.data, dict):  # pragma: no cover - load_yaml reports it
        raise ParamFileError("a parameter file must be a YAML mapping", path=path)
    return doc.data


def load_param_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read one YAML parameter file into a dict.

    Refuses files over 4 MiB, directories and devices, text that is not UTF-8 or
    holds NUL, and anything :func:`p2cfg.yamlio.load_yaml` reports as a problem
    (syntax errors, duplicate keys, ambiguous scalars, tabs, aliases, not a
    mapping, ...): the first becomes a :class:`ParamFileError` with its line and
    column.
    """
    p = str(path)
    raw = read_bounded(p)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = raw[: exc.start].count(b"\n") + 1
        raise ParamFileError("not UTF-8 text", path=p, line=line) from exc
    if "\x00" in text:
        line = text[: text.index("\x00")].count("\n") + 1
        raise ParamFileError("binary data (NUL byte), not a YAML file", path=p, line=line)
    return parse_param_text(text, p)


def load_param_file_shared(path: str | os.PathLike[str]) -> dict[str, Any]:
    """:func:`load_param_file`, parsed once per version of the file in this process.

    A fleet audit looks up the same type file for every robot, and a directory
    import reads the same few type files again and again.  A version is the
    file's inode, mtime and size (p2cfg's writers replace a file by rename, so
    each write is a new inode).  A file changed in the last :data:`RACY_SECONDS`
    is read afresh every time: an edit in place that keeps the size within one
    tick of the file system's clock (2 s on FAT) would keep its mtime too.
    Each caller gets its own copy.
    """
    import time

    p = str(path)
    try:
        st = os.stat(p)
    except OSError:
        return load_param_file(p)  # says why it cannot
    if time.time() - st.st_mtime < RACY_SECONDS:  # also a time in the future (clock skew)
        return load_param_file(p)
    return copy_params(_load_version(p, st.st_ino, st.st_mtime_ns, st.st_size))


@once(maxsize=64)
def _load_version(path: str, ino: int, mtime_ns: int, size: int) -> dict[str, Any]:
    return load_param_file(path)


def copy_params(value: Any) -> Any:
    """A copy of a parameter set (dicts and lists copied; the scalars are immutable)."""
    if isinstance(value, dict):
        return {k: copy_params(v) for k, v in value.items()}
    if isinstance(value, list):
        return [copy_params(v) for v in value]
    return value


def atomic_write(path: str | os.PathLike[str], data: str | bytes, *, mode: int | None = None) -> None:
    """Replace ``path`` with ``data`` atomically: :func:`p2cfg.fileio.write_text`, as a file
    of the kind ``data`` is (:func:`p2cfg.writeguard.kind_written`; this package gives the
    guard the kinds).  (It was also ``p2cfg.yamlio.atomic_write``, a writer in the files
    layer, which cannot give the guard its kinds.)"""
    from p2cfg.fileio import write_text
    from p2cfg.writeguard import kind_written

    raw = data.encode("utf-8", "surrogateescape") if isinstance(data, str) else data
    write_text(path, raw, kind=kind_written(path, raw), mode=mode)
