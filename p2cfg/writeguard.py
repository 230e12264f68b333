"""The one write guard: what may replace the file at a target (see :mod:`p2cfg.fileio`).

Every writer says the kind of file it writes (``p2cfg.kinds.FLASH``, ``ROP``,
``FLEET``, ...).  The guard knows no kind itself: the registry (:mod:`p2cfg.kinds`,
above it) gives it the table when imported (:func:`use_kinds`).  :func:`guard_target`
looks at what is there, under the write lock, and refuses (:class:`WriteRefused`,
also ``p2cfg.fileio.WriteRefused``, exit code 2):

* a name that says another kind (``x.flash.yaml`` is a FLASH image, ``x.rop`` a
  ``.rop`` file, ``x.svg`` a drawing, ``x.p`` an ARIA file), ``--force`` or not;
* a fleet file or a robot-type file, when the writer writes another kind,
  ``--force`` or not;
* a file of another kind whose name does not say the writer's kind
  (``fleet pull`` never replaces ``ci.yml`` or ``params/Rover.yaml``), ``--force``
  or not; no ``*.yaml`` name says a kind: a YAML file is of the writer's kind only
  if its ``kind:`` says so;
* unless ``force``: a file of another kind under a name of the writer's kind, a
  file of the writer's kind that cannot be read (it may hold what the new file
  would lose), or one that belongs to another robot (subclass differs, or the
  serial numbers, where both are known, else the names, differ).

:func:`distinct_targets` refuses two targets of one run that are one file.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from typing import Any, Protocol

from p2cfg.errors import EXIT_USAGE, ParamFileError


class WriteRefused(ParamFileError):
    """p2cfg will not write this path: not a regular file, a link, read-only, or what the
    write guard will not replace (also ``p2cfg.fileio.WriteRefused``)."""

    exit_code = EXIT_USAGE
    #: why, for scripts: ``read-only``, ``link``, ``not-regular``, ``name``, ``kind``,
    #: ``other-robot``, ``unreadable``, ``duplicate``
    reason: str = ""

    def __init__(self, message: str, *, path: str | None = None, hint: str = "",
                 reason: str = "") -> None:
        super().__init__(message, path=path, hint=hint)
        self.reason = reason


# -- the kinds, from the registry above (p2cfg.kinds) -----------------------------------


class KindInfo(Protocol):
    """What the guard asks of a kind (:class:`p2cfg.kinds.Kind`)."""

    @property
    def name(self) -> str: ...

    @property
    def what(self) -> str: ...

    @property
    def yaml(self) -> bool: ...

    @property
    def yaml_name(self) -> bool: ...

    @property
    def precious(self) -> bool: ...

    @property
    def new_hint(self) -> str | None: ...

    @property
    def noun(self) -> str: ...

    @property
    def name_hint(self) -> str: ...


class KindTable(Protocol):
    """What the guard asks of the registry of kinds (:class:`p2cfg.kinds.base.Registry`)."""

    def get(self, name: object) -> KindInfo | None: ...

    def name_kind(self, path: str | os.PathLike[str]) -> str | None: ...

    def kind_of(self, path: str | os.PathLike[str], raw: bytes) -> tuple[str, dict[str, str], str]: ...


_TABLE: KindTable | None = None


def use_kinds(table: KindTable) -> None:
    """Give the guard the document kinds: :mod:`p2cfg.kinds` calls it when imported (the
    kinds lie above the guard, so the guard never imports them)."""
    global _TABLE
    _TABLE = table


def _kinds() -> KindTable:
    if _TABLE is None:
        raise RuntimeError("the write guard has no document kinds: import p2cfg.kinds first "
                           "(it installs them with p2cfg.writeguard.use_kinds)")
    return _TABLE


def what(kind: str) -> str:
    """``kind`` in words (``a FLASH image``)."""
    info = _kinds().get(kind)
    return info.what if info is not None else f"a {kind!s} file"


def name_kind(path: str | os.PathLike[str]) -> str | None:
    """The kind a file name says: a kind, ``"yaml"`` (any YAML kind) or ``None`` (any)."""
    return _kinds().name_kind(path)


def name_allows(path: str | os.PathLike[str], kind: str) -> bool:
    said = name_kind(path)
    if said is None:
        return True
    if said == "yaml":
        info = _kinds().get(kind)
        return info is None or info.yaml or info.yaml_name
    return said == kind


def check_name(path: str | os.PathLike[str], kind: str) -> None:
    """Refuse a file name that says another kind than ``kind`` (``--force`` or not)."""
    if name_allows(path, kind):
        return
    said = name_kind(path)
    told = "a YAML file" if said == "yaml" else what(str(said))
    info = _kinds().get(kind)
    raise WriteRefused(
        f"the name says {told}; p2cfg does not write {what(kind)} under it", path=str(path),
        reason="name",
        hint=f"give a name that says what it holds ({info.name_hint if info else 'another name'})")


# -- what is there --------------------------------------------------------------------


def kind_of(path: str | os.PathLike[str], raw: bytes) -> tuple[str, dict[str, str], str]:
    """What ``raw`` (the bytes at ``path``) is: (kind, identity, why it is unreadable).

    The kind is a kind's name, another YAML ``kind:``, ``"empty"``, ``"unreadable"``
    (the name or content says a kind, but it does not read) or ``"other"`` (not a file
    p2cfg writes); the registry of kinds decides (:meth:`p2cfg.kinds.base.Registry.kind_of`).
    """
    return _kinds().kind_of(path, raw)


def kind_written(path: str | os.PathLike[str], data: bytes) -> str:
    """The kind of ``data`` about to be written to ``path``: for a writer that takes any
    text (``p2cfg.params.io.atomic_write``); what it is not is ``"other"``."""
    kind = kind_of(path, data)[0]
    return "other" if kind in ("empty", "unreadable") else kind


def ident(name: Any, subclass: Any, serial: Any) -> dict[str, str]:
    """An identity as :func:`other_robot` compares it (blank values left out)."""
    pairs = (("name", name), ("subclass", subclass), ("serial", serial))
    return {k: str(v) for k, v in pairs if v is not None and str(v).strip()}


_ident = ident


def robot_identity(info: Any) -> dict[str, str]:
    """The identity guard_target compares, of a connected robot (:class:`p2cfg.link.RobotInfo`)."""
    ident = info.identity
    return _ident(ident.name, ident.subclass, info.serial)


def other_robot(mine: dict[str, str], theirs: dict[str, str]) -> str | None:
    """Why ``theirs`` is another robot than ``mine`` (``None``: the same, or cannot tell).

    The same robot: the same subclass, and the same serial number where both are
    known (a serial that differs is another robot, whatever its name: attack #5),
    else the same name.
    """
    def differs(key: str) -> bool:
        return key in mine and key in theirs and mine[key].lower() != theirs[key].lower()

    if differs("subclass"):
        return f"subclass {theirs['subclass']!r}, this robot's is {mine['subclass']!r}"
    if "serial" in mine and "serial" in theirs:
        if not differs("serial"):
            return None
        named = f"robot {theirs['name']!r}, " if "name" in theirs else ""
        return f"{named}serial {theirs['serial']!r}, this robot's is {mine['serial']!r}"
    if differs("name"):
        return f"robot {theirs['name']!r}, this robot is {mine['name']!r}"
    return None


def check_owner(mine: dict[str, str], theirs: dict[str, Any], *, what: str, force: bool = False,
                hint: str = "give --force to use it anyway",
                done: str = "nothing was written") -> None:
    """Refuse (RefusedCommand) a file that belongs to another robot than ``mine``, unless ``force``.

    For a file whose values go to (or into a file for) this robot: ``robot pull
    --base``, ``calibrate --image``.  ``what`` names the file in the message.
    """
    from p2cfg.errors import RefusedCommand
    from p2cfg.text import safe

    other = other_robot(mine, _ident(theirs.get("name"), theirs.get("subclass"), theirs.get("serial")))
    if other is not None and not force:
        raise RefusedCommand(f"{safe(what)} is another robot's ({safe(other)}); {done}", hint=hint)


# -- the guard ------------------------------------------------------------------------


def guard_target(path: str | os.PathLike[str], old: bytes | None, *, kind: str,
                 identity: dict[str, str] | None = None, force: bool = False,
                 edit: bool = False, force_robot: bool | None = None) -> None:
    """Raise WriteRefused unless ``kind`` may replace ``old`` (the bytes at ``path``).

    ``old`` ``None``: no file there (then only the name is checked).  ``edit``: the
    writer changes the file that is there in its own kind (``params set``), so any
    kind may be there.  ``identity`` (see :func:`robot_identity`): the robot the
    new file is for; a file of the same kind for another robot needs ``force``
    (``force_robot``, if given: ``fleet pull`` never replaces another robot's image,
    its ``--force`` is for other things; attack #6).
    """
    if old is None and edit and not name_allows(path, kind):
        _refuse_new(path, kind)
    if old is None or not edit:
        check_name(path, kind)
    if old is not None and not edit:
        _judge(path, old, kind=kind, identity=identity, force=force,
               force_robot=force_robot)


def _refuse_new(path: str | os.PathLike[str], kind: str) -> None:
    """An edit of a missing file whose name says a kind the edit would not create (review #36)."""
    said = name_kind(path)
    info = _kinds().get(said)
    raise WriteRefused(
        f"no such file (the name says {'a YAML file' if said == 'yaml' else what(str(said))}; "
        f"p2cfg would only create {what(kind)} here, and not under this name)", path=str(path),
        reason="name", hint=(info.new_hint if info else None) or "check the file name")


def _judge(path: str | os.PathLike[str], old: bytes, *, kind: str,
           identity: dict[str, str] | None, force: bool, force_robot: bool | None) -> None:
    """Refuse replacing ``old`` (an existing file's bytes) with a file of ``kind``."""
    from p2cfg.text import safe

    there, theirs, why = kind_of(path, old)
    where = str(path)
    if there == "empty" or (there == "unreadable" and force):
        return
    if there == kind:
        other = other_robot(identity, theirs) if identity else None
        if other is not None and not (force if force_robot is None else force_robot):
            hint = ("give another file name, or --force to replace it" if force_robot is None
                    else "give this robot another image file name (--force never replaces another "
                    "robot's image here)")
            raise WriteRefused(f"is {what(kind)} of another robot ({safe(other)}); not replacing it",
                               path=where, hint=hint, reason="other-robot")
        return
    if there == "unreadable":
        named = _kinds().get(name_kind(path))
        noun = named.noun if named is not None else "the file"
        raise WriteRefused(f"{safe(why)}: {noun} there does not read; the file was left as it is "
                           "(nothing written)", path=where, reason="unreadable",
                           hint="fix it or move it away, or give --force to replace it")
    said = "a file p2cfg did not write" if there == "other" else what(there)
    # a file whose content says another kind is that kind whatever its name (a workflow
    # named x.flash.yaml): --force replaces only what says no kind, under the writer's name
    info = _kinds().get(there)
    if (info is not None and info.precious) or there != "other" or not _name_says(path, kind):
        raise WriteRefused(f"is {said}; p2cfg never replaces it with {what(kind)}, "
                           "not even with --force", path=where, hint="give another file name",
                           reason="kind")
    if not force:
        raise WriteRefused(f"is {said}, not {what(kind)}; not replacing it", path=where,
                           hint="give another file name, or --force to replace it", reason="kind")


def _name_says(path: str | os.PathLike[str], kind: str) -> bool:
    """Whether the name says ``kind`` (``x.flash.yaml``, ``x.rop``, ``x.svg``, ``x.p``):
    only then may ``--force`` replace a file of another kind there.  ``*.yaml`` says
    no kind: a YAML file is of a kind only if its content says so (attack #4)."""
    return name_kind(path) == kind


# -- one run, many targets ------------------------------------------------------------


def target_key(path: str | os.PathLike[str]) -> str:
    """The real path of ``path``, case-folded where its file system folds case."""
    real = os.path.realpath(path)
    parent = os.path.dirname(real)
    return os.path.normcase(real.casefold() if _folds_case(parent) else real)


_FOLDS: dict[str, bool] = {}


def _folds_case(directory: str) -> bool:
    """Whether ``directory``'s file system folds case (its own name, case-swapped, is it)."""
    if directory in _FOLDS:
        return _FOLDS[directory]
    folds = False
    probe = directory
    while probe and probe != os.path.dirname(probe):
        name = os.path.basename(probe)
        if name.swapcase() != name:
            swapped = os.path.join(os.path.dirname(probe), name.swapcase())
            try:
                folds = os.path.samefile(probe, swapped)
            except OSError:
                folds = False
            break
        probe = os.path.dirname(probe)
    _FOLDS[directory] = folds
    return folds


def duplicate_targets(paths: Iterable[tuple[str, str | os.PathLike[str]]]) -> list[str]:
    """For (label, path) pairs: a message for each path that is one file with an earlier one."""
    seen: dict[str, str] = {}
    out = []
    for label, path in paths:
        key = target_key(path)
        if key in seen:
            out.append(f"{label} and {seen[key]} are one file ({path})")
        else:
            seen[key] = label
    return out


def distinct_targets(paths: Iterable[tuple[str, str | os.PathLike[str]]]) -> None:
    """Refuse (WriteRefused) a run whose targets include one file twice; before any write."""
    from p2cfg.text import safe

    clashes = duplicate_targets(paths)
    if clashes:
        raise WriteRefused(f"two targets of one run are one file: {safe(clashes[0])}; nothing written",
                           hint="give each a file of its own", reason="duplicate")
