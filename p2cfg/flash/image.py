"""FLASH image files (YAML, one per robot): read, validate, render, write, pull."""

from __future__ import annotations

import json
import os
import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from p2cfg.errors import ParamFileError

if TYPE_CHECKING:
    from .rop import RopFile

# the kind's naming rules are p2cfg.kinds.flash_image's; their names stay here too
from p2cfg.kinds.flash_image import _STEM_BAD as _STEM_BAD
from p2cfg.kinds.flash_image import IMAGE_SUFFIX as IMAGE_SUFFIX
from p2cfg.kinds.flash_image import MAX_STEM as MAX_STEM
from p2cfg.kinds.flash_image import WINDOWS_RESERVED as WINDOWS_RESERVED
from p2cfg.kinds.flash_image import default_image_name as default_image_name
from p2cfg.kinds.flash_image import safe_stem as safe_stem

from .fields import (
    IMAGE_KIND,
    IMAGE_VERSION,
    FieldSpec,
    Value,
    field_specs,
    grouped_names,
    image_problems,
)


@dataclass
class Image:
    """A FLASH image: CONFIG values, identity, where it came from."""

    values: dict[str, Value]
    identity: dict[str, str] = field(default_factory=dict)
    source: dict[str, Any] = field(default_factory=dict)
    path: str = ""
    comment: str | None = None
    #: what a ``.rop`` holds beyond CONFIG: ``values`` (by .rop key), ``comments``
    rop: dict[str, Any] = field(default_factory=dict)

    @property
    def name(self) -> str | None:
        value = self.values.get("Name", self.identity.get("name"))
        return value if isinstance(value, str) else None

    @property
    def absent(self) -> list[str]:
        return list(self.source.get("absent", []))


def _read_doc(path: str | os.PathLike[str]) -> Any:
    from p2cfg.yamlio import read_yaml

    return _first_error(read_yaml(path), str(path))


def _first_error(doc: Any, where: str) -> Any:
    """``doc``, unless it has an error: then the first one, as a ParamFileError."""
    errors = [p for p in doc.problems if p.severity == "error"]
    if errors:
        first = errors[0]
        raise ParamFileError(first.message, path=where, line=first.line, column=first.column)
    return doc


def _parse_image_text(text: str, where: str) -> Any:
    """The data of an image's text (as update_text hands it over); errors as in read_image."""
    from p2cfg.yamlio import load_yaml

    return _first_error(load_yaml(text.encode("utf-8", "surrogateescape"), where), where).data


def image_from_data(data: Any, where: str = "<image>") -> Image:
    """An :class:`Image` from a parsed document; invalid ones raise ParamFileError."""
    problems = image_problems(data)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ParamFileError(
            f"not a valid FLASH image: {problems[0]}{more}",
            path=where,
            hint="; ".join(problems[1:6]) if len(problems) > 1 else "",
        )
    return Image(
        values=dict(data.get("flash", {})),
        identity=dict(data.get("identity", {})),
        source=dict(data.get("source", {})),
        path=where,
        comment=data.get("comment"),
        rop=dict(data.get("rop", {})),
    )


def read_image(path: str | os.PathLike[str]) -> Image:
    """Read and validate a FLASH image file (YAML, or a vendor ``.rop`` file)."""
    from .rop import is_rop

    if is_rop(path):
        return _image_from_rop(path)
    doc = _read_doc(path)
    return image_from_data(doc.data, str(path))


def _image_from_rop(path: str | os.PathLike[str]) -> Image:
    from .rop import read_valid

    flash, section = rop_to_image_parts(read_valid(path))
    identity = {k: str(flash[f]) for k, f in (("name", "Name"), ("class", "Type"),
                                              ("subclass", "SubType")) if f in flash}
    return Image(values=flash, identity=identity, path=str(path), rop=section)


# ---------------------------------------------------------------- writing images

_PLAIN = re.compile(r"^[A-Za-z][A-Za-z0-9_.+/-]*$")
_RESERVED = {"y", "n", "yes", "no", "on", "off", "true", "false", "null", "nan", "inf"}


def yaml_str(text: str) -> str:
    """``text`` as a YAML scalar every YAML 1.1 and 1.2 reader reads as this string."""
    if _PLAIN.match(text) and text.lower() not in _RESERVED and not text.endswith((".", "-")):
        return text
    return json.dumps(text, ensure_ascii=True)


def _scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    return yaml_str(str(value))


def _comment(text: str) -> str:
    from p2cfg.text import safe

    return safe(text).replace("\n", " ")


def _field_comment(spec: FieldSpec) -> str:
    parts = []
    if spec.unit:
        parts.append(spec.unit)
    if spec.settable:
        parts.append(f"push: {spec.command_name} {spec.command}")
    elif spec.read_only:
        parts.append("read-only")
    else:
        parts.append("FLASH only")
    return ", ".join(parts)


def render_image(
    values: dict[str, Value],
    *,
    identity: dict[str, str] | None = None,
    source: dict[str, Any] | None = None,
    comment: str | None = None,
    rop: dict[str, Any] | None = None,
) -> str:
    """The text of a FLASH image file: deterministic, grouped, units as comments."""
    specs = field_specs()
    identity = identity or {}
    source = source or {}
    title_name = identity.get("name") or str(values.get("Name", "")) or "robot"
    cls = identity.get("class") or str(values.get("Type", ""))
    sub = identity.get("subclass") or str(values.get("SubType", ""))
    lines = [f"# p2cfg FLASH image: {_comment(title_name)} ({_comment(cls)} {_comment(sub)})".rstrip()]
    lines.append("# Values pushed with 'p2cfg robot push' are working values, not FLASH: a reset")
    lines.append("# brings back the FLASH values (whether a disconnect does is not documented).")
    lines.append("# FLASH itself is written only by the vendor's cf tool (ARCOScf for ARCOS).")
    lines.append(f"kind: {IMAGE_KIND}")
    lines.append(f"version: {IMAGE_VERSION}")
    if comment is not None:
        lines.append(f"comment: {json.dumps(comment, ensure_ascii=True)}")
    if identity:
        lines.append("identity:")
        for key in ("name", "class", "subclass"):
            if key in identity:
                lines.append(f"  {key}: {_scalar(identity[key])}")
    if source:
        lines.append("source:")
        for key in ("tool", "port", "date", "simulator"):
            if key in source:
                lines.append(f"  {key}: {_scalar(source[key])}")
        if "absent" in source:
            absent = [str(a) for a in source["absent"]]
            lines.append(f"  absent: [{', '.join(absent)}]")
    lines.append("flash:" + ("" if values else " {}"))
    for _gid, title, names in grouped_names(values):
        if not names:
            continue
        lines.append(f"  # {title}")
        for name in names:
            text = f"  {name}: {_scalar(values[name])}"
            lines.append(text.ljust(34) + f" # {_field_comment(specs[name])}")
    unknown = [n for n in values if n not in specs]
    for name in unknown:  # never produced by p2cfg; kept so nothing is lost silently
        lines.append(f"  {yaml_str(name)}: {_scalar(values[name])}")
    if rop:
        lines.extend(_rop_section(rop))
    return "\n".join(lines) + "\n"


def _rop_section(rop: dict[str, Any]) -> list[str]:
    """The ``rop:`` section: .rop keys CONFIG does not carry, and the file's own comments."""
    lines = ["# .rop keys the CONFIG packet does not carry, and comments that differ from p2cfg's",
             "rop:"]
    for part in ("values", "comments"):
        if rop.get(part):
            lines.append(f"  {part}:")
            for key, value in rop[part].items():
                lines.append(f"    {yaml_str(key)}: {_scalar(value)}")
    return lines


def atomic_write(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (a FLASH image, or a ``.rop`` file for a ``.rop`` path) atomically:
    :func:`p2cfg.fileio.write_text`."""
    from p2cfg.fileio import write_text

    write_text(path, text, kind=_kind_of_path(path))


def write_new(path: str | os.PathLike[str], text: str, *, force: bool = False,
              identity: dict[str, str] | None = None) -> None:
    """Write a FLASH image (a ``.rop`` file for a ``.rop`` path) atomically, refusing to
    replace an existing file unless ``force`` (and what the write guard refuses:
    another kind, another robot's file than ``identity``'s, see :mod:`p2cfg.writeguard`)."""
    from p2cfg.fileio import write_text

    write_text(path, text, kind=_kind_of_path(path), identity=identity, force=force,
               new_only=not force)


def write_onto(path: str | os.PathLike[str], make: Any, *, force: bool = False,
               identity: dict[str, str] | None = None) -> str:
    """As :func:`write_new`, but the text is ``make(old_text)`` (``None``: no file there),
    run under the write lock, so a file of this robot replaced with ``force`` can give
    what the new one would drop (attack #8).  Returns the text written."""
    from p2cfg.fileio import check_target, locked, update_text

    kind = _kind_of_path(path)
    with locked(path):  # re-entrant: update_text takes it again
        check_target(path, kind=kind, identity=identity, force=force, new_only=not force)
        return update_text(path, make, kind=kind, identity=identity, force=force)


def _kind_of_path(path: str | os.PathLike[str]) -> str:
    from p2cfg.kinds import FLASH, ROP

    from .rop import is_rop

    return ROP if is_rop(path) else FLASH


# ---------------------------------------------------------------- pulling


def image_values(config: Any) -> tuple[dict[str, Value], list[str]]:
    """The CONFIG values the robot sent (in order) and the fields it did not send."""
    values = {n: v for n, v in config.values.items() if n in field_specs()}
    return values, list(config.absent)


def pull_text(info: Any, config: Any, *, date: str, tool: str) -> tuple[str, Image]:
    """The image text for a connected robot (``info``: a :class:`p2cfg.link.RobotInfo`)."""
    values, absent = image_values(config)
    ident = info.identity
    identity = {"name": ident.name, "class": ident.robot_class, "subclass": ident.subclass}
    sim, _why = info.simulator
    source: dict[str, Any] = {"tool": tool, "port": info.port, "date": date, "simulator": sim}
    if absent:
        source["absent"] = absent
    text = render_image(values, identity=identity, source=source)
    return text, Image(values, identity, source)


def _parse_text(text: str) -> Any:
    from p2cfg.yamlio import load_yaml

    return load_yaml(text).data


def _config_fits(name: str, value: Any) -> bool:
    spec = field_specs().get(name)
    if spec is None or isinstance(value, bool):
        return False
    if spec.is_string:
        return isinstance(value, str)
    return isinstance(value, int) and (spec.minimum is None or value >= spec.minimum) and (
        spec.maximum is None or value <= spec.maximum)


def rop_to_image_parts(rop: RopFile) -> tuple[dict[str, Any], dict[str, Any]]:
    """``(flash values by CONFIG name, rop section)`` for an image; everything kept."""
    from .keys import rop_keys
    from .rop import default_comment

    if rop.errors:
        first = rop.errors[0]
        raise ParamFileError(f"{first.message}", path=rop.source, line=first.line, column=first.column)
    table = rop_keys()
    values = rop.values
    flash: dict[str, Any] = {}
    extra: dict[str, Any] = {}
    comments: dict[str, str] = {}
    for e in rop.entries:
        key = e.canonical
        assert key is not None  # a file without errors has only known keys
        spec = table[key]
        value = values[key]
        if spec.config is not None and _config_fits(spec.config, value):
            flash[spec.config] = value
        else:
            extra[key] = value
        if e.comment != default_comment(key):
            comments[key] = "\n".join(e.comment)
    section: dict[str, Any] = {}
    if extra:
        section["values"] = extra
    if comments:
        section["comments"] = comments
    return flash, section
