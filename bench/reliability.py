"""Write docs/reliability.md: the fault matrix, the hostile-input tables, concurrency and permissions.

    python -m bench.reliability --write      # run the matrix, write the doc
    python -m bench.reliability --check      # run the matrix, exit 1 if the doc's tables differ
    python -m bench.reliability --check --no-run   # compare with the expectations only (fast)
    python -m bench.reliability --write --keep-matrix   # rerun only concurrency and permissions

The deterministic part of the doc (everything above the ``<!-- measured -->`` marker)
is rendered from the expectations in ``tests/reliability/matrix.py``, the corpus
manifests in ``tests/data/hostile/`` and the cases in ``tests/fileio/concurrency.py``; a cell whose run does not meet its expectation
is written as ``UNEXPECTED: ...`` instead, so the doc never claims what was not seen.
The test suite checks the same rendering against the doc without re-running
(``tests/reliability/test_reliability_doc.py``); the matrix tests check that every
cell meets its expectation, so the doc is true exactly when the suite passes.
Timings and the machine go below the marker and are not compared.
"""

from __future__ import annotations

import argparse
import datetime
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "reliability.md"
MARKER = "<!-- measured: below this line is not compared by --check -->"


def _imports() -> tuple[Any, Any]:
    if str(ROOT) not in sys.path:
        sys.path.insert(0, str(ROOT))
    import yaml

    from tests.reliability import matrix

    return matrix, yaml


def _fleet_matrix() -> Any:
    _imports()
    from tests.reliability import fleet_matrix

    return fleet_matrix


def fleet_section(table: str | None = None) -> str:
    fm = _fleet_matrix()
    legend = (
        "Each cell runs `python -m p2cfg --timeout 3 fleet COMMAND fleet.yaml -o json` on a fleet of "
        "two simulated robots, `Healthy` and `Faulty` (the row's fault, or another robot answering "
        "on its port), whose images a fault-free `fleet pull` wrote (for `fleet push`, with "
        f"{fm.PUSH_FIELD} changed to {fm.PUSH_VALUE}).  A cell gives the faulty robot's state and the "
        "run's exit code.  In every cell: exactly one JSON document on stdout, no traceback, the "
        "healthy robot as on a fault-free run (" + ", ".join(
            f"`{c}` {s}" for c, s in fm.HEALTHY.items()) + "), the whole run (start-up not "
        f"counted) within one robot's --timeout + {fm.SLACK:g} s, a pull that wrote nothing "
        "changed no image, a push changed no image."
    )
    return "\n".join(["### Fleet rows: one faulty robot next to a healthy one", "", legend, "",
                      table if table is not None else fm.render_table()])


def missing_commands() -> dict[str, str]:
    matrix, _ = _imports()
    out = {}
    for cmd in matrix.COMMANDS:
        why = matrix.command_available(cmd)
        if why:
            out[cmd] = why
    return out


def _md(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _code(text: str) -> str:
    shown = text.encode("unicode_escape").decode("ascii")
    return "`" + shown.replace("`", "'").replace("|", "\\|") + "`"


def hostile_tables() -> str:
    matrix, yaml = _imports()
    data = ROOT / "tests" / "data" / "hostile"
    cases = yaml.safe_load((data / "wire.yaml").read_text())["cases"]
    lines = ["### Bytes from a robot, through the host-role `Connection` (whole, byte by byte, "
             "random chunks)", "",
             "| case | what | outcome |", "|---|---|---|"]
    for c in cases:
        if c["kind"] != "wire":
            continue
        if "events" in c:
            outcome = "events " + (", ".join(c["events"]) if c["events"] else "none")
        else:
            outcome = "only " + ", ".join(c["only"])
        if "pending" in c:
            outcome += f"; {c['pending']} bytes held for the rest of the packet"
        lines.append(f"| `{c['name']}` | {_md(c['what'])} | {outcome} |")
    lines += ["", "Also: CONFIG data cut at every length from 0 to the whole packet (parsed, and framed "
              "up to 194 bytes), 1 MB of random bytes (whole and in 4 KiB chunks; under 20 s and 64 MiB), "
              "and 300 KB of `FA FB C5` false headers.", "",
              "### A fake robot answering with hostile bytes (`hostile://CASE`, a pyserial handler in "
              "tests/reliability/), end to end", "",
              "| case | what | `identify` | `lookup` (from the robot) |", "|---|---|---|---|"]
    for c in cases:
        if c["kind"] != "robot":
            continue
        ident = c["identify"]
        look = c.get("lookup") or ({"exit": 3} if ident["exit"] == 3 else {"exit": "0 or 1"})

        def fmt(w: dict[str, Any]) -> str:
            says = "; says " + ", ".join(_code(s) for s in w.get("stdout", []) + w.get("stderr", [])) \
                if w.get("stdout") or w.get("stderr") else ""
            return f"exit {w['exit']}{says}"

        lines.append(f"| `{c['name']}` | {_md(c['what'])} | {fmt(ident)} | {fmt(look)} |")
    lines += ["", "Every run: no traceback, no raw ESC or BEL on stdout or stderr, done within "
              "`--timeout` + 3 s.", "",
              "### Hostile files (tests/data/hostile/files/)", "",
              "| case | `validate` | `params show` | `params get` | `params set` | `aria import` |",
              "|---|---|---|---|---|---|"]
    fcases = yaml.safe_load((data / "files.yaml").read_text())["cases"]
    for c in fcases:
        cells = []
        for key in ("validate", "show", "get", "set", "import"):
            w = c.get(key)
            cells.append("" if w is None else f"exit {w['exit']}" + (f": {_code(w['says'])}" if "says" in w else ""))
        lines.append(f"| `{c['name']}` | " + " | ".join(cells) + " |")
    lines += ["", "Made at run time (tests/reliability/test_hostile_files.py):", "",
              "| case | outcome |", "|---|---|",
              "| a 50 MB YAML file through `validate`, `params show/get/set` | exit 1 `larger than`, in under 5 s, file untouched |",
              "| a 50 MB `.p` file through `aria import` | exit 1 `too large` |",
              "| lists or mappings nested 50,000 deep (flow `[[[`, `{a: {a:`, block `- - -`) through `validate`, `params set` "
              "(in a subprocess) | exit 1 `too deeply nested`, file untouched (was a segmentation fault) |",
              "| `validate --schema` with a schema nested 300 or 50,000 deep, or a `$ref`-recursive one over a list "
              "300 deep | exit 1 `nested too deeply` (was a RecursionError traceback) |",
              "| `lookup --name Evil` where `Evil.yaml` / `Evil.p` is a symlink out of the params directory | exit 1 `outside the params directory` |",
              "| the subclass file is a symlink out of the params directory | exit 1 `outside the params directory` |",
              "| a symlink inside the params directory | exit 0 (followed) |",
              "| `lookup --name` `../../etc/passwd`, `/etc/passwd`, `a\\b` | exit 1 `path separator` |",
              "| `lookup --name` `..` | exit 1 `directory` |",
              "| `lookup --name` with NUL, `\\x1b[2J`, `\\x1b]0;title\\x07` | exit 1 `control character` (escaped in the message) |",
              "| `lookup --name` of 5000 characters | exit 1 `characters long` |",
              "| `lookup --name ''` | exit 0, warning `empty name`, no name file read |",
              "| `Rover.yaml` and `Rover.p` both in the params directory | exit 0, `Rover.yaml` used (documented: YAML, else .p) |",
              "| the name file is not a mapping / is binary | exit 1 |",
              "| `aria import` onto a target that is a symlink | exit 2 `symbolic link`, the link's target untouched |",
              "| `aria import` of a file whose stem has ESC | exit 1 `control character`, nothing written |",
              "| `params set` on a file that is a symlink | exit 2 `symbolic link`, the link and its target untouched |"]
    return "\n".join(lines)


def bugs_section() -> str:
    matrix, _ = _imports()
    lines = ["## Known bugs (xfail strict in the tests)", ""]
    seen: set[str] = set()
    for why in matrix.KNOWN_BUGS.values():
        if why in seen:
            continue
        seen.add(why)
        cmds = [c for (r, c), w in matrix.KNOWN_BUGS.items() if w == why]
        rows = sorted({r for (r, c), w in matrix.KNOWN_BUGS.items() if w == why})
        lines.append(f"* fault `{', '.join(rows)}` x `{'`, `'.join(cmds)}`: {why}.")
    if not seen:
        lines.append("None known: every cell and every hostile input meets its expectation.")
    return "\n".join(lines)


def _concurrency() -> Any:
    _imports()
    from tests.fileio import concurrency

    return concurrency


def run_concurrency() -> tuple[str, list[str]]:
    """Run the concurrent writers and the permission cases: the section and measured lines."""
    conc = _concurrency()
    section = conc.render_expected()
    with tempfile.TemporaryDirectory(prefix="p2cfg-conc-") as tmp:
        rounds = [conc.concurrent_round(Path(tmp) / f"round{i}") for i in range(conc.BENCH_ROUNDS)]
        cases = [conc.run_case(c, Path(tmp) / f"case{i}") for i, c in enumerate(conc.CASES)]
    runs = sum(len(r.exits) for r in rounds)
    ok_runs = sum(code == 0 for r in rounds for code in r.exits)
    lost = sum(r.lost for r in rounds)
    if lost or ok_runs != runs or any(r.leftovers for r in rounds):
        section = section.replace(
            "**lost updates: 0**",
            f"UNEXPECTED: {runs - ok_runs} of {runs} runs failed, lost updates: {lost}, "
            f"files left: {sorted({f for r in rounds for f in r.leftovers})}")
    for res in cases:
        if not res.ok:
            c = res.case
            section = section.replace(f"| {c.exit} | {c.outcome} |",
                                      f"| {c.exit} | UNEXPECTED: exit {res.code}, {_md(res.problem)} |")
    secs = sorted(r.seconds for r in rounds)
    measured = [
        "",
        f"Concurrency: {len(rounds)} rounds of {conc.WRITERS} concurrent `params set` runs on one "
        f"file: {runs} runs, {ok_runs} exited 0, {sum(r.keys_written for r in rounds)} keys in the "
        f"files, lost updates: {lost}; seconds per round (all {conc.WRITERS} processes, start to "
        f"last exit): min {secs[0]:.2f}, median {secs[len(secs) // 2]:.2f}, max {secs[-1]:.2f}.",
        "Permission cases: " + "; ".join(f"{r.case.name}: exit {r.code} in {r.seconds:.2f} s"
                                         for r in cases) + ".",
    ]
    return section, measured


def _write_matrix() -> Any:
    _imports()
    from tests.reliability import write_matrix

    return write_matrix


def write_section(table: str | None = None) -> str:
    """The write guard's rows (tests/reliability/write_matrix.py): its expectations, or ``table``."""
    wm = _write_matrix()
    return "\n".join([
        "## Writing over what is there (the write guard)",
        "",
        "Every command that writes a file goes through one guard (p2cfg/writeguard.py, under the "
        "write lock): a file is replaced only by one of its kind (a FLASH image by an image of the "
        "same robot: subclass, and name or serial; a `.rop` by a `.rop`; a fleet file by a fleet "
        "file); a name says its kind (`*.flash.yaml`, `*.rop`, `*.svg`, `*.p`); `--force` never "
        "replaces a fleet file, a robot-type file, or another kind under a name that does not say "
        "the writer's kind.  Two targets of one run that are one file (real path, case-folded "
        "where the file system folds case) are refused before anything is written.  Each cell "
        "runs the command in-process (CliRunner, `sim://` robots) and checks the exit code, the "
        "message and the target's sha256 (kept where refused); the another-kind cells of `robot "
        "pull`, `robot convert`, `fleet init`, `fleet pull` and `aria import` give `--force`.  "
        "A `kill -9` during a write leaves "
        "`.NAME.p2cfg-PID-XXXXXXXX.tmp`, which the next run writing in that directory removes.",
        "",
        table if table is not None else wm.render_table(),
    ])


def run_write_rows() -> str:
    """Run the write guard's cells; their table (UNEXPECTED where a cell failed)."""
    wm = _write_matrix()
    unexpected = {}
    with tempfile.TemporaryDirectory(prefix="p2cfg-write-matrix-") as tmp:
        for i, cell in enumerate(c for c in wm.CELLS if c.exit is not None):
            bad = wm.violations(wm.run_cell(cell, Path(tmp) / f"cell{i}"))
            if bad:
                unexpected[cell.label] = _md(bad[-1])[:160]
    return wm.render_table(unexpected)


#: the classes of problem a hostile review found (issue 21): one mechanism each, and its tests
SAFETY_CLASSES = [
    ("Nothing overwritten: one write guard",
     "every writer says the kind it writes to `p2cfg.fileio` (`kind=` is required), which runs "
     "`p2cfg/writeguard.py` under the write lock: same kind, same robot, no two targets that are "
     "one file, an unreadable old file refused; temporaries are marked and cleaned",
     "the write matrix below (tests/reliability/test_write_matrix.py, which also fails on a module "
     "that writes outside fileio), tests/fileio/test_fileio.py (a real `kill -9` mid-write)"),
    ("Nothing dropped: one merge onto the file there",
     "`p2cfg/flash/merge.py` reads the old image or `.rop` strictly and keeps every key it does not "
     "replace (the `rop:` section, FLASH-only keys, comments, CRLF), saying what it kept",
     "tests/flash/test_review_e9d1daf.py, tests/fleet/test_review_e9d1daf.py (bytes checked after "
     "each refusal)"),
    ("Nothing driven further than asked: one check before motion",
     "`calibrate.check_request` (CLI and `calibrate_robot`) refuses 0, negative, non-finite and "
     "out-of-range settings before connecting; each step's preconditions are checked against the "
     "robot before the first motion; a person's Enter (an empty line) starts each drive on a "
     "terminal; Ctrl-C, SIGTERM, SIGHUP and a broken trace still stop the robot and restore its "
     "working values",
     "tests/calibrate/test_review_e9d1daf.py, tests/calibrate/test_attack.py (the motion commands "
     "a refused run sent: none)"),
    ("Measurements read one way",
     "`calibrate.parse_measurement`: a comma only as a thousands separator, no units, no non-ASCII "
     "digits; each run checked, not only the average",
     "tests/calibrate/test_review_e9d1daf.py, tests/calibrate/test_attack.py"),
    ("Values that cannot round-trip refused where they enter",
     "the schemas: one rule for `.rop` strings (no `;`, no leading, trailing or doubled spaces), "
     "JSON Schema numbers that exclude NaN and infinities (`validation.schema.validator_class`, "
     "the fast path too)",
     "tests/flash/test_review_e9d1daf_values.py, tests/params/test_review_e9d1daf_values.py"),
    ("The API as safe as the CLI",
     "`p2cfg/argcheck.py` checks every argument before I/O; the Link numbers CONFIG requests and "
     "replies, so a queued older reply is never the answer; one lock per `Robot`",
     "tests/api/test_review_e9d1daf.py (9600-baud pacing on the simulator's virtual clock; "
     "threads)"),
    ("The option the user typed wins; one meaning per word",
     "fleet `Settings.timeout_for`/`baud_rates_for` are the only readers of a fleet file's "
     "`timeout:`/`baud:`; a fleet file's paths resolve against it; `-o` is the output format "
     "everywhere; `PushReport.verdict` names what happened; `usage_errors` gives exit 2 where the "
     "help says so",
     "tests/fleet/test_review_e9d1daf_options.py, tests/robot/test_review_e9d1daf.py, "
     "tests/protocol/test_review_e9d1daf.py"),
]


def safety_section() -> str:
    lines = ["## Safety classes (issue 21)", "",
             "Each class of problem the hostile review of e9d1daf found has one mechanism that every "
             "command uses, so that a new command cannot reopen it.  Each review problem has a test "
             "named after its number (`test_review_NN_...`) that fails on e9d1daf.", "",
             "| class | mechanism | tested by |", "|---|---|---|"]
    lines += [f"| {name} | {how} | {tests} |" for name, how, tests in SAFETY_CLASSES]
    return "\n".join(lines)


def deterministic(table: str, fleet_table: str | None = None,
                  concurrency_section: str | None = None, write_table: str | None = None) -> str:
    matrix, _ = _imports()
    if concurrency_section is None:
        concurrency_section = _concurrency().render_expected()
    legend = (
        "Each cell runs `python -m p2cfg --port 'sim://p3dx-sh?name=Matrix&pace=0&fault=FAULT' "
        f"--timeout {matrix.TIMEOUT:g} [--baud ...] COMMAND` in a subprocess (hard limit "
        f"{matrix.HARD_LIMIT:g} s).  **recovered**: exit 0 and the right output (identify names the "
        "robot; lookup names the p3dx-sh file; show prints TransVelMax; pull writes a whole image; "
        f"push reports {matrix.PUSH_FIELD} {matrix.PUSH_VALUE} as changed).  **exit N: ...**: a clean "
        "failure with a `p2cfg: error:` line matching the reason.  In every cell: no traceback, "
        f"finished within --timeout + {matrix.SLACK:g} s, exit 0, 1 or 3 only, a failed pull leaves "
        "no file (or a whole one), a push never changes its image file.  Where two outcomes are "
        "given, either is accepted: the fault is random (drop) or its timing races the client's "
        "retries (delay:0.5, disconnect:config)."
    )
    return "\n".join([
        "# Reliability",
        "",
        "Generated by `python -m bench.reliability --write` from the fault-matrix and hostile-input "
        "tests (tests/reliability/); `python -m bench.reliability --check` re-runs them and fails if "
        "anything above the measurements changed.  The tests themselves: "
        "`python -m pytest tests/reliability -q`.  Longer fuzzing: docs/fuzzing.md.",
        "",
        "## Fault matrix",
        "",
        legend,
        "",
        table,
        "",
        "Also run over a real TCP `p2cfg sim --listen 127.0.0.1:0 --fault ...` subprocess "
        "(none, garbage:0.3, silent, connected, disconnect:handshake, ignore:SETV) and a "
        "pseudo-terminal `p2cfg sim --pty` (none, baud:38400 with auto and with 9600, garbage:0.3 "
        "pull), in-process through CliRunner with a check that no simulator thread or port is left "
        "open, and a check that no child process is left running.",
        "",
        "Servers that stop listening between clients (tests/sim/test_listen.py): 20 `identify` runs "
        "in a row against `p2cfg sim --relisten-delay 0.08` all exit 0 (a refused or "
        "reset-before-reply TCP connection is retried for up to min(1 s, --timeout)); with nothing "
        "listening, exit 3 `Connection refused` after that bound.  `rfc2217://` "
        "(tests/reliability/test_rfc2217.py): `identify` through an RFC 2217 server in front of the "
        "simulator exits 0 at 9600 and auto baud; a listener that never negotiates gives exit 3 "
        "`did not negotiate RFC 2217` within --timeout 0.5 + 1 s.",
        "",
        fleet_section(fleet_table),
        "",
        bugs_section(),
        "",
        "## Hostile inputs",
        "",
        hostile_tables(),
        "",
        safety_section(),
        "",
        write_section(write_table),
        "",
        concurrency_section,
        "",
        "## Fuzzing",
        "",
        "Hypothesis properties (tests/reliability/test_fuzz.py, 100-200 examples each in the suite): "
        "the frame decoder in random chunkings (same frames, every byte accounted for), "
        "parse_config, parse_identity, parse_sip, decode_command, the Connection in both roles "
        "from every state, host sends of any command, the client handshake policy under any event "
        "order (always ends by its deadline), the .p importer and exporter, the YAML loader and "
        "schema check, the param-file reader and the editor (dry run).  Invariant: a result, an "
        "event or a P2cfgError, nothing else, within 2 s per example.",
        "",
    ])


def render_expected() -> str:
    matrix, _ = _imports()
    return deterministic(matrix.render_table(missing_commands()))


def run_matrix() -> tuple[str, str]:
    """Run every cell; the deterministic part (from the results) and the measured section."""
    matrix, _ = _imports()
    missing = missing_commands()
    why = matrix.sim_available()
    if why:
        raise SystemExit(f"cannot run the matrix: {why}")
    cells = [(r.label, c) for r in matrix.ROWS for c in matrix.COMMANDS if c not in missing]
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="p2cfg-matrix-") as tmp:
        results = matrix.run_cells(cells, Path(tmp))
    wall = time.monotonic() - t0
    unexpected = {}
    for cell, res in results.items():
        bad = matrix.violations(res) if not res.skipped else []
        if cell in matrix.KNOWN_BUGS:
            if not bad:
                unexpected[cell] = "UNEXPECTED: passes now (remove it from KNOWN_BUGS)"
        elif bad:
            unexpected[cell] = "UNEXPECTED: " + _md(bad[-1])[:160]
    fleet_table, fleet_measured = run_fleet_rows()
    table = matrix.render_table(missing)
    if unexpected:
        lines = table.splitlines()
        for cell, text in unexpected.items():
            for i, line in enumerate(lines):
                if line.startswith(f"| `{cell[0]}` |"):
                    parts = line[2:-2].split(" | ")
                    col = list(matrix.COMMANDS).index(cell[1]) + 1
                    parts[col] = text
                    lines[i] = "| " + " | ".join(parts) + " |"
        table = "\n".join(lines)
    measured = ["", "## Measured (last --write)", "",
                f"Date: {datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M UTC}.  Machine: {_machine()}.",
                f"Whole matrix: {len(results)} cells in {wall:.1f} s wall time (subprocesses, several at a time).",
                "", "Time to outcome per cell, in seconds, and what the run did:", "",
                "| fault | " + " | ".join(f"`{c}`" for c in matrix.COMMANDS) + " |",
                "|" + "---|" * (len(matrix.COMMANDS) + 1)]
    for row in matrix.ROWS:
        cells_txt = []
        for c in matrix.COMMANDS:
            res = results.get((row.label, c))
            if res is None:
                cells_txt.append("n/a")
            else:
                cells_txt.append(f"{res.seconds:.2f} s, {matrix.cell_text(res)}")
        measured.append(f"| `{row.label}` | " + " | ".join(cells_txt) + " |")
    if missing:
        measured += ["", "Not run: " + "; ".join(missing.values())]
    measured += fleet_measured
    section, conc_measured = run_concurrency()
    measured += conc_measured
    return deterministic(table, fleet_table, section, run_write_rows()), "\n".join(measured) + "\n"


def run_fleet_rows() -> tuple[str, list[str]]:
    """Run the fleet rows; their table (UNEXPECTED where a cell failed) and measured lines."""
    fm = _fleet_matrix()
    cells = [(r.label, c) for r in fm.ROWS for c in fm.COMMANDS]
    t0 = time.monotonic()
    with tempfile.TemporaryDirectory(prefix="p2cfg-fleet-matrix-") as tmp:
        results = fm.run_cells(cells, Path(tmp))
    wall = time.monotonic() - t0
    lines = fm.render_table().splitlines()
    for (row, cmd), res in results.items():
        bad = fm.violations(res)
        if not bad:
            continue
        for i, line in enumerate(lines):
            if line.startswith(f"| `{row}` |"):
                parts = line[2:-2].split(" | ")
                parts[fm.COMMANDS.index(cmd) + 1] = "UNEXPECTED: " + _md(bad[-1])[:160]
                lines[i] = "| " + " | ".join(parts) + " |"
    measured = ["", f"Fleet rows: {len(results)} cells in {wall:.1f} s wall time.  Seconds per run "
                "(whole process; the run itself in brackets):", "",
                "| fault | " + " | ".join(f"`{c}`" for c in fm.COMMANDS) + " |",
                "|" + "---|" * (len(fm.COMMANDS) + 1)]
    for row in fm.ROWS:
        texts = []
        for cmd in fm.COMMANDS:
            res = results[(row.label, cmd)]
            ran = res.doc.get("seconds") if isinstance(res.doc, dict) else None
            texts.append(f"{res.seconds:.2f} s" + (f" ({ran:.2f} s)" if ran is not None else ""))
        measured.append(f"| `{row.label}` | " + " | ".join(texts) + " |")
    return "\n".join(lines), measured


def _machine() -> str:
    try:
        from bench._util import machine

        return machine()
    except Exception:  # noqa: BLE001
        import platform

        return platform.platform()


def split(doc: str) -> str:
    return doc.split(MARKER, 1)[0].rstrip() + "\n"


CONC_PREFIXES = ("Concurrency:", "Concurrency (", "Permission cases:")


def write_keeping_matrix() -> int:
    """``--write --keep-matrix``: rerun the concurrency section only."""
    matrix, _ = _imports()
    section, conc_measured = run_concurrency()
    want = deterministic(matrix.render_table(missing_commands()), None, section)
    old = DOC.read_text().split(MARKER, 1)[1] if DOC.exists() and MARKER in DOC.read_text() else "\n"
    kept = [line for line in old.rstrip("\n").split("\n") if not line.startswith(CONC_PREFIXES)]
    while kept and kept[-1] == "":
        kept.pop()
    date = f"{datetime.datetime.now(datetime.timezone.utc):%Y-%m-%d %H:%M UTC}"
    conc_measured = [line.replace("Concurrency:", f"Concurrency ({date}, {_machine()}):", 1)
                     for line in conc_measured if line]
    DOC.write_text(want.rstrip() + "\n\n" + MARKER + "\n".join(kept) + "\n\n"
                   + "\n".join(conc_measured) + "\n")
    print(f"wrote {DOC.relative_to(ROOT)} (fault matrix figures kept)")
    if want.rstrip() != render_expected().rstrip():
        print("some cases did not meet their expectation: see UNEXPECTED in the doc", file=sys.stderr)
        return 1
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m bench.reliability", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--write", action="store_true", help="run the matrix and write docs/reliability.md")
    parser.add_argument("--check", action="store_true", help="exit 1 if the doc's tables differ")
    parser.add_argument("--no-run", action="store_true",
                        help="with --check: compare with the expectations, without running the matrix")
    parser.add_argument("--keep-matrix", action="store_true",
                        help="with --write: run only the concurrency and permission cases; keep the "
                        "doc's fault-matrix figures (its table is the expectations, as --no-run)")
    args = parser.parse_args(argv)
    if not (args.write or args.check):
        parser.error("give --write or --check")
    if args.write and args.keep_matrix:
        return write_keeping_matrix()
    if args.check and args.no_run:
        want = render_expected()
        old = DOC.read_text() if DOC.exists() else ""
        measured = old.split(MARKER, 1)[1] if MARKER in old else "\n"
        measured = measured[1:] if measured.startswith("\n") else measured
    else:
        want, measured = run_matrix()
    if args.write:
        DOC.write_text(want.rstrip() + "\n\n" + MARKER + "\n" + measured)
        print(f"wrote {DOC.relative_to(ROOT)}")
        if want.rstrip() != render_expected().rstrip():
            print("some cells did not meet their expectation: see UNEXPECTED in the doc", file=sys.stderr)
            return 1
        return 0
    have = split(DOC.read_text()) if DOC.exists() else ""
    if have.rstrip() != want.rstrip():
        import difflib

        sys.stdout.writelines(difflib.unified_diff(have.splitlines(True), want.rstrip().splitlines(True) + ["\n"],
                                                   "docs/reliability.md", "regenerated"))
        print("docs/reliability.md differs: run python -m bench.reliability --write", file=sys.stderr)
        return 1
    print("docs/reliability.md is up to date")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
