"""A planted set of one-line bugs, and whether the tests of each area catch them.

Usage::

    python tools/mutants.py [--only ID ...] [--from ID] [--base COMMIT] [--list]
                            [-o text|json] [--target 0.95] [--timeout SECONDS]

Each mutation (see ``MUTATIONS`` in ``tools/mutant_set.py``) names a file under
``p2cfg/``, an exact source snippet that must occur exactly once, its replacement
and the test paths of its area.  When the named file no longer holds the snippet
(the module was split or moved), every ``*.py`` under ``p2cfg/`` is searched and
the one file that holds it exactly once is used; a snippet found nowhere (or in
more than one place) is reported as ``missing`` and makes the run fail (exit 2),
so the set cannot quietly rot.

The tree (the files git knows, committed or not) is copied once into a
temporary directory; each mutant is applied to the copy, the area's tests run
there with ``-x -q -p no:cacheprovider`` and ``PYTHONPATH`` pointing at the copy
(bytecode writing off, so a stale ``.pyc`` never hides a mutant), and the file
is restored.  A mutant is ``killed`` when pytest fails and the first failing
test fails again when run alone (a test that passes alone failed for the
machine's load, not the mutant; one that fails without the mutant too is
broken here: either is deselected and the area runs again),
``survived`` when the area passes, ``timeout`` when a run is over ``--timeout``
(counted as killed: a hang is noticed).  The kill rate is killed / (killed + survived + timeout); exit 1
when it is below ``--target``.

The copy sits next to a ``shared`` link to ``../shared`` when that exists, so the
tests that use the reference material run in the copy as they do in the tree.
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from contextlib import AbstractContextManager
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

from mutant_set import MUTATIONS, Mutation  # noqa: E402


@dataclass
class Outcome:
    id: str
    file: str
    status: str  # killed | survived | timeout | missing
    seconds: float
    detail: str = ""


def locate(tree: Path, m: Mutation) -> tuple[Path | None, str]:
    """The file in ``tree`` that holds ``m.old`` exactly once, or None and why."""
    named = tree / m.file
    if named.is_file() and named.read_text(encoding="utf-8").count(m.old) == 1:
        return named, ""
    hits = [p for p in sorted((tree / "p2cfg").rglob("*.py"))
            if p.read_text(encoding="utf-8").count(m.old) == 1]
    many = [p for p in sorted((tree / "p2cfg").rglob("*.py"))
            if p.read_text(encoding="utf-8").count(m.old) > 1]
    if len(hits) == 1 and not many:
        return hits[0], ""
    if not hits and not many:
        return None, f"snippet not found under p2cfg/: {m.old!r}"
    where = ", ".join(str(p.relative_to(tree)) for p in hits + many)
    return None, f"snippet not unique under p2cfg/ ({where}): {m.old!r}"


def copy_tree(dest: Path, base: str | None = None) -> Path:
    """Copy the files git knows (tracked and untracked, not ignored) into ``dest/tree``;
    with ``base``, the tree of that commit instead (to measure the tests as they were)."""
    tree = dest / "tree"
    if base is not None:
        tree.mkdir(parents=True)
        archive = subprocess.run(["git", "archive", base], cwd=ROOT, check=True,
                                 capture_output=True).stdout
        subprocess.run(["tar", "-x", "-C", str(tree)], input=archive, check=True)
        _link_shared(dest)
        return tree
    listed = subprocess.run(["git", "ls-files", "-co", "--exclude-standard", "-z"], cwd=ROOT,
                            check=True, capture_output=True).stdout.decode().split("\0")
    for rel in filter(None, listed):
        src = ROOT / rel
        if not src.is_file():
            continue  # deleted in the work tree
        out = tree / rel
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(src, out)
    _link_shared(dest)
    return tree


def _link_shared(dest: Path) -> None:
    shared = ROOT.parent / "shared"
    if shared.is_dir():
        (dest / "shared").symlink_to(shared)


def _pytest(tree: Path, args: list[str], timeout: float) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(tree), PYTHONDONTWRITEBYTECODE="1")
    cmd = [sys.executable, "-m", "pytest", "-x", "-q", "-p", "no:cacheprovider", *args]
    return subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True, timeout=timeout)


def _first_failure(out: str) -> str | None:
    """The node id of the first FAILED/ERROR line of pytest's summary."""
    for line in out.splitlines():
        if line.startswith(("FAILED ", "ERROR ")):
            return line.split(" ", 1)[1].split(" - ", 1)[0].strip()
    return None


def _verdict(tree: Path, tests: list[str], timeout: float,
             unmutated: Callable[[], AbstractContextManager[None]]) -> tuple[str, str]:
    """killed / survived / missing and the detail; a kill is confirmed (see the module doc)."""
    deselected: list[str] = []
    for _ in range(4):
        args = [*tests, *(f"--deselect={d}" for d in deselected)]
        proc = _pytest(tree, args, timeout)
        if proc.returncode in (4, 5):  # usage error, no tests collected: the set is wrong
            return "missing", f"pytest exit {proc.returncode}: {proc.stdout[-300:]}"
        if proc.returncode == 0:
            tail = proc.stdout.strip().splitlines()[-1:]
            return "survived", (tail[0] if tail else "") + (
                f" (not counted: {', '.join(deselected)})" if deselected else "")
        failed = _first_failure(proc.stdout)
        if failed is None:
            return "killed", proc.stdout.strip().splitlines()[-1][:200] if proc.stdout.strip() else ""
        # confirm: the failing test fails again on its own with the mutant, and passes without
        if _pytest(tree, [failed], timeout).returncode != 0:
            with unmutated():
                clean = _pytest(tree, [failed], timeout).returncode == 0
            if clean:
                return "killed", f"FAILED {failed}"
        deselected.append(failed)  # load, or a test that fails here anyway: not the mutant's kill
    return "killed", f"FAILED (unconfirmed: {', '.join(deselected)})"


def run_one(tree: Path, m: Mutation, timeout: float) -> Outcome:
    path, why = locate(tree, m)
    if path is None:
        return Outcome(m.id, m.file, "missing", 0.0, why)
    original = path.read_text(encoding="utf-8")
    path.write_text(original.replace(m.old, m.new, 1), encoding="utf-8")
    # a test file the tree does not have yet (--base of an older commit) is left out
    tests = [t for t in m.tests if (tree / t.split("::")[0]).exists()]
    mutated = original.replace(m.old, m.new, 1)

    @contextlib.contextmanager
    def unmutated() -> Iterator[None]:
        path.write_text(original, encoding="utf-8")
        try:
            yield
        finally:
            path.write_text(mutated, encoding="utf-8")

    start = time.monotonic()
    try:
        status, detail = _verdict(tree, tests, timeout, unmutated)
    except subprocess.TimeoutExpired:
        status, detail = "timeout", f"over {timeout:g} s"
    finally:
        path.write_text(original, encoding="utf-8")
    rel = str(path.relative_to(tree))
    return Outcome(m.id, rel, status, time.monotonic() - start, detail)


def kill_rate(outcomes: list[Outcome]) -> float:
    counted = [o for o in outcomes if o.status != "missing"]
    if not counted:
        return 0.0
    return sum(o.status in ("killed", "timeout") for o in counted) / len(counted)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--only", nargs="+", metavar="ID", help="run only these mutants")
    ap.add_argument("--list", action="store_true", help="list the mutants and exit")
    ap.add_argument("-o", "--output", choices=("text", "json"), default="text")
    ap.add_argument("--target", type=float, default=0.95, help="minimum kill rate (default 0.95)")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per mutant (default 300)")
    ap.add_argument("--base", metavar="COMMIT",
                    help="run against this commit's tree (default: the work tree, uncommitted "
                         "files included)")
    ap.add_argument("--from", dest="start", metavar="ID", help="start at this mutant (resume)")
    args = ap.parse_args(argv)
    chosen = MUTATIONS
    if args.only:
        known = {m.id for m in MUTATIONS}
        unknown = [i for i in args.only if i not in known]
        if unknown:
            print(f"unknown mutant id(s): {', '.join(unknown)}", file=sys.stderr)
            return 2
        chosen = [m for m in MUTATIONS if m.id in args.only]
    if args.start:
        ids = [m.id for m in chosen]
        chosen = chosen[ids.index(args.start):] if args.start in ids else chosen
    if args.list:
        for m in chosen:
            print(f"{m.id:28} {m.file:28} {m.why}")
        return 0
    outcomes: list[Outcome] = []
    with tempfile.TemporaryDirectory(prefix="p2cfg-mutants-") as tmp:
        tree = copy_tree(Path(tmp), args.base)
        for m in chosen:
            o = run_one(tree, m, args.timeout)
            outcomes.append(o)
            if args.output == "text":
                print(f"{o.status:9} {o.seconds:6.1f}s  {o.id:28} {o.file:28} {o.detail[:90]}",
                      flush=True)
    rate = kill_rate(outcomes)
    missing = [o for o in outcomes if o.status == "missing"]
    if args.output == "json":
        print(json.dumps({"kill_rate": rate, "target": args.target,
                          "mutants": [o.__dict__ for o in outcomes]}, indent=2))
    else:
        counts = {s: sum(o.status == s for o in outcomes)
                  for s in ("killed", "timeout", "survived", "missing")}
        print(", ".join(f"{n} {s}" for s, n in counts.items()) + f"; kill rate {rate:.1%}"
              f" (target {args.target:.0%})")
    if missing:
        return 2
    return 0 if rate >= args.target else 1


if __name__ == "__main__":
    sys.exit(main())
