"""Writing a robot's values over a file that is there: keep what it holds, or refuse.

``fleet pull`` writes each robot's CONFIG over the image the fleet file names,
and ``robot pull FILE.rop --base BASE.rop`` over a backup.  The file there is
read strictly (:func:`existing_rop`, :func:`existing_image`): one bad byte or
parse error refuses the write and leaves the file as it is, since p2cfg cannot
tell what it would drop.  A readable file keeps everything the robot's values
do not replace:

* a ``.rop``: every key CONFIG does not carry, the file's comments, layout and
  line ends (only the values' bytes change: :func:`p2cfg.flash.convert.rop_from_config`);
  a robot value the ``.rop`` cannot hold (GyroCW 0) leaves the old value, and
  the report says so;
* a FLASH image: its ``rop:`` section (what ``robot convert`` kept of a
  ``.rop``; a robot value that ``.rop`` cannot hold leaves the old value, as
  above), its ``comment`` and line ends (:func:`image_onto`); it is written
  anew, so one with ``#`` comments p2cfg did not write is refused unless ``force``.

The functions return notes (what was kept, what is not the robot's) for the report.
"""

from __future__ import annotations

from typing import Any

from p2cfg.errors import ParamFileError

from .image import Image

LEFT_ALONE = "the file was left as it is (nothing written)"
FIX_HINT = ("fix it (p2cfg validate FILE lists its problems) or move it away, then pull again; "
            "p2cfg does not replace a file it cannot read, as it cannot tell what would be lost")


def _refuse(message: str, where: str, line: int | None = None, column: int | None = None) -> ParamFileError:
    return ParamFileError(f"{message}; {LEFT_ALONE}", path=where, line=line, column=column,
                          hint=FIX_HINT)


def existing_rop(text: str, where: str) -> Any:
    """The ``.rop`` file there (its text as :func:`p2cfg.fileio.update_text` hands it over),
    parsed; any error refuses (ParamFileError)."""
    from .rop import decode, parse

    rop = parse(decode(text.encode("utf-8", "surrogateescape")), where)
    if rop.errors:
        first = rop.errors[0]
        key = f"{first.path[0]}: " if first.path else ""
        raise _refuse(f"{key}{first.message}: the .rop there does not read", where, first.line,
                      first.column)
    return rop


def existing_image(text: str, where: str) -> Image:
    """The FLASH image there, judged as ``p2cfg validate`` judges it; any error, or another
    kind of file, refuses (ParamFileError)."""
    from p2cfg.kinds import check_doc
    from p2cfg.text import safe
    from p2cfg.yamlio import load_yaml

    from .fields import IMAGE_KIND

    doc = load_yaml(text.encode("utf-8", "surrogateescape"), where)
    errors = [p for p in check_doc(doc) if p.severity == "error"]
    if errors:
        first = errors[0]
        key = f"{first.dotted}: " if first.path else ""
        raise _refuse(f"{key}{first.message}: the image there does not read as a valid FLASH image",
                      where, first.line, first.column)
    if doc.kind != IMAGE_KIND:
        raise _refuse(f"kind {safe(str(doc.kind))!r}: not a FLASH image (kind: {IMAGE_KIND})", where)
    data = doc.data
    return Image(dict(data.get("flash", {})), dict(data.get("identity", {})),
                 dict(data.get("source", {})), where, data.get("comment"), dict(data.get("rop") or {}))


def image_onto(new: Image, old: Image, old_text: str, *, force: bool = False) -> tuple[str, list[str]]:
    """The text of ``new`` (a pulled image) with what ``old`` (read from ``old_text``) holds
    beyond the robot's values: its ``rop:`` section, ``comment`` and line ends.  Returns
    ``(text, notes)``.

    The image is rendered anew, so ``#`` comments p2cfg did not write would be lost:
    such an image is refused (ParamFileError) unless ``force``.
    """
    from .image import render_image

    foreign = _foreign_comments(old_text, old)
    if foreign and not force:
        line, text = foreign[0]
        more = f" (and {len(foreign) - 1} more)" if len(foreign) > 1 else ""
        raise ParamFileError(
            f"has comments p2cfg did not write ({text[:40]!r}{more}); a pull writes the image "
            f"anew and would drop them; {LEFT_ALONE}", path=old.path, line=line,
            hint="move the notes to the image's comment: key (a pull keeps it), or give --force "
            "to drop them")
    values, kept = _keep_unwritable(new.values, old) if old.rop else (new.values, [])
    rop, notes = _kept_rop(old.rop, values)
    notes += kept
    if old.comment is not None:
        notes.append("kept from the image there: its comment")
    if foreign:
        notes.append(f"dropped {len(foreign)} comment lines p2cfg did not write (--force)")
    text = render_image(values, identity=new.identity, source=new.source, comment=old.comment,
                        rop=rop or None)
    if old_text.split("\n", 1)[0].endswith("\r"):  # a CRLF image stays CRLF
        text = text.replace("\n", "\r\n")
    return text, notes


def _keep_unwritable(values: dict[str, Any], old: Image) -> tuple[dict[str, Any], list[str]]:
    """The robot's ``values`` onto a converted image (``old`` has a ``rop:`` section): a
    value a ``.rop`` cannot hold (GyroCW 0) leaves the old one (of its ``rop:`` section or
    its values), as a ``.rop`` pull does (attack #7); and notes saying so."""
    import shlex

    from .keys import by_config

    out, notes = dict(values), []
    held = dict(old.rop.get("values") or {})
    typed = shlex.quote(str(old.path))  # a command the user can paste (attackpolish #3)
    for key, spec in by_config().items():
        why = spec.check(values[key]) if key in values else None
        before = held.get(spec.key, old.values.get(key))
        if why is None or before is None or spec.check(before) is not None:
            continue
        out[key] = before
        notes.append(f"not the robot's values: {key}: {why}, which a .rop cannot hold (the image "
                     f"was converted from one); kept {before!r} from the image there, so "
                     f"{old.path} and the robot differ on {key}: p2cfg robot show --diff "
                     f"{typed} lists it")
    return out, notes


def _kept_rop(section: dict[str, Any], values: dict[str, Any]) -> tuple[dict[str, Any], list[str]]:
    """The ``rop:`` section to keep under the robot's ``values``, and notes.

    A ``rop:`` value whose key the robot's CONFIG now gives (a value that did not fit
    CONFIG when the ``.rop`` was converted) is replaced by the robot's.
    """
    from .keys import rop_keys

    table = rop_keys()
    old_values = dict(section.get("values") or {})
    replaced = [k for k in old_values if _robot_gives(table.get(k), values)]
    kept = {k: v for k, v in old_values.items() if k not in replaced}
    comments = dict(section.get("comments") or {})
    rop = {part: body for part, body in (("values", kept), ("comments", comments)) if body}
    notes = []
    if rop:
        notes.append(f"kept from the image there: its rop: section ({len(kept)} .rop values "
                     f"CONFIG does not carry, {len(comments)} comments)")
    if replaced:
        notes.append(f"rop: {', '.join(replaced)} replaced by the robot's values")
    return rop, notes


def _comment_of(line: str) -> str:
    """The ``#`` comment of a YAML line, stripped ("" for none); a ``" #"`` inside a quoted
    value is taken for one too, which is harmless: p2cfg's own rendering has the same."""
    body = line.strip()
    if body.startswith("#"):
        return body
    at = body.find(" #")
    return body[at + 1:].strip() if at >= 0 else ""


def _foreign_comments(old_text: str, old: Image) -> list[tuple[int, str]]:
    """``(line, comment)`` of the comments in ``old_text`` that p2cfg's own rendering of
    ``old`` does not have (a user's notes)."""
    from .image import render_image

    ours = {_comment_of(x) for x in render_image(
        old.values, identity=old.identity, source=old.source, comment=old.comment,
        rop=old.rop or None).splitlines()}
    found = ((n, _comment_of(x)) for n, x in enumerate(old_text.splitlines(), 1))
    return [(n, c) for n, c in found if c and c not in ours]


def _robot_gives(spec: Any, values: dict[str, Any]) -> bool:
    """Whether the robot's ``values`` hold a value for the ``.rop`` key ``spec`` that fits it."""
    if spec is None or spec.config is None or spec.config not in values:
        return False
    return spec.check(values[spec.config]) is None


def rop_notes(made: Any, *, kept_from: str) -> list[str]:
    """What a ``.rop`` pull (:class:`p2cfg.flash.convert.RopPull`) kept, could not write and
    left out, for a report; ``kept_from`` names the old file ("the file there")."""
    from .convert import BASE

    notes = []
    kept = [k for k, src in made.sources.items() if src == BASE and k not in made.not_written]
    if kept:
        notes.append(f"kept from {kept_from}: {len(kept)} keys the robot's CONFIG does not give")
    notes += [f"not the robot's values: {key}: {why} (fleet audit will report it)"
              for key, why in made.not_written.items()]
    uncarried = [k for k, why in made.missing.items() if why.startswith("CONFIG does not carry")]
    if uncarried:
        notes.append(f"{len(uncarried)} keys not written: CONFIG does not carry them and p2cfg "
                     "never invents a value")
    notes += [f"not written: {key}: {why}" for key, why in made.missing.items() if key not in uncarried]
    return notes


def dropped_keys(old_text: str | None, new_text: str, where: str) -> list[str]:
    """The keys the file there (``old_text``) holds that ``new_text``, replacing it with
    ``--force``, does not (its values and ``rop:`` values; ``[]`` if it does not read):
    what a forced replacement drops, for the report (attack #8)."""
    if old_text is None:
        return []
    new = _keys(new_text, where)
    return [k for k in _keys(old_text, where) if k not in new]


def _keys(text: str, where: str) -> list[str]:
    from .rop import is_rop

    try:
        if is_rop(where):
            return list(existing_rop(text, where).values)
        image = existing_image(text, where)
    except ParamFileError:
        return []
    return [*image.values, *(image.rop.get("values") or {})]
