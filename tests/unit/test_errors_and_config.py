from __future__ import annotations

from pathlib import Path

import pytest

from nlmanip.config import Settings
from nlmanip.errors import (
    AmbiguityError,
    ConfigError,
    GroundingError,
    InputTooLong,
    NlmanipError,
    NoGraspFound,
    PlanningFailed,
    StageFailed,
    UnknownComponentError,
)


def test_errors_serialise_with_type_and_extra_fields() -> None:
    err = GroundingError("there is no banana; objects here: mug_1, tray_1", ["mug_1", "tray_1"])
    assert err.to_json() == {
        "type": "GroundingError",
        "message": "there is no banana; objects here: mug_1, tray_1",
        "candidates": ["mug_1", "tray_1"],
    }
    assert isinstance(AmbiguityError("two mugs", ["mug_1", "mug_2"]), GroundingError)


def test_exit_statuses_follow_the_contract() -> None:
    assert GroundingError("x", []).exit_status == 2
    assert NoGraspFound("x").exit_status == 3
    assert PlanningFailed("RRTConnect", 1.0, "no path").exit_status == 3
    assert StageFailed("parse", "p", "plug", RuntimeError("boom")).exit_status == 1


def test_unknown_component_lists_the_installed_ones() -> None:
    err = UnknownComponentError("parser", "spacy", ["nltk", "keyword"])
    assert "installed parsers: keyword, nltk" in err.message
    assert err.to_json()["candidates"] == ["keyword", "nltk"]


def test_input_too_long_says_what_would_work() -> None:
    err = InputTooLong(80, 60)
    assert "split it" in err.message and err.extra() == {"tokens": 80, "limit": 60}
    assert isinstance(err, NlmanipError)


def test_settings_defaults_point_into_the_repository() -> None:
    s = Settings.load(environ={})
    assert s.paths.objectdb.name == "objectdb" and s.paths.objectdb.is_dir()
    assert s.component("parser") == "nltk"


def test_environment_moves_data_and_selects_components(tmp_path: Path) -> None:
    env = {
        "NLMANIP_OBJECTDB": str(tmp_path / "db"),
        "NLMANIP_SESSIONS": str(tmp_path / "s"),
        "NLMANIP_CACHE": str(tmp_path / "c"),
        "NLMANIP_PARSER": "keyword",
        "NLMANIP_TRACE_PLUGINS": "1",
    }
    s = Settings.load(environ=env)
    assert s.paths.objectdb == (tmp_path / "db").resolve()
    assert s.paths.sessions == (tmp_path / "s").resolve()
    assert s.paths.cache == (tmp_path / "c").resolve()
    assert s.component("parser") == "keyword"
    assert "trace_plugins" not in s.components


def test_settings_file_is_read_and_env_wins(tmp_path: Path) -> None:
    f = tmp_path / "nlmanip.yaml"
    f.write_text("components:\n  parser: fancy\npaths:\n  cache: /tmp/x\nmax_tokens: 40\n")
    s = Settings.load(settings_file=f, environ={"NLMANIP_PARSER": "plain"})
    assert s.component("parser") == "plain"
    assert s.paths.cache == Path("/tmp/x").resolve()
    assert s.max_tokens == 40


@pytest.mark.parametrize(
    "content", ["components: [a, b]\n", "max_tokens: -3\n", "a: [unclosed\n", "- just a list\n"]
)
def test_malformed_settings_raise_config_error(tmp_path: Path, content: str) -> None:
    f = tmp_path / "bad.yaml"
    f.write_text(content)
    with pytest.raises(ConfigError) as info:
        Settings.load(settings_file=f, environ={})
    assert str(f) in info.value.message
