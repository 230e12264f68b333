"""ARIA's parameter files (``Rover.p``): written by ``p2cfg aria export`` (:mod:`p2cfg.params.aria`).

Recognised by the name alone (``*.p``); read by ``p2cfg aria import``.
"""

from __future__ import annotations

from p2cfg.kinds.base import Kind, Recognised

ARIA = "aria-p"


def recognise(path: str, raw: bytes) -> Recognised:
    return ARIA, {}, ""


KIND = Kind(ARIA, "an ARIA parameter file (.p)", suffixes=(".p",), yaml=False, recognise=recognise)
