"""Settings: which component runs each stage, where the data lives, and the few limits users tune.

Precedence, lowest first: built-in defaults, a YAML settings file (`NLMANIP_SETTINGS`, else
`nlmanip.yaml` in the repository root), then `NLMANIP_*` environment variables:
`NLMANIP_OBJECTDB`, `NLMANIP_SESSIONS`, `NLMANIP_CACHE` move the data folders;
`NLMANIP_<KIND>` (e.g. `NLMANIP_PARSER=keyword`) selects a component by name.

Planning limits (`PlanningLimits`), in the file as

    planning:
      timeout_s: 120      # the whole motion-planning call; the worker is stopped after it
      rrt_timeout_s: 10.0 # each RRTConnect query's wall-time safety cap

or as `NLMANIP_PLANNING_TIMEOUT_S` and `NLMANIP_PLANNING_RRT_TIMEOUT_S`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from nlmanip.errors import ConfigError

#: The repository this package was installed from (editable install) or, failing that, the cwd.
#: Tries an instruction gets in all when nobody says (`plan --attempts`, `nlmanip.recovery`).
DEFAULT_ATTEMPTS = 3
_PACKAGE_ROOT = Path(__file__).resolve().parent.parent
REPO_ROOT = _PACKAGE_ROOT if (_PACKAGE_ROOT / "objectdb").is_dir() else Path.cwd()

#: Component kind → name of the built-in that runs it unless settings choose another.
DEFAULT_COMPONENTS: Mapping[str, str] = MappingProxyType(
    {
        "parser": "nltk",
        "clusterer": "lccp",
        "spatial": "gaussian",
        "hand": "dlr_hit_ii",
        "grasp": "icr",
        "motion": "integrated",
        "simulator": "pybullet",
        "viewer": "meshcat",
        # `pybullet` tries pick grasps in physics before the planners choose them (`none`:
        # no checks; README, "Using a device from any pose")
        "grasp_checker": "pybullet",
    }
)


@dataclass(frozen=True)
class DataPaths:
    """Folders nlmanip reads and writes; all absolute."""

    objectdb: Path
    sessions: Path
    cache: Path


@dataclass(frozen=True)
class PlanningLimits:
    """Wall-time bounds of motion planning [s].

    `timeout_s` bounds one whole `plan` call: past it the planner's worker process is stopped
    and `PlanningTimeout` raised. Each RRTConnect query is bounded by iterations (search and
    simplification), so a seed gives the same path on any load; `rrt_timeout_s` is only a
    safety cap on one query, far above what the iterations take on a quiet machine (a query
    it stops is counted, as its outcome then depends on the machine).
    """

    timeout_s: float = 120.0
    rrt_timeout_s: float = 10.0


@dataclass(frozen=True)
class Settings:
    """Everything a `Pipeline` needs to know before it runs.

    `components` maps a component kind (`parser`, ...) to the registered name to use.
    `max_tokens` bounds an instruction's length before parsing (`CONTRACT.md`: ~60);
    `planning` bounds motion planning's wall time.
    """

    paths: DataPaths
    components: Mapping[str, str] = field(default_factory=lambda: DEFAULT_COMPONENTS)
    max_tokens: int = 60
    planning: PlanningLimits = field(default_factory=PlanningLimits)

    def component(self, kind: str) -> str:
        return self.components.get(kind, DEFAULT_COMPONENTS.get(kind, ""))

    def __reduce__(self) -> tuple[Any, ...]:
        # a mappingproxy does not pickle; settings cross to Ray workers and planner processes
        return (_settings, (self.paths, dict(self.components), self.max_tokens, self.planning))

    def with_components(self, **chosen: str) -> Settings:
        return replace(self, components=MappingProxyType({**self.components, **chosen}))

    @classmethod
    def load(
        cls, settings_file: Path | None = None, environ: Mapping[str, str] | None = None
    ) -> Settings:
        env = os.environ if environ is None else environ
        path = settings_file or _settings_file(env)
        data = _read_yaml(path) if path is not None else {}
        paths_data = _section(data, "paths", path)
        components = dict(DEFAULT_COMPONENTS)
        components.update({k: str(v) for k, v in _section(data, "components", path).items()})
        for key, value in env.items():
            if key.startswith("NLMANIP_") and key[8:].lower() in _component_kinds(components):
                components[key[8:].lower()] = value
        paths = DataPaths(
            objectdb=_path(env, "NLMANIP_OBJECTDB", paths_data.get("objectdb"), "objectdb"),
            sessions=_path(env, "NLMANIP_SESSIONS", paths_data.get("sessions"), "sessions"),
            cache=_path(env, "NLMANIP_CACHE", paths_data.get("cache"), ".cache"),
        )
        max_tokens = data.get("max_tokens", 60)
        if not isinstance(max_tokens, int) or max_tokens < 1:
            raise ConfigError(f"{path}: max_tokens must be a positive integer, not {max_tokens!r}")
        return cls(
            paths=paths,
            components=MappingProxyType(components),
            max_tokens=max_tokens,
            planning=_planning(_section(data, "planning", path), env, path),
        )


def _settings(
    paths: DataPaths, components: dict[str, str], max_tokens: int, planning: PlanningLimits
) -> Settings:
    return Settings(paths, MappingProxyType(components), max_tokens, planning)


def _planning(
    section: Mapping[str, Any], env: Mapping[str, str], path: Path | None
) -> PlanningLimits:
    known = [f.name for f in fields(PlanningLimits)]
    if set(section) - set(known):
        raise ConfigError(
            f"settings file {path}: unknown planning setting(s) {sorted(set(section) - set(known))}"
            f"; known: {', '.join(known)}"
        )
    limits = PlanningLimits()
    for name in known:
        var = f"NLMANIP_PLANNING_{name.upper()}"
        if var in env:
            limits = replace(limits, **{name: _seconds(env[var], var)})
        elif name in section:
            limits = replace(limits, **{name: _seconds(section[name], f"{path}: planning.{name}")})
    return limits


def _seconds(raw: Any, where: str) -> float:
    try:
        value = float(raw)
    except (TypeError, ValueError):
        value = math.nan
    if isinstance(raw, bool) or not math.isfinite(value) or value <= 0:
        raise ConfigError(f"{where} must be a positive number of seconds (e.g. 60), not {raw!r}")
    return value


def _component_kinds(components: Mapping[str, str]) -> set[str]:
    # Kinds known to the core plus any the settings file mentions; keeps unrelated NLMANIP_*
    # variables (NLMANIP_CACHE, NLMANIP_TRACE_PLUGINS) from being read as component choices.
    from nlmanip.registry import COMPONENT_KINDS

    return set(COMPONENT_KINDS) | set(components)


def _settings_file(env: Mapping[str, str]) -> Path | None:
    if "NLMANIP_SETTINGS" in env:
        return Path(env["NLMANIP_SETTINGS"])
    default = REPO_ROOT / "nlmanip.yaml"
    return default if default.is_file() else None


def _read_yaml(path: Path) -> dict[str, Any]:
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"cannot read settings file {path}: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise ConfigError(f"settings file {path} is not valid YAML: {exc}") from exc
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise ConfigError(f"settings file {path} must hold a mapping, not {type(data).__name__}")
    return data


def _section(data: Mapping[str, Any], name: str, path: Path | None) -> dict[str, Any]:
    section = data.get(name) or {}
    if not isinstance(section, dict):
        raise ConfigError(f"settings file {path}: {name!r} must be a mapping")
    return section


def _path(env: Mapping[str, str], var: str, configured: Any, default: str) -> Path:
    raw = env.get(var) or configured or (REPO_ROOT / default)
    return Path(str(raw)).expanduser().resolve()
