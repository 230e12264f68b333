"""Paths one step past what a file holds, and the float texts of the edges."""

from __future__ import annotations

import math

import pytest

from p2cfg.addressing import get_path
from p2cfg.errors import SettingError
from p2cfg.scalars import render_scalar

DATA = {"Sonar": {"SonarUnit": [{"x": 1}, {"x": 2}]}, "name": "Rover"}


@pytest.mark.parametrize("path", [("Sonar", "SonarUnit", 2), ("Sonar", "SonarUnit", -1),
                                  ("Sonar", "absent"), ("name", 0)])
def test_a_path_past_the_end_is_not_set(path: tuple) -> None:
    with pytest.raises(SettingError, match="is not set in this file"):
        get_path(DATA, path)


def test_the_last_list_entry_is_reachable() -> None:
    assert get_path(DATA, ("Sonar", "SonarUnit", 1)) == {"x": 2}


@pytest.mark.parametrize(("value", "text"), [(math.inf, ".inf"), (-math.inf, "-.inf")])
def test_infinities_keep_their_sign(value: float, text: str) -> None:
    assert render_scalar(value) == text
