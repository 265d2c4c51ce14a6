"""Scenes: a table and objects of the database posed on it (`objectdb/scenes/<name>.yaml`).

Schema (documented in `objectdb/scenes/README.md`)::

    name: tabletop
    table: {center: [0.65, 0.0, -0.025], size: [0.8, 1.2, 0.05]}   # metres, world frame
    objects:
      - id: mug_1                    # <name>_<n>
        name: mug                    # an object of the database
        pose: {position: [0.66, 0.02, 0.0], orientation: [0, 0, 0, 1]}
        color: red                   # optional, for "the red mug"

The robot base is the world origin, facing +x; the table top is where objects rest.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import yaml

from nlmanip.errors import NlmanipError, ObjectDBError
from nlmanip.geometry import Pose
from nlmanip.objectdb.catalog import ObjectCatalog, ObjectEntry

_ID = re.compile(r"^([a-z][a-z0-9]*(?:_[a-z0-9]+)*)_(\d+)$")
TABLE_ID = "table"
#: Colour words a scene's `color` may use, and that attributes are matched against.
COLORS = frozenset(
    "red green blue yellow white black orange purple pink brown grey gray silver beige".split()
)


class UnknownScene(NlmanipError):
    """No scene of that name (the message lists the scenes there are)."""


@dataclass(frozen=True)
class Table:
    """The support everything starts on: a box, `center` and `size` [m] in the world frame."""

    center: tuple[float, float, float]
    size: tuple[float, float, float]

    @property
    def top_z(self) -> float:
        return self.center[2] + self.size[2] / 2

    def contains_xy(self, x: float, y: float, margin: float = 0.0) -> bool:
        return (
            abs(x - self.center[0]) <= self.size[0] / 2 - margin
            and abs(y - self.center[1]) <= self.size[1] / 2 - margin
        )


@dataclass(frozen=True)
class SceneObject:
    """One object in the scene: its id (`mug_1`), database entry, pose and optional colour."""

    id: str
    entry: ObjectEntry
    pose: Pose
    color: str | None = None

    @property
    def name(self) -> str:
        return self.entry.name


@dataclass(frozen=True)
class Reach:
    """Horizontal distances from the robot base within which goals are reachable [m]."""

    min_m: float = 0.30
    max_m: float = 0.75


@dataclass(frozen=True)
class Scene:
    name: str
    table: Table
    objects: tuple[SceneObject, ...]
    source: Path | None = field(default=None, compare=False)
    reach: Reach = field(default_factory=Reach)

    def __iter__(self) -> Iterator[SceneObject]:
        return iter(self.objects)

    def ids(self) -> list[str]:
        return [o.id for o in self.objects]

    def get(self, object_id: str) -> SceneObject:
        for o in self.objects:
            if o.id == object_id:
                return o
        raise NlmanipError(f"the scene has no object {object_id!r}; it has {', '.join(self.ids())}")

    def with_pose(self, object_id: str, pose: Pose) -> Scene:
        """This scene with one object moved (the world after an instruction)."""
        self.get(object_id)
        objects = tuple(replace(o, pose=pose) if o.id == object_id else o for o in self.objects)
        return replace(self, objects=objects)


def scenes_folder(objectdb: Path) -> Path:
    return objectdb / "scenes"


def list_scenes(objectdb: Path) -> list[str]:
    folder = scenes_folder(objectdb)
    return sorted(p.stem for p in folder.glob("*.yaml")) if folder.is_dir() else []


def load_scene(name_or_path: str, catalog: ObjectCatalog) -> Scene:
    """A scene by name (`objectdb/scenes/<name>.yaml`) or by the path of a YAML file."""
    candidate = Path(name_or_path)
    if candidate.suffix in (".yaml", ".yml") or candidate.is_file():
        path = candidate
        if not path.is_file():
            raise UnknownScene(f"there is no scene file {path}")
    else:
        path = scenes_folder(catalog.root) / f"{name_or_path}.yaml"
        if not path.is_file():
            known = ", ".join(list_scenes(catalog.root)) or "none"
            raise UnknownScene(f"there is no scene {name_or_path!r}; scenes: {known}")
    return parse_scene(path, catalog)


def parse_scene(path: Path, catalog: ObjectCatalog) -> Scene:
    where = str(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:  # ValueError: not UTF-8, or a NUL in the path
        raise ObjectDBError(f"unreadable: {exc}", where) from exc
    except yaml.YAMLError as exc:
        raise ObjectDBError(f"not valid YAML: {exc}", where) from exc
    if not isinstance(data, dict):
        raise ObjectDBError("a scene file holds a mapping", where)
    table = _table(data.get("table"), where)
    raw_objects = data.get("objects")
    if not isinstance(raw_objects, list) or not raw_objects:
        raise ObjectDBError("must be a non-empty list", where, "objects")
    objects: list[SceneObject] = []
    seen: set[str] = set()
    for index, raw in enumerate(raw_objects):
        objects.append(_object(raw, index, catalog, where, seen))
    name = str(data.get("name") or path.stem)
    return Scene(name, table, tuple(objects), path, _reach(data.get("reach"), where))


def _reach(raw: Any, where: str) -> Reach:
    if raw is None:
        return Reach()
    ok = isinstance(raw, dict) and all(_number(raw.get(k)) for k in ("min", "max"))
    if not ok or not 0 <= raw["min"] < raw["max"]:
        raise ObjectDBError("needs 0 <= min < max [m]", where, "reach")
    return Reach(float(raw["min"]), float(raw["max"]))


def _number(value: Any) -> bool:
    """A finite int or float; YAML's `true` and `.inf` are not lengths."""
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def _three(value: Any) -> tuple[float, float, float] | None:
    if not (isinstance(value, list) and len(value) == 3 and all(_number(x) for x in value)):
        return None
    return (float(value[0]), float(value[1]), float(value[2]))


def _table(raw: Any, where: str) -> Table:
    if not isinstance(raw, dict):
        raise ObjectDBError("needs center and size", where, "table")
    center, size = _three(raw.get("center")), _three(raw.get("size"))
    if center is None or size is None:
        raise ObjectDBError("center and size are three numbers [m]", where, "table")
    if min(size) <= 0:
        raise ObjectDBError("size must be positive", where, "table.size")
    return Table(center, size)


def _object(
    raw: Any, index: int, catalog: ObjectCatalog, where: str, seen: set[str]
) -> SceneObject:
    field_ = f"objects[{index}]"
    if not isinstance(raw, dict):
        raise ObjectDBError("must be a mapping with id, name, pose", where, field_)
    object_id, name = raw.get("id"), raw.get("name")
    if not isinstance(name, str):
        raise ObjectDBError("needs the name of a database object", where, f"{field_}.name")
    try:
        entry = catalog.get(name)
    except NlmanipError as exc:
        raise ObjectDBError(exc.message, where, f"{field_}.name") from exc
    if not isinstance(object_id, str) or not _ID.match(object_id):
        raise ObjectDBError(f"ids look like {entry.name}_1", where, f"{field_}.id")
    if _ID.match(object_id).group(1) != entry.name:  # type: ignore[union-attr]
        raise ObjectDBError(
            f"the id of a {entry.name} starts with {entry.name}_", where, f"{field_}.id"
        )
    if object_id in seen:
        raise ObjectDBError(f"duplicate id {object_id!r}", where, f"{field_}.id")
    seen.add(object_id)
    try:
        pose = Pose.from_json(raw.get("pose"))
    except ValueError as exc:
        raise ObjectDBError(str(exc), where, f"{field_}.pose") from exc
    color = raw.get("color")
    if color is not None and (not isinstance(color, str) or color.lower() not in COLORS):
        raise ObjectDBError(
            f"colour must be one of {', '.join(sorted(COLORS))}", where, f"{field_}.color"
        )
    return SceneObject(object_id, entry, pose, None if color is None else color.lower())
