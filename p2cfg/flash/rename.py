"""Renaming a robot: the name in its FLASH image and its parameter override file."""

from __future__ import annotations

import contextlib
import os
from dataclasses import dataclass, field
from pathlib import Path

from p2cfg.errors import ParamFileError, SettingError

from .image import (
    Image,
    _comment,
    _parse_image_text,
    _parse_text,
    image_from_data,
    image_problems,
    render_image,
    safe_stem,
    yaml_str,
)

#: bytes the controller holds for its name, NUL included
NAME_BYTES = 20
MAX_NAME = NAME_BYTES - 1


def check_robot_name(name: str) -> str:
    """A name the controller can hold: printable ASCII, 1..19 characters."""
    if not name:
        raise SettingError("the robot name is empty")
    bad = [ch for ch in name if not " " <= ch <= "~"]
    if bad:
        from p2cfg.text import safe

        raise SettingError(
            f"the robot name {safe(name)!r} contains {safe(bad[0])!r}: only printable ASCII "
            "characters are allowed"
        )
    if len(name) > MAX_NAME:
        raise SettingError(
            f"the robot name {name!r} is {len(name)} characters long; the controller holds at "
            f"most {MAX_NAME} ({NAME_BYTES} bytes with the NUL)"
        )
    if name != name.strip():
        raise SettingError(f"the robot name {name!r} has leading or trailing spaces")
    return name


def _params_stem(name: str) -> str:
    try:
        from p2cfg.params.names import check_name
    except ImportError:  # pragma: no cover - the params package is part of p2cfg
        if safe_stem(name, fallback="") != name:
            raise SettingError(f"the robot name {name!r} cannot be used as a file name") from None
        return name
    return check_name(name)


@dataclass
class RenameResult:
    old: str | None
    new: str
    image: str
    params_old: str | None = None
    params_new: str = ""
    params_action: str = ""  # renamed | created | updated | taken-over | kept
    messages: list[str] = field(default_factory=list)


def _override_text(new: str, old_text: str | None) -> str:
    """A name file for ``new``: a new one, or ``old_text`` with its ``name:`` value replaced
    in place (the comment on that line, the other lines and the line endings kept)."""
    header = f"# p2cfg robot parameters: {_comment(new)} (robot name)"
    if old_text is None:
        return f"{header}\nkind: robot-name\nname: {yaml_str(new)}\n"
    from p2cfg.yamlio import load_yaml

    doc = load_yaml(old_text)
    node = doc.node(("name",))
    if not isinstance(doc.data, dict) or node is None or isinstance(doc.data.get("name"), (dict, list)):
        raise ParamFileError("has no top-level 'name:' line to change")
    text = doc.text[: node.start_mark.index] + yaml_str(new) + doc.text[node.end_mark.index:]
    if text.startswith("# p2cfg robot parameters:"):
        eol = len(text.split("\n", 1)[0].rstrip("\r"))
        text = header + text[eol:]
    return ("\ufeff" if doc.bom else "") + text


def _check_new_name_file(new: str, new_path: Path, image: Image) -> None:
    """Refuse a name whose file would be a robot-type file, --force or not."""
    from p2cfg.params.lookup import BUILTIN_SUBTYPES
    from p2cfg.text import safe

    own = str(image.values.get("SubType") or image.identity.get("subclass") or "").lower()
    kind = _kind_of(new_path)
    if kind not in (None, "robot-name", "robot-type") and new.lower() not in BUILTIN_SUBTYPES \
            and new.lower() != own:  # a fleet file, a workflow: no type file (attack #9)
        from p2cfg.fileio import WriteRefused
        from p2cfg.writeguard import what as kind_words

        said = "a file p2cfg did not write" if kind == "unreadable" else kind_words(str(kind))
        raise WriteRefused(f"is {said}, not a robot-name file; p2cfg never replaces it with the "
                           "robot's name file, not even with --force (nothing changed)",
                           path=str(new_path), reason="kind",
                           hint="choose another robot name, or another --params-dir")
    if new.lower() in BUILTIN_SUBTYPES or new.lower() == own or kind not in (None, "robot-name"):
        what = f"{safe(new)!r} is the name of a robot type (subclass)"
        if kind not in (None, "robot-name"):
            what = f"{new_path} is {'a robot-type file' if kind == 'robot-type' else 'not a name file'}"
        if new.lower() == own:
            then = (f"it is this robot's own subclass, so ARIA would load params/{safe(new)}.p as "
                    "both its type file and its name file, leaving no place for this robot's "
                    "own values")
        else:
            then = (f"ARIA loads params/<subclass>.p and then params/{safe(new)}.p as the robot's "
                    f"name file, so that whole type file would be applied on top of this "
                    f"robot's {safe(own) or 'own'} parameters")
        raise SettingError(
            f"refusing the name {safe(new)!r}: {what}; {then}. A robot-type file is never "
            "replaced by a name file, --force or not",
            hint="choose a robot name that is not a subclass name (e.g. add a suffix: "
            f"{safe(new)}-1)",
        )


def _check_old_name_file(path: Path, old: str) -> None:
    """Refuse (exit 2) to rename or remove ``path`` unless it is the robot-name file of
    ``old`` (``kind: robot-name``, ``name: OLD``): a workflow ``Wf.yaml`` is not (attack #2)."""
    from p2cfg.fileio import WriteRefused
    from p2cfg.text import safe
    from p2cfg.yamlio import read_yaml

    try:
        data = read_yaml(path).data
    except ParamFileError:
        data = None
    kind = data.get("kind") if isinstance(data, dict) else None
    named = data.get("name") if isinstance(data, dict) else None
    if kind == "robot-name" and isinstance(named, str) and named.casefold() == old.casefold():
        return
    why = (f"is the name file of {safe(str(named))!r}" if kind == "robot-name"
           else "is not a robot-name file (no 'kind: robot-name')")
    raise WriteRefused(f"{why}, not {safe(old)!r}'s; not renaming or removing it (nothing changed)",
                       path=str(path), reason="kind",
                       hint="move it out of the params directory, or give another --params-dir")


def _one_file(a: Path, b: Path) -> bool:
    """Whether ``a`` and ``b`` are one file (the guard's case-folded target key)."""
    from p2cfg.writeguard import target_key

    return target_key(a) == target_key(b)


def _read_name_file(path: Path) -> str:
    """The old name file's text, byte for byte (its line endings kept)."""
    from p2cfg.yamlio import read_yaml

    doc = read_yaml(path)
    return ("\ufeff" if doc.bom else "") + doc.text


def _kind_of(path: Path) -> str | None:
    """The ``kind`` of an existing file (``"unreadable"`` if it is not a parameter file)."""
    if not os.path.lexists(path):
        return None
    from p2cfg.yamlio import read_yaml

    try:
        kind = read_yaml(path).kind
    except ParamFileError:
        return "unreadable"
    return kind if kind is not None else "unreadable"


def rename(image_path: str | os.PathLike[str], new: str, params_dir: str | os.PathLike[str],
           *, force: bool = False) -> RenameResult:
    """Set the name in a FLASH image and rename (or create) the robot's override file.

    The override file is ``<params dir>/<name>.yaml`` (``kind: robot-name``).  The
    new override file is written first, then the image, then the old override file
    is removed, so a failure leaves the old pair consistent.  The image is read,
    changed and written under its write lock (:func:`p2cfg.fileio.update_text`);
    ``force`` replaces an existing override file for ``new`` and a read-only image.
    """
    from p2cfg.fileio import check_writable, locked_all, update_text
    from p2cfg.kinds import FLASH, ROP
    from p2cfg.writeguard import distinct_targets

    from .rop import apply, is_rop, parse_valid

    check_robot_name(new)
    _params_stem(new)
    pdir = Path(params_dir)
    results: list[RenameResult] = []

    def transform(current: str | None) -> str:
        if current is None:
            raise ParamFileError("no such file", path=str(image_path))
        check_writable(image_path, force=force)  # before the override file is touched
        if is_rop(image_path):  # a vendor .rop file: its Name line only
            rop = parse_valid(current, str(image_path))
            named = Image(values={"Name": rop.name} if rop.name else {}, path=str(image_path))
            text = apply(rop, {"Name": new})  # refuses a name the file cannot hold, before any write
            results.append(_rename_override(named, new, pdir, str(image_path), force=force))
            return text
        image = image_from_data(_parse_image_text(current, str(image_path)), str(image_path))
        results.append(_rename_override(image, new, pdir, str(image_path), force=force))
        return _renamed_image_text(image, new)

    distinct_targets([("the image", image_path),
                      ("the override file", pdir / f"{_params_stem(new)}.yaml")])
    try:
        # both directories' locks first, in the one fixed order (see locked_all)
        with locked_all(image_path, pdir / f"{_params_stem(new)}.yaml"):
            # an edit of the image there (transform says what it is not); never a new file
            update_text(image_path, transform, kind=ROP if is_rop(image_path) else FLASH, edit=True,
                        force=force)
    except ParamFileError:
        if results and results[-1].params_action in ("created", "renamed"):
            with contextlib.suppress(OSError):
                os.unlink(results[-1].params_new)
        raise
    result = results[-1]
    if result.params_old is not None:
        try:
            os.unlink(result.params_old)
        except OSError as exc:
            result.messages.append(f"could not remove {result.params_old}: {exc}")
    return result


def _renamed_image_text(image: Image, new: str) -> str:
    values = dict(image.values)
    values["Name"] = new
    identity = dict(image.identity)
    identity["name"] = new
    text = render_image(values, identity=identity, source=image.source or None,
                        comment=image.comment, rop=image.rop or None)
    problems = image_problems(_parse_text(text))
    if problems:  # pragma: no cover - defensive: the name was checked
        raise SettingError(f"the renamed image would not validate: {problems[0]}")
    return text


def _rename_override(image: Image, new: str, pdir: Path, image_path: str, *,
                     force: bool) -> RenameResult:
    """Write the override file for ``new`` (renamed from the old name's, or a new one)."""
    from p2cfg.fileio import write_text
    from p2cfg.kinds import ROBOT_NAME
    from p2cfg.params.names import safe_join

    old = image.name
    new_path = safe_join(pdir, _params_stem(new) + ".yaml")
    _check_new_name_file(new, new_path, image)
    old_path = None
    if old is not None and old != new:
        try:
            candidate = safe_join(pdir, _params_stem(old) + ".yaml")
        except (SettingError, ParamFileError, ValueError):
            candidate = None  # the old name could not name a file: nothing to rename
        if candidate is not None and candidate.is_file():
            old_path = candidate
    if old_path is not None:
        _check_old_name_file(old_path, str(old))
    result = RenameResult(old, new, image_path, str(old_path) if old_path else None, str(new_path))
    if old_path is not None:
        old_text = _read_name_file(old_path)
        if _one_file(old_path, new_path):  # Rover.yaml -> rover.yaml where case folds (attack #10)
            write_text(old_path, _override_text(new, old_text), kind=ROBOT_NAME, force=force)
            result.params_old, result.params_new, result.params_action = None, str(old_path), "updated"
            return result
        if os.path.lexists(new_path) and not force:
            raise ParamFileError(
                "already exists; not replacing it with the renamed override file",
                path=str(new_path),
                hint=f"merge it with {old_path} by hand, or give --force",
            )
        write_text(new_path, _override_text(new, old_text), kind=ROBOT_NAME, force=force)
        result.params_action = "renamed"
    elif new_path.exists():
        _keep_or_update(new_path, new, result, force=force)
    else:
        if not pdir.is_dir():
            raise ParamFileError("the params directory does not exist", path=str(pdir),
                                 hint=f"create it first (mkdir -p {pdir}), or give the right "
                                 "--params-dir")
        write_text(new_path, _override_text(new, None), kind=ROBOT_NAME, new_only=True)
        result.params_action = "created"
    return result


def _keep_or_update(path: Path, new: str, result: RenameResult, *, force: bool) -> None:
    """An existing name file for ``new``: kept when it names ``new`` (or no one); one that
    names another robot is refused, or with ``force`` gets its ``name:`` line changed."""
    from p2cfg.fileio import write_text
    from p2cfg.kinds import ROBOT_NAME
    from p2cfg.yamlio import read_yaml

    try:
        data = read_yaml(path).data
    except ParamFileError:
        data = None
    named = data.get("name") if isinstance(data, dict) else None
    if not isinstance(named, str) or named.casefold() == new.casefold():
        result.params_action = "kept"
        return
    if not force:
        _check_old_name_file(path, new)  # refuses: it is the name file of another robot
    write_text(path, _override_text(new, _read_name_file(path)), kind=ROBOT_NAME, force=force)
    result.params_action = "taken-over"
    result.messages.append(f"{path} was the name file of {named!r}; --force changed its name: "
                           f"line to {new!r} and kept the rest")
