"""`.rop` lines in shapes other than the vendor's layout, and the layout's own edges.

The rules (rop-format notes, from ARCOScf's files): ``Key Value`` padded so that ``; ``
starts at column 26; where ``Key Value`` is 25 characters or longer, one space separates
it from ``;``; a comment continues on lines of 25 spaces, then ``; ``.  A reader must not
depend on the ``;`` being in column 26, nor on a space after it.
"""

from __future__ import annotations

import pytest

from p2cfg.flash.rop import parse, render_line


@pytest.mark.parametrize(("value", "want"), [
    ("A" * 19, "Name " + "A" * 19 + " ; robot name\n"),   # 24 characters: padded to 25
    ("A" * 20, "Name " + "A" * 20 + " ; robot name\n"),   # exactly 25: one space
    ("A" * 21, "Name " + "A" * 21 + " ; robot name\n"),   # longer: one space
])
def test_one_space_before_the_semicolon_from_25_characters_on(value: str, want: str) -> None:
    assert render_line("Name", value, ["robot name"]) == want


def test_the_semicolon_is_in_column_26_below_25_characters() -> None:
    line = render_line("Ticks/mm", "164", ["range [0, 200],  Ticks/mm (max 200)"])
    assert line.index(";") + 1 == 26
    assert line == "Ticks/mm 164             ; range [0, 200],  Ticks/mm (max 200)\n"


@pytest.mark.parametrize(("line", "column"), [
    ("Ticks/mm 164; range [0, 200],  Ticks/mm (max 200)", 10),   # ';' right after the value
    ("Ticks/mm    164 ; range [0, 200],  Ticks/mm (max 200)", 13),  # several spaces before it
    ("Ticks/mm\t164", 10),                                         # a tab, no comment
])
def test_the_value_column_does_not_depend_on_the_layout(line: str, column: int) -> None:
    rop = parse(line + "\n")
    (entry,) = rop.entries
    assert (entry.value, entry.column) == ("164", column)


def test_a_bad_value_is_reported_at_its_own_column() -> None:
    rop = parse("Ticks/mm   900; range [0, 200],  Ticks/mm (max 200)\n")
    bad = [p for p in rop.problems if p.code in ("range", "type")]
    assert bad and (bad[0].line, bad[0].column) == (1, 12)


def test_a_continuation_without_a_space_after_the_semicolon_keeps_only_its_text() -> None:
    text = ("HostBaud 0               ; range [0, 4],  HostBaud (0=9.6K, 1=19.2K, 2=38.4K\n"
            + " " * 25 + ";3=57.6K 4=115K)\n")
    (entry,) = parse(text).entries
    assert entry.comment == ("range [0, 4],  HostBaud (0=9.6K, 1=19.2K, 2=38.4K", "3=57.6K 4=115K)")


def test_build_over_a_base_keeps_every_entry_it_does_not_set_as_it_was() -> None:
    """A base in its own shape (a key in its own spelling, ';' off column 26): what is not
    set is kept, value, spelling and comment; only the set key changes."""
    from p2cfg.flash.rop import build

    base = parse("ticks/MM 164; my own note\n"
                 "HostBaud 0               ; range [0, 4],  HostBaud\n")
    text = build({"HostBaud": 2}, base=base)
    (ticks, baud) = parse(text).entries
    assert (ticks.key, ticks.value, ticks.comment) == ("ticks/MM", "164", ("my own note",))
    assert (baud.key, baud.value) == ("HostBaud", "2")


def test_values_at_the_edges_of_configs_range_go_to_flash_others_are_kept_aside() -> None:
    """HostBaud 0 and DriftFactor -32768 are CONFIG's own minimums: FLASH values of the image.
    LowBattery 1001 is a .rop value CONFIG cannot carry (0..1000): kept in the .rop section."""
    from p2cfg.flash.convert import rop_to_image_parts

    rop = parse("HostBaud 0\nDriftFactor -32768\nLowBattery 1001\nSipCycle 1000\n")
    flash, section = rop_to_image_parts(rop)
    assert flash == {"HostBaud": 0, "DriftFactor": -32768}
    assert section["values"] == {"LowBattery": 1001, "SipCycle": 1000}
