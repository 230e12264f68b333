"""Fixtures of the doctor tests."""

from __future__ import annotations

from typing import Any

import pytest


@pytest.fixture
def sent(monkeypatch: pytest.MonkeyPatch) -> list[tuple[int, Any]]:
    """Every command any Link writes, handshake included."""
    from p2cfg.link import Link

    record: list[tuple[int, Any]] = []
    original = Link._write

    def write(self: Link, cmd: Any, port: Any = None, data: bytes | None = None) -> None:
        record.append((cmd.command, cmd.arg))
        original(self, cmd, port, data)

    monkeypatch.setattr(Link, "_write", write)
    return record
