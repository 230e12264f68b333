"""The package's metadata agrees with itself: one version, a licence file for the declared licence."""

from __future__ import annotations

import re
from pathlib import Path

import p2cfg

ROOT = Path(__file__).resolve().parents[1]


def _project() -> dict[str, str]:
    """``version`` and ``license`` of pyproject.toml's [project] table (no tomllib before 3.11)."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    table = text.split("[project]", 1)[1].split("\n[", 1)[0]
    return dict(re.findall(r'^(version|license) = "([^"]*)"', table, re.MULTILINE))


def _newest_release() -> str:
    """The first ``## X.Y.Z`` heading of CHANGELOG.md (``## Unreleased`` is skipped)."""
    for line in (ROOT / "CHANGELOG.md").read_text(encoding="utf-8").splitlines():
        found = re.match(r"## (\d+\.\d+\.\d+)\b", line)
        if found:
            return found.group(1)
    raise AssertionError("CHANGELOG.md has no '## X.Y.Z' release heading")


def test_one_version_in_package_changelog_and_action() -> None:
    version = _project()["version"]
    assert p2cfg.__version__ == version
    assert _newest_release() == version
    tags = re.findall(r"uses: OWNER/p2cfg@v(\S+)", (ROOT / "action.yml").read_text(encoding="utf-8"))
    assert tags == [version]


def test_licence_file_is_the_declared_licence() -> None:
    assert _project()["license"] == "GPL-2.0-or-later"
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert "GNU GENERAL PUBLIC LICENSE" in text and "Version 2, June 1991" in text
