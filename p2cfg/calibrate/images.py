"""The FLASH image a calibration starts from and writes each new value into (YAML or ``.rop``)."""

from __future__ import annotations

from typing import Any

from p2cfg.calibrate.settings import CAL_FIELDS, MotionSettingError


def write_image_values(path: str, values: dict[str, int]) -> list[str]:
    """Write ``values`` into an image with the ``params set`` edit; the one-line diffs."""
    from p2cfg.editing import set_values

    result = set_values(path, [f"{k}={v}" for k, v in values.items()])
    from p2cfg.text import unset_or

    return [f"{path}: {where} {unset_or(old)} -> {new}"
            for where, old, new in result.changes if old != new]


def image_values(path: str) -> dict[str, int]:
    """The calibration values an image holds; refuses one that cannot be written back."""
    import os

    from p2cfg.fileio import WriteRefused, check_writable
    from p2cfg.flash import read_image

    if not os.path.lexists(path):
        raise MotionSettingError(f"{path}: no such calibration image; nothing was driven",
                                 hint="pull one first: p2cfg robot pull FILE")
    try:
        check_writable(path)  # a link, a non-regular or a read-only file: refused before driving
    except WriteRefused as exc:
        if "--force" in exc.hint:  # calibrate has no --force: each new value is written there
            exc.hint = "make it writable (chmod u+w): calibrate writes each new value into it"
        raise
    image = read_image(path)
    return {k: v for k, v in image.values.items() if k in CAL_FIELDS and isinstance(v, int)}


def check_image_robot(path: str, info: Any) -> None:
    """Refuse an image of another robot (subclass, or name and serial, differ), as ``robot push``."""
    from p2cfg.flash import read_image
    from p2cfg.kinds.flash_image import image_identity
    from p2cfg.writeguard import check_owner, robot_identity

    check_owner(robot_identity(info), image_identity(read_image(path)), what=f"the image {path}",
                done="nothing was sent and nothing moved",
                hint="calibrate with an image pulled from this robot (p2cfg robot pull FILE)")


def rop_vendor_step(path: str, port: str | None) -> str:
    """The vendor step for a ``.rop`` image (the one the ``.rop`` commands print); "" otherwise."""
    from p2cfg.flash import vendor_step
    from p2cfg.flash.rop import is_rop, read_valid

    if not is_rop(path):
        return ""
    return vendor_step(path, port=port, have=len(read_valid(path).values))
