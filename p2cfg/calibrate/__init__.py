"""Odometry calibration: drive, ask for the tape-measure result, compute, push, record.

One *step* calibrates one value (the manual's order: DriftFactor, TicksMM and
RevCount with the gyro off, then GyroCW/GyroCCW):

========  ==========================  ==================================================
step      drives                       asks for (the prompt contains "measured")
========  ==========================  ==================================================
drift     ``distance`` mm straight     lateral offset at the end, mm, left positive
ticks     ``distance`` mm straight     distance travelled, mm
revcount  ``turns`` turns in place,    turned, degrees
          counter-clockwise
gyro      ``turns`` turns each way     turned, degrees (counter-clockwise, then clockwise)
check     one straight run or one      nothing: reports what the robot believes it did
          turn with the current values
========  ==========================  ==================================================

The new values are a *proportional update*, an engineering choice (no manual
gives a formula; see docs/calibration.md):

* TicksMM: ``old x reported / measured`` distance;
* RevCount: ``old x reported / measured`` turn, over whole turns;
* GyroCCW, GyroCW: ``old x reported / measured`` turn, per direction;
* DriftFactor: a robot whose left wheel travels ``e`` more than its right per
  counted tick drives an arc with lateral offset ``y = -e d^2 / (2 b)`` after
  ``d`` mm on a track of ``b`` mm, so ``e = -2 b y / d^2``; the left wheel's
  count scale ``1 + DriftFactor/8192`` becomes ``(1 + old/8192)(1 + s e)``
  with ``s`` the sign convention (+1 by default: a positive DriftFactor makes
  the left wheel count more; ``drift_sign=-1`` for firmware that does the
  opposite -- ARCOS 2.3 fixed this sign once, so find it by testing).

Each value is pushed as a working value through :mod:`p2cfg.flash`'s push
(range-checked as ``robot push`` checks it, verified by reading CONFIG back)
and, with an image file, written there through the ``params set`` edit.
Nothing moves unless ``allow_motion`` is given.  A Ctrl-C, a lost link, a
stall or a bumper hit sends E_STOP then STOP at once and puts the working
values back to what they were before the step; so does an exception raised by
a callback (``measure``, ``on_sip``), which then propagates unchanged.

The measurements come from one ``measure(request) -> float`` callable, called
once at the end of every measured run with a :class:`MeasurementRequest`: the
CLI's :func:`ask_person` turns it into the prompt a person answers, and
:func:`p2cfg.calibrate_robot` (the Python API) passes the caller's own.
"""

from __future__ import annotations

# the domain gives the write guard the document kinds (it lies below them: p2cfg.writeguard)
from p2cfg import kinds as _kinds  # noqa: F401
from p2cfg.calibrate.images import (
    check_image_robot,
    image_values,
    rop_vendor_step,
    write_image_values,
)
from p2cfg.calibrate.measure import (
    UNIT_SPELLINGS,
    Measure,
    MeasurementRequest,
    ask_person,
    checked_measurement,
    drift_update,
    parse_measurement,
    proportional,
)
from p2cfg.calibrate.report import Report, Run, StepResult, client_factors, factor_notes
from p2cfg.calibrate.run import calibrate
from p2cfg.calibrate.session import Odometry, Session, ctrl_c_held
from p2cfg.calibrate.settings import (
    BUMPER_MASK,
    CAL_FIELDS,
    CHUNK_DEG,
    DHEAD,
    DRIFT_LIMIT,
    DRIFT_UNIT,
    E_STOP,
    ENABLE,
    ESTOP_FLAG,
    FIRMWARE_GYROS,
    GYRO,
    MAX_DISTANCE,
    MAX_RATIO,
    MAX_WHEEL_DIFFERENCE,
    MOTORS_FLAG,
    MOVE,
    ORDER,
    PULSE,
    QUANTITY_UNITS,
    RANGES,
    RESTORE_FIELDS,
    SETO,
    STALL_MASK,
    START_WITHIN,
    STEPS,
    STOP,
    Ask,
    MotionSettingError,
    MotionStopped,
    Say,
    Settings,
    check_request,
    option_name,
)

__all__ = [
    "Ask",
    "BUMPER_MASK",
    "CAL_FIELDS",
    "CHUNK_DEG",
    "DHEAD",
    "DRIFT_LIMIT",
    "DRIFT_UNIT",
    "ENABLE",
    "ESTOP_FLAG",
    "E_STOP",
    "FIRMWARE_GYROS",
    "GYRO",
    "MAX_DISTANCE",
    "MAX_RATIO",
    "MAX_WHEEL_DIFFERENCE",
    "MOTORS_FLAG",
    "MOVE",
    "MotionSettingError",
    "MotionStopped",
    "ORDER",
    "PULSE",
    "QUANTITY_UNITS",
    "RANGES",
    "RESTORE_FIELDS",
    "SETO",
    "STALL_MASK",
    "START_WITHIN",
    "STEPS",
    "STOP",
    "Say",
    "Settings",
    "check_request",
    "option_name",
    "Measure",
    "MeasurementRequest",
    "UNIT_SPELLINGS",
    "ask_person",
    "checked_measurement",
    "drift_update",
    "parse_measurement",
    "proportional",
    "Report",
    "Run",
    "StepResult",
    "client_factors",
    "factor_notes",
    "check_image_robot",
    "image_values",
    "rop_vendor_step",
    "write_image_values",
    "Odometry",
    "Session",
    "ctrl_c_held",
    "calibrate",
]
