"""Reading the key table of the .rop format description (``spec/rop-format.md``) into rows."""

from __future__ import annotations

import re

ARM = ("Home", "Speed", "Max", "Min", "Center", "TicksPer90Deg")


def _names(cell: str) -> list[str]:
    cell = cell.strip()
    if cell.startswith("Home1..6"):
        return [f"{stem}{n}" for stem in ARM for n in range(1, 7)]
    m = re.fullmatch(r"(\w+?)(\d) \.\. (\w+?)(\d)", cell)
    if m:
        return [f"{m.group(1)}{n}" for n in range(int(m.group(2)), int(m.group(4)) + 1)]
    return [c.strip() for c in cell.split(" / ")]


def _ranges(cell: str, count: int) -> list[tuple[int, int] | None]:
    cell = cell.strip()
    if cell == "-":
        return [None] * count
    parts = [tuple(int(x) for x in p.split("..")) for p in cell.split(" / ")]
    return [parts[i] if len(parts) > 1 else parts[0] for i in range(count)]  # type: ignore[misc]


def _commands(cell: str, count: int) -> list[int | None]:
    nums = [int(n) for n in re.findall(r"\d+", cell)] if "session only" not in cell else []
    if not nums:
        return [None] * count
    if len(nums) == 1:
        return nums * count
    return nums if len(nums) == count else [nums[0]] * count


def rows(text: str) -> list[dict]:
    """One dict per key: key, range, config, command (as the format description states them)."""
    out = []
    table = text.split("## The keys, in file order", 1)[1]
    for line in table.splitlines():
        if not line.startswith("| ") or line.startswith(("| key", "| ---")):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        key, rng, _meaning, config, command = cells
        names = _names(key)
        configs = [None] * len(names) if config == "-" else _names(config)
        if len(configs) == 1 and len(names) > 1:
            configs = configs * len(names)
        for name, r, c, cmd in zip(names, _ranges(rng, len(names)), configs,
                                   _commands(command, len(names)), strict=True):
            out.append({"key": name, "range": list(r) if r else None, "config": c, "command": cmd})
    return out
