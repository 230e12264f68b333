"""SVG drawings (``params plot --svg x.svg``): written, never read.

Recognised by the name (``*.svg``) and the content (``<svg`` first): a README or an
image's comment that mentions ``<svg`` further on is not a drawing.  The drawings p2cfg
makes are also recognised whatever their name, by the comment p2cfg writes first in
``<svg>`` (:func:`marked`), so ``--svg robot.png`` may replace its own drawing on the next
run; another program's file under such a name is kept (the write guard's rule for a
file of another kind under a name that does not say the writer's).
"""

from __future__ import annotations

import re

from p2cfg.kinds.base import START_TAG_REST, Kind, Recognised

SVG = "svg"

_PROLOG = re.compile(rb"(?:\s+|<\?xml.*?\?>|<!--.*?-->|<!DOCTYPE[^>]*>)*<svg[\s>/]", re.S)


def is_svg_document(raw: bytes) -> bool:
    """Whether ``raw`` is an SVG document: ``<svg`` first, after an optional XML
    declaration, comments, a doctype and white space."""
    return _PROLOG.match(raw.removeprefix(b"\xef\xbb\xbf")[:65536]) is not None


#: how p2cfg's drawings begin (p2cfg.params.plotsvg.MARK: the first thing in ``<svg>``)
_MARK = re.compile(rb"\A(?:\xef\xbb\xbf)?(?:<\?xml[^>]*\?>\s*)?<svg" + START_TAG_REST
                   + rb"\s*<!-- drawn by p2cfg params plot -->")


def marked(raw: bytes) -> str | None:
    """``"svg"`` for a drawing p2cfg made (``None``: not one)."""
    return SVG if _MARK.match(raw) else None


def recognise(path: str, raw: bytes) -> Recognised:
    return (SVG if is_svg_document(raw) else "other"), {}, ""


KIND = Kind(SVG, "an SVG drawing", suffixes=(".svg",), yaml=False, recognise=recognise,
            mark=marked)
