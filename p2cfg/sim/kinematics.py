"""Drive kinematics of the simulated controller: velocity ramps, position goals, odometry.

Pure and deterministic: time is passed in as a duration, nothing reads a clock
and nothing is random.  :class:`Drive` is the differential drive that
:class:`p2cfg.sim.robot.SimRobot` steers with the motion commands (spec §5).

The model, kept simple on purpose:

* Two axes, translation (mm/s, along the heading) and rotation (deg/s,
  counter-clockwise positive).  Each one is either in *velocity* mode (VEL,
  RVEL, ROTATE, VEL2) or has a *position goal* (MOVE: a path length; HEAD,
  DHEAD, DCHEAD: a heading).  A command for one axis leaves the other alone,
  except VEL2, which sets both (its wheel speeds turned into a translational
  and a rotational velocity) and drops both goals.
* The actual velocity moves toward the setpoint in straight ramps: at the
  working ``TransAccel``/``RotAccel`` while speeding up and
  ``TransDecel``/``RotDecel`` while slowing down (through zero when the
  direction reverses).  Setpoints are capped at ``TransVelMax``/``RotVelMax``
  as they are when the ramp runs, so a later SETV/SETRV takes effect at once.
  An acceleration of 0 means the ``...AccelTop`` value; if that is 0 too the
  velocity changes at once.
* A position goal drives toward it at up to the maximum velocity, no faster
  than it can still stop at the decel rate, and ends exactly on the goal,
  stopped (no overshoot, no PID).
* The pose (x, y in mm, heading in degrees) and the distance each wheel
  travelled are integrated in steps of :data:`STEP` seconds while anything
  ramps, and in one exact arc while both velocities are steady.  The wheel
  track is ``2 / DiffConvFactor`` mm, from ARIA's parameter files
  (:data:`DIFF_CONV`), so ARIA's own ``(vR - vL) * DiffConvFactor / 2``
  gives back the rotational velocity the SIP reports.

Reported values (:meth:`Drive.sip_pose`): XPOS and YPOS are millimetres as
16-bit two's complement, as AMRISim sends them (-64 mm is 0xFFC0; ARIA masks
with ``0x7FFF`` and Player with 0x0FFF, and both follow the wrap), THPOS is
4096 units per turn in ``-2048..2047``.  All models report millimetres, also
those whose ARIA parameter files scale positions (``DistConvFactor`` other
than 1 on old P2OS/PSOS robots).

Odometry and truth (:class:`Physics`, :class:`Calibration`).  The pose above is
what the *controller believes*: it is what it steers and what the SIP
reports.  The controller turns that motion into encoder ticks with its working
values, following the manual's definitions: translation with TicksMM (ticks
per mm), the heading with RevCount (differential ticks per 180 degrees), and
the left wheel's counts scaled by ``1 + DriftFactor / 8192`` before they are
used.  Each wheel really travels its raw ticks times its true millimetres per
tick, and the wheels' true travel over the true wheel track moves the *true*
pose (:attr:`Drive.truth`).  The errors are relative to the FLASH values, so
with the defaults (all scales 1, no wheel difference) truth and odometry agree
exactly, as before:

* ``wheel_scale``: the true tire circumference over the one the FLASH TicksMM
  assumes (both wheels; the mean of the two when they differ);
* ``wheel_diff``: the fraction by which the left circumference is larger than
  the right (left / right = 1 + wheel_diff);
* ``track_scale``: the true wheel track over the one the FLASH RevCount
  assumes (the model's track, ``2 / DiffConvFactor``);
* ``gyro_scale``: the true turn rate over the rate the gyro reports.

With a firmware gyro (GyroType 2, 3 or 4, gyro on) the controller's heading is
the gyro's: the reported turn times FLASH Gyro over working Gyro (GyroCCW for
counter-clockwise turns, GyroCW for clockwise ones), so a larger GyroCW/GyroCCW
turns the robot further, as a larger RevCount does.  The simulator's
convention for DriftFactor's sign: a positive value makes the left wheel count
more.  Neither convention is documented for real controllers.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

#: integration step (s) while a velocity ramps or a goal is approached
STEP = 0.01
#: THPOS units per full turn (ARIA AngleConvFactor 0.001534 rad)
THPOS_PER_TURN = 4096
#: XPOS and YPOS go out as 16-bit two's complement (ARIA reads the low 15 bits)
XY_MASK = 0xFFFF
#: a position goal closer than this (mm, degrees) counts as reached
GOAL_TOLERANCE_MM = 0.05
GOAL_TOLERANCE_DEG = 0.005
#: DriftFactor steps per unit: the left wheel's ticks are scaled by 1 + DriftFactor / 8192
DRIFT_UNIT = 8192.0

#: ARIA's DiffConvFactor per subclass (lower case), from ARIA's robot parameter files
#: (taken once, kept here as data): rotational velocity = (vR - vL) * DiffConvFactor / 2
DIFF_CONV: dict[str, float] = {
    **dict.fromkeys(("amigo", "amigo-sh", "amigo-sh-tim3xx"), 0.011),
    **dict.fromkeys(("p2at", "p2at8", "p2at8+", "p3at", "p3at-sh", "p3at-sh-lms1xx",
                     "p3at-sh-lms500", "p3atiw-sh"), 0.0034),
    "p2it": 0.0032,
    "p2ce": 0.0057,
    **dict.fromkeys(("mt400", "p2d8", "p2d8+", "p2de", "p2dx", "p2pb", "p3dx", "p3dx-sh",
                     "p3dx-sh-lms1xx", "p3dx-sh-lms500", "patrolbot-sh", "pioneer-lx",
                     "pioneer-lx-ld", "researchpb", "researchpb-lms500", "seekur",
                     "seekurjr"), 0.0056),
    **dict.fromkeys(("p2df", "p2pp", "peoplebot-sh", "peoplebot-sh-lms1xx",
                     "peoplebot-sh-lms500", "perfpb", "perfpb+"), 0.006),
    **dict.fromkeys(("pion1m", "pion1x", "pionat", "psos1m", "psos1x", "psos43m"), 0.00333),
    **dict.fromkeys(("powerbot", "powerbot-sh", "powerbot-sh-lms500", "powerbot-sh-uarcs",
                     "wheelchair-sh"), 0.00373),
}
DEFAULT_DIFF_CONV = 0.0056  # a Pioneer 3-DX


def track_mm(subclass: str) -> float:
    """The wheel track (mm) the simulator uses for a robot subclass."""
    return 2.0 / DIFF_CONV.get(subclass.lower(), DEFAULT_DIFF_CONV)


@dataclass(frozen=True)
class Limits:
    """Velocity caps (mm/s, deg/s) and ramp rates (per second; ``inf``: at once)."""

    trans_vel_max: float
    trans_accel: float
    trans_decel: float
    rot_vel_max: float
    rot_accel: float
    rot_decel: float

    @classmethod
    def from_working(cls, working: Mapping[str, object]) -> Limits:
        """The limits the working CONFIG values give (see the module doc for 0)."""

        def num(name: str) -> float:
            value = working.get(name, 0)
            return float(value) if isinstance(value, int) else 0.0

        def rate(name: str, top: str) -> float:
            return num(name) or num(top) or math.inf

        return cls(
            num("TransVelMax"), rate("TransAccel", "TransAccelTop"),
            rate("TransDecel", "TransAccelTop"),
            num("RotVelMax"), rate("RotAccel", "RotAccelTop"), rate("RotDecel", "RotAccelTop"),
        )


@dataclass(frozen=True)
class Physics:
    """How the real robot differs from what its FLASH values assume (see the module doc)."""

    wheel_scale: float = 1.0
    wheel_diff: float = 0.0
    track_scale: float = 1.0
    gyro_scale: float = 1.0

    def __post_init__(self) -> None:
        for name in ("wheel_scale", "track_scale", "gyro_scale"):
            value = getattr(self, name)
            if not (math.isfinite(value) and 0.5 <= value <= 2.0):
                raise ValueError(f"{name} {value!r} is not between 0.5 and 2")
        if not (math.isfinite(self.wheel_diff) and -0.5 <= self.wheel_diff <= 0.5):
            raise ValueError(f"wheel_diff {self.wheel_diff!r} is not between -0.5 and 0.5")

    def wheel_factors(self) -> tuple[float, float]:
        """(left, right) true circumference over the assumed one."""
        right = 2.0 * self.wheel_scale / (2.0 + self.wheel_diff)
        return right * (1.0 + self.wheel_diff), right


PERFECT = Physics()


@dataclass(frozen=True)
class Calibration:
    """The controller's values that turn motion into ticks: working, and FLASH for reference."""

    ticks_mm: float
    flash_ticks_mm: float
    rev_count: float = 0.0
    flash_rev_count: float = 0.0
    drift: int = 0
    flash_drift: int = 0
    #: firmware gyro integrating the heading
    gyro: bool = False
    gyro_cw: float = 0.0
    gyro_ccw: float = 0.0
    flash_gyro_cw: float = 0.0
    flash_gyro_ccw: float = 0.0

    @classmethod
    def nominal(cls, ticks_mm: float) -> Calibration:
        """Every working value at its FLASH value."""
        return cls(ticks_mm, ticks_mm)

    def rev_ratio(self) -> float:
        """Working over FLASH RevCount (1 when either is unset)."""
        if self.rev_count > 0 and self.flash_rev_count > 0:
            return self.rev_count / self.flash_rev_count
        return 1.0

    def gyro_ratio(self, counter_clockwise: bool) -> float:
        """Working over FLASH gyro factor for a turn this way (1 when either is unset)."""
        work, flash = ((self.gyro_ccw, self.flash_gyro_ccw) if counter_clockwise
                       else (self.gyro_cw, self.flash_gyro_cw))
        return work / flash if work > 0 and flash > 0 else 1.0


def arc_delta(ds: float, dth_rad: float, th0_rad: float) -> tuple[float, float]:
    """(dx, dy) of a path ``ds`` long whose heading turns by ``dth_rad`` from ``th0_rad``."""
    if dth_rad == 0:
        return ds * math.cos(th0_rad), ds * math.sin(th0_rad)
    radius = ds / dth_rad
    th1 = th0_rad + dth_rad
    return radius * (math.sin(th1) - math.sin(th0_rad)), -radius * (math.cos(th1) - math.cos(th0_rad))


def _toward(v: float, target: float, rate: float, h: float) -> tuple[float, float, float]:
    """Move ``v`` linearly toward ``target`` at ``rate`` for up to ``h`` s: (v, distance, time)."""
    dv = target - v
    t = abs(dv) / rate
    if t >= h:
        v_new = v + math.copysign(rate * h, dv)
        return v_new, (v + v_new) / 2 * h, h
    return target, (v + target) / 2 * t, t


def ramp(v: float, target: float, accel: float, decel: float, h: float) -> tuple[float, float]:
    """Velocity after ``h`` s ramping from ``v`` toward ``target``, and the distance covered.

    Slowing down (toward zero, or to a lower speed the same way) uses ``decel``;
    speeding up (from zero or the same way) uses ``accel``; a reversal slows to
    zero at ``decel`` first.
    """
    dist = 0.0
    if v != 0 and v != target:
        same_way = target != 0 and (target > 0) == (v > 0)
        if not same_way or abs(target) < abs(v):
            stop_at = target if same_way else 0.0
            v, d, t = _toward(v, stop_at, decel, h)
            dist += d
            h -= t
    if h > 0 and v != target:
        v, d, t = _toward(v, target, accel, h)
        dist += d
        h -= t
    return v, dist + v * h


def _goal_step(remaining: float, v: float, vmax: float, accel: float, decel: float,
               h: float, tolerance: float) -> tuple[float, float, bool]:
    """One step toward a goal ``remaining`` away: (velocity, distance, reached)."""
    if abs(remaining) <= tolerance and abs(v) <= (decel * h if math.isfinite(decel) else math.inf):
        return 0.0, remaining, True
    reachable = math.sqrt(2 * decel * abs(remaining)) if math.isfinite(decel) else math.inf
    desired = math.copysign(min(vmax, reachable), remaining)
    v_new, dist = ramp(v, desired, accel, decel, h)
    if (remaining > 0 and dist >= remaining) or (remaining < 0 and dist <= remaining):
        return 0.0, remaining, True
    return v_new, dist, False


def _clamp(value: float, limit: float) -> float:
    return max(-limit, min(limit, value))


class Drive:
    """A differential drive: setpoints in, pose and wheel distances out."""

    def __init__(self, track: float, physics: Physics = PERFECT) -> None:
        #: wheel track, mm (the one the FLASH RevCount assumes)
        self.track = track
        self.physics = physics
        #: the true pose (x mm, y mm, heading degrees, not wrapped): where the robot really
        #: is.  A robot does not move when its controller resets, so reset() keeps it.
        self.truth = (0.0, 0.0, 0.0)
        self.reset()

    def reset(self) -> None:
        """Power-on state: at rest at 0,0,0, encoders at 0, no setpoints."""
        self.x = 0.0  # mm
        self.y = 0.0  # mm
        self.th = 0.0  # degrees, counter-clockwise, not wrapped
        self.v = 0.0  # actual translational velocity, mm/s
        self.w = 0.0  # actual rotational velocity, deg/s
        self.path = 0.0  # signed path length travelled, mm (MOVE goals are on this)
        self.left = 0.0  # distance each wheel travelled, mm
        self.right = 0.0
        self.left_ticks = 0.0
        self.right_ticks = 0.0
        #: distance the wheels travelled, mean of both, either way (mm)
        self.odometer = 0.0
        self.halt()

    # ---------------------------------------------------------------- commands

    def halt(self) -> None:
        """Stop at once and forget every setpoint and goal (E_STOP, motors off, watchdog)."""
        self.v = self.w = 0.0
        self.stop()

    def stop(self) -> None:
        """Setpoints to zero, goals dropped: the ramps bring the robot to rest (STOP)."""
        self.trans_cmd = 0.0
        self.rot_cmd = 0.0
        self.trans_goal: float | None = None
        self.rot_goal: float | None = None

    def set_vel(self, vel: float) -> None:
        self.trans_cmd = float(vel)
        self.trans_goal = None

    def set_rot_vel(self, deg_per_s: float) -> None:
        self.rot_cmd = float(deg_per_s)
        self.rot_goal = None

    def set_wheels(self, left: float, right: float) -> None:
        """VEL2: both wheel velocities (mm/s), as a translational and a rotational setpoint."""
        self.trans_cmd = (left + right) / 2
        self.rot_cmd = math.degrees((right - left) / self.track)
        self.trans_goal = self.rot_goal = None

    def move(self, mm: float) -> None:
        """MOVE: drive this far along the heading (- backwards), then stop."""
        self.trans_goal = self.path + mm
        self.trans_cmd = 0.0

    def turn_by(self, degrees: float, *, from_setpoint: bool = False) -> None:
        """DHEAD (from the heading now) or DCHEAD (from the heading setpoint, if there is one)."""
        base = self.rot_goal if from_setpoint and self.rot_goal is not None else self.th
        self.rot_goal = base + degrees
        self.rot_cmd = 0.0

    def head(self, degrees: float) -> None:
        """HEAD: turn the shorter way to this absolute heading."""
        delta = (degrees - self.th + 180.0) % 360.0 - 180.0
        self.turn_by(delta)

    def zero_odometry(self) -> None:
        """SETO: the pose back to 0,0,0; a heading goal keeps the turn it has left."""
        if self.rot_goal is not None:
            self.rot_goal -= self.th
        self.x = self.y = self.th = 0.0

    # ---------------------------------------------------------------- time

    def steady(self, limits: Limits) -> bool:
        """Nothing ramps and no goal is active: the motion is a constant arc."""
        return (self.trans_goal is None and self.rot_goal is None
                and self.v == _clamp(self.trans_cmd, limits.trans_vel_max)
                and self.w == _clamp(self.rot_cmd, limits.rot_vel_max))

    def advance(self, dt: float, limits: Limits, ticks_mm: float,
                calibration: Calibration | None = None) -> None:
        """Let ``dt`` seconds pass; encoder ticks accumulate at ``ticks_mm`` per mm.

        ``calibration`` says how the controller turns the motion into ticks (when it is
        given, its ``ticks_mm`` is used); the default is every value at FLASH, ``ticks_mm``.
        """
        cal = calibration or Calibration.nominal(ticks_mm)
        while dt > 0:
            if self.steady(limits):
                self._arc(dt, cal)
                return
            h = min(STEP, dt)
            self._step(h, limits, cal)
            dt -= h

    def _step(self, h: float, lim: Limits, cal: Calibration) -> None:
        if self.trans_goal is not None:
            self.v, ds, done = _goal_step(self.trans_goal - self.path, self.v, lim.trans_vel_max,
                                          lim.trans_accel, lim.trans_decel, h, GOAL_TOLERANCE_MM)
            if done:
                self.trans_goal = None
        else:
            self.v, ds = ramp(self.v, _clamp(self.trans_cmd, lim.trans_vel_max),
                              lim.trans_accel, lim.trans_decel, h)
        if self.rot_goal is not None:
            self.w, dth, done = _goal_step(self.rot_goal - self.th, self.w, lim.rot_vel_max,
                                           lim.rot_accel, lim.rot_decel, h, GOAL_TOLERANCE_DEG)
            if done:
                self.rot_goal = None
        else:
            self.w, dth = ramp(self.w, _clamp(self.rot_cmd, lim.rot_vel_max),
                               lim.rot_accel, lim.rot_decel, h)
        mid = math.radians(self.th + dth / 2)
        self.x += ds * math.cos(mid)
        self.y += ds * math.sin(mid)
        self._moved(ds, dth, cal)

    def _arc(self, dt: float, cal: Calibration) -> None:
        ds, dth = self.v * dt, self.w * dt
        if ds == 0 and dth == 0:
            return
        th0 = math.radians(self.th)
        if dth == 0:
            self.x += ds * math.cos(th0)
            self.y += ds * math.sin(th0)
        else:
            th1 = th0 + math.radians(dth)
            radius = ds / math.radians(dth)
            self.x += radius * (math.sin(th1) - math.sin(th0))
            self.y -= radius * (math.cos(th1) - math.cos(th0))
        self._moved(ds, dth, cal)

    def _moved(self, ds: float, dth: float, cal: Calibration) -> None:
        self.th += dth
        self.path += ds
        half = math.radians(dth) * self.track / 2
        self.left += ds - half
        self.right += ds + half
        self.odometer += (abs(ds - half) + abs(ds + half)) / 2
        left, right = self._ticks(ds, dth, cal)
        self.left_ticks += left
        self.right_ticks += right
        self._move_truth(left, right, cal)

    def _true_mm_per_tick(self, cal: Calibration) -> tuple[float, float]:
        """(left, right) true travel per raw encoder tick, mm."""
        f_left, f_right = self.physics.wheel_factors()
        base = 1.0 / cal.flash_ticks_mm if cal.flash_ticks_mm > 0 else 1.0
        return base * f_left * (1.0 + cal.flash_drift / DRIFT_UNIT), base * f_right

    def _ticks(self, ds: float, dth: float, cal: Calibration) -> tuple[float, float]:
        """The raw (left, right) encoder ticks the controller drives for a believed motion."""
        drift = 1.0 + cal.drift / DRIFT_UNIT
        mean = 2.0 * cal.ticks_mm * ds  # right + corrected left
        if cal.gyro and dth:
            # the gyro's heading rules: solve for the true turn it takes to see dth
            true_dth = dth * self.physics.gyro_scale * cal.gyro_ratio(dth > 0)
            m_left, m_right = self._true_mm_per_tick(cal)
            spin = math.radians(true_dth) * self.track * self.physics.track_scale
            left = (mean * m_right - spin) / (drift * m_right + m_left)
            return left, mean - left * drift
        diff = math.radians(dth) * self.track * cal.flash_ticks_mm * cal.rev_ratio()
        return (mean - diff) / 2 / drift, (mean + diff) / 2

    def _move_truth(self, left: float, right: float, cal: Calibration) -> None:
        m_left, m_right = self._true_mm_per_tick(cal)
        d_left, d_right = left * m_left, right * m_right
        ds = (d_left + d_right) / 2
        dth = (d_right - d_left) / (self.track * self.physics.track_scale)
        x, y, th = self.truth
        dx, dy = arc_delta(ds, dth, math.radians(th))
        self.truth = (x + dx, y + dy, th + math.degrees(dth))

    # ---------------------------------------------------------------- read-outs

    @property
    def moving(self) -> bool:
        return self.v != 0 or self.w != 0

    def wheel_velocities(self) -> tuple[int, int]:
        """(left, right) wheel velocities, mm/s, rounded."""
        half = math.radians(self.w) * self.track / 2
        return round(self.v - half), round(self.v + half)

    def sip_pose(self) -> tuple[int, int, int]:
        """(XPOS, YPOS, THPOS) as the SIP carries them."""
        th = round(self.th * THPOS_PER_TURN / 360.0)
        th = (th + THPOS_PER_TURN // 2) % THPOS_PER_TURN - THPOS_PER_TURN // 2
        return round(self.x) & XY_MASK, round(self.y) & XY_MASK, th

    def encoders(self) -> tuple[int, int]:
        """Cumulative (left, right) encoder ticks, wrapped to int32 as ENCODERpac carries them."""
        def wrap(ticks: float) -> int:
            return (int(ticks) + 0x80000000) % 0x100000000 - 0x80000000

        return wrap(self.left_ticks), wrap(self.right_ticks)
