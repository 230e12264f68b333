"""Which parameter files apply to a robot, as ARIA decides at connect time.

ARIA (``ArRobot::madeConnection``) takes the subtype the robot reports,
lower-cases it, loads ``params/<subtype>.p`` on top of the built-in defaults of
that subtype, then ``params/<name>.p`` with the robot's name exactly as sent.
If neither exists it uses the built-ins of a known subtype, and refuses to
connect for an unknown one.

p2cfg does the same in its params directory (``--params-dir``, else
``$P2CFG_PARAMS``, else the shipped one), reading ``<stem>.yaml`` or, when
there is none, an ARIA ``<stem>.p``.  Its built-in defaults are the shipped type
files.  Where ARIA would behave differently from what p2cfg shows (a mixed-case
file a case-sensitive filesystem hides, values ARIA ignores, ...), the result
carries a warning.
"""

from __future__ import annotations

import difflib
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import LookupFailed, ParamFileError
from p2cfg.params.model import KIND_NAME, KIND_TYPE, merge
from p2cfg.params.subtypes import (
    BUILTIN_SUBTYPES,
    FILE_ALIASES,
    MAX_SUBTYPE,
    ascii_lower,
    builtin_defaults,
    generic_defaults,
)

DEAD_KEYS = {"LatVelMax": "TransVelMax", "LatAccel": "TransAccel", "LatDecel": "TransDecel"}


@dataclass
class RobotId:
    robot_class: str | None
    subclass: str
    name: str | None


@dataclass
class FileEntry:
    role: str  # "subclass" | "name"
    path: str
    exists: bool
    reason: str
    #: "yaml" or "aria" (.p); None when the file does not exist
    format: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return {"path": self.path, "role": self.role, "exists": self.exists, "reason": self.reason}


@dataclass
class LookupResult:
    robot: RobotId
    params_dir: str
    file_stem: str
    known_subclass: bool
    #: where the built-in defaults come from (a shipped type file), or "generic"
    defaults: str
    files: list[FileEntry] = field(default_factory=list)
    warnings: list[str] = field(default_factory=list)
    effective: dict[str, Any] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        return {
            "robot": {
                "class": self.robot.robot_class,
                "subclass": self.robot.subclass,
                "name": self.robot.name,
                "file_stem": self.file_stem,
                "known_subclass": self.known_subclass,
                "defaults": self.defaults,
                "params_dir": self.params_dir,
            },
            "files": [f.to_dict() for f in self.files],
            "warnings": list(self.warnings),
            "effective": _jsonable(self.effective),
        }


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items() if k != "kind"}
    if isinstance(value, list):
        return [_jsonable(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    return value


def _listing(directory: Path) -> list[str]:
    try:
        return os.listdir(directory)
    except FileNotFoundError:
        raise LookupFailed(f"params directory {directory} does not exist") from None
    except NotADirectoryError:
        raise LookupFailed(f"params directory {directory} is not a directory") from None
    except OSError as exc:
        raise LookupFailed(
            f"cannot list params directory {directory}: {exc.strerror or exc}"
        ) from exc


def _both_forms(names: set[str], stem: str, role: str) -> list[str]:
    """A warning when ``stem.yaml`` and ``stem.p`` both exist (p2cfg reads the YAML, ARIA the .p)."""
    from p2cfg.text import safe

    if stem + ".yaml" in names and stem + ".p" in names:
        return [
            f"both {safe(stem)}.yaml and {safe(stem)}.p are in the params directory: p2cfg uses the "
            f"{role} file {safe(stem)}.yaml, ARIA would load {safe(stem)}.p; keep one (p2cfg aria "
            "export/import converts between them)"
        ]
    return []


def _find(directory: Path, names: set[str], lower_names: dict[str, str], stem: str, *, fold: bool):
    """(file name, how) for ``stem`` in the listing: exact .yaml, exact .p, then case-folded."""
    for ext in (".yaml", ".p"):
        if stem + ext in names:
            return stem + ext, "exact"
    if fold:
        for ext in (".yaml", ".p"):
            hit = lower_names.get(ascii_lower(stem + ext))
            if hit is not None:
                return hit, "folded"
    return None, None


def _read(
    path: Path, fmt: str, *, name: str | None, defaults_dir: str | os.PathLike[str] | None = None
) -> tuple[dict[str, Any], list[str], list[int]]:
    """A file's parameter set, its warnings and (for .p) keys above the first section."""
    if fmt == "yaml":
        from p2cfg.params.io import load_param_file_shared

        return load_param_file_shared(path), [], []
    from p2cfg.params.aria import read_p

    res = read_p(path, name=name, defaults_dir=defaults_dir)
    return res.data, res.warnings, res.keys_before_section


def _suggestions(sub: str, stems: list[str]) -> str:
    pool = sorted(set(BUILTIN_SUBTYPES) | {ascii_lower(s) for s in stems})
    close = difflib.get_close_matches(sub, pool, n=3, cutoff=0.6)
    return f"; did you mean {', '.join(close)}?" if close else ""


@dataclass
class _Listing:
    """The names in a params directory, exact and case-folded."""

    directory: Path
    names: set[str]
    lower: dict[str, str]

    def find(self, stem: str, *, fold: bool) -> tuple[str | None, str | None]:
        return _find(self.directory, self.names, self.lower, stem, fold=fold)

    def stems(self) -> list[str]:
        return [Path(e).stem for e in self.names]


def _scan(directory: Path) -> _Listing:
    entries = _listing(directory)
    lower: dict[str, str] = {}
    for e in sorted(entries):
        lower.setdefault(ascii_lower(e), e)
    return _Listing(directory, set(entries), lower)


@dataclass
class Located:
    """The files ARIA would load for a robot, before any is read (see :func:`locate`)."""

    robot: RobotId
    params_dir: Path
    #: the subtype lower-cased and cut as ARIA does, and the file stem it looks for
    subtype: str
    file_stem: str
    files: list[FileEntry]
    warnings: list[str]


def locate(
    robot_class: str | None,
    subclass: str,
    name: str | None = None,
    params_dir: str | os.PathLike[str] | None = None,
) -> Located:
    """Which files ARIA would load for a robot, and what it finds odd about them, read from
    the directory listing alone (no file is opened).  Raises LookupFailed as :func:`lookup`.
    """
    from p2cfg.params.names import check_name
    from p2cfg.resources import params_dir as resolve_dir

    pdir = resolve_dir(params_dir)
    if not subclass:
        raise LookupFailed(
            "the robot reports no subclass (subtype), so no parameter file can be chosen"
        )
    sub = ascii_lower(subclass[:MAX_SUBTYPE])
    check_name(sub, what="subclass")
    stem = FILE_ALIASES.get(sub, sub)
    listing = _scan(pdir)
    warnings: list[str] = []
    files = [_subclass_entry(listing, subclass, stem, warnings)]
    if name is not None:
        entry = _name_entry(listing, name, stem, warnings)
        if entry is not None:
            files.append(entry)
    return Located(RobotId(robot_class, subclass, name), pdir, sub, stem, files, warnings)


def lookup(
    robot_class: str | None,
    subclass: str,
    name: str | None = None,
    params_dir: str | os.PathLike[str] | None = None,
    *,
    defaults_dir: str | os.PathLike[str] | None = None,
) -> LookupResult:
    """Resolve the files and effective parameters for a robot (see the module docstring).

    ``params_dir``: explicit directory, else ``$P2CFG_PARAMS``, else the shipped one.
    ``defaults_dir``: where the built-in defaults (type files) are read from; the
    shipped params directory unless given (tests).
    """
    found = locate(robot_class, subclass, name, params_dir)
    warnings = found.warnings
    defaults, defaults_src = _defaults(found.subtype, found.file_stem, defaults_dir, warnings)
    effective = _apply_files(defaults, found.files, name, warnings, defaults_dir)
    _class_warning(robot_class, effective, warnings)
    effective["kind"] = KIND_TYPE
    return LookupResult(
        robot=found.robot,
        params_dir=str(found.params_dir),
        file_stem=found.file_stem,
        known_subclass=found.subtype in BUILTIN_SUBTYPES,
        defaults=defaults_src,
        files=found.files,
        warnings=warnings,
        effective=effective,
    )


def _subclass_entry(listing: _Listing, subclass: str, stem: str, warnings: list[str]) -> FileEntry:
    """The subclass file ARIA loads (or its absence); an unknown subclass without one fails."""
    from p2cfg.params.names import safe_join
    from p2cfg.text import safe

    sub = ascii_lower(subclass[:MAX_SUBTYPE])
    pdir = listing.directory
    fname, how = listing.find(stem, fold=True)
    warnings += _both_forms(listing.names, stem, "subclass")
    if fname is None:
        if sub not in BUILTIN_SUBTYPES:
            raise LookupFailed(
                f"unknown subclass '{safe(subclass)}': ARIA has no built-in defaults for it and there is no "
                f"{stem}.yaml or {stem}.p in {pdir}{_suggestions(sub, listing.stems())}",
                hint="check the subclass, or add a type file for it to the params directory",
            )
        reason = f"no file for subclass {sub!r}; ARIA finds no params/{stem}.p and uses its built-in defaults"
        return FileEntry("subclass", str(pdir / f"{stem}.yaml"), False, reason)
    fmt = "yaml" if fname.endswith(".yaml") else "aria"
    if how == "exact":
        reason = f"ARIA loads params/{stem}.p for subclass '{safe(subclass)}' (lower-cased, as ARIA does)"
        if sub in FILE_ALIASES:
            reason = f"ARIA reads params/{stem}.p for subclass {sub!r} (its one special case)"
    else:
        reason = (
            f"found by a case-insensitive match; ARIA looks for params/{stem}.p and, on a case-sensitive "
            "filesystem (Linux), does not find this file"
        )
        warnings.append(
            f"{fname}: ARIA looks for params/{stem}.p (lower-cased); on Linux it would not find "
            f"{Path(fname).stem}.p and would use its built-in defaults instead (identical unless the file was edited)"
        )
    return FileEntry("subclass", str(safe_join(pdir, fname)), True, reason, fmt)


def _name_entry(listing: _Listing, name: str, stem: str, warnings: list[str]) -> FileEntry | None:
    """The robot-name file ARIA loads on top of the subclass file (or its absence)."""
    from p2cfg.params.names import check_name, safe_join
    from p2cfg.text import safe

    if name == "":
        warnings.append(
            "the robot reports an empty name; ARIA would try params/.p, p2cfg reads no name file"
        )
        return None
    check_name(name)
    pdir = listing.directory
    nfile, _ = listing.find(name, fold=False)
    warnings += _both_forms(listing.names, name, "name")
    if nfile is not None:
        entry = FileEntry(
            "name",
            str(safe_join(pdir, nfile)),
            True,
            f"ARIA loads params/{safe(name)}.p for robot name '{safe(name)}' (exact case) on top of the subclass",
            "yaml" if nfile.endswith(".yaml") else "aria",
        )
    else:
        reason = f"no file for robot name '{safe(name)}'; ARIA tries params/{safe(name)}.p (exact case)"
        folded = listing.lower.get(ascii_lower(name + ".yaml")) or listing.lower.get(
            ascii_lower(name + ".p")
        )
        if folded:
            reason += f"; {folded} differs only in case and is not used"
        entry = FileEntry("name", str(pdir / f"{name}.yaml"), False, reason)
    if ascii_lower(name) in BUILTIN_SUBTYPES or name == stem:
        warnings.append(
            f"the robot's name '{safe(name)}' is also a subclass name, so its name file is a type file"
        )
    return entry


def _defaults(
    sub: str, stem: str, defaults_dir: str | os.PathLike[str] | None, warnings: list[str]
) -> tuple[dict[str, Any], str]:
    """The built-in defaults ARIA starts from for ``sub``, and where p2cfg read them."""
    known = sub in BUILTIN_SUBTYPES
    dstem = BUILTIN_SUBTYPES.get(sub)
    if dstem is None:
        if known:
            warnings.append(
                f"ARIA has built-in defaults for {sub!r} that p2cfg does not know; showing ARIA's generic defaults"
            )
        else:
            warnings.append(
                f"subclass {sub!r} is not one ARIA knows: it applies {stem}.p on top of its generic defaults"
            )
        return generic_defaults(), "generic"
    try:
        defaults, source = builtin_defaults(sub, defaults_dir)
    except ParamFileError as exc:
        raise LookupFailed(f"cannot read the built-in defaults for {sub!r}: {exc}") from exc
    if dstem != stem and sub not in FILE_ALIASES and ascii_lower(dstem) != sub:
        warnings.append(
            f"ARIA uses the built-in defaults of {dstem} for subclass {sub!r}; there is no {sub}.p"
        )
    return defaults, source


def _apply_files(
    defaults: dict[str, Any],
    files: list[FileEntry],
    name: str | None,
    warnings: list[str],
    defaults_dir: str | os.PathLike[str] | None,
) -> dict[str, Any]:
    """The defaults with each existing file merged on, as ARIA applies them in turn."""
    effective = dict(defaults)
    flags = _defaults_flags(defaults)
    layers_with_flags = 0
    for entry in files:
        if not entry.exists:
            continue
        data, file_warnings, above = _read(
            Path(entry.path), entry.format or "yaml", name=name, defaults_dir=defaults_dir
        )
        warnings.extend(file_warnings)
        base = Path(entry.path).name
        warnings.extend(_layer_warnings(entry, data, above, name, first_file=files[0].exists))
        effective, notes = merge(effective, data)
        layers_with_flags += _apply_flag_bug(flags, data)
        warnings.extend(f"{base}: {n}" for n in notes)
    if layers_with_flags:
        _sonar_flag_bug(effective, flags, warnings)
    return effective


def _layer_warnings(
    entry: FileEntry, data: dict[str, Any], above: list[int], name: str | None, *, first_file: bool
) -> list[str]:
    """What ARIA does differently with one file than its values say."""
    from p2cfg.text import safe

    out: list[str] = []
    base = Path(entry.path).name
    # ArConfig rejects sectionless keys only in a file after the first one it
    # parsed; without a subclass file the name file is that first file
    if entry.role == "name" and above and first_file:
        lines = ", ".join(map(str, above[:5]))
        out.append(
            f"{base}: keys above the first Section line (line {lines}) are errors for ARIA in a name file: "
            "it ignores them and reports the file as not loaded"
        )
    kind = data.get("kind")
    if entry.role == "subclass" and kind == KIND_NAME:
        out.append(f"{base}: is a robot-name file but is used as the subclass file")
    if entry.role == "name" and kind == KIND_NAME and data.get("name") not in (None, name):
        out.append(
            f"{base}: says name '{safe(str(data.get('name')))}', but is read for robot '{safe(name or '')}'"
        )
    mv = data.get("Movement control parameters")
    if isinstance(mv, dict):
        for dead, live in DEAD_KEYS.items():
            if mv.get(dead) not in (None, 0):
                out.append(f"{base}: ARIA ignores {dead} {mv[dead]} from files; it uses {live} instead")
    return out


def _class_warning(robot_class: str | None, effective: dict[str, Any], warnings: list[str]) -> None:
    from p2cfg.text import safe

    gen = effective.get("General settings", {})
    if robot_class and isinstance(gen, dict) and gen.get("Class") not in (None, robot_class):
        warnings.append(
            f"the robot's class is '{safe(robot_class)}' but the parameters say Class '{safe(str(gen.get('Class')))}'; "
            "ARIA does not use the class to choose files"
        )


def _mtx_units(data: dict[str, Any]) -> list[dict[str, Any]]:
    sec = data.get("Sonar parameters")
    units = sec.get("SonarUnit") if isinstance(sec, dict) else None
    return sorted(
        (u for u in units or () if isinstance(u, dict) and "useForAutonomousDriving" in u
         and isinstance(u.get("index"), int)),
        key=lambda u: u["index"],
    )


def _defaults_flags(defaults: dict[str, Any]) -> dict[int, bool]:
    """The autonomous-driving flags of the built-in defaults (set without the bug)."""
    return {u["index"]: bool(u["useForAutonomousDriving"]) for u in _mtx_units(defaults)}


def _apply_flag_bug(flags: dict[int, bool], data: dict[str, Any]) -> int:
    """Apply one file's MTX SonarUnit lines to ``flags`` as ARIA's parser does.

    Each MTX line first sets its own unit's flag to true, then stores the line's
    flag under unit ``getArgBool(number)``: 1 for unit 1, 0 for every other unit.
    Lines are taken in unit order (the order p2cfg writes them).  Returns 1 if the
    file had MTX lines, else 0.
    """
    units = _mtx_units(data)
    for u in units:
        flags[u["index"]] = True
        flags[1 if u["index"] == 1 else 0] = bool(u["useForAutonomousDriving"])
    return 1 if units else 0


def _sonar_flag_bug(effective: dict[str, Any], flags: dict[int, bool], warnings: list[str]) -> None:
    """Warn where ARIA's MTX SonarUnit flag bug makes its flags differ from the files'."""
    wanted = {u["index"]: bool(u["useForAutonomousDriving"]) for u in _mtx_units(effective)}
    diff = [i for i in sorted(wanted) if flags.get(i, wanted[i]) != wanted[i]]
    if diff:
        units_txt = ", ".join(f"unit {i} gets {str(flags[i]).lower()}" for i in diff)
        warnings.append(
            "ARIA stores each MTX SonarUnit's autonomous-driving flag under unit 0 (unit 1 for unit 1) "
            "instead of its own number, and sets the unit's own flag to true (a bug), so with these "
            f"values {units_txt}"
        )
