"""``p2cfg ros``: ROS robot descriptions from ARIA's parameter files.

* :mod:`p2cfg.ros.frames` builds the *expected description* of one robot
  (:func:`describe`, :func:`describe_inputs`): every frame with its pose in
  REP 103 units, the ARIA value it came from and where (file:line, an option,
  an assumed default, a derivation).  It is the one model that the generators
  (:mod:`p2cfg.ros.generate`) write and that ``ros check`` compares
  hand-written descriptions with.
* :func:`urdf` writes it as URDF (or xacro), :func:`nav2` as a Nav2 costmap
  parameter snippet.
* :func:`check` compares hand-written descriptions (URDF, xacro, Nav2 YAML, read by
  :mod:`p2cfg.ros.read`) with it (:mod:`p2cfg.ros.compare`).

Imports are lazy: ``import p2cfg.ros`` loads nothing heavy.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from p2cfg.ros.compare import CheckResult, Mismatch
    from p2cfg.ros.frames import Description, Frame, Value
    from p2cfg.ros.generate import RosOutput

__all__ = ["CheckResult", "Description", "Frame", "Mismatch", "RosOutput", "Value", "check", "describe",
           "describe_inputs", "nav2", "urdf"]


def urdf(inputs: str | Sequence[str], *, name: str | None = None, sonar_z: float | None = None,
         laser_z: float | None = None, wheel_radius: float | None = None,
         wheel_separation: float | None = None, xacro: bool = False,
         params_dir: str | None = None, out: str | None = None,
         force: bool = False) -> RosOutput:
    """The URDF (``xacro``: the xacro) of the robot ``inputs`` describe: parameter files
    layered as ARIA layers them, or a subclass name looked up in ``params_dir``.

    Returns a :class:`p2cfg.ros.generate.RosOutput`: ``.text`` (the document),
    ``.description`` (the :class:`Description` it was written from) and
    ``.assumed`` (what the files do not say, as sentences).  Lengths in metres.
    ``out``: also write it there (through :func:`p2cfg.fileio.write_text`: it replaces
    only a description p2cfg wrote, or with ``force`` a ``*.urdf``/``*.xacro`` file).
    """
    from p2cfg.ros.generate import urdf_output

    return urdf_output(inputs, name=name, sonar_z=sonar_z, laser_z=laser_z,
                       wheel_radius=wheel_radius, wheel_separation=wheel_separation,
                       xacro=xacro, params_dir=params_dir, out=out, force=force)


def nav2(inputs: str | Sequence[str], *, params_dir: str | None = None, out: str | None = None,
         force: bool = False) -> RosOutput:
    """A Nav2 costmap parameter snippet (``footprint``, ``robot_radius``) for the robot
    ``inputs`` describe (as :func:`urdf`)."""
    from p2cfg.ros.generate import nav2_output

    return nav2_output(inputs, params_dir=params_dir, out=out, force=force)


def check(descriptions: str | Sequence[str], params: str | Sequence[str], *,
          tolerance_mm: float = 10.0, tolerance_deg: float = 2.0,
          frames: dict[str, str] | Sequence[str] | None = None,
          wheel_separation: float | None = None, params_dir: str | None = None,
          xacro_args: dict[str, str] | Sequence[str] | None = None) -> CheckResult:
    """Compare hand-written descriptions (URDF, xacro, Nav2/costmap YAML files) with the
    robot ``params`` describe (as :func:`urdf`'s ``inputs``).

    ``frames`` maps ARIA's frame names to the description's (``{"laser": "laser_frame"}``),
    ``xacro_args`` gives xacro files' ``$(arg NAME)`` values (``{"prefix": "p3dx_"}``).
    Returns a :class:`p2cfg.ros.compare.CheckResult`: ``.ok``, ``.mismatches`` (each with
    both sides' file:line and values), ``.compared``, ``.not_compared`` (what ARIA's files
    do not give).  Inputs that do not read raise :class:`p2cfg.errors.P2cfgError` (exit
    code 2).  Lengths in metres.
    """
    from p2cfg.ros.compare import check as run

    return run(descriptions, params, tolerance_mm=tolerance_mm, tolerance_deg=tolerance_deg,
               frames=frames, wheel_separation=wheel_separation, params_dir=params_dir,
               xacro_args=xacro_args)


def __getattr__(name: str) -> Any:
    if name in ("Description", "Frame", "Value", "describe", "describe_inputs"):
        from p2cfg.ros import frames

        return getattr(frames, name)
    if name in ("CheckResult", "Mismatch"):
        from p2cfg.ros import compare

        return getattr(compare, name)
    if name == "RosOutput":
        from p2cfg.ros.generate import RosOutput

        return RosOutput
    raise AttributeError(f"module 'p2cfg.ros' has no attribute {name!r}")
