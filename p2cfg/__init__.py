"""p2cfg: configuration tool and simulator for Pioneer-family robots.

The Python API (docs/api.md)::

    import p2cfg

    with p2cfg.connect("sim://p3dx-sh?name=Rover") as robot:
        print(robot.identity.name, robot.config()["TransVelMax"])
    problems = p2cfg.validate(["params/"])
    report = p2cfg.calibrate_robot(url, ["ticks"], measure=my_tracker, allow_motion=True)

The package is imported by the ``p2cfg`` command at start-up, so it imports
nothing heavy: the names below load on first use (module ``__getattr__``),
and the protocol core, pyserial, PyYAML and jsonschema only when a function
needs them.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

_API = "p2cfg.api"
_CALIBRATE = "p2cfg.calibrate.api"
_ERRORS = "p2cfg.errors"
_LAZY = {
    # p2cfg/version.py: a module of its own, so that the layers below may name the version
    # without importing this package (tests/test_layers.py)
    "__version__": "p2cfg.version",
    "connect": _API,
    "lookup": _API,
    "validate": _API,
    "load_params": _API,
    "Robot": _API,
    "Identity": _API,
    "Handshake": _API,
    "PushResult": _API,
    "PullResult": _API,
    "fleet": "p2cfg.fleet",
    "calibrate_robot": _CALIBRATE,
    "CalibrationReport": _CALIBRATE,
    "CalibrationStep": _CALIBRATE,
    "CalibrationRun": _CALIBRATE,
    "MeasurementRequest": "p2cfg.calibrate",
    "FieldResult": _API,
    "Sent": _API,
    "Problem": _API,
    "Problems": _API,
    "Params": _API,
    "LookupResult": "p2cfg.params.lookup",
    "P2cfgError": _ERRORS,
    "LinkError": _ERRORS,
    "PortOpenError": _ERRORS,
    "PortURLError": _ERRORS,
    "ListenError": "p2cfg.sim.server",
    "HandshakeError": _ERRORS,
    "LinkTimeout": _ERRORS,
    "ConnectionLost": _ERRORS,
    "ParamFileError": _ERRORS,
    "InvalidParams": _ERRORS,
    "SchemaError": _ERRORS,
    "LookupFailed": _ERRORS,
    "UnsafeName": _ERRORS,
    "SettingError": _ERRORS,
    "ArgumentError": _ERRORS,
    "RefusedCommand": _ERRORS,
    "VerificationFailed": _ERRORS,
    "ProtocolError": _ERRORS,
    "LocalProtocolError": _ERRORS,
    "RemoteProtocolError": _ERRORS,
    "Interrupted": _ERRORS,
    "ArgumentSyntaxError": "p2cfg.commandtable",
    "WriteRefused": "p2cfg.fileio",
    "FileBusy": "p2cfg.fileio",
    "MotionStopped": "p2cfg.calibrate",
    "MotionSettingError": "p2cfg.calibrate",
    "DescriptionError": "p2cfg.ros.read",
    "XacroMissing": "p2cfg.ros.read",
}

# a literal list, so that type checkers see what is exported
__all__ = [
    "__version__",
    "connect",
    "lookup",
    "validate",
    "load_params",
    "Robot",
    "Identity",
    "Handshake",
    "PushResult",
    "PullResult",
    "fleet",
    "calibrate_robot",
    "CalibrationReport",
    "CalibrationStep",
    "CalibrationRun",
    "MeasurementRequest",
    "FieldResult",
    "Sent",
    "Problem",
    "Problems",
    "Params",
    "LookupResult",
    "P2cfgError",
    "LinkError",
    "PortOpenError",
    "PortURLError",
    "ListenError",
    "HandshakeError",
    "LinkTimeout",
    "ConnectionLost",
    "ParamFileError",
    "InvalidParams",
    "SchemaError",
    "LookupFailed",
    "UnsafeName",
    "SettingError",
    "ArgumentError",
    "RefusedCommand",
    "VerificationFailed",
    "ProtocolError",
    "LocalProtocolError",
    "RemoteProtocolError",
    "Interrupted",
    "ArgumentSyntaxError",
    "WriteRefused",
    "FileBusy",
    "MotionStopped",
    "MotionSettingError",
    "DescriptionError",
    "XacroMissing",
]

if TYPE_CHECKING:
    from p2cfg import fleet as fleet
    from p2cfg.api import (
        FieldResult,
        Handshake,
        Identity,
        Params,
        Problem,
        Problems,
        PullResult,
        PushResult,
        Robot,
        Sent,
        connect,
        load_params,
        lookup,
        validate,
    )
    from p2cfg.calibrate import MeasurementRequest, MotionSettingError, MotionStopped
    from p2cfg.calibrate.api import (
        CalibrationReport,
        CalibrationRun,
        CalibrationStep,
        calibrate_robot,
    )
    from p2cfg.commandtable import ArgumentSyntaxError
    from p2cfg.errors import (
        ArgumentError,
        ConnectionLost,
        HandshakeError,
        Interrupted,
        InvalidParams,
        LinkError,
        LinkTimeout,
        LocalProtocolError,
        LookupFailed,
        P2cfgError,
        ParamFileError,
        PortOpenError,
        PortURLError,
        ProtocolError,
        RefusedCommand,
        RemoteProtocolError,
        SchemaError,
        SettingError,
        UnsafeName,
        VerificationFailed,
    )
    from p2cfg.fileio import FileBusy, WriteRefused
    from p2cfg.params.lookup import LookupResult
    from p2cfg.ros.read import DescriptionError, XacroMissing
    from p2cfg.version import __version__ as __version__


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'p2cfg' has no attribute {name!r}")
    from importlib import import_module

    value = import_module(module) if module == f"p2cfg.{name}" else getattr(import_module(module), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_LAZY))
