"""Pulling: a connected robot's CONFIG values saved as a FLASH image or a ``.rop`` file.

``p2cfg robot pull`` and :meth:`p2cfg.Robot.pull` both build (and write) their files
here, so a script and the CLI get the same file by construction.  The robot is read
by the caller: these functions take its :class:`p2cfg.link.RobotInfo` and CONFIG.
"""

from __future__ import annotations

import datetime
from dataclasses import dataclass
from typing import Any

from .convert import RopPull, rop_from_config
from .fields import image_problems
from .image import Image, _parse_text, default_image_name, pull_text, write_onto
from .rop import RopFile
from .vendor import vendor_step


def _now() -> str:
    """The pull's date: now, UTC, to the second (``2024-05-01T12:00:00Z``)."""
    return datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


@dataclass(frozen=True)
class ImagePull:
    """A FLASH image made from a robot's CONFIG, checked but not yet written."""

    #: where it goes (``<name>.flash.yaml`` unless the caller named a file)
    path: str
    text: str
    image: Image
    #: what does not validate in the robot's values (the image is written anyway)
    problems: list[str]

    def write(self, *, force: bool = False) -> list[str]:
        """Write :attr:`text` to :attr:`path` atomically; an existing file only with ``force``
        (and never one the write guard refuses, :mod:`p2cfg.writeguard`).  This robot's
        image there keeps its ``rop:`` section and comment (as ``fleet pull``,
        :func:`p2cfg.flash.merge.image_onto`); returns notes saying what was kept."""
        from p2cfg.kinds.flash_image import image_identity
        from p2cfg.writeguard import other_robot

        notes: list[str] = []

        def make(old_text: str | None) -> str:
            old = _old_image(old_text, self.path)
            other = other_robot(image_identity(self.image), image_identity(old)) if old else None
            if old is None or other:
                notes[:] = [note] if (note := replaced_note(old_text, old is None, other)) else []
                return self.text
            from .merge import image_onto

            text, said = image_onto(self.image, old, old_text or "", force=True)
            notes[:] = said
            return text

        write_onto(self.path, make, force=force, identity=image_identity(self.image))
        return notes


def replaced_note(old_text: str | None, unreadable: bool, other: str | None) -> str | None:
    """What a ``--force`` pull says when it replaces a file it could not build on: one that
    does not read, or another robot's (nothing of either is kept); None otherwise."""
    if old_text is None or not old_text.strip():
        return None
    if other:
        return f"replaced (--force) another robot's file ({other}): nothing of it was kept"
    if unreadable:
        return ("replaced (--force) the file there, which does not read: nothing of it was kept "
                "(its FLASH-only keys and comments are gone)")
    return None


def _old_image(old_text: str | None, path: str) -> Image | None:
    """The image there, if it reads (one that does not is replaced: ``--force``)."""
    from p2cfg.errors import P2cfgError

    from .merge import existing_image

    if old_text is None:
        return None
    try:
        return existing_image(old_text, path)
    except P2cfgError:
        return None


def _old_rop(old_text: str | None, path: str) -> RopFile | None:
    """The ``.rop`` there, if it reads (one that does not is replaced: ``--force``)."""
    from p2cfg.errors import P2cfgError

    from .merge import existing_rop

    if old_text is None:
        return None
    try:
        rop: RopFile = existing_rop(old_text, path)
    except P2cfgError:
        return None
    return rop


def image_pull(info: Any, config: Any, path: str | None, *, tool: str) -> ImagePull:
    """The FLASH image for a connected robot (``info``) and its CONFIG, dated now.

    ``path`` ``None`` means ``<name>.flash.yaml`` (the robot's name made safe);
    ``tool`` is recorded as the image's ``source.tool``.
    """
    target = path if path is not None else default_image_name(info.identity.name)
    text, image = pull_text(info, config, date=_now(), tool=tool)
    return ImagePull(target, text, image, image_problems(_parse_text(text)))


@dataclass(frozen=True)
class RopSave:
    """A ``.rop`` written from a robot's CONFIG (and a base file)."""

    path: str
    pull: RopPull
    #: how to apply the file with the vendor tool
    vendor_step: str
    #: the file there that was the base (``robot pull --force`` onto this robot's ``.rop``)
    kept_from: str | None = None
    #: what ``--force`` replaced whole (a file that does not read, another robot's), if any
    replaced: str | None = None


def rop_pull(config: Any, path: str, *, base: RopFile | None, port: str | None,
             force: bool = False, p2cfg_sim: str | None = None,
             identity: dict[str, str] | None = None) -> RopSave:
    """Write ``path``: the keys CONFIG carries from the robot, the others from ``base``.

    ``base`` is an already read, valid ``.rop`` (or ``None``: those keys are left out,
    never invented); ``port`` is the robot's, for the vendor step; ``p2cfg_sim`` its
    subclass when it is p2cfg's own simulator (:func:`~p2cfg.flash.vendor.vendor_step`).
    ``identity`` (:func:`p2cfg.writeguard.robot_identity`): a base or a file at ``path``
    of another robot is refused unless ``force``.
    """
    from p2cfg.writeguard import _ident, check_owner, other_robot

    if base is not None and identity:
        values = base.values
        check_owner(identity, {"name": values.get("Name"), "subclass": values.get("SubType"),
                               "serial": values.get("SerNum")},
                    what=f"the base {base.source}", force=force)
    made: list[RopPull] = []
    kept: list[str] = []
    replaced: list[str] = []

    def make(old_text: str | None) -> str:
        # this robot's .rop there, replaced with --force, is the base (attack #8): nothing dropped
        old = _old_rop(old_text, path) if base is None else None
        other = other_robot(identity, _ident(old.values.get("Name"), old.values.get("SubType"),
                                             old.values.get("SerNum"))) if old and identity else None
        if other:
            old = None  # another robot's (replaced with --force): nothing of it is kept
        note = replaced_note(old_text, old is None and not other, other) if base is None else None
        replaced[:] = [note] if note else []
        made[:] = [rop_from_config(dict(config.values), base=base if old is None else old)]
        kept[:] = [path] if old is not None else []
        return made[0].text

    write_onto(path, make, force=force, identity=identity)
    pull = made[0]
    step = vendor_step(path, port=port, have=len(pull.sources), p2cfg_sim=p2cfg_sim)
    return RopSave(path, pull, step, kept[0] if kept else None, replaced[0] if replaced else None)
