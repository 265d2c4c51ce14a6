"""Planning limits from the settings file and `NLMANIP_PLANNING_*`, and their typed errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from nlmanip.config import PlanningLimits, Settings
from nlmanip.errors import ConfigError


def load(tmp_path: Path, text: str, **env: str) -> Settings:
    path = tmp_path / "nlmanip.yaml"
    path.write_text(text)
    return Settings.load(path, environ=env)


def test_defaults_bound_the_whole_call_and_each_rrt_query(tmp_path: Path) -> None:
    limits = load(tmp_path, "").planning
    assert limits == PlanningLimits()
    assert limits.rrt_timeout_s < limits.timeout_s


def test_the_file_sets_them_and_the_environment_wins(tmp_path: Path) -> None:
    text = "planning:\n  timeout_s: 30\n  rrt_timeout_s: 0.5\n"
    assert load(tmp_path, text).planning == PlanningLimits(30.0, 0.5)
    env = load(tmp_path, text, NLMANIP_PLANNING_TIMEOUT_S="7.5").planning
    assert env == PlanningLimits(7.5, 0.5)
    rrt = load(tmp_path, "", NLMANIP_PLANNING_RRT_TIMEOUT_S="1").planning
    assert rrt == PlanningLimits(rrt_timeout_s=1.0)


@pytest.mark.parametrize("value", ["0", "-1", "nan", "inf", "soon", "true", "[1]"])
def test_a_limit_that_is_no_positive_number_names_where_it_came_from(
    tmp_path: Path, value: str
) -> None:
    with pytest.raises(ConfigError, match=r"planning\.timeout_s must be a positive number"):
        load(tmp_path, f"planning:\n  timeout_s: {value}\n")
    with pytest.raises(ConfigError, match="NLMANIP_PLANNING_RRT_TIMEOUT_S must be a positive"):
        load(tmp_path, "", NLMANIP_PLANNING_RRT_TIMEOUT_S=value)


def test_an_unknown_planning_setting_lists_the_known_ones(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="timeout_s, rrt_timeout_s") as caught:
        load(tmp_path, "planning:\n  timeout: 30\n")
    assert "'timeout'" in caught.value.message


def test_the_planning_variables_are_not_taken_for_component_choices(tmp_path: Path) -> None:
    settings = load(tmp_path, "", NLMANIP_PLANNING_TIMEOUT_S="9")
    assert "planning_timeout_s" not in settings.components
