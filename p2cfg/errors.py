"""The whole exception tree of p2cfg.

Every error p2cfg raises on purpose derives from :class:`P2cfgError`.  Foreign
exceptions (``serial.SerialException``, ``OSError``, ``yaml.YAMLError``, ...)
are translated into one of these at the edge where they enter, with
``raise ... from``.  The command-line interface turns them into a message and
an exit code (``exit_code`` below); anything else reaching the CLI is a bug.

Exit codes (documented in the README):

* 0 success
* 1 invalid input or a failed operation (validation errors, refused edits,
  unverified pushes, unreadable files)
* 2 usage error (click's own, and a malformed port URL: :class:`PortURLError`)
* 3 robot unreachable: the port could not be opened, the handshake failed,
  or the robot stopped answering
* 130 interrupted (Ctrl-C)
"""

from __future__ import annotations

EXIT_OK = 0
EXIT_FAILED = 1
EXIT_USAGE = 2
EXIT_UNREACHABLE = 3
EXIT_INTERRUPTED = 130


class P2cfgError(Exception):
    """Root of every error p2cfg raises on purpose."""

    exit_code = EXIT_FAILED
    #: a hint for the user: what to check or do next (may be empty)
    hint: str = ""

    def __init__(self, message: str, *, hint: str = "") -> None:
        super().__init__(message)
        if hint:
            self.hint = hint

    @property
    def code(self) -> str:
        """A stable name for scripts: the class name in kebab case (``link-timeout``); an
        acronym is one word (``PortURLError``: ``port-url-error``)."""
        import re

        words = re.findall(r"[A-Z]+(?![a-z0-9])|[A-Z]?[a-z0-9]+", type(self).__name__)
        return "-".join(w.lower() for w in words)


# -- protocol -----------------------------------------------------------------


class ProtocolError(P2cfgError):
    """Bytes or packets that break the P2OS protocol.

    Abstract: raise :class:`LocalProtocolError` (we were asked to send
    something illegal) or :class:`RemoteProtocolError` (the peer sent it).
    """

    def __init__(self, message: str, *, hint: str = "") -> None:
        if type(self) is ProtocolError:
            raise TypeError("ProtocolError is abstract; use Local/RemoteProtocolError")
        super().__init__(message, hint=hint)


class LocalProtocolError(ProtocolError):
    """We tried to build or send something the protocol does not allow."""


class RemoteProtocolError(ProtocolError):
    """The peer sent something the protocol does not allow."""


# -- link ---------------------------------------------------------------------


class LinkError(P2cfgError):
    """The link to the robot failed: open, handshake, or lost connection."""

    exit_code = EXIT_UNREACHABLE


class PortOpenError(LinkError):
    """The port URL could not be opened."""


class PortURLError(P2cfgError, ValueError):
    """A port URL that names no port p2cfg can open: a malformed socket:// address, an
    unknown scheme, a sim:// URL with a bad model, option or flash= file (a usage error)."""

    exit_code = EXIT_USAGE


class HandshakeError(LinkError):
    """The SYNC0/SYNC1/SYNC2 handshake did not complete."""


class LinkTimeout(LinkError, TimeoutError):
    """The robot did not answer within the time allowed."""


class ConnectionLost(LinkError):
    """The robot or the transport went away in the middle of a session."""


class Interrupted(LinkError):
    """The user stopped the run (Ctrl-C): links are closed, CLOSE sent where connected."""

    exit_code = EXIT_INTERRUPTED


# -- files, schemas, settings ---------------------------------------------------


class ParamFileError(P2cfgError, ValueError):
    """A parameter, image or ``.p`` file could not be read or written."""

    def __init__(
        self,
        message: str,
        *,
        path: str | None = None,
        line: int | None = None,
        column: int | None = None,
        hint: str = "",
    ) -> None:
        self.path = path
        self.line = line
        self.column = column
        where = ""
        if path is not None:
            where = path
            if line is not None:
                where += f":{line}"
                if column is not None:
                    where += f":{column}"
            where += ": "
        super().__init__(where + message, hint=hint)
        self.bare_message = message


class InvalidParams(ParamFileError):
    """Parameter files that do not validate, where valid ones are needed.

    ``problems`` holds every problem found (``p2cfg.Problem`` records), as
    ``p2cfg validate`` reports them.
    """

    def __init__(self, message: str, *, problems: list[object] | None = None,
                 hint: str = "") -> None:
        super().__init__(message, hint=hint)
        self.problems = list(problems or [])


class SchemaError(P2cfgError):
    """A JSON Schema is broken or cannot be found."""


class LookupFailed(P2cfgError):
    """No parameters can be found for a robot (unknown subclass, bad name)."""


class UnsafeName(LookupFailed, ValueError):
    """A robot name cannot be mapped to a file name safely."""


class SettingError(P2cfgError, ValueError):
    """A setting cannot be applied: unknown key, bad value, out of range."""


class ArgumentError(SettingError):
    """The arguments are malformed or missing (a KEY without =VALUE, no FILE): a usage error."""

    exit_code = EXIT_USAGE


class RefusedCommand(P2cfgError):
    """A command was refused before anything was sent (safety, range)."""


class VerificationFailed(P2cfgError):
    """Values were sent to the robot but did not all read back as wanted."""
