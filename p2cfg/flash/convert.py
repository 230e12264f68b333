"""Between ``.rop`` files, CONFIG values and FLASH images (YAML).

The key table (:mod:`p2cfg.flash.keys`) says which CONFIG field carries each
``.rop`` key.  A ``.rop`` converted to an image keeps everything: the keys
CONFIG carries go to ``flash:``, the others and any comment that differs from
p2cfg's own go to ``rop:``, so converting the image back gives the same bytes
(for a file in the vendor layout).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import ParamFileError

from .image import Image, render_image
from .image import _config_fits as _config_fits
from .image import rop_to_image_parts as rop_to_image_parts
from .keys import by_config, rop_keys
from .rop import RopEntry, RopFile, default_comment, render
from .rop import wanted_from_rop as wanted_from_rop

ROBOT, BASE = "robot", "base"


@dataclass
class RopPull:
    """A ``.rop`` built from a robot's CONFIG values (and a base file)."""

    text: str
    sources: dict[str, str] = field(default_factory=dict)  # key -> robot | base
    missing: dict[str, str] = field(default_factory=dict)  # key -> why it is not in the file
    #: key -> why the robot's value is not in the file, though the base's is (show --diff differs)
    not_written: dict[str, str] = field(default_factory=dict)

    @property
    def partial(self) -> bool:
        return bool(self.missing)


def _why_not(spec: Any, got: Any, bad: str | None) -> str:
    """Why the robot's value for ``spec`` is not in the file (it sent none, or a bad one)."""
    if spec.config is None:
        return "CONFIG does not carry it (give --base with a backup .rop)"
    if got is None:
        return f"the robot did not report {spec.config}"
    return f"the robot reported {spec.config} {got!r}: {bad}"


def rop_from_config(config: dict[str, Any], *, base: RopFile | None = None) -> RopPull:
    """The ``.rop`` for CONFIG values over ``base``: the keys CONFIG carries from the robot, the
    rest kept from ``base`` as it is written there (its bytes, comments, line ends), none invented.

    ``base`` is a ``.rop`` without errors (the file being replaced, or a backup); only the
    values' bytes of the keys the robot sets change (:func:`p2cfg.flash.rop.apply`).
    """
    from .rop import apply, build

    old = {e.canonical: e for e in base.entries} if base is not None else {}
    values: dict[str, Any] = {}
    pull = RopPull("")
    for key, spec in rop_keys().items():
        prev = old.get(key)
        got = config.get(spec.config) if spec.config else None
        bad = spec.check(got) if got is not None else None
        if got is not None and bad is None:
            values[key] = got
            pull.sources[key] = ROBOT
            continue
        if prev is None:
            pull.missing[key] = _why_not(spec, got, bad)
            continue
        pull.sources[key] = BASE
        if got is not None:
            pull.not_written[key] = f"{_why_not(spec, got, bad)}; the file keeps {prev.value}"
    pull.text = apply(base, values) if base is not None else build(values)
    return pull


def image_text_from_rop(rop: RopFile) -> str:
    """A FLASH image (YAML) holding everything in ``rop``."""
    flash, section = rop_to_image_parts(rop)
    identity = {k: flash[f] for k, f in (("name", "Name"), ("class", "Type"), ("subclass", "SubType"))
                if f in flash}
    return render_image(flash, identity=identity, rop=section or None)


def rop_text_from_image(image: Image) -> str:
    """The ``.rop`` for an image: its CONFIG values with a ``.rop`` key, and its ``rop:`` section."""
    return rop_from_image(image)[0]


def rop_from_image(image: Image) -> tuple[str, dict[str, str]]:
    """``(.rop text, {key: why it was left out})`` for an image.

    A value the ``.rop`` cannot hold (GyroCW 0 from a robot without a gyro) is left
    out with the reason, as ``robot pull FILE.rop`` does.
    """
    section = image.rop or {}
    extra = section.get("values", {})
    comments = section.get("comments", {})
    mapped = by_config()
    entries = []
    left_out: dict[str, str] = {}
    for key, spec in rop_keys().items():
        if key in extra:
            value = extra[key]
        elif spec.config is not None and spec.config in image.values and spec.config in mapped:
            value = image.values[spec.config]
        else:
            continue
        bad = spec.check(value)
        if bad is not None:
            left_out[key] = f"the image has {spec.config or key} {value!r}: {bad}"
            continue
        comment = tuple(comments[key].split("\n")) if key in comments else default_comment(key)
        entries.append(RopEntry(key, str(value), comment))
    if not entries:
        raise ParamFileError("no value that a .rop file holds", path=image.path)
    return render(entries), left_out


_YAML = (".yaml", ".yml")


@dataclass(frozen=True)
class Converted:
    """What ``robot convert`` writes: the text, its number of keys (to a .rop) or values (to
    an image), the keys left out with the reason, and the robot the file is for."""

    text: str
    count: int
    left_out: dict[str, str]
    identity: dict[str, str]


def convert_file(source: str, target: str, *, force: bool = False) -> tuple[int, dict[str, str]]:
    """Convert ``source`` (.rop or FLASH image) to ``target`` (the other): the number of keys
    (to a .rop) or values (to an image) written, and the keys left out with the reason.
    Refuses an existing target unless ``force`` (and what the write guard refuses)."""
    from .image import write_new

    done = converted(source, target)
    write_new(target, done.text, force=force, identity=done.identity)
    return done.count, done.left_out


def converted(source: str, target: str) -> Converted:
    """What :func:`convert_file` writes to ``target``.  Extensions that say no direction and
    an invalid ``source`` raise (the target is the write's to judge)."""
    from p2cfg.errors import SettingError
    from p2cfg.kinds.flash_image import image_identity

    from .image import read_image
    from .rop import is_rop, parse, read_valid

    to_image = is_rop(source) and target.lower().endswith(_YAML)
    if not to_image and not (is_rop(target) and source.lower().endswith(_YAML)):
        raise SettingError(
            "robot convert goes between a .rop file and a FLASH image (.flash.yaml): "
            f"cannot tell a direction from {source!r} -> {target!r}",
            hint="p2cfg robot convert IN.rop OUT.flash.yaml, or IN.flash.yaml OUT.rop",
        )
    left_out: dict[str, str] = {}
    if to_image:
        rop = read_valid(source)
        text, count = image_text_from_rop(rop), len(rop.entries)
        identity: dict[str, Any] = {"name": rop.values.get("Name"), "subclass": rop.values.get("SubType"),
                                    "serial": rop.values.get("SerNum")}
    else:
        image = read_image(source)
        (text, left_out), identity = rop_from_image(image), image_identity(image)
        count = len(parse(text).entries)
    return Converted(text, count, left_out,
                     {k: str(v) for k, v in identity.items() if v is not None})
