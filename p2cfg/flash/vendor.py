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



#: what p2cfg cannot confirm about a file that lacks keys
PARTIAL_CAVEAT = (
    "This file has {have} of {total} keys. How the vendor tool treats a partial file (whether it "
    "keeps the FLASH values of the keys the file leaves out) is not documented; p2cfg cannot "
    "confirm it."
)


def _serial_port(port: str | None) -> str | None:
    """``port`` when it names a serial device the vendor tool can open, else None."""
    if not port:
        return None
    if port.startswith("/dev/") or port.upper().startswith("COM"):
        return port
    return None


def vendor_step(path: str, *, port: str | None = None, have: int | None = None,
                total: int = 109, p2cfg_sim: str | None = None) -> str:
    """The documented way to apply a ``.rop`` file with ARCOScf, and how to verify it took.

    ``port`` fills in the serial port where it is one (``-rp``); ``have`` < ``total``
    adds the partial-file caveat.  ``p2cfg_sim`` is the subclass when the robot is p2cfg's
    own simulator: no vendor tool writes its FLASH (its pty is no controller's port), so
    the step says how to boot it from the file, and gives ARCOScf's for a real robot.
    """
    import shlex

    from p2cfg.text import safe

    name = shlex.quote(safe(path))
    lines = []
    if p2cfg_sim is not None:
        model = shlex.quote(safe(p2cfg_sim))
        lines.append(f"This robot is p2cfg's simulator: no vendor tool writes its FLASH. Boot it "
                     f"with these values: p2cfg sim --model {model} --flash {name}")
        lines.append("On a real robot:")
        port = None
    dev = shlex.quote(safe(_serial_port(port) or "PORT"))
    lines += [
        f"Vendor step (p2cfg never writes FLASH): apply {name} with ARCOScf:",
        f"  ARCOScf -rp {dev}    then, in its menu:  r {name}  and  save",
        f"  or in batch mode:  ARCOScf -rp {dev} -r {name} -b",
    ]
    if dev == "PORT":
        lines.append("  (PORT: the robot's serial port, e.g. /dev/ttyUSB0 or COM1; ARCOScf needs a "
                     "serial line)")
    lines.append("Whether AROScf, uARCScf or the P2OS-era tool read .rop files is not documented.")
    verify = f"--port {shlex.quote(safe(port))}" if port else "--port URL"
    lines.append(f"Then verify: p2cfg {verify} robot show --diff {name}  (0 differences in the "
                 "keys CONFIG carries)")
    if have is not None and have < total:
        lines.append(PARTIAL_CAVEAT.format(have=have, total=total))
    return "\n".join(lines)
