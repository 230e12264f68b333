"""Record what p2cfg prints and writes for a fixed corpus, to prove a refactoring changed nothing.

Usage (from the repository, with the venv's python):

    python tools/same_outputs.py OUT_DIR [--aria-dir DIR]
    diff -r OUT_BEFORE OUT_AFTER        # empty when nothing changed

Runs, in process through the CLI (click's runner, stdout and stderr apart) and
through the library API:

* ``aria import`` of every ARIA ``.p`` file (``--aria-dir``, default
  /work/shared/aria-params, skipped when absent) and of the test fixtures, one
  by one in text and ``-o json``, as a batch, again (unchanged), then
  ``aria export`` of what was imported and of ``params/*.yaml``, and the round
  trip (export, import again); ``read_p``/``write_p``/``convert_all`` through
  the API;
* ``fleet init|status|pull|audit|push`` over ``sim://`` robots, text and JSON,
  and the same through ``p2cfg.fleet``;
* ``calibrate`` on the simulator (virtual clock, fixed measurements), text and
  ``-o json``, and ``p2cfg.calibrate_robot``;
* ``params show|show --effective|diff|get|set`` and ``p2cfg.load_params``;
* ``command`` (replies as text and JSON, ``--expect``, ``--sips``) and ``console`` on the simulator.

Each case records its exit code, stdout, stderr and every file under the work
directory afterwards, in OUT_DIR/<case>.txt.  The work directory is always
OUT_DIR/work (removed at the end: the case files hold its files, masked), so the
paths printed are the same from run to run; OUT_DIR, the
repository's path, timestamps and durations are masked (so a checkout of
another commit, run with ``PYTHONPATH=CHECKOUT python CHECKOUT/tools/...``,
compares too).  Not a test: a tool for before/after comparisons.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import sys
from pathlib import Path
from typing import Any

REPO = Path(__file__).resolve().parents[1]
DATES = re.compile(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d(?:\.\d+)?(?:Z|[+-]\d\d:?\d\d)?")
SECONDS = re.compile(r"\b\d+(?:\.\d+)? ?(?:s|ms)\b")
DURATION = re.compile(r'"(elapsed|seconds|duration|took)(_s)?": [0-9.e-]+')


OUT = ["<unset>"]


def mask(text: str) -> str:
    text = text.replace(OUT[0], "<OUT>").replace(str(REPO), "<REPO>")
    text = DATES.sub("<DATE>", text)
    text = DURATION.sub(r'"\1\2": <T>', text)
    return SECONDS.sub("<T>", text)


class Recorder:
    def __init__(self, out: Path) -> None:
        self.out = out
        self.work = out / "work"
        self.n = 0
        #: what a snapshot lists (a section's own directory)
        self.root = self.work

    def snapshot(self) -> list[str]:
        lines: list[str] = []
        for p in sorted(self.root.rglob("*")):
            if p.is_file():
                rel = p.relative_to(self.root)
                data = p.read_bytes()
                try:
                    body = mask(data.decode("utf-8"))
                except UnicodeDecodeError:
                    body = repr(data)
                lines.append(f"--- file {rel} ({len(data)} bytes)\n{body}")
        return lines

    def save(self, name: str, parts: list[str], files: bool = True) -> None:
        self.n += 1
        text = "\n".join(parts)
        if files:
            text += "\n" + "\n".join(self.snapshot())
        (self.out / f"{self.n:04d}-{name}.txt").write_text(text, encoding="utf-8")

    def cli(self, name: str, args: list[str], stdin: str | None = None, files: bool = True) -> None:
        from click.testing import CliRunner

        from p2cfg.cli import cli

        result = CliRunner().invoke(cli, args, input=stdin)
        parts = [mask(f"$ p2cfg {' '.join(args)}"), f"exit {result.exit_code}",
                 "--- stdout", mask(result.stdout), "--- stderr", mask(result.stderr)]
        if result.exception is not None and not isinstance(result.exception, SystemExit):
            parts.append(f"--- exception {type(result.exception).__name__}: {result.exception}")
        self.save(name, parts, files)

    def api(self, name: str, fn: Any, files: bool = True) -> None:
        from p2cfg.errors import P2cfgError

        try:
            value = fn()
            shown = json.dumps(value, indent=1, sort_keys=True, default=repr)
        except (P2cfgError, ValueError, TypeError) as exc:
            shown = f"raised {type(exc).__name__}: {exc} | hint={getattr(exc, 'hint', None)!r}"
        self.save(name, [f"api {name}", mask(shown)], files)


def _safe(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.+-]", "_", name)


def aria_cases(rec: Recorder, aria_dir: Path | None) -> None:
    w = rec.work
    sources: list[Path] = []
    if aria_dir is not None and aria_dir.is_dir():
        shutil.copytree(aria_dir, w / "shared", dirs_exist_ok=True)
        sources += sorted((w / "shared").glob("*.p"))
    for sub in ("tests/data/aria", "tests/data/aria/lab", "tests/data/hostile/files/aria"):
        d = w / "fixtures" / sub.replace("/", "_")
        d.mkdir(parents=True, exist_ok=True)
        for p in sorted((REPO / sub).glob("*.p")):
            shutil.copy2(p, d / p.name)
        sources += sorted(d.glob("*.p"))
    shutil.copytree(REPO / "params", w / "yaml", dirs_exist_ok=True)
    os.chdir(w)
    for p in sources:
        rel = str(p.relative_to(w))
        tag = _safe(rel)
        rec.cli(f"import-{tag}", ["aria", "import", rel, "--to", "one"], files=False)
        rec.cli(f"import-json-{tag}", ["aria", "import", rel, "--to", "one", "-o", "json"], files=False)
        rec.cli(f"import-v-name-{tag}", ["-v", "aria", "import", rel, "--to", "named", "--kind",
                                         "robot-name", "-o", "json"], files=False)
        rec.api(f"read_p-{tag}", lambda p=p: _read(p), files=False)
    rec.save("after-single-imports", ["files"], files=True)
    for d in sorted({str(p.parent.relative_to(w)) for p in sources}):
        rec.cli(f"batch-{_safe(d)}", ["aria", "import", d, "--to", f"batch/{d}"], files=False)
        rec.cli(f"batch-v-json-{_safe(d)}", ["-v", "aria", "import", d, "--to", f"batch/{d}",
                                             "-o", "json"], files=False)
    rec.cli("export-one", ["aria", "export", "one", "--to", "exported"], files=False)
    rec.cli("export-one-json", ["-v", "aria", "export", "one", "--to", "exported", "-o", "json"],
            files=False)
    rec.cli("export-params", ["-v", "aria", "export", "yaml", "--to", "exported-params"], files=False)
    rec.cli("roundtrip-import", ["-v", "aria", "import", "exported", "--to", "round", "-o", "json"],
            files=False)
    rec.cli("roundtrip-export", ["aria", "export", "round", "--to", "round-p"], files=False)
    rec.cli("export-missing", ["aria", "export", "nope.yaml", "--to", "x", "-o", "json"], files=False)
    rec.cli("import-empty-dir", ["aria", "import", "exported-params", "--to", "x"], files=False)
    (w / "clash").mkdir()
    (w / "clash/Rover.yaml").write_text("not what import writes\n")
    rec.cli("import-clash", ["aria", "import", "fixtures/tests_data_aria_lab/Rover.p", "--to", "clash"],
            files=False)
    rec.cli("import-clash-force", ["aria", "import", "fixtures/tests_data_aria_lab/Rover.p", "--to",
                                   "clash", "--force", "-o", "json"], files=False)
    rec.api("convert_all", lambda: _convert_all(w), files=False)
    rec.save("after-aria", ["files"], files=True)


def _read(p: Path) -> Any:
    from p2cfg.params import read_p, write_p

    r = read_p(p)
    out: dict[str, Any] = {"data": r.data, "warnings": [(str(n), getattr(n, "kind", None)) for n in r.warnings],
                           "complete": r.complete, "before": r.keys_before_section,
                           "version": r.config_version, "lost": r.lost_comment_lines,
                           "defaulted": r.defaulted, "code_lines": r.code_lines}
    from p2cfg.errors import P2cfgError

    try:
        out["written"] = write_p(r.data)
    except P2cfgError as exc:
        out["written"] = f"raised {exc}"
    out["written_unchecked"] = write_p(r.data, validate=False) if r.data.get("kind") else None
    return out


def _convert_all(w: Path) -> Any:
    from p2cfg.params.aria import convert_all, expand_sources, export_file, import_file

    files, batch = expand_sources([str(w / "yaml")], ".yaml")
    b = convert_all(export_file, files, str(w / "api-export"))
    files2, _ = expand_sources([str(w / "api-export")], ".p")
    b2 = convert_all(import_file, files2, str(w / "api-import"))
    return {"batch": batch, "summary": b.summary(), "lines": b.summary_lines(),
            "summary2": b2.summary(), "lines2": b2.summary_lines(),
            "items": [(s, repr(c)) for s, c in b2.items]}


FLEET = """kind: fleet
defaults:
  timeout: 5
robots:
  - name: Rover
    port: "sim://p3dx-sh?name=Rover&pace=0"
  - name: Atlas
    port: "sim://p3at-sh?name=Atlas&pace=0"
  - name: Other
    port: "sim://p3dx-sh?name=NotOther&pace=0"
  - name: Sim
    port: "sim://p3dx-sh?pace=0"
  - name: Quiet
    port: "sim://p3dx-sh?fault=silent&clock=virtual&name=Quiet"
"""


def fleet_cases(rec: Recorder) -> None:
    w = rec.work / "lab"
    w.mkdir()
    os.chdir(w)
    rec.root = w
    (w / "fleet.yaml").write_text(FLEET)
    ports = ["--port", "sim://p3dx-sh?name=Rover&pace=0", "--port", "sim://p3at-sh?name=Atlas&pace=0",
             "--port", "sim://amigo-sh?pace=0"]
    rec.cli("fleet-init", ["fleet", "init", "found.yaml", *ports, "-j", "1"])
    rec.cli("fleet-init-again", ["fleet", "init", "found.yaml", *ports, "-o", "json", "-j", "1"])
    rec.cli("fleet-init-force", ["fleet", "init", "found.yaml", *ports, "--force", "-o", "json", "-j", "1"])
    for f in ("fleet.yaml", "found.yaml"):
        for out in ("text", "json"):
            rec.cli(f"status-{f}-{out}", ["fleet", "status", f, "-o", out, "-j", "1"])
            rec.cli(f"audit-before-{f}-{out}", ["fleet", "audit", f, "-o", out, "-j", "1"])
            rec.cli(f"pull-{f}-{out}", ["fleet", "pull", f, "-o", out, "-j", "1"])
            rec.cli(f"audit-{f}-{out}", ["fleet", "audit", f, "-o", out, "-j", "1"])
            rec.cli(f"push-dry-{f}-{out}", ["fleet", "push", f, "--dry-run", "-o", out, "-j", "1"])
            rec.cli(f"push-{f}-{out}", ["fleet", "push", f, "--only", "Rover", "-o", out, "-j", "1"])
        rec.cli(f"audit-github-{f}", ["fleet", "audit", f, "-f", "github", "-j", "1"])
    img = w / "images"
    for p in sorted(img.glob("*.flash.yaml"))[:1]:
        p.write_text(p.read_text().replace("TicksMM: 128", "TicksMM: 131"))
    rec.cli("audit-drift", ["fleet", "audit", "found.yaml", "-o", "json", "-j", "1"])
    rec.cli("pull-force", ["fleet", "pull", "found.yaml", "--force", "-j", "1"])
    rec.cli("push-bad", ["fleet", "push", "found.yaml", "--only", "Nobody", "-j", "1"])
    rec.cli("status-missing", ["fleet", "status", "nope.yaml", "-o", "json"])

    def api(fn_name: str) -> Any:
        import p2cfg.fleet as fleet
        from p2cfg.fleet.ops import Settings

        return getattr(fleet, fn_name)(str(w / "found.yaml"), Settings(jobs=1)).as_dict()

    for fn in ("status", "audit"):
        rec.api(f"fleet-api-{fn}", lambda fn=fn: api(fn))
    from p2cfg.fleet.ops import check_init_args, expand_ports

    rec.api("expand_ports", lambda: expand_ports(["sim://p3dx-sh"], ["socket://127.0.0.1:9000-9003"]))
    rec.api("check_init_args", lambda: check_init_args([], [], None))


def params_cases(rec: Recorder) -> None:
    w = rec.work / "params"
    w.mkdir()
    os.chdir(w)
    rec.root = w
    shutil.copytree(REPO / "params", w / "types")
    shutil.copy2(REPO / "tests/data/aria/lab/Rover.p", w / "Rover.p")
    rec.cli("name-file", ["aria", "import", "Rover.p", "--to", "names", "--kind", "robot-name"], files=False)
    types = sorted(str(p.relative_to(w)) for p in (w / "types").glob("*.yaml"))
    for t in types[:12]:
        for out in ("text", "json"):
            rec.cli(f"show-{_safe(t)}-{out}", ["params", "show", t, "-o", out], files=False)
    pairs = list(zip(types, types[1:], strict=False))[:20]
    for a, b in pairs:
        for out in ("text", "json"):
            rec.cli(f"diff-{_safe(a)}-{_safe(b)}-{out}", ["params", "diff", a, b, "-o", out], files=False)
    for out in ("text", "json"):
        rec.cli(f"effective-{out}", ["params", "show", "--effective", "types/p3dx-sh.yaml",
                                     "names/Rover.yaml", "-o", out], files=False)
        rec.cli(f"effective-odd-{out}", ["params", "show", "--effective", "names/Rover.yaml",
                                         "types/p3dx-sh.yaml", "types/p3at-sh.yaml", "-o", out], files=False)
        rec.cli(f"get-{out}", ["params", "get", "types/p3dx-sh.yaml", "RobotRadius", "SonarUnit[3].x",
                               "-o", out], files=False)
        rec.cli(f"diff-name-{out}", ["params", "diff", "types/p3dx-sh.yaml", "names/Rover.yaml", "-o", out],
                files=False)
    rec.cli("set", ["params", "set", "types/p3dx-sh.yaml", "RobotRadius=251", "SonarUnit[3].x=77"])
    rec.cli("set-new", ["params", "set", "names/Rover.yaml", "MaxVelocity=900", "-o", "json"])
    rec.cli("set-bad", ["params", "set", "types/p3dx-sh.yaml", "RobotRadius=abc", "-o", "json"])

    def api() -> Any:
        import p2cfg

        ps = p2cfg.load_params(str(w / "types/p3dx-sh.yaml"), str(w / "names/Rover.yaml"))
        return {"params": dict(ps), "notes": getattr(ps, "notes", None)}

    rec.api("load_params", api)


def command_cases(rec: Recorder) -> None:
    w = rec.work / "command"
    w.mkdir()
    os.chdir(w)
    rec.root = w
    port = ["--port", "sim://p3dx-sh?clock=virtual&pace=0&name=Rover"]
    runs = [["CONFIG", "--expect", "CONFIG"], ["ENCODER", "1", "--expect", "ENCODER"],
            ["IOREQUEST", "1", "--expect", "IO"], ["--sips", "2", "PULSE"], ["SONAR", "0"],
            ["SETV", "500", "--expect", "0x20"], ["CONFIG", "--expect", "BOGUS"],
            ["CONFIG", "--expect", "SIP", "--sips", "1"], ["ENCODER", "1", "--expect", "240"]]
    for i, args in enumerate(runs):
        for out in ("text", "json"):
            rec.cli(f"command-{i}-{out}", [*port, "command", *args, "-o", out], files=False)
    rec.cli("console", [*port, "console", "--sip-interval", "0"],
            "CONFIG\nENCODER 1\nIOREQUEST 1\nhelp SONAR\nquit\n", files=False)


def calibrate_cases(rec: Recorder) -> None:
    w = rec.work / "cal"
    w.mkdir()
    os.chdir(w)
    rec.root = w
    v = "clock=virtual&pace=0"
    drifting = f"sim://p3dx-sh?{v}&wheel_scale=1.03&wheel_diff=0.01&track_scale=0.97"
    for out in ("text", "json"):
        o = ["-o", out]
        rec.cli(f"cal-3-{out}", ["--port", drifting, "calibrate", "drift", "ticks", "revcount",
                                 "--allow-motion", "--distance", "2000", *o], "-61\n2059\n382\n")
        rec.cli(f"cal-ticks-{out}", ["--port", f"sim://p3dx-sh?{v}", "calibrate", "ticks", "--allow-motion",
                                     "--distance", "1000", *o], "1010\n")
        rec.cli(f"cal-eof-{out}", ["--port", f"sim://p3dx-sh?{v}", "calibrate", "ticks", "--allow-motion",
                                   "--distance", "1000", *o], "")
        rec.cli(f"cal-check-turn-{out}", ["--port", f"sim://p3dx-sh?{v}", "calibrate", "check",
                                          "--allow-motion", "--turns", "1", *o])
        rec.cli(f"cal-check-{out}", ["--port", drifting, "calibrate", "check", "--allow-motion", *o])
        rec.cli(f"cal-stall-{out}", ["--port", f"sim://p3dx-sh?{v}&fault=stall:200", "calibrate", "ticks",
                                     "--allow-motion", *o], "")
        rec.cli(f"cal-nomotion-{out}", ["--port", f"sim://p3dx-sh?{v}", "calibrate", "ticks", *o])
        rec.cli(f"cal-badarg-{out}", ["--port", f"sim://p3dx-sh?{v}", "calibrate", "ticks", "--allow-motion",
                                      "--distance", "5", *o])
        rec.cli(f"cal-runs-{out}", ["--port", drifting, "calibrate", "revcount", "--allow-motion",
                                    "--runs", "3", "--turns", "2", *o], "720\n730\n740\n")
        rec.cli(f"cal-refused-{out}", ["--port", f"sim://p3dx-sh?{v}", "calibrate", "ticks",
                                       "--allow-motion", *o], "9000\n")
        rec.cli(f"cal-gyro-{out}", ["--port", f"sim://p3atiw-sh?{v}&flash={REPO / 'tests/data/rop/p3at-tuned.rop'}",
                                    "calibrate", "gyro", "--allow-motion", *o], "372\n352\n")
    rec.cli("robot-pull", ["--port", drifting, "robot", "pull", "Rover.flash.yaml"])
    rec.cli("cal-image", ["--port", drifting, "calibrate", "drift", "ticks", "--allow-motion", "--image",
                          "Rover.flash.yaml", "--distance", "2000"], "-61\n2059\n")
    shutil.copy2(REPO / "tests/data/rop/p3at-tuned.rop", w / "p3at.rop")
    rec.cli("cal-rop", ["--port", f"sim://p3atiw-sh?{v}&wheel_scale=1.02&name=Pioneer3AT&serial=3AT0412",
                        "calibrate", "ticks", "--allow-motion", "--distance", "2000", "--image", "p3at.rop", "-o", "json"],
            "2040\n")
    rec.cli("cal-rop-gyro", ["--port", f"sim://p3atiw-sh?{v}&flash={REPO / 'tests/data/rop/p3at-tuned.rop'}",
                             "calibrate", "gyro", "--allow-motion", "--image", "p3at.rop"], "372\n352\n")

    def api(steps: Any, answers: list[float], **kw: Any) -> Any:
        import p2cfg

        it = iter(answers)
        said: list[str] = []
        report = p2cfg.calibrate_robot(drifting, steps, measure=lambda request: next(it),
                                       allow_motion=True, say=said.append, **kw)
        return {"report": report.as_dict(), "said": said}

    rec.api("cal-api-3", lambda: api(["drift", "ticks", "revcount"], [-61, 2059, 382], distance=2000))
    rec.api("cal-api-check", lambda: api("check", [361.0], check_turn=True))
    rec.api("cal-api-bad", lambda: api("ticks", [9000.0]))
    rec.api("cal-api-usage", lambda: api("ticks", [1.0], distance=5))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out")
    ap.add_argument("--aria-dir", default="/work/shared/aria-params")
    ap.add_argument("--only", choices=["aria", "fleet", "calibrate", "params", "command"], action="append")
    args = ap.parse_args()
    out = Path(args.out).resolve()
    if out.exists():
        shutil.rmtree(out)
    (out / "work").mkdir(parents=True)
    OUT[0] = str(out)
    rec = Recorder(out)
    only = args.only or ["aria", "fleet", "calibrate", "params", "command"]
    if "aria" in only:
        aria_cases(rec, Path(args.aria_dir))
    if "fleet" in only:
        fleet_cases(rec)
    if "calibrate" in only:
        calibrate_cases(rec)
    if "params" in only:
        params_cases(rec)
    if "command" in only:
        command_cases(rec)
    # the case files hold every file the cases wrote, masked; the raw copies (timestamps
    # inside them) would make ``diff -r`` of two unchanged runs differ
    shutil.rmtree(out / "work")
    print(f"{rec.n} cases recorded in {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
