"""The checks that move, run only with ``allow_motion``: encoders and stall under motion.

One short straight run (:data:`RUN_MM` forward at up to :data:`SPEED` mm/s) with
calibrate's motion safety (:class:`p2cfg.calibrate.Session`): the settings are
refused by :func:`p2cfg.calibrate.check_request` before anything moves; a stall,
a bumper, the e-stop or motors switched off stop the run; on every exit
(finished, error, Ctrl-C, a lost link) the robot gets E_STOP and STOP and the
speed limit is put back to its working value, with Ctrl-C and SIGTERM held off
meanwhile (:func:`p2cfg.calibrate.ctrl_c_held`).  The user is told what will
move and how far before anything does.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from p2cfg.doctor.model import Observation, SipSample

RUN_MM = 200
SPEED = 150  # mm/s
ENCODER = 19
ENCODER_PACKET = 0x90
#: how long the robot stands still between the two encoder readings at rest (seconds)
REST_SECONDS = 0.5
#: why nothing moves when CONFIG gave no TransVelMax
NO_SPEED = ("no CONFIG TransVelMax: the speed limit cannot be capped to "
            f"{SPEED} mm/s nor put back, so the robot was not driven")

Say = Callable[[str], None]


def plan_text() -> str:
    return (f"doctor --allow-motion: the robot will drive {RUN_MM} mm straight forward at up to "
            f"{SPEED} mm/s and stop (the encoders and stall checks); keep "
            f"{RUN_MM * 2 // 10 / 100:g} m clear in front of it")


def _encoders(link: Any, timeout: float = 1.5) -> tuple[int, int] | None:
    """One ENCODERpac (ENCODER 1): (left, right) counts, None if none came."""
    from p2cfg.protocol import OtherPacket

    link.send(ENCODER, 1)
    for event in link.events(timeout):
        if isinstance(event, OtherPacket) and event.type == ENCODER_PACKET and len(event.data) >= 8:
            return (int.from_bytes(event.data[0:4], "little", signed=True),
                    int.from_bytes(event.data[4:8], "little", signed=True))
    return None


def drive_checks(link: Any, obs: Observation, *, say: Say | None = None,
                 reconnect: Callable[[], Any] | None = None) -> None:
    """Drive the short run and record what the motion checks read into ``obs``.

    ``reconnect`` (``() -> (link, info, config values)``) connects again when the link is lost
    during the run, to stop the robot and put its speed limit back."""
    from p2cfg.calibrate import MotionStopped, Session, Settings, check_request, ctrl_c_held

    settings = Settings(distance=RUN_MM, max_speed=SPEED, allow_motion=True)
    check_request(["check"], settings, api=True)
    tell = say or (lambda _text: None)
    live = dict(obs.config or {})
    if not _known_speed(live):
        obs.motion = {"what": "nothing", "sips": [], "rest": [], "stopped": NO_SPEED}
        tell(f"doctor --allow-motion: not driving: {NO_SPEED}")
        return
    tell(plan_text())
    sips: list[SipSample] = []

    def on_sip(sip: Any) -> None:
        sips.append(SipSample(round(link.clock(), 4), dict(sip.fields), tuple(sip.sonar), sip.moving))

    def no_reconnect() -> Any:
        raise MotionStopped("the link was lost during the run")

    session = Session(link, None, live, settings, measure=lambda _r: 0.0, say=tell,
                      reconnect=reconnect or no_reconnect, on_sip=on_sip, api=True)
    snapshot = {k: live[k] for k in ("TransVelMax",) if k in live}
    obs.motion = {"what": f"{RUN_MM} mm straight forward", "sips": sips, "rest": []}
    try:
        before = _encoders(link)
        for _ in link.events(REST_SECONDS):
            pass
        rest = _encoders(link)
        if before is not None and rest is not None:
            obs.motion["rest"] = [(0.0, *before), (REST_SECONDS, *rest)]
        session.push({k: SPEED for k, v in snapshot.items() if isinstance(v, int) and v > SPEED},
                     "capping the speed for the run")
        try:
            session.straight(RUN_MM)
        except MotionStopped as exc:
            obs.motion["stopped"] = str(exc)
        link.send(29)  # STOP
        after = _encoders(link)
        if rest is not None and after is not None:
            obs.encoders = [(0.0, *rest), (1.0, *after)]
        session.push(snapshot, "restoring the speed limit")
    except BaseException as exc:
        with ctrl_c_held():
            what = session.abort(snapshot, exc)
            tell(f"doctor: {what}")
        raise
    finally:
        _finish(session, link, motors_were_on=bool(_last_flags(obs) & 1))


def _finish(session: Any, link: Any, *, motors_were_on: bool) -> None:
    """E_STOP, STOP and (if they were off) the motors off, on the link the session ended on
    (a new one after a lost link, which is then closed); best effort after a failure."""
    from p2cfg.errors import P2cfgError

    session.halt()
    try:
        if not motors_were_on:  # the motors were off before: off again
            session.link.send(4, 0)
    except (P2cfgError, OSError):
        pass  # the link is gone: the robot's watchdog stops it
    finally:
        if session.link is not link:
            session.link.close()


def _known_speed(live: dict[str, Any]) -> bool:
    """Whether CONFIG gave the speed limit the run caps (to SPEED) and puts back."""
    value = live.get("TransVelMax")
    return isinstance(value, int) and not isinstance(value, bool) and value > 0


def _last_flags(obs: Observation) -> int:
    for sample in reversed(obs.sips):
        if "flags" in sample.fields:
            return sample.fields["flags"]
    return 0
