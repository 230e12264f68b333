"""Renaming a robot: the name in its FLASH image and its parameter override file."""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from pathlib import Path

from p2cfg.errors import ParamFileError, SettingError

from .image import (
    _comment,
    _parse_text,
    atomic_write,
    image_problems,
    read_image,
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
    params_action: str = ""  # renamed | created | updated | kept
    messages: list[str] = field(default_factory=list)


def _override_text(new: str, old_text: str | None) -> str:
    if old_text is None:
        return f"# p2cfg robot parameters: {_comment(new)} (robot name)\nkind: robot-name\nname: {yaml_str(new)}\n"
    lines = old_text.splitlines(keepends=True)
    out = []
    done = False
    for line in lines:
        if not done and re.match(r"^name\s*:", line):
            out.append(f"name: {yaml_str(new)}\n")
            done = True
        elif line.startswith("# p2cfg robot parameters:") and not out:
            out.append(f"# p2cfg robot parameters: {_comment(new)} (robot name)\n")
        else:
            out.append(line)
    if not done:
        raise ParamFileError("has no top-level 'name:' line to change")
    return "".join(out)


def _renamed(image_path: str | os.PathLike[str], new: str) -> tuple[str | None, str]:
    """The robot's old name and the image's text with the new name (nothing written).

    A ``.rop`` file changes in its ``Name`` line only; a YAML image is re-rendered.
    """
    from .rop import apply, is_rop, read_valid

    if is_rop(image_path):
        rop = read_valid(image_path)
        return rop.name, apply(rop, {"Name": new})
    image = read_image(image_path)
    values = dict(image.values)
    values["Name"] = new
    identity = dict(image.identity)
    identity["name"] = new
    text = render_image(values, identity=identity, source=image.source or None,
                        comment=image.comment, rop=image.rop or None)
    problems = image_problems(_parse_text(text))
    if problems:  # pragma: no cover - defensive: the name was checked
        raise SettingError(f"the renamed image would not validate: {problems[0]}")
    return image.name, text


def rename(image_path: str | os.PathLike[str], new: str, params_dir: str | os.PathLike[str],
           *, force: bool = False) -> RenameResult:
    """Set the name in a FLASH image and rename (or create) the robot's override file.

    The override file is ``<params dir>/<name>.yaml`` (``kind: robot-name``).  The
    new override file is written first, then the image, then the old override file
    is removed, so a failure leaves the old pair consistent.
    """
    check_robot_name(new)
    _params_stem(new)
    old, text = _renamed(image_path, new)
    pdir = Path(params_dir)
    from p2cfg.params.names import safe_join

    new_path = safe_join(pdir, _params_stem(new) + ".yaml")
    old_path = None
    if old is not None and old != new:
        try:
            candidate = safe_join(pdir, _params_stem(old) + ".yaml")
        except (SettingError, ParamFileError, ValueError):
            candidate = None  # the old name could not name a file: nothing to rename
        if candidate is not None and candidate.is_file():
            old_path = candidate
    result = RenameResult(old, new, str(image_path), str(old_path) if old_path else None, str(new_path))
    if old_path is not None:
        old_text = old_path.read_text(encoding="utf-8")
        if new_path.exists() and not force:
            raise ParamFileError(
                "already exists; not replacing it with the renamed override file",
                path=str(new_path),
                hint=f"merge it with {old_path} by hand, or give --force",
            )
        atomic_write(new_path, _override_text(new, old_text))
        result.params_action = "renamed"
    elif new_path.exists():
        result.params_action = "kept"
    else:
        if not pdir.is_dir():
            raise ParamFileError("the params directory does not exist", path=str(pdir))
        atomic_write(new_path, _override_text(new, None))
        result.params_action = "created"
    try:
        atomic_write(image_path, text)
    except ParamFileError:
        if result.params_action in ("created", "renamed"):
            try:
                os.unlink(new_path)
            except OSError:
                pass
        raise
    if old_path is not None:
        try:
            os.unlink(old_path)
        except OSError as exc:
            result.messages.append(f"could not remove {old_path}: {exc}")
    return result

