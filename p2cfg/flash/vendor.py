"""The vendor tools that write a controller's FLASH (p2cfg never does)."""

from __future__ import annotations

OTHER_SIMULATOR_NOTE = (
    "none: this simulator is not p2cfg's (AMRISim, MobileSim); it has no FLASH that p2cfg "
    "or a vendor cf tool writes: change its robot's defaults the way its own documentation says")


def cf_tool(subclass: str | None, firmware: str | None = None, *, simulator: bool = False,
            p2cfg_sim: bool = True) -> str:
    """Which vendor tool writes this controller's FLASH (as far as the name tells).

    ``simulator``: the robot is a simulator; ``p2cfg_sim``: it is p2cfg's own
    (which boots from a FLASH image), not AMRISim or MobileSim.
    """
    if simulator and not p2cfg_sim:
        return OTHER_SIMULATOR_NOTE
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

