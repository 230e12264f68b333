"""Check the built sdist and wheel hold what an installed p2cfg needs.

    python tools/check_dist.py DIST_DIR

The wheel must carry the package with its ``py.typed`` marker, every shipped
params file and every JSON Schema (as ``p2cfg/_data/...``); the sdist the
sources the wheel is built from.  Exits 1 naming what is missing.
"""

from __future__ import annotations

import sys
import tarfile
import zipfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def expected_wheel_files() -> set[str]:
    files = {"p2cfg/__init__.py", "p2cfg/api.py", "p2cfg/py.typed", "p2cfg/cli/__init__.py"}
    files |= {f"p2cfg/_data/params/{p.name}" for p in (ROOT / "params").glob("*.yaml")}
    files |= {f"p2cfg/_data/schemas/{p.name}" for p in (ROOT / "schemas").glob("*.json")}
    return files


def expected_sdist_files() -> set[str]:
    files = {"pyproject.toml", "README.md", "p2cfg/py.typed", "p2cfg/api.py"}
    files |= {f"params/{p.name}" for p in (ROOT / "params").glob("*.yaml")}
    files |= {f"schemas/{p.name}" for p in (ROOT / "schemas").glob("*.json")}
    return files


def one(dist: Path, pattern: str) -> Path:
    found = sorted(dist.glob(pattern))
    if len(found) != 1:
        raise SystemExit(f"check_dist: expected one {pattern} in {dist}, found {len(found)}")
    return found[0]


def main(argv: list[str]) -> int:
    if len(argv) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    dist = Path(argv[0])
    wheel = one(dist, "p2cfg-*.whl")
    sdist = one(dist, "p2cfg-*.tar.gz")
    with zipfile.ZipFile(wheel) as zf:
        in_wheel = set(zf.namelist())
    with tarfile.open(sdist) as tf:
        # members are under p2cfg-VERSION/
        in_sdist = {name.split("/", 1)[1] for name in tf.getnames() if "/" in name}
    missing = sorted(expected_wheel_files() - in_wheel) + sorted(
        f"(sdist) {n}" for n in expected_sdist_files() - in_sdist)
    if missing:
        print(f"check_dist: missing from {wheel.name} / {sdist.name}:", file=sys.stderr)
        for name in missing:
            print(f"  {name}", file=sys.stderr)
        return 1
    n_params = len(list((ROOT / "params").glob("*.yaml")))
    print(f"check_dist: {wheel.name} and {sdist.name} are complete "
          f"({n_params} params files, py.typed, schemas)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
