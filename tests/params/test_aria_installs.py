"""Real ARIA installs and lab files: older releases' directories, per-robot files as labs write them.

"What ARIA loads" is written out by hand below from ARIA's reader rules
(docs of ArFileParser / ArConfig / ArRobotParams in the reference spec), not
taken from p2cfg's output.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.errors import ParamFileError
from p2cfg.params.aria import read_p, strtod_prefix, write_p
from p2cfg.params.io import load_param_file
from p2cfg.params.lookup import lookup
from p2cfg.params.model import load_catalog, schema_errors

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "params"
LAB = REPO / "tests" / "data" / "aria" / "lab"
#: the keys ARIA added after 2.9.1 (in every PTZ and Video section)
LATER_KEYS = re.compile(r"(PTZ|Video)(Username|Password)\b")


def run(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def _stderr(result) -> str:
    try:
        return result.stderr
    except ValueError:  # click < 8.2 with mixed output
        return result.output


@pytest.fixture(scope="module")
def old_release_dir(tmp_path_factory) -> Path:
    """A 2.9.0/2.9.1-era params directory: the 48 files without the keys added later."""
    d = tmp_path_factory.mktemp("aria-2.9.1") / "params"
    d.mkdir()
    for y in sorted(SHIPPED.glob("*.yaml")):
        lines = write_p(load_param_file(y)).splitlines(keepends=True)
        kept = [line for line in lines if not LATER_KEYS.match(line)]
        assert len(lines) - len(kept) == 32, y
        (d / f"{y.stem}.p").write_text("".join(kept), encoding="ascii")
    return d


def _present_keys(path: Path) -> set[tuple[str, str]]:
    """(section, key) of every line ARIA applies: a known key under its own known section.

    A scanner of its own (not p2cfg's reader): comments cut at ';' or '#', 'Section'
    lines matched case-insensitively, keys matched case-insensitively; wrapped comment
    text without ';' is not a key, as it names none.
    """
    cat = load_catalog()
    found: set[tuple[str, str]] = set()
    section = None
    for raw in path.read_text(encoding="latin-1").splitlines():
        code = re.split("[;#]", raw, maxsplit=1)[0].split()
        if not code:
            continue
        if code[0].lower() == "section":
            section = cat.section(" ".join(code[1:]))
            continue
        info = section.by_lower.get(code[0].lower()) if section is not None else None
        if info is not None and (len(code) > 1 or info.aria_type in ("STRING", "CPPSTRING")):
            found.add((section.name, info.key))
    return found


# -- 1. older releases' directories ---------------------------------------------------


def test_an_older_release_directory_imports_as_type_files(old_release_dir, tmp_path):
    r = run("aria", "import", str(old_release_dir), "--to", str(tmp_path))
    assert r.exit_code == 0, r.output
    assert r.stdout.splitlines() == [
        f"48 files imported into {tmp_path}: 48 robot-type (48 written, 0 unchanged, 0 failed)",
        "warnings (48):",
        "  48  type files lack keys (ARIA's built-in defaults apply)",
    ]
    assert _stderr(r) == "(p2cfg -v aria ... lists every file and its warnings)\n"
    # the keys the old files lack take ARIA's built-in defaults: the shipped files come back
    for y in sorted(SHIPPED.glob("*.yaml")):
        assert (tmp_path / y.name).read_bytes() == y.read_bytes(), y.name
    # -v: every file and its warnings, then the summary
    r = run("-v", "aria", "import", str(old_release_dir), "--to", str(tmp_path))
    assert r.exit_code == 0
    out = r.stdout.splitlines()
    assert out[:2] == [
        f"unchanged: {tmp_path}/amigo-sh-tim3xx.yaml (robot-type)",
        f"unchanged: {tmp_path}/amigo-sh.yaml (robot-type)",
    ]
    assert len(out) == 48 + 3
    warnings = [line for line in _stderr(r).splitlines() if line.startswith("warning: ")]
    assert len(warnings) == 48  # one per file, not one per key
    assert warnings[-1] == (
        f"warning: {old_release_dir}/wheelchair-sh.p: a robot-type file without 32 key(s) ARIA "
        "registers (PTZ 1 parameters/PTZUsername, PTZ 1 parameters/PTZPassword, PTZ 2 "
        "parameters/PTZUsername, PTZ 2 parameters/PTZPassword, PTZ 3 parameters/PTZUsername, PTZ 3 "
        "parameters/PTZPassword, ... (32 in all)); ARIA keeps its built-in defaults for "
        "'wheelchair-sh' for them, and so does p2cfg"
    )


def test_every_present_key_is_in_the_yaml(old_release_dir, aria_data):
    files = sorted(old_release_dir.glob("*.p")) + sorted(LAB.glob("*.p"))
    files += [aria_data / "hand-edited.p", aria_data / "old-layout.p"]
    for f in files:
        data = read_p(f).data
        for section, key in _present_keys(f):
            assert key in data.get(section, {}), (f.name, section, key)


def test_every_present_key_of_the_shipped_files_is_in_the_yaml(shipped_p_files):
    for f in shipped_p_files:
        data = read_p(f).data
        keys = _present_keys(f)
        assert len(keys) >= 294, f.name
        for section, key in keys:
            assert key in data[section], (f.name, section, key)


def test_mtx_type_file_keeps_its_sonar_count(old_release_dir):
    # pioneer-lx.p of an older release: 'SonarNum 4' and four MTX lines
    r = read_p(old_release_dir / "pioneer-lx.p")
    assert r.data["kind"] == "robot-type"
    assert r.data["Sonar parameters"]["SonarNum"] == 4
    # a name file's SonarNum stays too (ARIA reads the export the same way: SonarNum first)
    text = "Section Sonar parameters\nSonarNum 4\nSonarUnit 0 331 61 10 1 1 0 600 400 1\n"
    r = read_p(text.encode(), path="Rover.p")
    assert r.data["kind"] == "robot-name"
    assert r.data["Sonar parameters"]["SonarNum"] == 4
    again = read_p(write_p(r.data).encode(), path="Rover.p")
    assert again.data == r.data


@pytest.mark.parametrize(
    "stem, text, kind",
    [
        # a hand-tuned type file without ConfigVersion: the stem is a subclass ARIA knows
        ("p3dx", "Section General settings\nClass Pioneer\nSubclass p3dx\nRobotRadius 260\n", "robot-type"),
        ("researchPB", "Section General settings\nRobotRadius 260\n", "robot-type"),
        # the stem equals the file's own Subclass, lower-cased as ARIA does
        ("labbot", "Section General settings\nSubclass LabBot\n", "robot-type"),
        # a complete-looking file under a robot's name is that robot's file
        ("Rover", "Section General settings\nSubclass p3dx-sh\nRobotRadius 260\n", "robot-name"),
        ("blue", "Section General settings\nRobotRadius 260\n", "robot-name"),
    ],
)
def test_kind_by_stem_and_subclass(stem, text, kind):
    r = read_p(text.encode(), path=f"{stem}.p")
    assert r.data["kind"] == kind
    if kind == "robot-type":
        # ARIA's generic defaults leave DiffConvFactor unset: such a file cannot validate
        assert schema_errors(r.data) == ([] if stem != "labbot" else [
            "Conversion factors: 'DiffConvFactor' is a required property"])
        assert sum(getattr(w, "kind", "") == "defaults" for w in r.warnings) == 1
    else:
        assert r.data["name"] == stem


def test_kind_option_still_overrides(tmp_path):
    r = run("aria", "import", str(LAB / "p3dx.p"), "--to", str(tmp_path), "--kind", "robot-name")
    assert r.exit_code == 0
    assert r.stdout == f"written: {tmp_path}/p3dx.yaml (robot-name)\n"
    data = load_param_file(tmp_path / "p3dx.yaml")
    assert data["General settings"] == {
        "Class": "Pioneer", "Subclass": "p3dx", "RobotRadius": 265.0, "RobotWidth": 430.0,
        "RobotLength": 520.0, "MaxVelocity": 1500,
    }


# -- 2. lab files, as they are ------------------------------------------------------


def _defaults(stem: str) -> dict:
    return load_param_file(SHIPPED / f"{stem}.yaml")


def test_lab_type_file(tmp_path):
    # '#' and ';' lines before ConfigVersion, a key above the first Section, tabs and
    # trailing spaces, 425-style and 425.00000-style numbers, 8 of 16 SonarUnit lines,
    # an obsolete key, a LaserIncrement ARIA does not compute
    r = read_p(LAB / "p3dx.p")
    want = _defaults("p3dx")
    want["General settings"].update(RobotRadius=265.0, RobotWidth=430.0, RobotLength=520.0,
                                    MaxVelocity=1500)
    want["Conversion factors"]["DistConvFactor"] = 0.485
    want["Laser parameters"].update(
        LaserAutoConnect=True, LaserType="urg2.0", LaserPortType="serial", LaserPort="/dev/ttyACM0",
        LaserX=160, LaserStartDegrees="-120", LaserEndDegrees="120", LaserIncrement="360/1024",
    )
    assert r.data == want  # SonarNum 16 and the built-in SonarUnit 8-15 included
    assert r.config_version == "2.0"
    assert [(w.kind, w.split(": ", 1)[0]) for w in r.warnings] == [
        ("before-section", f"{LAB}/p3dx.p:4"),
        ("obsolete-key", f"{LAB}/p3dx.p:29"),
        ("number-text", f"{LAB}/p3dx.p:37"),
        ("defaults", f"{LAB}/p3dx.p"),
        ("defaults", f"{LAB}/p3dx.p"),
    ]
    assert "gets 360;" in r.warnings[2]
    assert "SonarUnit 8-15 not in the file" in r.warnings[4]
    assert schema_errors(r.data) == []


def test_lab_name_file():
    # no ConfigVersion, a stray comment first, a wrapped comment that lost its ';',
    # an obsolete key, tabs, a host:port laser address, trailing spaces
    r = read_p(LAB / "Rover.p")
    assert r.config_version is None
    assert r.data == {
        "kind": "robot-name",
        "name": "Rover",
        "General settings": {"RobotRadius": 270.0, "RobotWidth": 440.0},
        "GPS parameters": {"GPSType": "novatel"},
        "Sonar parameters": {
            "SonarNum": 16,
            "SonarUnit": [
                {"index": 0, "x": 70, "y": 136, "th": 90},
                {"index": 7, "x": 70, "y": -136, "th": -90},
            ],
        },
        "Laser parameters": {
            "LaserAutoConnect": True, "LaserX": 55, "LaserType": "lms1xx",
            "LaserPortType": "tcp", "LaserPort": "192.168.0.1:8102",
        },
    }
    assert [(w.kind, w.split(": ", 1)[0]) for w in r.warnings] == [
        ("ignored-text", f"{LAB}/Rover.p:6"),
        ("obsolete-key", f"{LAB}/Rover.p:10"),
    ]
    assert schema_errors(r.data) == []


def test_lab_file_for_a_subclass_aria_does_not_know():
    r = read_p(LAB / "labbot.p")
    assert r.data["kind"] == "robot-type"
    gen = r.data["General settings"]
    assert (gen["Subclass"], gen["RobotRadius"], gen["RobotWidth"], gen["RobotLength"]) == (
        "labbot", 300.0, 500.0, 600.0)
    assert gen["MaxVelocity"] == 0  # ARIA's generic default
    assert r.data["Sonar parameters"]["SonarNum"] == 16
    assert len(r.data["Sonar parameters"]["SonarUnit"]) == 8
    assert [w.kind for w in r.warnings] == ["defaults", "sonar"]
    assert "places sonar 8-15: ARIA puts them at x 0, y 0, th 0" in r.warnings[1]


@pytest.mark.parametrize("name", ["p3dx.p", "Rover.p", "labbot.p"])
def test_lab_export_loads_with_the_same_values(name):
    first = read_p(LAB / name)
    if name == "labbot.p":
        # ARIA leaves DiffConvFactor unset for a subclass it does not know: the file does
        # not validate and export refuses it until the user gives the value
        with pytest.raises(ParamFileError, match="DiffConvFactor' is a required property"):
            write_p(first.data)
        first.data["Conversion factors"]["DiffConvFactor"] = 0.0056
    exported = write_p(first.data)
    again = read_p(exported.encode("ascii"), path=name)
    assert again.data == first.data
    # the export holds every key of the import: nothing left to ARIA's defaults
    assert not [w for w in again.warnings if "key(s) ARIA registers" in w]


def test_lab_directory_as_a_lookup_sees_it(tmp_path):
    d = tmp_path / "params"
    d.mkdir()
    for f in ("p3dx.p", "Rover.p"):
        (d / f).write_bytes((LAB / f).read_bytes())
    r = lookup("Pioneer", "p3dx", "Rover", params_dir=d)
    eff = r.effective
    assert eff["General settings"]["RobotRadius"] == 270.0  # Rover over p3dx.p
    assert eff["General settings"]["RobotLength"] == 520.0  # p3dx.p
    assert eff["Laser parameters"]["LaserPort"] == "192.168.0.1:8102"
    units = {u["index"]: u for u in eff["Sonar parameters"]["SonarUnit"]}
    assert sorted(units) == list(range(16))
    assert (units[0]["x"], units[9]["x"]) == (70, -203)  # Rover, then the built-in entry


def test_lab_directory_summary_json(tmp_path):
    import json

    r = run("aria", "import", str(LAB), "--to", str(tmp_path), "-o", "json")
    assert r.exit_code == 0
    d = json.loads(r.stdout)
    assert d["ok"] is True
    assert d["summary"] == {
        "files": 3,
        "kinds": {"robot-type": 2, "robot-name": 1},
        "written": 3,
        "unchanged": 0,
        "failed": 0,
        "warnings": {"defaults": 3, "obsolete-key": 2, "before-section": 1, "ignored-text": 1,
                     "number-text": 1, "sonar": 1, "validate": 1},
    }


def test_directory_export_summary_with_a_file_that_does_not_validate(tmp_path):
    y, p = tmp_path / "y", tmp_path / "p"
    y.mkdir()
    p.mkdir()
    assert run("aria", "import", str(LAB), "--to", str(y)).exit_code == 0
    r = run("aria", "export", str(y), "--to", str(p))
    assert r.exit_code == 1
    assert r.stdout.splitlines() == [
        f"3 files exported into {p}: 1 robot-type, 1 robot-name (2 written, 0 unchanged, 1 failed)"
    ]
    assert _stderr(r).splitlines()[0].startswith(
        f"p2cfg: error: {y}/labbot.yaml: not a valid parameter set: Conversion factors: "
        "'DiffConvFactor' is a required property"
    )
    # what was exported loads in ARIA's reader with the values imported
    for stem in ("p3dx", "Rover"):
        assert read_p(p / f"{stem}.p").data == load_param_file(y / f"{stem}.yaml")


def test_empty_directory_is_a_clear_error(tmp_path):
    (tmp_path / "empty").mkdir()
    r = run("aria", "import", str(tmp_path / "empty"), "--to", str(tmp_path))
    assert r.exit_code == 1
    assert _stderr(r) == f"p2cfg: error: {tmp_path}/empty: no .p files in this directory\n"


@pytest.mark.parametrize(
    "text, prefix",
    [("360/1024", "360"), ("0.5deg", "0.5"), ("-120", "-120"), ("1e2x", "1e2"), (".5", ".5"),
     ("abc", ""), ("", ""), ("0x1p3", "0x1p3"), ("inf", "inf"), ("1.0", "1.0"), ("+7,5", "+7")],
)
def test_strtod_prefix(text, prefix):
    assert strtod_prefix(text) == prefix
