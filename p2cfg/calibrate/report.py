"""What a calibration reports: the runs, the steps, the summary, and what the robot's
parameter file (its client-side factors) means for the new values."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import P2cfgError


@dataclass
class Run:
    """One run: what the robot reported and what was measured."""

    reported: float
    measured: float | None = None
    lateral: float = 0.0  # reported lateral offset (mm, left positive), straight runs
    #: what ``measured`` is of (a key of QUANTITY_UNITS): the lateral offset for drift runs
    quantity: str = ""

    @property
    def odometry(self) -> float:
        """What the odometry says about ``quantity`` (``reported`` is the distance or turn)."""
        return self.lateral if self.quantity == "lateral offset" else self.reported

    def as_dict(self) -> dict[str, Any]:
        return {"reported": round(self.reported, 3), "measured": self.measured,
                "reported_lateral": round(self.lateral, 3)}


@dataclass
class StepResult:
    step: str
    what: str
    runs: list[Run] = field(default_factory=list)
    #: field -> (old, new)
    values: dict[str, tuple[Any, Any]] = field(default_factory=dict)
    pushed: bool = False
    image_diff: list[str] = field(default_factory=list)
    formula: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"step": self.step, "what": self.what, "runs": [r.as_dict() for r in self.runs],
                "values": {k: {"old": o, "new": n} for k, (o, n) in self.values.items()},
                "formula": self.formula, "pushed": self.pushed, "image_diff": self.image_diff}


@dataclass
class Report:
    robot: dict[str, Any]
    steps: list[StepResult] = field(default_factory=list)
    flash_values: dict[str, Any] = field(default_factory=dict)
    vendor_step: str = ""
    client_factors: dict[str, Any] = field(default_factory=dict)
    factor_notes: list[str] = field(default_factory=list)
    image: str | None = None
    image_start: list[str] = field(default_factory=list)
    simulator: bool = False
    #: how to apply a written ``.rop`` image with the vendor tool ("" for a YAML image)
    image_vendor_step: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "steps": [s.as_dict() for s in self.steps],
                "flash_values": self.flash_values, "vendor_step": self.vendor_step,
                "client_factors": self.client_factors, "factor_notes": self.factor_notes,
                "image": self.image, "image_start": self.image_start, "simulator": self.simulator,
                "image_vendor_step": self.image_vendor_step or None}


def client_factors(info: Any) -> dict[str, Any]:
    """DistConvFactor, AngleConvFactor, DiffConvFactor of the robot's parameter file ({} if none)."""
    from p2cfg.params.lookup import lookup

    ident = info.identity
    try:
        found = lookup(ident.robot_class, ident.subclass, ident.name)
    except P2cfgError:
        return {}
    out = {}
    for section in found.effective.values():
        if isinstance(section, dict):
            for key in ("DistConvFactor", "AngleConvFactor", "DiffConvFactor"):
                value = section.get(key)
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    out[key] = value  # numbers only: the file may be hostile
    return out


def factor_notes(factors: dict[str, Any], results: list[StepResult]) -> list[str]:
    """What the client-side factors mean for the new values."""
    notes = []
    dist = factors.get("DistConvFactor")
    changed = {name for r in results for name in r.values}
    if isinstance(dist, (int, float)) and dist != 1:
        notes.append(f"this robot's parameter file scales positions (DistConvFactor {dist:g}): ARIA "
                     "converts the robot's distance units with it, so after a TicksMM change run "
                     "calibrate check with ARIA's conversion and scale DistConvFactor if distances "
                     "no longer agree")
    elif isinstance(dist, (int, float)):
        notes.append("DistConvFactor 1 and the robot reports millimetres: nothing to change on "
                     "the client side for TicksMM")
    if "RevCount" in changed and factors.get("DiffConvFactor"):
        notes.append(f"DiffConvFactor {factors['DiffConvFactor']:g} (2 / wheel track, mm) turns wheel "
                     "speeds into a turn rate on the client; if RevCount moved a lot, the true track "
                     "differs from the file's: check ARIA's reported turn rate against a measured one")
    return notes
