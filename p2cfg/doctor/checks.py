"""The doctor's checks: one pure function per check, an :class:`Observation` in, a :class:`Check` out.

Facts and the readings chosen where sources disagree: docs/doctor.md.  The standard SIP's
optional tail is read only while bytes remain, so a field a firmware does not
send is "not reported", never 0 and never "ok".  Where sources disagree the
check says which reading it used:

* STALL AND BUMPERS: ARIA's reading, bit 0 left wheel, bit 8 right wheel,
  bits 9-15 front bumpers, bits 1-7 rear (a lab's ROS 2 bridge calls the high
  byte left; ArModes' help says 1-7 front).
* LowBattery and ShutdownVoltage on a 24 V system: a value below 18 V is taken
  on BATTERY's 12 V scale and doubled against the real voltage (no manual says
  which scale a 24 V controller's thresholds use).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from p2cfg.doctor.model import (
    BUILTIN,
    CONFIG,
    FAIL,
    IMAGE,
    NOT_REPORTED,
    OK,
    PARAMS,
    SIP,
    WARN,
    Check,
    Evidence,
    Observation,
)

# ---------------------------------------------------------------- facts

#: FLAGS bits
MOTORS_BIT, SONAR_BITS, ESTOP_BITS, CHARGER_BIT, HOT_BIT = 0x0001, 0x001E, 0x0060, 0x0400, 0x0800
#: STALL AND BUMPERS bits (ARIA's reading)
LEFT_STALL, RIGHT_STALL = 0x0001, 0x0100
FRONT_BUMPERS, REAR_BUMPERS = 0xFE00, 0x00FE
#: FAULTFLAGS bits by name (ArModes; bits 3 and 4 confirmed by the ARCOS 2.3 README)
FAULT_BITS = {
    0: "power/PDB-laser error", 1: "high temperature", 2: "PDB error",
    3: "low battery / undervoltage shutdown started", 4: "gyro fault",
    5: "battery over-temperature", 6: "balance needed", 7: "encoder degradation",
    8: "encoder failure", 9: "drive fault", 10: "e-stop mismatch", 11: "e-stop safety fault",
    12: "speed-zone fault", 13: "safety unknown", 14: "backed up too fast", 15: "joydrive unsafe",
}
#: FAULTFLAGS bits the faults check leaves to the named checks
FAULTS_ELSEWHERE = {1: "temperature", 3: "battery", 4: "gyro"}
#: bits that are a warning, not a failure
FAULTS_WARN = {6, 7}
#: FLAGS3 (MTX) bits; bit 4 is a fault when clear
FLAGS3_BITS = {0: "joystick override", 1: "amp comm error", 2: "silent e-stop",
               3: "laser safety error", 5: "rotation integrator saturated"}
FLAGS3_ROTATION_LOOP = 0x10
CHARGE_STATES = {0: "not charging", 1: "bulk", 2: "overcharge", 3: "float", 4: "balance",
                 255: "unknown"}
#: factory thresholds (P3-AT: LowBattery 115, ShutdownVolts 105), 0.1 V on the 12 V scale
BUILTIN_LOW, BUILTIN_SHUTDOWN = 115, 105
#: a 24 V threshold below this (0.1 V) is on the 12 V scale
SCALE_LIMIT = 180
#: subclasses whose battery system is 24 V when no FLASH image says BattConv
SUBCLASSES_24V = ("powerbot",)
#: GyroType values whose firmware integrates the gyro (README-ARCOS)
FIRMWARE_GYROS = (2, 3, 4)
#: sonar ranges top out near 5 m: a reading at or above this is "maximum range"
SONAR_MAX = 4999
DISCS_PER_ARRAY = 8
#: a disc is judged dead only after this many disc intervals (one may have fired just before
#: the watch began, and its reading comes a SIP later)
FIRES = 2
#: a bumper bit held for less than this (seconds of SIPs) was pressed, not proven stuck
STUCK_SECONDS = 1.0
#: built-in SipCycle (ms) and SonarCycle (ms, legacy 40)
BUILTIN_SIP_CYCLE, BUILTIN_SONAR_CYCLE = 100, 40
#: temperature readings at or below this are "no sensor" (-128; p2cfg's simulator sends -127)
NO_SENSOR = -127
#: within this many degrees C of HighTemperatureShutdown: a warning
TEMP_MARGIN = 10
#: count bytes from here up are rejected by AriaCoda a32c290..c746e1a (signed char count)
BIG_PACKET = 128
ARIA_BIG_NOTE = ("AriaCoda builds from a32c290 (2021-07-02) to c746e1a (2025-01-09) read the count "
                 "byte as a signed char and reject every packet of 128 bytes or more as a bad "
                 "checksum; the robot is fine, update such an ARIA")


# ---------------------------------------------------------------- helpers


def _values(obs: Observation, name: str, *, at_rest: bool = False) -> list[int]:
    return [s.fields[name] for s in obs.sips
            if name in s.fields and not (at_rest and s.moving)]


def _last(obs: Observation, name: str) -> int | None:
    vals = _values(obs, name)
    return vals[-1] if vals else None


def _setting(obs: Observation, *names: str) -> tuple[Any, str, str]:
    """(value, source, field name) of the first of ``names`` CONFIG, else the image, carries."""
    for where, values in ((CONFIG, obs.config), (IMAGE, _own_image(obs))):
        for name in names:
            if values and isinstance(values.get(name), int) and not isinstance(values.get(name), bool):
                return values[name], where, name
    return None, "", names[0]


def _own_image(obs: Observation) -> dict[str, Any]:
    """The FLASH image's values when the image is this robot's; {} for another robot's
    (its Name or SubType differs: the config check says so and nothing else reads it)."""
    return {} if _other_robot(obs) else (obs.image or {})


def _param(obs: Observation, key: str) -> Any:
    """A key of the robot's parameter files (any section); None if absent."""
    for section in (obs.params or {}).values():
        if isinstance(section, dict) and key in section:
            return section[key]
    return None


def _bits(value: int, mask: int) -> list[int]:
    return [b for b in range(32) if value & mask & (1 << b)]


def _median(values: list[int]) -> int:
    ordered = sorted(values)
    return ordered[len(ordered) // 2]


def _not_reported(name: str, what: str, hint: str = "") -> Check:
    return Check(name, NOT_REPORTED, f"{what} not reported by this firmware", hint=hint)


# ---------------------------------------------------------------- link


def check_link(obs: Observation) -> Check:
    ev: list[Evidence] = []
    verdict, problems = OK, []
    hint = ""
    n = len(obs.sips)
    cycle, src, _ = _setting(obs, "SipCycle")
    if not cycle:
        cycle, src = BUILTIN_SIP_CYCLE, BUILTIN
    expected = 1000.0 / cycle
    if n == 0:
        return Check("link", FAIL, f"no SIPs in {obs.seconds:.1f} s (expected {expected:g}/s)",
                     [Evidence("SIP rate", 0, f"{expected:g}/s", src)],
                     "the robot answered the handshake but sends no SIPs: another client may "
                     "hold it, or the firmware is stuck; power-cycle the controller")
    rate = n / max(obs.seconds, 1e-9)
    ev.append(Evidence("SIP rate", round(rate, 1), f"{expected:g}/s from SipCycle {cycle} ms", src))
    # one SIP of slack: a short watch holds n or n+1 SIPs of a healthy robot by chance
    if (n + 1) / max(obs.seconds, 1e-9) < 0.5 * expected:
        verdict = WARN
        problems.append(f"SIPs come at {rate:.1f}/s, under half of the {expected:g}/s SipCycle gives")
        hint = "a slow line (9600 baud with sonar) or a busy bridge; check --baud and the cable"
    seconds = max(obs.seconds, 1e-9)
    lk = obs.link
    for label, count in (("checksum errors", lk.corrupt_frames), ("garbage bytes", lk.garbage_bytes)):
        ev.append(Evidence(f"{label}/s", round(count / seconds, 2), 0, BUILTIN))
        if count:
            verdict = WARN
            problems.append(f"{count} {label} in {obs.seconds:.1f} s")
            hint = hint or ("a noisy line or a flaky USB-serial adapter: try a shorter cable, "
                            "another adapter or a lower --baud")
    big = [(what, c) for what, c in (("CONFIG", lk.config_count), ("SIP", lk.largest_sip_count))
           if c is not None]
    for what, count in big:
        ev.append(Evidence(f"{what} packet size", count, f"{BIG_PACKET - 1} for every ARIA",
                           BUILTIN, ARIA_BIG_NOTE if count >= BIG_PACKET else ""))
    large = [f"{what} of {c} bytes" for what, c in big if c >= BIG_PACKET]
    if large:
        problems.append(f"{' and '.join(large)}: fine for the robot, but some ARIA builds "
                        "reject packets of 128 bytes or more")
    if lk.stale_retry:
        verdict = WARN
        problems.append("stale session: the robot refused the first connection; sent CLOSE, "
                        "waited for its close loop and connected again")
        hint = hint or ("ARCOS 2.1 and later refuse a new connection until their close loop ran "
                        "after the last client left: end clients with CLOSE, or wait before "
                        "reconnecting")
        if lk.stale_error:
            ev.append(Evidence("first handshake", lk.stale_error, None, "",
                               "retried once after CLOSE and a wait; if this repeats, it is not "
                               "a stale session"))
    ev.append(Evidence("handshake tries", lk.handshake_tries, None, ""))
    if lk.handshake_corrupt or lk.handshake_garbage:
        ev.append(Evidence("handshake damage", f"{lk.handshake_corrupt} checksum errors, "
                           f"{lk.handshake_garbage} garbage bytes", None, "",
                           "a baud scan at the wrong rates makes some: not counted above"))
    summary = "; ".join(problems) if problems else f"{n} SIPs at {rate:.1f}/s, no damaged packets"
    if verdict == OK and problems:
        summary = f"{n} SIPs at {rate:.1f}/s; " + summary
        hint = ARIA_BIG_NOTE
    return Check("link", verdict, summary, ev, hint)


# ---------------------------------------------------------------- battery


def battery_system(obs: Observation) -> tuple[int, str]:
    """12 or 24 (volts) and why: BattConv of the FLASH image, else what the subclass implies."""
    conv = _own_image(obs).get("BattConv")
    if isinstance(conv, int) and conv in (0, 1):
        return (24 if conv else 12), f"BattConv {conv}, {IMAGE}"
    sub = obs.subclass.lower()
    if any(sub.startswith(p) for p in SUBCLASSES_24V):
        return 24, f"subclass {obs.subclass}, {BUILTIN}"
    return 12, f"subclass {obs.subclass or '?'}, {BUILTIN}"


def _threshold(obs: Observation, names: tuple[str, ...], builtin: int,
               system: int) -> tuple[float, str]:
    value, src, name = _setting(obs, *names)
    if not value:
        value, src = builtin, BUILTIN
    volts = value / 10.0
    where = f"{name} {value}, {src}"
    if system == 24 and value < SCALE_LIMIT:
        volts *= 2
        where += ", on the 12 V scale: doubled for 24 V"
    return volts, where


def check_battery(obs: Observation) -> Check:
    system, why = battery_system(obs)
    x10 = [v for v in _values(obs, "battery_x10") if v > 0]
    if x10:
        volts, fld = _median(x10) / 10.0, "BATTERYX10"
    else:
        raw = _values(obs, "battery")
        if not raw:
            ev: list[Evidence] = []
            _, summary, _ = _charge(obs, ev, NOT_REPORTED, "voltage not reported (BATTERY, "
                                    "BATTERYX10)", "")
            return Check("battery", NOT_REPORTED, summary, ev)
        volts, fld = _median(raw) / 10.0 * (2 if system == 24 else 1), "BATTERY"
    low, low_src = _threshold(obs, ("LowBattery",), BUILTIN_LOW, system)
    shut, shut_src = _threshold(obs, ("ShutdownVoltage", "ShutdownVolts"), BUILTIN_SHUTDOWN, system)
    scaled = "" if fld == "BATTERYX10" or system == 12 else " (12 V scale, doubled)"
    ev = [Evidence("battery system", f"{system} V", None, why),
          Evidence(fld + scaled, f"{volts:.1f} V", f"warn {low:.1f} V", low_src),
          Evidence(fld + scaled, f"{volts:.1f} V", f"fail {shut:.1f} V", shut_src)]
    verdict, summary, hint = OK, f"{volts:.1f} V on a {system} V system", ""
    if volts <= shut:
        verdict, summary = FAIL, f"{volts:.1f} V: at or below the shutdown voltage {shut:.1f} V"
        hint = "charge the battery now; the controller shuts the PC down at this voltage"
    elif volts <= low:
        verdict, summary = WARN, f"{volts:.1f} V: at or below the low-battery warning {low:.1f} V"
        hint = "charge the battery soon"
    faults = _last(obs, "fault_flags")
    if faults is not None:
        ev.append(Evidence("FAULTFLAGS bit 3 (undervoltage shutdown)", int(bool(faults & 8)), None, SIP))
        if faults & 8:
            verdict = FAIL
            summary += "; the controller started its undervoltage shutdown (FAULTFLAGS bit 3)"
            hint = hint or "charge the battery now"
    verdict, summary, hint = _charge(obs, ev, verdict, summary, hint)
    return Check("battery", verdict, summary, ev, hint)


def _charge(obs: Observation, ev: list[Evidence], verdict: str, summary: str,
            hint: str) -> tuple[str, str, str]:
    state = _last(obs, "charge_state")
    if state is not None:
        ev.append(Evidence("CHARGESTATE", f"{state} ({CHARGE_STATES.get(state, 'unknown code')})"))
        if state in (1, 2, 3, 4):
            summary += f", charging ({CHARGE_STATES[state]})"
    flags = _last(obs, "flags")
    if flags is not None and flags & CHARGER_BIT:
        ev.append(Evidence("FLAGS bit 10 (charger power good)", 1, None, SIP))
        summary += ", on the charger (power good)"
    soc = _last(obs, "state_of_charge")
    if soc is None:
        return verdict, summary, hint
    low, src, _ = _setting(obs, "StateOfChargeLow")
    shut, shut_src, _ = _setting(obs, "StateOfChargeShutdown")
    ev.append(Evidence("STATEOFCHARGE", f"{soc} %", f"warn {low} %" if low else None,
                       src if low else SIP))
    if shut and soc <= shut:
        ev.append(Evidence("STATEOFCHARGE", f"{soc} %", f"fail {shut} %", shut_src))
        return FAIL, summary + f"; state of charge {soc} % at or below {shut} %", hint or "charge now"
    if low and soc <= low and verdict == OK:
        return WARN, summary + f"; state of charge {soc} % at or below {low} %", hint or "charge soon"
    return verdict, summary, hint


# ---------------------------------------------------------------- motors, e-stop, stall


def check_estop(obs: Observation) -> Check:
    flags = _values(obs, "flags")
    if not flags:
        return _not_reported("estop", "FLAGS")
    pressed = [f for f in flags if f & ESTOP_BITS]
    ev = [Evidence("FLAGS bits 5-6 (STOP)", f"{flags[-1] & ESTOP_BITS:#04x}", None, SIP,
                   "ARIA tests bit 5; either bit is taken as the e-stop")]
    if pressed and len(pressed) == len(flags):
        return Check("estop", FAIL, "the e-stop is pressed (FLAGS bits 5-6) for the whole watch", ev,
                     "release the e-stop (the red button), then enable the motors")
    if pressed:
        return Check("estop", WARN, f"the e-stop was pressed in {len(pressed)} of {len(flags)} SIPs",
                     ev, "a loose e-stop switch or cable? check it")
    return Check("estop", OK, "not pressed", ev)


def check_motors(obs: Observation) -> Check:
    flags = _values(obs, "flags")
    if not flags:
        return _not_reported("motors", "FLAGS")
    last = flags[-1]
    ev = [Evidence("FLAGS bit 0 (motors enabled)", last & MOTORS_BIT, None, SIP),
          Evidence("FLAGS bits 5-6 (e-stop)", f"{last & ESTOP_BITS:#04x}", None, SIP)]
    if last & MOTORS_BIT:
        return Check("motors", OK, "motors enabled", ev)
    if last & ESTOP_BITS:
        return Check("motors", FAIL, "motors off because the e-stop is pressed", ev,
                     "release the e-stop; the motors cannot be enabled while it is pressed")
    return Check("motors", OK, "motors off, no e-stop (ENABLE or the motors button turns them "
                 "on; doctor sends none)", ev)


def check_stall(obs: Observation) -> Check:
    values = _values(obs, "stall_bumpers", at_rest=True)
    if not values:
        return _not_reported("stall", "STALL AND BUMPERS at rest")
    stall_val, src, _ = _setting(obs, "StallVal")
    count, csrc, _ = _setting(obs, "StallCount")
    seen = 0
    for v in values:
        seen |= v & (LEFT_STALL | RIGHT_STALL)
    wheels = [w for w, b in (("left", LEFT_STALL), ("right", RIGHT_STALL)) if seen & b]
    ev = [Evidence("STALL bits (0 left, 8 right; ARIA's reading)", f"{seen:#06x}", None, SIP),
          Evidence("StallVal", stall_val if stall_val is not None else "not reported", None, src),
          Evidence("StallCount", count if count is not None else "not reported", None, csrc)]
    if wheels:
        return Check("stall", FAIL, f"the {' and '.join(wheels)} wheel reports a stall at rest", ev,
                     "nothing should stall a wheel at rest: check the wheel and motor for a jam, "
                     f"and StallVal {stall_val} against PwmMax (a low StallVal trips early)")
    return Check("stall", OK, "no wheel stalled at rest", ev)


# ---------------------------------------------------------------- bumpers


def _fitted(obs: Observation, name: str) -> tuple[int | None, str]:
    value, src, _ = _setting(obs, name)
    return value, src


def check_bumpers(obs: Observation) -> Check:
    values = _values(obs, "stall_bumpers", at_rest=True)
    if not values:
        return _not_reported("bumpers", "STALL AND BUMPERS at rest")
    held, seen = 0xFFFF, 0
    for v in values:
        held &= v
        seen |= v
    mask = FRONT_BUMPERS | REAR_BUMPERS
    held, seen = held & mask, seen & mask
    ev = [Evidence("bumper bits held", f"{held:#06x}", None, SIP,
                   "ARIA's reading: bits 9-15 front, bits 1-7 rear"),
          Evidence("bumper bits seen", f"{seen:#06x}", None, SIP)]
    problems, verdict, hint = [], OK, ""
    for label, name, first, bits in (("front", "FrontBumps", 9, FRONT_BUMPERS),
                                     ("rear", "RearBumps", 1, REAR_BUMPERS)):
        fitted, src = _fitted(obs, name)
        if fitted is None:
            continue
        ev.append(Evidence(name, fitted, None, src))
        extra = [b for b in _bits(seen, bits) if b - first >= fitted]
        if extra:
            verdict = FAIL
            problems.append(f"{label} bumper bit{'s' if len(extra) > 1 else ''} "
                            f"{','.join(map(str, extra))} set where {name} {fitted} says no "
                            "bumper is fitted")
            hint = "a reserved or unwired input reads triggered: check the wiring, or FrontBumps/RearBumps in FLASH"
    span = round(_at_rest_span(obs), 3)
    if held and span < STUCK_SECONDS:
        verdict = verdict if verdict == FAIL else WARN
        problems.append(f"bit{'s' if len(_bits(held, mask)) > 1 else ''} "
                        f"{','.join(map(str, _bits(held, mask)))} pressed throughout a "
                        f"{obs.seconds:.1f} s watch ({_sides(held)}): too short to tell a press "
                        f"from a switch that hangs (watch {STUCK_SECONDS:g} s or more)")
        hint = hint or "was something touching the robot? watch longer (--seconds) to tell"
    elif held:
        verdict = FAIL
        problems.append(f"bit{'s' if len(_bits(held, mask)) > 1 else ''} "
                        f"{','.join(map(str, _bits(held, mask)))} held for the whole watch with no "
                        f"motion ({_sides(held)}): stuck, unwired or inverted polarity")
        hint = hint or ("if nothing touches the bumper: check its switch and cable; if every "
                        "segment reads pressed, InvertBumps may be wrong in FLASH")
    elif seen and verdict == OK:
        verdict = WARN
        problems.append(f"bits {','.join(map(str, _bits(seen, mask)))} pressed at times during the watch")
        hint = "was something touching the robot? a loose bumper switch flickers"
    _io_cross_check(obs, held, ev, problems)
    summary = "; ".join(problems) if problems else "no bumper pressed at rest"
    return Check("bumpers", verdict, summary, ev, hint)


def _at_rest_span(obs: Observation) -> float:
    """Seconds the SIPs at rest cover: their number times the SIP cycle (each stands for one)."""
    count = len(_values(obs, "stall_bumpers", at_rest=True))
    cycle, _, _ = _setting(obs, "SipCycle")
    return count * (cycle or BUILTIN_SIP_CYCLE) / 1000.0


def _sides(bits: int) -> str:
    sides = [s for s, m in (("front", FRONT_BUMPERS), ("rear", REAR_BUMPERS)) if bits & m]
    return " and ".join(sides) + " set"


def _io_cross_check(obs: Observation, held: int, ev: list[Evidence], problems: list[str]) -> None:
    """Compare the SIP's bits with the IOpac's raw inputs (idle high, low when triggered; not
    changed by InvertBumps)."""
    samples = [s for s in obs.io if s.front_bumps is not None]
    invert, src, _ = _setting(obs, "InvertBumps")
    if invert is not None:
        ev.append(Evidence("InvertBumps", invert, None, src))
    if not samples:
        ev.append(Evidence("IOpac raw bumper bits", "not reported", None, ""))
        return
    last = samples[-1]
    ev.append(Evidence("IOpac FRONTBUMPS/REARBUMPS (raw, idle high)",
                       f"{last.front_bumps:#04x}/{last.rear_bumps:#04x}", None, "IOpac",
                       "bits 1-7 of each byte read at the SIP's positions (the manual gives the "
                       "bytes, not the bits)"))
    for label, raw, shift in (("front", last.front_bumps or 0, 8),
                              ("rear", last.rear_bumps or 0, 0)):
        sip_pressed = (held >> shift) & 0xFE
        raw_pressed = ~raw & 0xFE
        if sip_pressed and not (sip_pressed & raw_pressed):
            problems.append(f"the {label} raw inputs read idle where the SIP says pressed: "
                            f"inverted polarity (InvertBumps {invert if invert is not None else 'unknown'})")
        elif sip_pressed:
            problems.append(f"the {label} raw inputs read triggered too: the switch or its wiring, "
                            "not the polarity")


# ---------------------------------------------------------------- sonar


def _ping_sequences(obs: Observation) -> dict[int, set[int]] | None:
    """Disc numbers (0-based) each array fires, from the image's Sonar1..Sonar4 (None: unknown)."""
    image = _own_image(obs)
    if not any(f"Sonar{k}" in image for k in range(1, 5)):
        return None
    out: dict[int, set[int]] = {}
    for k in range(1, 5):
        text = str(image.get(f"Sonar{k}", "0"))
        out[k - 1] = {(k - 1) * DISCS_PER_ARRAY + int(c) - 1 for c in text if c.isdigit() and c != "0"}
    return out


def _readings(obs: Observation) -> dict[int, list[int]]:
    """Per disc, one range per SIP (the last of two readings of one disc in one SIP, as ARIA)."""
    out: dict[int, list[int]] = {}
    for s in obs.sips:
        per: dict[int, int] = {}
        for disc, rng in s.sonar:
            per[disc] = rng
        for disc, rng in per.items():
            out.setdefault(disc, []).append(rng)
    return out


def check_sonar(obs: Observation) -> Check:
    if not obs.sips:
        return _not_reported("sonar", "sonar (no SIPs)")
    num = _param(obs, "SonarNum")
    units = _param(obs, "SonarUnit")
    readings = _readings(obs)
    flags = _last(obs, "flags")
    ev: list[Evidence] = []
    if isinstance(num, int):
        ev.append(Evidence("SonarNum", num, None, PARAMS))
    if isinstance(units, list):
        ev.append(Evidence("SonarUnit entries", len(units), None, PARAMS))
    ev.append(Evidence("discs seen", sorted(readings), None, SIP))
    if not isinstance(num, int):
        if not readings:
            return _not_reported("sonar", "sonar (no readings, and no parameter file gives SonarNum)")
        num = max(readings) + 1
    if num == 0 and not readings:
        return Check("sonar", OK, "no sonar (SonarNum 0), none reported", ev)
    cycle, src, _ = _setting(obs, "SonarCycle")
    if not cycle:
        cycle, src = BUILTIN_SONAR_CYCLE, BUILTIN
    interval = cycle * min(DISCS_PER_ARRAY, max(num, 1)) / 1000.0
    ev.append(Evidence("disc interval", f"{interval:.2f} s", None, f"SonarCycle {cycle} ms, {src}"))
    if flags is not None:
        ev.append(Evidence("FLAGS bits 1-4 (arrays on)", f"{flags & SONAR_BITS:#04x}", None, SIP))
    problems: list[str] = []
    verdict = OK
    hint = ""
    if flags is not None and not flags & SONAR_BITS and num:
        return Check("sonar", WARN, "every sonar array is off (FLAGS bits 1-4 clear)", ev,
                     "ARCOS fires no disc until a client sends SONAR 1 (ARIA does on connect)")
    if isinstance(units, list) and len(units) != num:
        verdict = WARN
        problems.append(f"the parameter file has {len(units)} SonarUnit entries for SonarNum {num}")
    beyond = [d for d in readings if d >= num]
    if beyond:
        verdict = WARN
        problems.append(f"disc{'s' if len(beyond) > 1 else ''} {','.join(map(str, beyond))} "
                        f"reported but the parameter file says SonarNum {num}")
    sequences = _ping_sequences(obs)
    dead = [d for d in range(num) if d not in readings]
    if dead and obs.seconds < FIRES * interval:
        return Check("sonar", NOT_REPORTED, f"{len(readings)} of {num} discs fired in a "
                     f"{obs.seconds:.2f} s watch, shorter than {FIRES} disc intervals (disc"
                     f"{'s' if len(dead) > 1 else ''} {','.join(map(str, dead))} not seen yet)",
                     ev, "watch longer (--seconds; the default lets every disc fire twice)")
    if dead:
        verdict, hint = _dead(obs, dead, sequences, flags, problems, verdict)
    verdict = _stuck(readings, problems, verdict)
    if not problems:
        return Check("sonar", OK, f"{len(readings)} of {num} discs fired", ev)
    return Check("sonar", verdict, "; ".join(problems), ev,
                 hint or "a dead or stuck transducer, or its cable; swap it with a good one to tell")


def _dead(obs: Observation, dead: list[int], sequences: dict[int, set[int]] | None,
          flags: int | None, problems: list[str], verdict: str) -> tuple[str, str]:
    off = [d for d in dead if flags is not None and not flags & (2 << (d // DISCS_PER_ARRAY))]
    unsequenced = [d for d in dead if d not in off and sequences is not None
                   and d not in sequences.get(d // DISCS_PER_ARRAY, set())]
    never = [d for d in dead if d not in off and d not in unsequenced]
    hint = ""
    if off:
        problems.append(f"disc{'s' if len(off) > 1 else ''} {','.join(map(str, off))}: "
                        "the array is off (FLAGS)")
        verdict = WARN if verdict != FAIL else verdict
    if unsequenced:
        problems.append(f"disc{'s' if len(unsequenced) > 1 else ''} "
                        f"{','.join(map(str, unsequenced))} not in the ping sequence (FLASH "
                        "Sonar1..Sonar4), so never fired")
        verdict = WARN if verdict != FAIL else verdict
        hint = "add the disc to its array's ping sequence in FLASH (the vendor tool)"
    if never:
        problems.append(f"disc{'s' if len(never) > 1 else ''} {','.join(map(str, never))} never "
                        f"fired in {obs.seconds:.1f} s")
        verdict = FAIL
    return verdict, hint


def _stuck(readings: dict[int, list[int]], problems: list[str], verdict: str) -> str:
    varied = [d for d, r in readings.items() if len(set(r)) > 1]
    at_max = [d for d, r in readings.items() if r and min(r) >= SONAR_MAX]
    if at_max and len(at_max) == len(readings):
        problems.append("every disc always at maximum range: an open space, or no echo comes "
                        "back (the sonar board or its power)")
        verdict = verdict if verdict == FAIL else WARN
    elif at_max:
        problems.append(f"disc{'s' if len(at_max) > 1 else ''} {','.join(map(str, at_max))} "
                        "always at maximum range")
        verdict = verdict if verdict == FAIL else WARN
    if varied:
        same = [d for d, r in readings.items()
                if len(r) >= 3 and len(set(r)) == 1 and r[0] < SONAR_MAX]
        if same:
            problems.append(f"disc{'s' if len(same) > 1 else ''} {','.join(map(str, same))} "
                            "the same reading throughout while others vary")
            verdict = verdict if verdict == FAIL else WARN
    return verdict


# ---------------------------------------------------------------- gyro, temperature, faults


def check_gyro(obs: Observation) -> Check:
    gtype, src, _ = _setting(obs, "GyroType")
    has, hsrc, _ = _setting(obs, "HasGyro")
    faults = _last(obs, "fault_flags")
    ev = [Evidence("GyroType", gtype if gtype is not None else "not reported", None, src)]
    if has is not None:
        ev.append(Evidence("HasGyro", has, None, hsrc))
    if faults is not None:
        ev.append(Evidence("FAULTFLAGS bit 4 (gyro fault)", int(bool(faults & 0x10)), None, SIP))
    if gtype is None:
        return _not_reported("gyro", "GyroType")
    if gtype in FIRMWARE_GYROS:
        if faults is None:
            return Check("gyro", NOT_REPORTED, f"firmware gyro (GyroType {gtype}); FAULTFLAGS "
                         "not reported, so its state is unknown", ev)
        if faults & 0x10:
            return Check("gyro", FAIL, f"gyro fault: the firmware gyro (GyroType {gtype}) is "
                         "disabled (FAULTFLAGS bit 4)", ev,
                         "a fault or a GYRO 0 disabled it; GYRO 1 (p2cfg command GYRO 1) may "
                         "restart it, else check the gyro board")
        if has is not None and not has:
            return Check("gyro", WARN, f"GyroType {gtype} says a firmware gyro, HasGyro {has} says "
                         "none", ev, "make GyroType and HasGyro agree in FLASH")
        return Check("gyro", OK, f"firmware gyro (GyroType {gtype}) running", ev)
    if gtype == 1:
        return _client_gyro(obs, ev)
    if has:
        return Check("gyro", WARN, f"HasGyro {has} but GyroType {gtype} (no gyro)", ev,
                     "make GyroType and HasGyro agree in FLASH")
    return Check("gyro", OK, f"no gyro (GyroType {gtype})", ev)


def _client_gyro(obs: Observation, ev: list[Evidence]) -> Check:
    packets = obs.gyro_packets
    if packets is None:
        return Check("gyro", NOT_REPORTED, "GyroType 1: a client-side gyro, its packets not asked "
                     "for", ev)
    ev.append(Evidence("GYROpacs after GYRO 1", packets, "1 or more", BUILTIN))
    faulted = obs.sips and obs.sips[-1].fields.get("fault_flags", 0) & 0x10
    if packets and not faulted:
        return Check("gyro", OK, f"client-side gyro (GyroType 1): {packets} gyro packets", ev)
    why = " and FAULTFLAGS bit 4 is set" if faulted else ""
    return Check("gyro", FAIL, f"client-side gyro (GyroType 1): no gyro packets{why}" if not packets
                 else "client-side gyro (GyroType 1): FAULTFLAGS bit 4 (gyro fault) is set", ev,
                 "check the gyro board and its cable; GYRO 1 restarts the packets")


def check_temperature(obs: Observation) -> Check:
    temps = _values(obs, "temperature")
    flags = _last(obs, "flags")
    faults = _last(obs, "fault_flags")
    limit, src, _ = _setting(obs, "HighTemperatureShutdown")
    limit = limit or None  # 0: no shutdown temperature set (as the battery thresholds' 0)
    ev = []
    hot_flag = flags is not None and bool(flags & HOT_BIT)
    hot_fault = faults is not None and bool(faults & 0x02)
    if flags is not None:
        ev.append(Evidence("FLAGS bit 11 (high temperature)", int(hot_flag), None, SIP))
    if faults is not None:
        ev.append(Evidence("FAULTFLAGS bit 1 (high temperature)", int(hot_fault), None, SIP))
    real = [t for t in temps if t > NO_SENSOR]
    if hot_flag or hot_fault:
        return Check("temperature", FAIL, "the controller reports high temperature", ev,
                     "let it cool; check the fans and vents")
    if not real:
        why = "TEMPERATURE not reported" if not temps else f"TEMPERATURE {temps[-1]} (no sensor)"
        return Check("temperature", NOT_REPORTED, why, ev)
    now = real[-1]
    ev.append(Evidence("TEMPERATURE", f"{now} C", f"{limit} C" if limit is not None else None, src))
    if limit is not None and now >= limit:
        return Check("temperature", FAIL, f"{now} C: at or above HighTemperatureShutdown {limit} C",
                     ev, "let it cool; check the fans and vents")
    if limit is not None and now >= limit - TEMP_MARGIN:
        return Check("temperature", WARN, f"{now} C: within {TEMP_MARGIN} C of the shutdown "
                     f"temperature {limit} C", ev, "check the fans and vents")
    if limit is None:
        return Check("temperature", OK, f"{now} C; no HighTemperatureShutdown to compare with, "
                     "the controller's high-temperature flags are clear", ev)
    return Check("temperature", OK, f"{now} C", ev)


def check_faults(obs: Observation) -> Check:
    faults = _values(obs, "fault_flags")
    flags3 = _values(obs, "flags3")
    if not faults and not flags3:
        return _not_reported("faults", "FAULTFLAGS")
    seen = 0
    for f in faults:
        seen |= f
    named = [(b, FAULT_BITS[b]) for b in _bits(seen, 0xFFFF) if b not in FAULTS_ELSEWHERE]
    ev = [Evidence("FAULTFLAGS", f"{seen:#06x}" if faults else "not reported", None, SIP)]
    problems = [f"FAULTFLAGS bit {b}: {name}" for b, name in named]
    mtx: list[str] = []
    if flags3:
        f3 = flags3[-1]
        ev.append(Evidence("FLAGS3", f"{f3:#010x}", None, SIP))
        mtx += [f"FLAGS3 bit {b}: {n}" for b, n in FLAGS3_BITS.items() if f3 & (1 << b)]
        if not f3 & FLAGS3_ROTATION_LOOP:
            mtx.append("FLAGS3 bit 4 clear: rotation loop not enabled")
    else:
        ev.append(Evidence("FLAGS3", "not reported", None, ""))
    problems += mtx
    if not problems:
        return Check("faults", OK, "no fault bits set", ev)
    verdict = WARN if all(b in FAULTS_WARN for b, _ in named) and not mtx else FAIL
    return Check("faults", verdict, "; ".join(problems), ev,
                 "see the controller's manual for each fault; a reset clears latched ones")


# ---------------------------------------------------------------- config


#: parameter-file limit -> the CONFIG top that caps it
CAPS = (("TransVelMax", "TransVelTop"), ("MaxVelocity", "TransVelTop"),
        ("RotVelMax", "RotVelTop"), ("MaxRVelocity", "RotVelTop"),
        ("LatVelMax", "LatVelTop"), ("MaxLatVelocity", "LatVelTop"))


def check_config(obs: Observation) -> Check:
    ev: list[Evidence] = []
    problems: list[str] = []
    verdict, hint = OK, ""
    if obs.params_error:
        verdict = FAIL
        problems.append(obs.params_error)
        hint = "p2cfg lookup shows the files ARIA would look for; add one for this subclass"
    for path in obs.params_files:
        ev.append(Evidence("parameter file", path, None, PARAMS))
    if obs.config is None:
        return Check("config", NOT_REPORTED if not problems else FAIL,
                     "; ".join(problems) or "no CONFIG packet (old firmware)", ev, hint)
    for key, top in CAPS:
        limit: Any = _param(obs, key)
        cap: Any = obs.config.get(top)
        if _num(limit) and _num(cap) and cap > 0 and limit > cap:
            verdict = verdict if verdict == FAIL else WARN
            problems.append(f"{key} {limit:g} in the parameter file is above the robot's {top} "
                            f"{cap} (ARIA silently caps it)")
            ev.append(Evidence(key, limit, f"{top} {cap}", CONFIG))
    other = _other_robot(obs)
    if other:
        verdict = verdict if verdict == FAIL else WARN
        problems.append(f"the FLASH image is of another robot ({other}): not compared")
        hint = hint or "give the image pulled from this robot (p2cfg robot pull FILE)"
    elif obs.image is not None:
        changed = _changed(obs.config, obs.image)
        for name, live, flash in changed:
            ev.append(Evidence(name, live, f"{flash} in FLASH", IMAGE))
        if changed:
            verdict = verdict if verdict == FAIL else WARN
            names = ", ".join(n for n, _, _ in changed[:6]) + (" ..." if len(changed) > 6 else "")
            problems.append(f"working values differ from the FLASH image: {names} (a driver "
                            "changed them this session?)")
    verdict = _sonar_agree(obs, ev, problems, verdict)
    if not problems:
        return Check("config", OK, "the parameter file and CONFIG agree", ev)
    return Check("config", verdict, "; ".join(problems), ev,
                 hint or "p2cfg robot show compares the working values; p2cfg params show the file")


def _other_robot(obs: Observation) -> str:
    """What says the image is another robot's (its Name or SubType), "" if nothing does."""
    image = obs.image or {}
    name, sub = image.get("Name"), image.get("SubType")
    if isinstance(sub, str) and obs.subclass and sub.lower() != obs.subclass.lower():
        return f"SubType {sub!r}, the robot is {obs.subclass!r}"
    if isinstance(name, str) and obs.name and name != obs.name:
        return f"Name {name!r}, the robot is {obs.name!r}"
    return ""


def _num(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _changed(config: dict[str, Any], image: dict[str, Any]) -> list[tuple[str, Any, Any]]:
    skip = {"Name", "SerialNumber", "FirmwareVersion", "FirmwareBootloaderVersion", "Type", "SubType"}
    return [(k, config[k], v) for k, v in image.items()
            if k in config and k not in skip and _num(v) and _num(config[k]) and config[k] != v]


def _sonar_agree(obs: Observation, ev: list[Evidence], problems: list[str], verdict: str) -> str:
    num = _param(obs, "SonarNum")
    cfg = obs.config or {}
    front, rear = cfg.get("FrontSonar"), cfg.get("RearSonar")
    if not isinstance(num, int) or not isinstance(front, int):
        return verdict
    ev.append(Evidence("FrontSonar/RearSonar", f"{front}/{rear}", f"SonarNum {num}", PARAMS))
    if (num > 0) != bool(front) or (isinstance(rear, int) and (num > DISCS_PER_ARRAY) != bool(rear)):
        problems.append(f"SonarNum {num} in the parameter file, but the robot says FrontSonar "
                        f"{front}, RearSonar {rear}")
        return verdict if verdict == FAIL else WARN
    return verdict


# ---------------------------------------------------------------- motion checks


def check_encoders(obs: Observation) -> Check:
    enc = obs.encoders
    ev = [Evidence("commanded", obs.motion.get("what", "?"), None, "")]
    stopped = obs.motion.get("stopped", "")
    if not enc and stopped:
        return Check("encoders", NOT_REPORTED, f"the robot did not move ({stopped})",
                     ev + [Evidence("run stopped", stopped)])
    if not enc:
        return _not_reported("encoders", "ENCODERpac")
    if stopped and not any(s.moving for s in obs.motion.get("sips", [])):
        return Check("encoders", NOT_REPORTED, f"the robot did not move ({stopped}), so the "
                     "encoders could not be followed", ev + [Evidence("run stopped", stopped)])
    rest = obs.motion.get("rest", [])
    if len(rest) >= 2 and (rest[0][1:] != rest[-1][1:]):
        ev.append(Evidence("counts while stopped", f"{rest[0][1:]} -> {rest[-1][1:]}"))
        return Check("encoders", FAIL, "the encoders count while the robot is stopped", ev,
                     "a loose encoder cable or electrical noise")
    left = abs(enc[-1][1] - enc[0][1])
    right = abs(enc[-1][2] - enc[0][2])
    ev.append(Evidence("left counts", left))
    ev.append(Evidence("right counts", right))
    dead = [w for w, c in (("left", left), ("right", right)) if c == 0]
    if dead:
        return Check("encoders", FAIL, f"the {' and '.join(dead)} encoder did not count while "
                     "the wheels were driven", ev, "check the encoder cable and the encoder")
    spread = abs(left - right) / max(left, right)
    ev.append(Evidence("difference", f"{spread:.0%}", "20%", BUILTIN))
    if spread > 0.2:
        return Check("encoders", FAIL, f"the wheels' counts differ by {spread:.0%} for a straight "
                     "run", ev, "a slipping wheel, a bad encoder or a wrong DriftFactor")
    return Check("encoders", OK, f"both encoders follow the motion ({left} and {right} counts)", ev)


def check_stall_motion(obs: Observation) -> Check:
    moving = [s for s in obs.motion.get("sips", []) if "stall_bumpers" in s.fields]
    stopped = obs.motion.get("stopped", "")
    ev = [Evidence("commanded", obs.motion.get("what", "nothing"), None, "")]
    if stopped:
        ev.append(Evidence("run stopped", stopped))
    if "stall" in stopped:
        return Check("stall-motion", FAIL, f"the run was stopped: {stopped}", ev,
                     "clear the path; check the wheels, and StallVal against PwmMax")
    if not any(s.moving for s in moving):
        return Check("stall-motion", NOT_REPORTED, "the robot did not move, so no stall under "
                     f"motion could be seen{': ' + stopped if stopped else ''}", ev)
    seen = 0
    for s in moving:
        seen |= s.fields["stall_bumpers"] & (LEFT_STALL | RIGHT_STALL)
    ev.append(Evidence("STALL bits under motion", f"{seen:#06x}", None, SIP))
    if seen:
        return Check("stall-motion", FAIL, "a wheel stalled during the short run", ev,
                     "clear the path; check the wheels, and StallVal against PwmMax")
    return Check("stall-motion", OK, "no stall during the short run", ev)


CHECK_FUNCTIONS: dict[str, Callable[[Observation], Check]] = {
    "link": check_link, "battery": check_battery, "motors": check_motors, "estop": check_estop,
    "stall": check_stall, "bumpers": check_bumpers, "sonar": check_sonar, "gyro": check_gyro,
    "temperature": check_temperature, "faults": check_faults, "config": check_config,
    "encoders": check_encoders, "stall-motion": check_stall_motion,
}


def diagnose(obs: Observation, *, motion: bool = False) -> list[Check]:
    """Every check's result for ``obs``, in the documented order."""
    from p2cfg.doctor.model import CHECKS, MOTION_CHECKS

    names = CHECKS + (MOTION_CHECKS if motion else ())
    return [CHECK_FUNCTIONS[name](obs) for name in names]
