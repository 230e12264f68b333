"""SVG drawings (``params plot -o x.svg``): written, never read.

Recognised by the name (``*.svg``) and the content (``<svg`` first): a README or an
image's comment that mentions ``<svg`` further on is not a drawing.
"""

from __future__ import annotations

import re

from p2cfg.kinds.base import Kind, Recognised

SVG = "svg"

_PROLOG = re.compile(rb"(?:\s+|<\?xml.*?\?>|<!--.*?-->|<!DOCTYPE[^>]*>)*<svg[\s>/]", re.S)


def is_svg_document(raw: bytes) -> bool:
    """Whether ``raw`` is an SVG document: ``<svg`` first, after an optional XML
    declaration, comments, a doctype and white space."""
    return _PROLOG.match(raw.removeprefix(b"\xef\xbb\xbf")[:65536]) is not None


def recognise(path: str, raw: bytes) -> Recognised:
    return (SVG if is_svg_document(raw) else "other"), {}, ""


KIND = Kind(SVG, "an SVG drawing", suffixes=(".svg",), yaml=False, recognise=recognise)
