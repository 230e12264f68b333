"""The vendor tools that write a controller's FLASH (p2cfg never does)."""

from __future__ import annotations


def cf_tool(subclass: str | None, firmware: str | None = None, *, simulator: bool = False) -> str:
    """Which vendor tool writes this controller's FLASH (as far as the name tells)."""
    if simulator:
        return ("none: this is a simulator; boot p2cfg's simulator from an image with "
                "sim://MODEL?flash=FILE")
    sub = (subclass or "").lower()
    if "uarcs" in sub or sub.startswith("patrolbot"):
        # uARCScf is not interchangeable with ARCOScf (README-ARCOS)
        return "uARCScf (uARCS firmware; ARCOScf will not manage it)"
    if sub.startswith(("seekur", "pioneer-lx", "lx", "marc", "mtx")):
        return ("the vendor's configuration tool for this controller (Seekur / MTX firmware; "
                "which tool, and how it writes FLASH, is not documented in any public source)")
    if sub.endswith("-sh") or "-sh-" in sub:
        return "ARCOScf (ARCOS firmware)"
    if sub.startswith(("pion1", "pionat", "psos")):
        return ("the vendor's tool for PSOS (Pioneer 1) controllers, if there is one: no public "
                "source names it")
    return ("AROScf for AROS firmware (the name of the P2OS-era tool is not confirmed by any "
            "public source), ARCOScf if the controller runs ARCOS")

