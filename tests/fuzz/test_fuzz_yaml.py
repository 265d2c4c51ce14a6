"""Fuzzing the YAML loaders: scenes (`nlmanip.scene`) and `object.yaml` (the catalogue).

Documents are a valid file with one field replaced, removed or added, or arbitrary YAML, or
arbitrary text. Each loads or is refused with an `ObjectDBError` naming the file — and the field
whenever the document is a mapping, since then some field is at fault. Paths in `object.yaml`
(`mesh`, `cloud`, `urdf`) never resolve outside the object's folder.
"""

from __future__ import annotations

import copy
import math
import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from budget import budget
from hypothesis import given
from hypothesis import strategies as st

from nlmanip.config import Settings
from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.catalog import ObjectCatalog, load_entry
from nlmanip.scene import Scene, parse_scene

_SCRATCH = Path(tempfile.mkdtemp(prefix="nlmanip-fuzz-yaml-"))
CATALOG = ObjectCatalog.load(Settings.load(environ={}).paths.objectdb)
SCENE: dict[str, Any] = yaml.safe_load(
    (CATALOG.root / "scenes" / "tabletop.yaml").read_text(encoding="utf-8")
)
OBJECT: dict[str, Any] = {
    "name": "thing",
    "synonyms": ["widget"],
    "kind": "tool",
    "verbs": ["stir"],
    "mesh": "mesh.obj",
    "cloud": "cloud.ply",
    "urdf": "thing.urdf",
    "mass_kg": 0.2,
    "rgba": [0.5, 0.5, 0.5, 1.0],
    "labels": {"validated": True, "validated_by": "me", "source": "manual"},
}

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(2**70), 2**70),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=30),
    st.sampled_from(["../../etc/passwd", "/etc/passwd", "..", "mug", "mug_1", "red", "tool"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5), st.dictionaries(st.text(max_size=10), inner, max_size=5)
    ),
    max_leaves=12,
)


def _paths(doc: Any, prefix: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    """Every key path into `doc`, for picking one field to break."""
    out = [prefix] if prefix else []
    if isinstance(doc, dict):
        for k, v in doc.items():
            out += _paths(v, (*prefix, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            out += _paths(v, (*prefix, i))
    return out


@st.composite
def mutated(draw: st.DrawFn, valid: dict[str, Any]) -> Any:
    doc = copy.deepcopy(valid)
    for _ in range(draw(st.integers(1, 3))):
        path = draw(st.sampled_from(_paths(doc)))
        parent = doc
        for key in path[:-1]:
            parent = parent[key]
        action = draw(st.sampled_from(["replace", "delete", "add"]))
        if action == "delete" and isinstance(parent, dict):
            del parent[path[-1]]
        elif action == "add" and isinstance(parent, dict):
            parent[draw(st.text(max_size=8))] = draw(values)
        else:
            parent[path[-1]] = draw(values)
    return doc


def documents(valid: dict[str, Any]) -> st.SearchStrategy[str]:
    def dump(doc: Any) -> str:
        return yaml.safe_dump(doc, allow_unicode=True)

    return st.one_of(
        mutated(valid).map(dump),
        values.map(dump),
        st.text(max_size=200),
        st.sampled_from(["", "---", "[1, 2", "a: b: c", "!!python/object:os.system ls", "*x"]),
    )


def _is_mapping(text: str) -> bool:
    try:
        return isinstance(yaml.safe_load(text), dict)
    except yaml.YAMLError:
        return False


@budget(300)
@given(documents(SCENE))
def test_scene_files_load_or_are_refused_naming_file_and_field(text: str) -> None:
    path = _SCRATCH / "scene.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        scene = parse_scene(path, CATALOG)
    except ObjectDBError as exc:
        assert exc.file == str(path) and str(path) in exc.message
        if _is_mapping(text):
            assert exc.field and repr(exc.field) in exc.message
        return
    assert isinstance(scene, Scene) and scene.objects
    assert len(set(scene.ids())) == len(scene.ids())
    numbers = [*scene.table.center, *scene.table.size, scene.reach.min_m, scene.reach.max_m]
    numbers += [v for o in scene for v in (*o.pose.position, *o.pose.orientation)]
    assert all(math.isfinite(v) for v in numbers)


@pytest.mark.parametrize(
    ("key", "value", "field"),
    [
        ("table", {"center": [float("inf"), 0, 0], "size": [1, 1, 0.05]}, "table"),
        ("table", {"center": [0.6, 0, 0], "size": [True, 1, 0.05]}, "table"),
        ("reach", {"min": 0.3, "max": float("nan")}, "reach"),
        ("reach", {"min": False, "max": 0.8}, "reach"),
    ],
)
def test_non_numbers_in_a_scene_are_refused(key: str, value: Any, field: str) -> None:
    path = _SCRATCH / "numbers.yaml"
    path.write_text(yaml.safe_dump({**SCENE, key: value}), encoding="utf-8")
    with pytest.raises(ObjectDBError) as info:
        parse_scene(path, CATALOG)
    assert info.value.field == field


@budget(300)
@given(documents(OBJECT))
def test_object_yaml_loads_or_is_refused_naming_file_and_field(text: str) -> None:
    folder = _SCRATCH / "thing"
    folder.mkdir(exist_ok=True)
    (folder / "object.yaml").write_text(text, encoding="utf-8")
    try:
        entry = load_entry(folder)
    except ObjectDBError as exc:
        assert exc.file == str(folder / "object.yaml") and exc.file in exc.message
        if _is_mapping(text):
            assert exc.field and repr(exc.field) in exc.message
        return
    assert entry.name == "thing"
    for path in (entry.mesh_path, entry.cloud_path, entry.urdf_path):
        assert path is None or path.is_relative_to(folder.resolve())
