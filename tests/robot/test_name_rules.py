"""check_robot_name at its edges: 1..19 printable ASCII characters, no space at either end."""

from __future__ import annotations

import pytest

from p2cfg.errors import SettingError
from p2cfg.flash.rename import check_robot_name


@pytest.mark.parametrize("name", ["R", "A" * 19, "Rover 2", "~!x"])
def test_names_the_controller_holds(name: str) -> None:
    assert check_robot_name(name) == name


@pytest.mark.parametrize(("name", "why"), [
    ("", "empty"),
    ("A" * 20, "20 characters"),
    (" Rover", "leading or trailing spaces"),
    ("Rover ", "leading or trailing spaces"),
    ("Rov\ter", "printable ASCII"),
    ("Rövr", "printable ASCII"),
])
def test_names_refused(name: str, why: str) -> None:
    with pytest.raises(SettingError, match=why):
        check_robot_name(name)
