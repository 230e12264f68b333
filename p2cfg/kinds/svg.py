"""SVG drawings (``params plot --svg x.svg``): written, never read.

The drawings p2cfg makes are recognised, whatever their name, by the comment p2cfg writes
first in ``<svg>`` (:func:`marked`), so ``--svg robot.png`` may replace its own drawing on
the next run; another program's file under such a name is kept (the write guard's rule
for a file of another kind under a name that does not say the writer's).  Under
``*.svg``, as the ros kinds do under ``*.urdf``, a file without the mark (another
program's SVG, a drawing edited in Inkscape, which moves the mark, a README) is someone's
own: only ``--force`` replaces it (attackpolish #5).
"""

from __future__ import annotations

import re

from p2cfg.kinds.base import START_TAG_REST, Kind, Recognised

SVG = "svg"

#: how p2cfg's drawings begin (p2cfg.params.plotsvg.MARK: the first thing in ``<svg>``)
_MARK = re.compile(rb"\A(?:\xef\xbb\xbf)?(?:<\?xml[^>]*\?>\s*)?<svg" + START_TAG_REST
                   + rb"\s*<!-- drawn by p2cfg params plot -->")


def marked(raw: bytes) -> str | None:
    """``"svg"`` for a drawing p2cfg made (``None``: not one)."""
    return SVG if _MARK.match(raw) else None


def recognise(path: str, raw: bytes) -> Recognised:
    return marked(raw) or "other", {}, ""


KIND = Kind(SVG, "an SVG drawing", suffixes=(".svg",), yaml=False, recognise=recognise,
            mark=marked)
