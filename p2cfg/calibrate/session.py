"""One connected robot being calibrated: odometry from the SIPs, pushing, driving, the
safety stop and restore, and each step (:class:`Session`)."""

from __future__ import annotations

import contextlib
import functools
import math
from collections.abc import Callable, Iterator
from typing import Any

from p2cfg.calibrate.images import write_image_values
from p2cfg.calibrate.measure import (
    Measure,
    MeasurementRequest,
    _mean,
    checked_measurement,
    drift_update,
    proportional,
)
from p2cfg.calibrate.report import Run, StepResult, client_factors
from p2cfg.calibrate.settings import (
    BUMPER_MASK,
    CHUNK_DEG,
    DHEAD,
    DRIFT_LIMIT,
    DRIFT_UNIT,
    E_STOP,
    ENABLE,
    ESTOP_FLAG,
    FIRMWARE_GYROS,
    GYRO,
    MAX_RATIO,
    MAX_WHEEL_DIFFERENCE,
    MOTORS_FLAG,
    MOVE,
    QUANTITY_UNITS,
    RESTORE_FIELDS,
    SETO,
    STALL_MASK,
    START_WITHIN,
    STOP,
    MotionStopped,
    Say,
    Settings,
    option_name,
)
from p2cfg.errors import LinkError, P2cfgError, RefusedCommand, SettingError, VerificationFailed

# ---------------------------------------------------------------- odometry from SIPs


class Odometry:
    """The pose a robot reports, unwrapped: XPOS/YPOS low 15 bits, THPOS 4096 per turn."""

    def __init__(self, fields: dict[str, int]) -> None:
        self._raw = (fields.get("x", 0), fields.get("y", 0), fields.get("th", 0))
        self.x = self.y = self.th = 0.0

    def update(self, fields: dict[str, int]) -> None:
        x, y, th = fields.get("x", 0), fields.get("y", 0), fields.get("th", 0)
        px, py, pth = self._raw
        self.x += (x - px + 0x4000) % 0x8000 - 0x4000
        self.y += (y - py + 0x4000) % 0x8000 - 0x4000
        self.th += ((th - pth + 2048) % 4096 - 2048) * 360.0 / 4096
        self._raw = (x, y, th)


# ---------------------------------------------------------------- the session


class Session:
    """One connected robot being calibrated (use :func:`calibrate`)."""

    def __init__(self, link: Any, info: Any, live: dict[str, Any], settings: Settings, *,
                 measure: Measure, say: Say, reconnect: Callable[[], Any],
                 on_sip: Callable[[Any], None] | None = None, ready: Say | None = None,
                 progress: Say | None = None, api: bool = False) -> None:
        self.link = link
        self.info = info
        self.live = live
        self.s = settings
        self.measure = measure
        self.say = say
        self.reconnect = reconnect
        self.on_sip = on_sip
        #: ``ready(what)`` before each drive returns when it may start (the CLI waits for Enter)
        self.ready = ready
        #: ``progress(line)`` while driving (distance and heading so far); "" when a drive ends
        self.progress = progress
        self.api = api
        self.gyro_off_sent = False
        #: the speeds the runs go at: the settings' caps, or the robot's own limit below them
        self.speed, self.turn_speed = settings.max_speed, settings.max_turn_speed

    # ------------------------------------------------------------ before anything moves

    def check_robot(self, steps: list[str], values: dict[str, Any] | None = None) -> None:
        """What needs the robot's CONFIG, checked before the first motion command.

        A speed cap above the robot's own limit does not apply: it is said, and the
        narration gives the limit.  Every step's preconditions (:meth:`precheck`) hold.
        """
        for attr, name, unit in (("max_speed", "TransVelMax", "mm/s"),
                                 ("max_turn_speed", "RotVelMax", "deg/s")):
            wanted, limit = getattr(self.s, attr), self.live.get(name)
            if isinstance(limit, int) and 0 < limit < wanted:
                option = option_name(attr.replace("_", "-"), self.api)
                self.say(f"{option}{'' if self.api else ' '}{wanted} is above the robot's {name} "
                         f"({limit} {unit}), which stays the limit: the runs go at up to "
                         f"{limit} {unit}")
                if attr == "max_speed":
                    self.speed = limit
                else:
                    self.turn_speed = limit
        for step in dict.fromkeys(steps):
            self.precheck(step, values)

    def precheck(self, step: str, values: dict[str, Any] | None = None) -> None:
        """Refuse ``step`` when the robot's values (``values``: those about to be pushed, over
        the working ones) leave nothing to calibrate; at connect, before anything moves."""
        have = {**self.live, **(values or {})}

        def positive(name: str, why: str) -> None:
            value = have.get(name)
            if not isinstance(value, int):
                raise RefusedCommand(f"{step}: the robot does not report {name}; nothing to calibrate")
            if value <= 0:
                raise RefusedCommand(f"{step}: the working {name} is {value}{why}")

        if step == "ticks":
            positive("TicksMM", " (the firmware default): enter the FLASH value first (robot show)")
        elif step == "revcount":
            positive("RevCount", ": nothing to scale")
        elif step == "drift":
            if not isinstance(have.get("DriftFactor"), int):
                raise RefusedCommand("drift: the robot does not report DriftFactor; nothing to calibrate")
            self.track()
        elif step == "gyro":
            if not self.has_gyro:
                raise RefusedCommand(
                    f"gyro: this robot has no firmware gyro (GyroType {self.live.get('GyroType')}); "
                    "GyroCW/GyroCCW are used only with GyroType 2, 3 or 4")
            positive("GyroCCW", ": nothing to scale")
            positive("GyroCW", ": nothing to scale")

    # ------------------------------------------------------------ pushing

    def push(self, wanted: dict[str, Any], why: str) -> None:
        """Set working values with the push machinery; VerificationFailed unless all read back."""
        from p2cfg.flash import plan_push, run_push

        wanted = {k: v for k, v in wanted.items() if self.live.get(k) != v}
        if not wanted:
            return
        plan = plan_push(wanted, self.live)
        # recorded before anything is sent: interrupted on the way (Ctrl-C while the command
        # goes out), a restore still sends the old value back for what may have reached the robot
        self.live.update({step.name: step.wanted for step in plan.to_send})
        report = run_push(self.link, plan, readback_timeout=2.0)
        self._quiet()
        for step in report.steps:
            if step.readback is not None:
                self.live[step.name] = step.readback
        if report.error:
            raise VerificationFailed(f"{why}: {report.error}")
        if any(s.status == "refused" for s in report.steps):
            self._reverify(report.steps)
        bad = [f"{s.name} ({s.status}{': ' + s.note if s.note else ''})"
               for s in report.steps if s.status not in ("changed", "unchanged")]
        if bad:
            raise VerificationFailed(f"{why}: not verified: {', '.join(bad)}")

    def _quiet(self, gap: float = 0.6, most: float = 4.0) -> None:
        """Let CONFIG replies still on the way arrive (until none for ``gap`` s).

        A push re-asks for CONFIG while a slow line (9600 baud, shared with the SIPs)
        still carries the first reply; left queued, the extra replies would delay the
        SIPs a run follows and answer the next push's read-back.
        """
        from p2cfg.protocol import ConfigReply

        end = self.link.clock() + most
        last = self.link.clock()
        while self.link.clock() < min(end, last + gap):
            for event in self.link.events(min(gap, end - self.link.clock())):
                if isinstance(event, ConfigReply):
                    last = self.link.clock()
                    break
                if self.link.clock() >= last + gap:
                    return
            else:
                return

    def _reverify(self, steps: list[Any]) -> None:
        """Read CONFIG once more after the replies still on the way have arrived.

        On a slow line the SIP stream delays CONFIG replies past the push's re-asks,
        so a read-back may be an answer to an earlier request.
        """
        from p2cfg.flash import read_config

        config = read_config(self.link, 2.0)
        self._quiet()
        for step in steps:
            if step.status == "refused" and config.get(step.name) == step.wanted:
                step.status, step.readback, step.note = "changed", step.wanted, ""
                self.live[step.name] = step.wanted

    # ------------------------------------------------------------ driving

    def _sips(self, seconds: float, what: str) -> Iterator[Any]:
        from p2cfg.protocol import SipReceived

        for event in self.link.events(seconds):
            if isinstance(event, SipReceived):
                sip = event.sip
                if self.on_sip is not None:
                    self.on_sip(sip)
                self._check(sip.fields)
                yield sip
        raise MotionStopped(f"{what} did not finish within {seconds:.0f} s",
                            hint="check that nothing blocks the robot and that its motors are on")

    def _check(self, fields: dict[str, int]) -> None:
        bits = fields.get("stall_bumpers", 0)
        flags = fields.get("flags", 0)
        if bits & STALL_MASK:
            wheels = [w for w, b in (("left", 0x0001), ("right", 0x0100)) if bits & b]
            raise MotionStopped(f"the {' and '.join(wheels)} wheel stalled (STALL bits {bits:#06x})",
                                hint="clear the path and check the wheels; then run the step again")
        if bits & BUMPER_MASK:
            raise MotionStopped(f"a bumper was hit (BUMPERS bits {bits:#06x})",
                                hint="clear the path (the run needs the room it said); then run again")
        if flags & ESTOP_FLAG:
            raise MotionStopped("the robot reports an emergency stop",
                                hint="release the e-stop; then run the step again")

    def _settle(self) -> Odometry:
        """Motors on, odometry zeroed (SETO): two SIPs at rest at 0,0,0 are the origin of a run."""
        self.link.send(ENABLE, 1)
        self.link.send(SETO)
        seen = 0
        try:
            for sip in self._sips(3.0, "switching the motors on"):
                f = sip.fields
                zeroed = (f.get("x", 0), f.get("y", 0), f.get("th", 0)) == (0, 0, 0)
                ready = not sip.moving and f.get("flags", 0) & MOTORS_FLAG and zeroed
                seen = seen + 1 if ready else 0
                if seen >= 2:
                    return Odometry(sip.fields)
        except MotionStopped as exc:
            if "did not finish" not in str(exc):
                raise
        raise MotionStopped("the robot did not come to rest with its motors on and its odometry "
                            "zeroed (ENABLE, SETO)",
                            hint="check the motors button and the e-stop; then run the step again")

    def _motion(self, command: int, arg: int, odo: Odometry, seconds: float, what: str) -> None:
        """Send one motion command and follow it until the robot is at rest again."""
        self.link.send(command, arg)
        try:
            self._follow(odo, seconds, what)
        finally:
            if self.progress is not None:
                with contextlib.suppress(Exception):  # a closed stderr must not hide why it ended
                    self.progress("")

    def _follow(self, odo: Odometry, seconds: float, what: str) -> None:
        moved = False
        start = self.link.clock()
        for sip in self._sips(seconds, what):
            odo.update(sip.fields)
            if self.progress is not None:
                self.progress(f"{what}: {math.hypot(odo.x, odo.y):.0f} mm, "
                              f"heading {odo.th:+.0f} degrees so far")
            if not sip.fields.get("flags", 0) & MOTORS_FLAG:
                raise MotionStopped("the motors are off (the motors button?)",
                                    hint="switch the motors on; then run the step again")
            moved = moved or sip.moving
            if moved and not sip.moving:
                return
            if not moved and self.link.clock() - start > START_WITHIN:
                raise MotionStopped(f"{what}: the robot did not start moving")

    def straight(self, mm: int) -> Run:
        if self.ready is not None:
            self.ready(f"drive {mm} mm straight ahead")
        odo = self._settle()
        seconds = abs(mm) / max(self.speed, 1) * 2 + 10
        self._motion(MOVE, mm, odo, seconds, f"the {mm} mm run")
        return Run(reported=math.hypot(odo.x, odo.y), lateral=odo.y)

    def turn(self, degrees: int) -> Run:
        if self.ready is not None:
            way = "counter-clockwise" if degrees > 0 else "clockwise"
            self.ready(f"turn {abs(degrees)} degrees {way} in place")
        odo = self._settle()
        left = degrees
        while left:
            chunk = max(-CHUNK_DEG, min(CHUNK_DEG, left))
            seconds = abs(chunk) / max(self.turn_speed, 1) * 3 + 8
            self._motion(DHEAD, chunk, odo, seconds, f"the {degrees} degree turn")
            left -= chunk
        return Run(reported=abs(odo.th))

    # ------------------------------------------------------------ safety

    def halt(self) -> None:
        """E_STOP, then STOP, at once (best effort: each is tried whatever the other did)."""
        for command in (E_STOP, STOP):
            try:
                self.link.send(command)
            except Exception:  # noqa: BLE001 - the other stop command is tried all the same
                continue

    def abort(self, snapshot: dict[str, Any], exc: BaseException) -> str:
        """Stop, restore the working values of ``snapshot``; what happened, for the message."""
        if isinstance(exc, LinkError):
            return self._recover(snapshot)
        self.halt()
        try:
            self._restore(snapshot)
        except Exception as err:  # noqa: BLE001 - said, and the original error goes on
            return f"stopped (E_STOP, STOP), but the working values could not be restored: {err}"
        return "stopped (E_STOP, STOP) and restored the working values from before the step"

    def _restore(self, snapshot: dict[str, Any]) -> None:
        self.push(snapshot, "restoring the working values")
        if self.gyro_off_sent:
            self.link.send(GYRO, 1)
            self.gyro_off_sent = False

    def _recover(self, snapshot: dict[str, Any]) -> str:
        """The link is gone: connect again to stop the robot and restore its values."""
        try:
            self.link.close()
        except Exception:  # noqa: BLE001 - the old link is dead anyway
            pass
        try:
            self.link, self.info, self.live = self.reconnect()
            self.halt()
            self._restore(snapshot)
        except (P2cfgError, OSError) as err:
            return (f"could not reconnect to stop the robot and restore its values ({err}); its "
                    "watchdog stops it once no client command arrives, and a reset restores "
                    "the FLASH values")
        return "reconnected, stopped the robot (E_STOP, STOP) and restored the working values"

    # ------------------------------------------------------------ steps

    def run_step(self, step: str) -> StepResult:
        snapshot = {k: self.live[k] for k in RESTORE_FIELDS if k in self.live}
        try:
            self._prepare(step)
            result = getattr(self, f"_step_{step}")()
            self._finish(step, snapshot)
            return result
        except BaseException as exc:  # also a callback's own error (measure, on_sip; SystemExit)
            with ctrl_c_held():  # a second Ctrl-C must not cut the stop, the restore or the news
                what = self.abort(snapshot, exc)
                replacement = self._stopped(step, exc, what)
            if replacement is not None:
                raise replacement from exc
            raise

    def _stopped(self, step: str, exc: BaseException, what: str) -> P2cfgError | None:
        """Say what the abort did (or put it in ``exc``'s message); an error to raise instead."""
        named = "" if str(exc).startswith(f"{step}: ") else f"{step}: "
        if isinstance(exc, KeyboardInterrupt):
            self._say_safely(f"interrupted{f' ({exc})' if str(exc) else ''}: {what}")
        elif isinstance(exc, P2cfgError):
            exc.args = (f"{named}{exc}; {what}",)
        elif isinstance(exc, OSError):
            return SettingError(f"{named}{exc}; {what}")
        else:
            self._say_safely(f"{step}: {type(exc).__name__} from a callback: {what}")
            if hasattr(exc, "add_note"):  # Python 3.11+
                exc.add_note(f"p2cfg calibrate {step}: {what}")
        return None

    def _say_safely(self, text: str) -> None:
        """Narrate on the way out of a fault: a failing ``say`` (a closed stderr) changes nothing."""
        with contextlib.suppress(Exception):
            self.say(text)

    def _prepare(self, step: str) -> None:
        caps: dict[str, Any] = {}
        trans, rot = self.live.get("TransVelMax"), self.live.get("RotVelMax")
        if isinstance(trans, int) and trans > self.s.max_speed:
            caps["TransVelMax"] = self.s.max_speed
        if isinstance(rot, int) and rot > self.s.max_turn_speed:
            caps["RotVelMax"] = self.s.max_turn_speed
        self.push(caps, "capping the speed for the run")
        if self.has_gyro and step == "gyro":
            self.link.send(GYRO, 1)
        elif self.has_gyro and step != "check":  # the manual: the gyro off for the others
            self.link.send(GYRO, 0)
            self.gyro_off_sent = True

    def _finish(self, step: str, snapshot: dict[str, Any]) -> None:
        self.link.send(STOP)
        keep: dict[str, Any] = {k: snapshot[k] for k in ("TransVelMax", "RotVelMax") if k in snapshot}
        self.push(keep, "restoring the speed limits")
        if self.gyro_off_sent:
            self.link.send(GYRO, 1)
            self.gyro_off_sent = False

    @property
    def has_gyro(self) -> bool:
        return self.live.get("GyroType") in FIRMWARE_GYROS

    def measured(self, step: str, run: Run, n: int, runs: int, commanded: int, prompt: str,
                 what: str) -> float:
        """Ask ``measure`` about ``run`` (run ``n`` of ``runs``); the checked number."""
        run.quantity = what
        request = MeasurementRequest(
            step=step, quantity=what, unit=QUANTITY_UNITS[what], run=n, runs=runs,
            reported=run.odometry,
            commanded=commanded, direction=_direction(what, commanded), prompt=prompt)
        number = checked_measurement(self.measure(request), request)
        # a clockwise turn may be given signed (clockwise negative) or as its size
        return abs(number) if what == "turn" and commanded < 0 else number

    def _runs(self, step: str, drive: Callable[[], Run], commanded: int, prompt: str, what: str,
              unit: str) -> list[Run]:
        runs = []
        for n in range(self.s.runs):
            label = f" (run {n + 1} of {self.s.runs})" if self.s.runs > 1 else ""
            run = drive()
            self.say(f"the robot reports {run.reported:.1f} {unit}{label}")
            run.measured = self.measured(step, run, n + 1, self.s.runs, commanded, prompt, what)
            self._plausible(run, f"run {n + 1} of {self.s.runs}: " if self.s.runs > 1 else "")
            runs.append(run)
            if n + 1 < self.s.runs:
                self.say("mark where the robot is now: the next run starts there")
        return runs

    def _field(self, name: str) -> int:
        value = self.live.get(name)
        if not isinstance(value, int):
            raise RefusedCommand(f"the robot does not report {name}; nothing to calibrate")
        return value

    def _plan_value(self, name: str, new: int) -> None:
        """Range-check ``name = new`` as a push would (RefusedCommand before anything is sent)."""
        from p2cfg.flash import plan_push

        plan_push({name: new}, self.live)

    def _apply(self, result: StepResult, new: dict[str, int]) -> StepResult:
        for name, value in new.items():
            self._plan_value(name, value)
            result.values[name] = (self.live.get(name), value)
        self.push(new, f"pushing {', '.join(f'{k} {v}' for k, v in new.items())}")
        result.pushed = True
        if self.s.image:
            result.image_diff = write_image_values(self.s.image, new)
        return result

    def _scaled(self, old: int, runs: list[Run], what: str) -> int:
        """The proportional update from the runs' averages (refused when far off)."""
        reported, measured = _mean([r.reported for r in runs]), _mean([r.measured or 0.0 for r in runs])
        # each run was checked as it was measured (_plausible); the average is checked too
        self._check_ratio(reported, measured, what)
        return proportional(old, reported, measured)

    def _plausible(self, run: Run, label: str) -> None:
        """Refuse one run's measurement out of the bounds the step's average must keep."""
        measured = run.measured or 0.0
        if run.quantity == "lateral offset":
            self._check_drift(measured, run.reported, label)
        else:
            self._check_ratio(run.reported, measured, run.quantity, label)

    def _check_ratio(self, reported: float, measured: float, what: str, label: str = "") -> None:
        if measured <= 0 or not (1 / MAX_RATIO <= reported / measured <= MAX_RATIO):
            raise SettingError(
                f"{label}measured {measured:g} is too far from the {reported:.1f} the robot reports "
                f"for the {what} (more than a factor {MAX_RATIO:g}); nothing changed",
                hint="measure again; calibration corrects errors of a few percent")

    def _check_drift(self, lateral: float, distance: float, label: str = "") -> None:
        excess = 2.0 * self.track() * abs(lateral) / max(distance, 1.0) ** 2
        if abs(lateral) > distance / 4 or excess > MAX_WHEEL_DIFFERENCE:
            raise SettingError(
                f"{label}measured lateral offset {lateral:g} mm over {distance:.0f} mm is far too "
                f"large for a drift correction (a wheel difference of {excess:.0%}, more than "
                f"{MAX_WHEEL_DIFFERENCE:.0%}); nothing changed",
                hint="measure again (mm, left positive); calibration corrects errors of a few percent")

    def _step_ticks(self) -> StepResult:
        self.precheck("ticks")
        old = self._field("TicksMM")
        self.say(f"ticks: drives {self.s.distance} mm straight ahead at up to {self.speed} mm/s; "
                 f"needs {self.s.distance + 500} mm of clear floor in front")
        runs = self._runs("ticks", lambda: self.straight(self.s.distance), self.s.distance,
                          "distance travelled, in mm, measured: ", "distance", "mm")
        result = StepResult("ticks", f"{self.s.distance} mm straight", runs,
                            formula="TicksMM x reported / measured distance")
        return self._apply(result, {"TicksMM": self._scaled(old, runs, "distance")})

    def _step_drift(self) -> StepResult:
        self.precheck("drift")
        old = self._field("DriftFactor")
        track = self.track()
        self.say(f"drift: drives {self.s.distance} mm straight ahead; needs {self.s.distance + 500} mm "
                 "in front and 500 mm either side; mark the start line and the heading")
        runs = self._runs("drift", lambda: self.straight(self.s.distance), self.s.distance,
                          "lateral offset at the end, in mm, left positive, measured: ",
                          "lateral offset", "mm")
        lateral = _mean([r.measured or 0.0 for r in runs])
        distance = _mean([r.reported for r in runs])
        self._check_drift(lateral, distance)
        new = drift_update(old, lateral, distance, track, self.s.drift_sign)
        if abs(new) > DRIFT_LIMIT:
            raise SettingError(
                f"drift: the new DriftFactor {new} is beyond -{DRIFT_LIMIT}..{DRIFT_LIMIT} (a left-wheel "
                f"scale 1 + DriftFactor/8192 of {1 - DRIFT_LIMIT / DRIFT_UNIT:g}..{1 + DRIFT_LIMIT / DRIFT_UNIT:g}); "
                "nothing changed", hint="measure again; check --drift-sign and the wheels")
        result = StepResult("drift", f"{self.s.distance} mm straight", runs,
                            formula=f"drift from the arc: e = -2 b y / d^2, b = {track:.1f} mm; "
                                    f"sign {self.s.drift_sign:+d}")
        return self._apply(result, {"DriftFactor": new})

    def _step_revcount(self) -> StepResult:
        self.precheck("revcount")
        old = self._field("RevCount")
        degrees = 360 * self.s.turns
        self.say(f"revcount: turns {self.s.turns} time(s) in place, counter-clockwise, at up to "
                 f"{self.turn_speed} deg/s; needs a circle of the robot's diameter plus 300 mm")
        runs = self._runs("revcount", lambda: self.turn(degrees), degrees,
                          "turned, in degrees, measured: ", "turn", "degrees")
        result = StepResult("revcount", f"{self.s.turns} turn(s) counter-clockwise", runs,
                            formula="RevCount x reported / measured turn")
        return self._apply(result, {"RevCount": self._scaled(old, runs, "turn")})

    def _step_gyro(self) -> StepResult:
        self.precheck("gyro")
        degrees = 360 * self.s.turns
        self.say(f"gyro: turns {self.s.turns} time(s) counter-clockwise, then clockwise, with the gyro on")
        result = StepResult("gyro", f"{self.s.turns} turn(s) each way", formula=(
            "GyroCCW/GyroCW x reported / measured turn, per direction"))
        new = {}
        for name, sign, way in (("GyroCCW", 1, "counter-clockwise"), ("GyroCW", -1, "clockwise")):
            old = self._field(name)
            self.say(f"gyro: {way}")
            size = " (its size; a minus sign is allowed)" if sign < 0 else ""
            runs = self._runs("gyro", functools.partial(self.turn, sign * degrees), sign * degrees,
                              f"turned {way}, in degrees{size}, measured: ", "turn", "degrees")
            result.runs += runs
            new[name] = self._scaled(old, runs, "turn")
        return self._apply(result, new)

    def _step_check(self) -> StepResult:
        if self.s.check_turn:
            degrees = 360 * self.s.turns
            self.say(f"check: turns {self.s.turns} time(s) counter-clockwise with the current values")
            run = self.turn(degrees)
            self.say(f"the robot reports {run.reported:.1f} degrees")
            if self.s.measure_check:
                run.measured = self.measured("check", run, 1, 1, degrees,
                                             "turned, in degrees, measured: ", "turn")
            return StepResult("check", f"{self.s.turns} turn(s) counter-clockwise", [run])
        self.say(f"check: drives {self.s.distance} mm straight with the current values")
        run = self.straight(self.s.distance)
        self.say(f"the robot reports {run.reported:.1f} mm, lateral {run.lateral:.1f} mm")
        if self.s.measure_check:
            run.measured = self.measured("check", run, 1, 1, self.s.distance,
                                         "distance travelled, in mm, measured: ", "distance")
        return StepResult("check", f"{self.s.distance} mm straight", [run])

    def track(self) -> float:
        if self.s.track is not None:
            return float(self.s.track)
        factors = client_factors(self.info)
        diff = factors.get("DiffConvFactor")
        if not isinstance(diff, (int, float)) or diff <= 0:
            raise SettingError("no wheel track for the drift formula: the robot's parameter file "
                               "has no DiffConvFactor", hint="give --track MM")
        return 2.0 / float(diff)


@contextlib.contextmanager
def ctrl_c_held() -> Iterator[None]:
    """Hold Ctrl-C (SIGINT), SIGTERM and SIGHUP off while the robot is being stopped and restored.

    It is used only while an error (or the first Ctrl-C) is on its way out, which
    then goes on: a Ctrl-C pressed meanwhile has nothing more to stop.  A SIGTERM or
    SIGHUP meanwhile is delivered once the hold ends (to the handler it had).  Only
    the main thread receives signals; elsewhere this does nothing.
    """
    import os
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: list[int] = []

    def defer(number: int, _frame: Any) -> None:
        held.append(number)

    numbers: list[int] = [getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n)]
    previous: dict[int, Any] = {signal.SIGINT: signal.signal(signal.SIGINT, signal.SIG_IGN)}
    previous.update({number: signal.signal(number, defer) for number in numbers})
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        for pending in dict.fromkeys(held):
            os.kill(os.getpid(), pending)


def _direction(quantity: str, commanded: int) -> str:
    if quantity != "turn":
        return "forward"
    return "counter-clockwise" if commanded > 0 else "clockwise"
