"""The shapes a robot's parameter files describe: footprint, sonars, IRs, lasers, bumpers,
each value with the file and line it came from (:class:`Geometry`), and the laser families'
defaults.  Data only: :mod:`p2cfg.params.plot` fills it from the files, and
:mod:`p2cfg.params.plotsvg` draws it (neither imports the other's way round).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

GENERAL = "General settings"
SONAR = "Sonar parameters"
IR = "IR parameters"
ACCESSORIES = "Accessories the robot has"
CONVERSIONS = "Conversion factors"

#: default (start, end) degrees of ARIA's laser drivers, by family (:func:`laser_family`), when
#: LaserStartDegrees/EndDegrees are blank (ArLMS2xx: the "180" degrees choice; ArLMS1XX:
#: LMS1xx and every TiM 270, LMS5xx 190; ArUrg 240; ArUrg_2_0 360; ArS3Series/ArSZSeries 270)
LASER_FOV: dict[str, tuple[float, float]] = {
    "lms2xx": (-90.0, 90.0), "lms1xx": (-135.0, 135.0), "lms5xx": (-95.0, 95.0), "tim": (-135.0, 135.0),
    "urg": (-120.0, 120.0), "urg2.0": (-180.0, 180.0), "s3series": (-135.0, 135.0),
    "szseries": (-135.0, 135.0),
}
#: LMS2xx "LaserDegreesChoice" values (ArLMS2xx: 180 or 100 degrees, centred)
LMS2XX_CHOICES = {"180": 180.0, "100": 100.0}
#: approximate housing size (mm, the larger horizontal side) by laser family: the drawn
#: body, and how far ``--check`` lets a laser stick out of the footprint
LASER_SIZE: dict[str, float] = {"lms2xx": 155.0, "lms1xx": 105.0, "lms5xx": 160.0, "tim": 60.0,
                                "urg": 50.0, "s3series": 105.0, "szseries": 105.0}
DEFAULT_LASER_SIZE = 100.0
#: ArBumpers' default arc covered by a bump ring (degrees)
BUMPER_ARC = 135.0


@dataclass(frozen=True)
class Where:
    """The file and 1-based line a value came from (``line`` 0: a built-in default)."""

    file: str
    line: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}" if self.line else f"{self.file} (default)"


@dataclass(frozen=True)
class Sonar:
    index: int
    x: float
    y: float
    th: float
    where: Where


@dataclass(frozen=True)
class Infrared:
    index: int
    x: float
    y: float
    ir_type: Any
    cycles: Any
    where: Where


@dataclass(frozen=True)
class Laser:
    section: str
    number: int
    laser_type: str
    x: float
    y: float
    th: float
    start: float
    end: float
    flipped: bool
    autoconnect: bool
    where: Where
    #: LaserZ (mm): the height ARIA gives (0 in most shipped files: not given)
    z: float = 0.0

    @property
    def size(self) -> float:
        return laser_size(self.laser_type)


@dataclass
class Geometry:
    """What one robot's effective parameters say about its shape and sensors."""

    robot_class: str
    subclass: str
    files: list[str]
    width: float
    length: float
    front: float
    rear: float
    radius: float
    sonars: list[Sonar] = field(default_factory=list)
    sonar_num: int = 0
    irs: list[Infrared] = field(default_factory=list)
    ir_num: int = 0
    front_bumpers: int = 0
    rear_bumpers: int = 0
    lasers: list[Laser] = field(default_factory=list)
    #: DiffConvFactor (0: not given); ``2 / DiffConvFactor`` mm is the wheel separation it implies
    diff_conv: float = 0.0
    #: where each scalar came from: ``(section, key) -> Where``
    origin: dict[tuple[str, str], Where] = field(default_factory=dict)
    #: values that could not be drawn (not numbers, out of range), as notes
    notes: list[str] = field(default_factory=list)
    #: the same values as findings at their file:line, for ``--check``
    bad: list[Finding] = field(default_factory=list)


@dataclass(frozen=True)
class Finding:
    """One geometric oddity: a hint, not an error."""

    file: str
    line: int
    code: str
    message: str

    def to_dict(self) -> dict[str, Any]:
        return {"file": self.file, "line": self.line, "code": self.code, "message": self.message}

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        return f"{where}: warning: {self.message}"


def laser_family(laser_type: str) -> str:
    """``tim3XX``, ``tim510``, ``tim551`` ... -> ``tim``; other LaserType values lower-cased."""
    kind = laser_type.lower()
    return "tim" if kind.startswith("tim") else kind


def laser_size(laser_type: str) -> float:
    family = laser_family(laser_type)
    return LASER_SIZE.get("urg" if family.startswith("urg") else family, DEFAULT_LASER_SIZE)


def bumper_angles(count: int, rear: bool = False) -> list[float]:
    """The centre heading (degrees) of each of ``count`` bumper segments, as ``ArBumpers``
    places them: equal parts of a :data:`BUMPER_ARC` arc around the front (or the rear),
    segment 1 first (front: from the left; rear: from the right)."""
    step = BUMPER_ARC / count if count else 0.0
    offset = 180.0 if rear else 0.0
    return [offset - (i * step + step / 2 - BUMPER_ARC / 2) for i in range(count)]
