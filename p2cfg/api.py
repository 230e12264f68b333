"""p2cfg's Python API: the names exported from :mod:`p2cfg` (documented in docs/api.md).

Everything here is built on the library the CLI uses (:mod:`p2cfg.link`,
:mod:`p2cfg.flash`, :mod:`p2cfg.params.lookup`, :mod:`p2cfg.validation`); the
``identify``, ``lookup`` and ``validate`` commands call these functions,
:meth:`Robot.pull` and ``robot pull`` write their files with :mod:`p2cfg.flash.pull`,
and :func:`load_params` and ``params show --effective`` layer with
:func:`p2cfg.layering.layer`, so a script and the CLI get the same answers.
:class:`Identity` is :mod:`p2cfg.identity`'s (calibration reports carry it too);
calibration's names (:func:`p2cfg.calibrate_robot`, ``CalibrationReport``, ...) are
:mod:`p2cfg.calibrate.api`'s, exported from :mod:`p2cfg` with these.  Every error raised on purpose is a
:class:`p2cfg.errors.P2cfgError`; a robot that does not answer raises a
:class:`p2cfg.errors.LinkError` (the CLI's exit code 3).

Heavy modules (pyserial, PyYAML, jsonschema, the protocol core) load on first
use, inside the functions.
"""

from __future__ import annotations

import os
import threading
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from p2cfg import argcheck
from p2cfg.errors import InvalidParams, RefusedCommand, SettingError
from p2cfg.identity import Identity as Identity
from p2cfg.identity import identity_of

if TYPE_CHECKING:
    from p2cfg.doctor import Report as DoctorReport
    from p2cfg.flash import PushReport
    from p2cfg.link import Link, RobotInfo
    from p2cfg.params.lookup import LookupResult
    from p2cfg.validation.runner import Report

__all__ = [
    "FieldResult",
    "Handshake",
    "Identity",
    "Params",
    "Problem",
    "Problems",
    "PullResult",
    "PushResult",
    "Robot",
    "Sent",
    "connect",
    "load_params",
    "lookup",
    "validate",
]

#: a CONFIG value: a number, or text (Name, SerialNumber, firmware versions)
ConfigValue = int | str
PathLike = str | os.PathLike[str]
TraceFn = Callable[[str], None]

# ---------------------------------------------------------------- the robot


@dataclass(frozen=True)
class Handshake:
    """How the connection went."""

    seconds: float
    tries: int
    config_received: bool
    notes: tuple[str, ...]
    corrupt_frames: int
    garbage_bytes: int


@dataclass(frozen=True)
class FieldResult:
    """One field of a push: what it was, what was wanted, what the robot reads back."""

    name: str
    old: ConfigValue | None
    wanted: ConfigValue
    readback: ConfigValue | None
    #: changed, unchanged, refused, not-settable, absent, unverified, not-sent or would-send
    status: str
    #: the command that sets it (``None`` when nothing is sent for it)
    command: str | None
    note: str


@dataclass(frozen=True)
class PushResult:
    """The outcome of :meth:`Robot.push`, verified by reading CONFIG back."""

    #: fields the robot now reports with the wanted value (after a command was sent)
    changed: tuple[str, ...]
    #: fields that already had the wanted value (nothing sent)
    unchanged: tuple[str, ...]
    #: fields that do not have the wanted value afterwards: read back different, not
    #: settable by a client command (FLASH only), not reported by this robot, or not
    #: verified because the link was lost (``fields`` says which, ``error`` why)
    refused: tuple[str, ...]
    fields: tuple[FieldResult, ...]
    #: names of the fields a command was sent for, in order
    sent: tuple[str, ...]
    warnings: tuple[str, ...]
    #: why the push stopped (the link was lost), else ``None``
    error: str | None
    dry_run: bool

    @property
    def ok(self) -> bool:
        """Every field has its wanted value (or, in a dry run, would be sent)."""
        return not self.refused and self.error is None


@dataclass(frozen=True)
class Sent:
    """A command as it went out."""

    name: str
    number: int
    arg: int | bytes | None
    #: the whole frame, header and checksum included
    frame: bytes


CommandPayload = int | bytes | str | tuple[int, int] | None


@dataclass(frozen=True)
class PullResult:
    """A FLASH image written by :meth:`Robot.pull`."""

    #: the file written
    path: str
    #: how many CONFIG fields it holds
    fields: int
    #: fields this firmware does not send (left out of the image)
    absent: tuple[str, ...]
    #: what does not validate in the robot's values (the image is written anyway)
    problems: tuple[str, ...]
    #: for a ``.rop``: where each written key came from (``"robot"`` or ``"base"``)
    sources: dict[str, str] = field(default_factory=dict)
    #: for a ``.rop``: how to apply it with the vendor tool (empty for a YAML image)
    vendor_step: str = ""
    #: for a ``.rop`` with a base: keys where the robot's value cannot go in a ``.rop``
    #: (GyroCW 0), so the base's stays, and why
    not_written: dict[str, str] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return not self.problems


class Robot:
    """A connected robot.  Made by :func:`connect`; a context manager that closes it.

    The link stays open between calls; :meth:`close` (or leaving the ``with``
    block) sends CLOSE and closes the port.  One robot may be used from several
    threads: each call holds the robot's lock for its whole exchange with the
    robot (a push with its read-back included), so calls from different threads
    run one after another, never interleaved.
    """

    def __init__(self, link: Link, info: RobotInfo, *, allow_motion: bool = False) -> None:
        self._link = link
        self._info = info
        self._lock = threading.RLock()
        self.allow_motion = allow_motion
        self.identity = identity_of(info.as_dict())
        self.handshake = Handshake(
            seconds=info.handshake_seconds, tries=info.tries,
            config_received=info.config is not None, notes=tuple(info.notes),
            corrupt_frames=info.corrupt_frames, garbage_bytes=info.garbage_bytes,
        )

    def __enter__(self) -> Robot:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        state = "open" if self.is_open else "closed"
        return f"<p2cfg.Robot {self.identity.name!r} on {self.identity.port} ({state})>"

    @property
    def allow_motion(self) -> bool:
        """Whether commands that move the robot are sent: only ``True`` allows them
        (any other value raises :class:`~p2cfg.errors.SettingError`)."""
        return self._allow_motion

    @allow_motion.setter
    def allow_motion(self, value: bool) -> None:
        self._allow_motion = argcheck.flag(value, "allow_motion")

    @property
    def is_open(self) -> bool:
        return self._link.port is not None

    def close(self) -> None:
        """Send CLOSE and close the port.  Safe to call twice."""
        with self._lock:
            self._link.close()

    def config(self) -> dict[str, ConfigValue]:
        """The robot's CONFIG values by field name, read from the robot on each call.

        The values are the robot's answer to this call's request, never a reply
        to an earlier one still on the line.  Fields this firmware does not send
        are absent from the mapping (not zero).  Raises
        :class:`~p2cfg.errors.LinkTimeout` when no CONFIG comes within the
        connection's timeout (a 9600-baud line full of SIPs may take 2-3 s when
        CONFIG is read in a loop), :class:`~p2cfg.errors.ConnectionLost` when the
        link is gone.
        """
        return dict(self._read_config().values)

    def _read_config(self) -> Any:
        from p2cfg.errors import LinkTimeout
        from p2cfg.flash import read_config

        try:
            with self._lock:
                return read_config(self._link, self._link.timeout)
        except LinkTimeout as exc:
            if self._info.config is None:
                raise LinkTimeout(
                    f"{exc}; the robot answered the handshake but sends no CONFIG packet",
                    hint="very old PSOS firmware has no CONFIG packet; p2cfg needs it to read "
                    "the robot's settings",
                ) from exc
            raise

    def push(self, values: Mapping[str, ConfigValue], *, dry_run: bool = False) -> PushResult:
        """Set working values, then read CONFIG back and verify every one.

        Only values that differ from the robot's are sent, with the documented
        change-working-value commands (as ``p2cfg robot push``).  Everything is
        checked first: an unknown field raises :class:`~p2cfg.errors.SettingError`,
        an out-of-range value :class:`~p2cfg.errors.RefusedCommand`, and then
        nothing is sent.  A link lost mid-push does not raise: the result says
        what was sent (``error``, ``refused``).  Working values last until the
        controller is reset; FLASH is not written.
        """
        from p2cfg.flash import plan_push, run_push

        wanted = argcheck.config_values(values)
        argcheck.flag(dry_run, "dry_run")
        with self._lock:
            live = dict(self._read_config().values)
            plan = plan_push(wanted, live)
            report = run_push(self._link, plan, readback_timeout=self._link.timeout,
                              dry_run=dry_run)
        return _push_result(report)

    def pull(self, path: PathLike | None = None, *, base: PathLike | None = None,
             force: bool = False) -> PullResult:
        """Save the robot's CONFIG values and identity to a FLASH image, as ``p2cfg robot pull``.

        ``path`` defaults to ``<name>.flash.yaml`` in the current directory (the name
        made safe for a file name).  A ``path`` ending in ``.rop`` writes the vendor
        tool's file instead, as ``p2cfg robot pull FILE.rop [--base BASE.rop]`` does: the
        keys CONFIG carries from the robot, the others from ``base`` (a backup ``.rop``,
        refused before anything is read if it does not validate) and, without it, left
        out (listed in ``absent``; no value is ever invented); ``vendor_step`` says how to
        apply it.  The write is atomic (p2cfg's shared writer) and refuses to replace an
        existing file unless ``force``, and a directory or other non-regular file at
        ``path`` always (:class:`~p2cfg.errors.ParamFileError`), as well as what the write
        guard refuses (:mod:`p2cfg.writeguard`: a fleet or robot-type file, even with
        ``force``); a ``base`` of another robot raises :class:`~p2cfg.errors.RefusedCommand`
        unless ``force``.  Values that do not validate are reported in ``problems``, not raised.
        """
        from p2cfg.flash.rop import is_rop

        target = argcheck.optional_path(path)
        base_path = argcheck.optional_path(base, "base")
        argcheck.flag(force, "force")
        if target is not None and is_rop(target):
            return self._pull_rop(target, base_path, force)
        if base_path is not None:
            raise SettingError("base= goes with a .rop path (robot.pull('FILE.rop', base='BASE.rop'))")
        return self._pull_image(target, force)

    def _pull_image(self, target: str | None, force: bool) -> PullResult:
        from p2cfg.flash.pull import image_pull
        from p2cfg.version import __version__

        pulled = image_pull(self._info, self._read_config(), target, tool=f"p2cfg {__version__} API pull")
        pulled.write(force=force)
        return PullResult(pulled.path, len(pulled.image.values), tuple(pulled.image.absent),
                          tuple(pulled.problems))

    def _pull_rop(self, target: str, base: str | None, force: bool) -> PullResult:
        from p2cfg.flash.pull import rop_pull
        from p2cfg.flash.rop import read_valid
        from p2cfg.writeguard import robot_identity

        base_rop = read_valid(base) if base is not None else None
        sim = self.identity.subclass if self._info.p2cfg_simulator else None
        saved = rop_pull(self._read_config(), target, base=base_rop, port=self.identity.port,
                         force=force, p2cfg_sim=sim, identity=robot_identity(self._info))
        return PullResult(target, len(saved.pull.sources), tuple(saved.pull.missing), (),
                          dict(saved.pull.sources), saved.vendor_step, dict(saved.pull.not_written))

    def doctor(self, *, seconds: float | None = None, image: PathLike | None = None,
               params_dir: PathLike | None = None) -> DoctorReport:
        """Check the robot's health and configuration, as ``p2cfg doctor`` (nothing moves).

        Watches the SIPs for ``seconds`` (default: long enough for every sonar disc to
        fire twice), reads one IOpac, finds the robot's parameter files (in
        ``params_dir``, as :func:`lookup`) and compares with the FLASH ``image`` if given.
        Returns a :class:`p2cfg.doctor.Report`: ``checks`` (name, verdict ``ok``, ``warn``,
        ``fail`` or ``not reported``, summary, evidence, hint), ``ok`` (no check failed),
        ``as_dict()`` (what ``p2cfg doctor -o json`` prints, less its ``error`` object).
        """
        from p2cfg.doctor import examine

        target = argcheck.optional_path(image, "image")
        where = argcheck.optional_path(params_dir, "params_dir")
        with self._lock:
            return examine(self._link, self._info, seconds=seconds, image=target,
                           params_dir=where)

    def command(self, name: str | int, payload: CommandPayload = None, *,
                raw: bool = False) -> Sent:
        """Send one client command by name (``"SAY"``) or number, as ``p2cfg command``.

        ``payload`` is what the command takes: an int, bytes or text for string
        commands, ``(hi, lo)`` for two-byte commands, or ``None``.  Commands that
        can move the robot or enable its motors raise
        :class:`~p2cfg.errors.RefusedCommand` unless the robot was connected with
        ``allow_motion=True``; HOSTBAUD, RESET and MAINTENANCE need ``raw=True``.
        Nothing is sent when a command is refused.  Read working values back
        with :meth:`config`.
        """
        from p2cfg.commandtable import prepare

        if isinstance(name, bool) or not isinstance(name, (str, int)):
            raise SettingError(f"a command is a name ('SAY') or a number, not {name!r}")
        argcheck.flag(raw, "raw")
        text, data = _payload(payload)
        try:
            prepared = prepare(str(name), text, data=data, allow_motion=self.allow_motion, raw=raw)
        except RefusedCommand as exc:
            if self.allow_motion:
                raise
            # refused for motion alone?  Then say how the API allows it (not the CLI flag).
            try:
                prepare(str(name), text, data=data, allow_motion=True, raw=raw)
            except RefusedCommand:
                raise exc from None
            raise RefusedCommand(str(exc), hint="connect with allow_motion=True if the robot has "
                                 "room to move and someone is watching; STOP and E_STOP are "
                                 "always allowed") from None
        with self._lock:
            self._link.send(prepared.number, prepared.arg, nul=prepared.nul)
        return Sent(prepared.name, prepared.number, prepared.arg, prepared.frame)


def _payload(payload: object) -> tuple[str | None, bytes | None]:
    """A command payload as ``prepare`` takes it: (text, data); a wrong type is a SettingError."""
    if payload is None:
        return None, None
    if isinstance(payload, (bytes, bytearray)):
        return None, bytes(payload)
    if isinstance(payload, str):
        return payload, None
    if isinstance(payload, int) and not isinstance(payload, bool):
        return str(payload), None
    if (isinstance(payload, tuple) and len(payload) == 2
            and all(isinstance(b, int) and not isinstance(b, bool) for b in payload)):
        return f"{payload[0]},{payload[1]}", None
    raise SettingError(f"a command argument must be an int, bytes, text, (hi, lo) or None, "
                       f"not {payload!r}")


def _push_result(report: PushReport) -> PushResult:
    from p2cfg.flash import STATUS_CHANGED, STATUS_UNCHANGED, STATUS_WOULD_SEND

    fields = tuple(
        FieldResult(s.name, s.old, s.wanted, s.readback, s.status, s.command_name, s.note)
        for s in report.steps
    )
    ok = (STATUS_CHANGED, STATUS_UNCHANGED, STATUS_WOULD_SEND)
    return PushResult(
        changed=tuple(f.name for f in fields if f.status == STATUS_CHANGED),
        unchanged=tuple(f.name for f in fields if f.status == STATUS_UNCHANGED),
        refused=tuple(f.name for f in fields if f.status not in ok),
        fields=fields,
        sent=tuple(report.sent),
        warnings=tuple(report.warnings),
        error=report.error or None,
        dry_run=report.dry_run,
    )


def _baud_rates(baud: int | Sequence[int] | None) -> list[int] | None:
    return argcheck.baud_rates(baud)


def connect(
    url: str,
    timeout: float = 5.0,
    baud: int | Sequence[int] | None = None,
    allow_motion: bool = False,
    *,
    trace: TraceFn | None = None,
    log: TraceFn | None = None,
) -> Robot:
    """Open ``url`` (any port URL the CLI's ``--port`` takes) and do the handshake.

    ``baud``: the rate, several rates to try in order, or ``None`` to scan
    9600, 38400, 19200, 57600, 115200 on serial lines (a TCP port has none).
    ``timeout`` (seconds, 0.1..600 as ``--timeout``) bounds the handshake and each
    CONFIG read.  Only ``allow_motion=True`` lets motion commands through.
    ``trace`` gets one line per packet both ways; ``log`` gets notes such as a
    refused TCP connection being retried.  A wrong argument raises
    :class:`~p2cfg.errors.SettingError` before anything is opened.  Raises
    :class:`~p2cfg.errors.PortOpenError` or :class:`~p2cfg.errors.HandshakeError`
    (both :class:`~p2cfg.errors.LinkError`, exit code 3 on the CLI); the port is
    closed again when it does.
    """
    from p2cfg.link import Link

    port = argcheck.url(url)
    seconds = argcheck.timeout(timeout)
    argcheck.flag(allow_motion, "allow_motion")
    link = Link(port, baud_rates=_baud_rates(baud), timeout=seconds,
                trace=argcheck.callback(trace, "trace"), log=argcheck.callback(log, "log"))
    try:
        info = link.connect()
    except BaseException:
        link.close()
        raise
    return Robot(link, info, allow_motion=allow_motion)


# ---------------------------------------------------------------- parameter files


def lookup(
    subclass: str,
    name: str | None = None,
    robot_class: str | None = None,
    params_dir: PathLike | None = None,
) -> LookupResult:
    """The parameter files ARIA would load for a robot, in order, with reasons.

    ``params_dir``: the directory to look in, else ``$P2CFG_PARAMS``, else the
    shipped one.  The result has ``files`` (role, path, exists, reason),
    ``warnings``, ``effective`` (the merged parameters) and ``to_dict()`` (what
    ``p2cfg lookup -o json`` prints).  Raises :class:`~p2cfg.errors.LookupFailed`
    for an empty subclass and :class:`~p2cfg.errors.UnsafeName` for a name that
    cannot be a file name.
    """
    from p2cfg.params.lookup import lookup as do_lookup

    argcheck.text(subclass, "subclass")
    argcheck.text(name, "name", optional=True)
    argcheck.text(robot_class, "robot_class", optional=True)
    return do_lookup(robot_class, subclass, name, argcheck.optional_path(params_dir, "params_dir"))


@dataclass(frozen=True)
class Problem:
    """One problem ``p2cfg validate`` reports."""

    file: str
    line: int
    column: int
    #: the key, as ``Section.Key`` or ``Section.List[3].x`` (empty for the whole file)
    path: str
    #: a stable identifier: schema, duplicate-key, ambiguous-scalar, no-kind, ...
    code: str
    #: ``error`` (the file is invalid) or ``warning``
    severity: str
    message: str

    def __str__(self) -> str:
        where = f"{self.file}:{self.line}:{self.column}: "
        if self.severity == "warning":
            where += "warning: "
        return where + (f"{self.path}: " if self.path else "") + self.message


class Problems(list[Problem]):
    """The problems :func:`validate` found (a list), and how many files it checked."""

    def __init__(self, problems: Iterable[Problem] = (), *, files_checked: int = 0,
                 report: Report | None = None) -> None:
        super().__init__(problems)
        self.files_checked = files_checked
        #: the validation report the CLI renders from (``p2cfg.validation.runner.Report``)
        self.report = report

    @property
    def errors(self) -> list[Problem]:
        return [p for p in self if p.severity == "error"]

    @property
    def ok(self) -> bool:
        """Valid: no problem of severity ``error`` (warnings do not make a file invalid)."""
        return not self.errors


def validate(
    paths: PathLike | Iterable[PathLike],
    *,
    schema: PathLike | None = None,
    jobs: int | None = None,
) -> Problems:
    """Validate parameter files and FLASH images, exactly as ``p2cfg validate``.

    ``paths``: files and directories (searched for ``*.yaml``/``*.yml``), or one
    path.  ``schema``: check every file against this JSON Schema instead of the
    one its ``kind`` names.  Invalid files are results, not exceptions; a broken
    ``schema`` raises :class:`~p2cfg.errors.SchemaError`.
    """
    from p2cfg.kinds import validate_paths

    names = argcheck.paths(paths)
    schema_file = argcheck.optional_path(schema, "schema")
    argcheck.positive_int(jobs, "jobs", optional=True)
    report = validate_paths(names, schema_file=schema_file, jobs=jobs)
    problems = (
        Problem(r.path, p.line, p.column, p.dotted, p.code, p.severity, p.message)
        for r in report.results
        for p in r.problems
    )
    return Problems(problems, files_checked=report.files_checked, report=report)


class Params(dict[str, Any]):
    """Effective parameters (section -> key -> value), and how they were made."""

    def __init__(self, data: Mapping[str, Any], *, files: Sequence[str],
                 notes: Sequence[str]) -> None:
        super().__init__(data)
        #: the files layered, in order
        self.files = list(files)
        #: values ARIA would not apply as written (an empty string keeps the earlier value, ...)
        self.notes = list(notes)


def load_params(*files: PathLike, check: bool = True) -> Params:
    """Layer parameter files in order, as ARIA applies ``<subclass>.p`` then ``<name>.p``.

    Later files replace the keys they hold; list records (SonarUnit, IRUnit)
    merge by ``index``.  The files are first judged as :func:`validate` judges
    them: an invalid one raises :class:`~p2cfg.errors.InvalidParams` (with the
    ``problems``), unless ``check=False``.  A file that cannot be read at all, or
    that is not a parameter file (a ``.rop``, a FLASH image, a fleet file), raises
    :class:`~p2cfg.errors.ParamFileError`.
    """
    from p2cfg import layering, reading

    if not files:
        raise SettingError("load_params needs at least one file (a type file, then name files)")
    names = [argcheck.path(f, "each file") for f in files]
    if argcheck.flag(check, "check"):
        problems = validate(names)
        if not problems.ok:
            first = problems.errors[0]
            more = len(problems.errors) - 1
            raise InvalidParams(
                f"{first}" + (f" (and {more} more problem{'s' if more != 1 else ''})" if more else ""),
                problems=list(problems),
                hint="run p2cfg validate on the files for the full report, or pass check=False",
            )
    # the layering ``params show --effective`` does; each file is read just before it is merged
    data, notes = layering.layer(reading.read_param_set(Path(n)).data for n in names)
    return Params(data, files=names, notes=notes)
