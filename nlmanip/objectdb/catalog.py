"""The object database's catalogue: `objectdb/<name>/object.yaml`, strictly loaded.

Only the descriptive fields live here (name, synonyms, kind, verbs, file names and label
status); geometry (clouds, meshes) is loaded by the modules that need it. Loading is strict and
names the file and field of every problem, because a silently skipped object shows up later as
a baffling "there is no spray bottle".
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml

from nlmanip.atomic import write_atomic
from nlmanip.errors import ObjectDBError, UnknownObject
from nlmanip.stages.parse import OBJECT_KINDS, ObjectVocabulary

#: Folders of the database that hold no object.
RESERVED_FOLDERS = frozenset({"scenes", "robots", "tables"})
_NAME = re.compile(r"^[a-z][a-z0-9]*(?:_[a-z0-9]+)*$")
LABEL_SOURCES = ("lccp", "manual")


@dataclass(frozen=True)
class LabelStatus:
    """Whether a person has validated the object's A/E/F labels (`object.yaml`, `labels:`).

    `geometry_hash` is the hash of the mesh the labels were validated on: a changed mesh is
    never silently relabelled, it comes back unvalidated.
    """

    validated: bool = False
    validated_by: str | None = None
    validated_at: str | None = None
    source: str | None = None
    geometry_hash: str | None = None

    def to_yaml(self) -> dict[str, Any]:
        return {
            "validated": self.validated,
            "validated_by": self.validated_by,
            "validated_at": self.validated_at,
            "source": self.source,
            "geometry_hash": self.geometry_hash,
        }


@dataclass(frozen=True)
class ObjectEntry:
    """One object of the database, as its `object.yaml` describes it.

    `mesh_path` and `cloud_path` are absolute paths inside `folder`, or None before the object has
    geometry.
    """

    name: str
    synonyms: tuple[str, ...]
    kind: str
    verbs: tuple[str, ...]
    folder: Path
    mesh_path: Path | None = None
    cloud_path: Path | None = None
    labels: LabelStatus | None = None
    urdf_path: Path | None = None
    mass_kg: float | None = None
    rgba: tuple[float, float, float, float] | None = None
    geometry_hash: str | None = None

    @property
    def yaml_path(self) -> Path:
        return self.folder / "object.yaml"

    def label_warning(self) -> str | None:
        """What to tell a person using this object whose labels nobody has validated (None
        once someone has): the grasp may then put fingers where it must not."""
        if self.labels is not None and self.labels.validated:
            return None
        return (
            f"the A/E/F labels of {self.name} were never validated by a person: check them "
            f"with `nlmanip labels review {self.name}`, then `nlmanip labels accept {self.name}`"
        )

    def require_cloud(self) -> Path:
        """The cloud file, or an `ObjectDBError` saying the object has no geometry yet."""
        if self.cloud_path is None or not self.cloud_path.is_file():
            raise ObjectDBError(
                f"object {self.name!r} has no point cloud yet; build it with "
                "scripts/build_objects.py or import a mesh with `nlmanip objects add`",
                str(self.yaml_path),
                "cloud",
            )
        return self.cloud_path

    def phrases(self) -> tuple[str, ...]:
        """Every phrase that names this object: its name with spaces, then its synonyms."""
        return (self.name.replace("_", " "), *self.synonyms)


class ObjectCatalog:
    """Every object of one database folder, by name."""

    def __init__(self, root: Path, entries: Mapping[str, ObjectEntry]) -> None:
        self.root = root
        self._entries = dict(sorted(entries.items()))

    @classmethod
    def load(cls, root: Path) -> ObjectCatalog:
        if not root.is_dir():
            raise ObjectDBError("the object database folder does not exist", str(root))
        entries, problems = {}, []
        for folder in sorted(p for p in root.iterdir() if p.is_dir()):
            if folder.name in RESERVED_FOLDERS or folder.name.startswith((".", "_")):
                continue
            try:
                entry = load_entry(folder)
            except ObjectDBError as exc:
                # one bad folder (a half-finished import, a hand edit) must not hide the rest
                problems.append(exc)
                continue
            entries[entry.name] = entry
        catalog = cls(root, entries)
        catalog.problems = tuple(problems)
        return catalog

    #: Why each object folder that could not be read was left out (file and field named).
    problems: tuple[ObjectDBError, ...] = ()

    def __iter__(self) -> Iterator[ObjectEntry]:
        return iter(self._entries.values())

    def __len__(self) -> int:
        return len(self._entries)

    def names(self) -> list[str]:
        return list(self._entries)

    def get(self, name: str) -> ObjectEntry:
        """The object called `name` or one of its synonyms ("spray" → spray_bottle)."""
        key = name.strip().lower()
        if key.replace(" ", "_") in self._entries:
            return self._entries[key.replace(" ", "_")]
        for entry in self._entries.values():
            if key in entry.synonyms:
                return entry
        raise UnknownObject(name, self.names())

    def vocabulary(self) -> ObjectVocabulary:
        kinds: dict[str, str] = {}
        affordances: dict[str, list[str]] = {}
        for entry in self._entries.values():
            for phrase in entry.phrases():
                kinds.setdefault(phrase, entry.kind)
            for verb in entry.verbs:
                affordances.setdefault(verb, []).append(entry.name)
        return ObjectVocabulary(
            kinds=MappingProxyType(kinds),
            affordances=MappingProxyType({v: tuple(n) for v, n in affordances.items()}),
        )


def edit_synonyms(root: Path, name: str, verb: str, word: str) -> list[str]:
    """Add or remove a synonym of object `name` in its `object.yaml`, atomically; returns the
    synonyms now. `ObjectDBError` for an unknown object, a word another object already
    answers to, or one it does not have."""
    catalog = ObjectCatalog.load(root)
    entry = catalog.get(name)
    word = " ".join(word.strip().lower().split())
    if not word:
        raise ObjectDBError("a synonym is a word or a few", str(entry.yaml_path), "synonyms")
    data = yaml.safe_load(entry.yaml_path.read_text(encoding="utf-8"))
    synonyms = list(data.get("synonyms") or [])
    if verb == "add":
        taken = next((e.name for e in catalog if e.name != entry.name and word in e.synonyms), None)
        if taken is not None or word.replace(" ", "_") in catalog.names():
            raise ObjectDBError(
                f"{word!r} already names {taken or word}: a synonym must name one object",
                str(entry.yaml_path),
                "synonyms",
            )
        if word not in synonyms:
            synonyms.append(word)
    elif word in synonyms:
        synonyms.remove(word)
    else:
        raise ObjectDBError(
            f"{entry.name} has no synonym {word!r}; it has {', '.join(synonyms) or 'none'}",
            str(entry.yaml_path),
            "synonyms",
        )
    data["synonyms"] = synonyms
    write_atomic(entry.yaml_path, yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return synonyms


def load_entry(folder: Path) -> ObjectEntry:
    path = folder / "object.yaml"
    where = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ObjectDBError("missing object.yaml", where) from None
    except (OSError, ValueError) as exc:  # ValueError: not UTF-8, or a NUL in the path
        raise ObjectDBError(f"unreadable: {exc}", where) from exc
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ObjectDBError(f"not valid YAML: {exc}", where) from exc
    if not isinstance(data, dict):
        raise ObjectDBError("must hold a mapping of fields", where)

    name = _str(data, "name", where)
    if not _NAME.match(name):
        raise ObjectDBError("must be lowercase words joined by underscores", where, "name")
    if name != folder.name:
        raise ObjectDBError(f"must equal the folder name {folder.name!r}", where, "name")
    kind = _str(data, "kind", where)
    if kind not in OBJECT_KINDS:
        raise ObjectDBError(f"must be one of {', '.join(OBJECT_KINDS)}", where, "kind")
    return ObjectEntry(
        name=name,
        synonyms=tuple(s.lower() for s in _str_list(data, "synonyms", where)),
        kind=kind,
        verbs=tuple(v.lower() for v in _str_list(data, "verbs", where)),
        folder=folder,
        mesh_path=_inside(folder, data, "mesh", where),
        cloud_path=_inside(folder, data, "cloud", where),
        labels=_labels(data, where),
        urdf_path=_inside(folder, data, "urdf", where),
        mass_kg=_positive(data, "mass_kg", where),
        rgba=_rgba(data, where),
        geometry_hash=None if data.get("geometry_hash") is None else str(data["geometry_hash"]),
    )


def _str(data: Mapping[str, Any], key: str, where: str) -> str:
    value = data.get(key)
    if not isinstance(value, str) or not value.strip():
        raise ObjectDBError("required, a non-empty string", where, key)
    return value.strip()


def _str_list(data: Mapping[str, Any], key: str, where: str) -> list[str]:
    value = data.get(key, [])
    if value is None:
        return []
    if not isinstance(value, list) or not all(isinstance(v, str) and v.strip() for v in value):
        raise ObjectDBError("must be a list of non-empty strings", where, key)
    return [v.strip() for v in value]


def _inside(folder: Path, data: Mapping[str, Any], key: str, where: str) -> Path | None:
    if data.get(key) is None:
        return None
    rel = _str(data, key, where)
    resolved = (folder / rel).resolve()
    if not resolved.is_relative_to(folder.resolve()):
        raise ObjectDBError(f"path {rel!r} escapes the object's folder", where, key)
    return resolved


def _labels(data: Mapping[str, Any], where: str) -> LabelStatus | None:
    raw = data.get("labels")
    if raw is None:
        return None
    if not isinstance(raw, dict):
        raise ObjectDBError("must be a mapping", where, "labels")
    validated = raw.get("validated", False)
    if not isinstance(validated, bool):
        raise ObjectDBError("must be true or false", where, "labels.validated")
    source = raw.get("source")
    if source is not None and source not in LABEL_SOURCES:
        raise ObjectDBError(f"must be one of {', '.join(LABEL_SOURCES)}", where, "labels.source")
    at = raw.get("validated_at")
    if isinstance(at, datetime):
        at = at.isoformat()
    return LabelStatus(
        validated=validated,
        validated_by=None if raw.get("validated_by") is None else str(raw["validated_by"]),
        validated_at=None if at is None else str(at),
        source=source,
        geometry_hash=None if raw.get("geometry_hash") is None else str(raw["geometry_hash"]),
    )


def _positive(data: Mapping[str, Any], key: str, where: str) -> float | None:
    value = data.get(key)
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, int | float) or value <= 0:
        raise ObjectDBError("must be a positive number", where, key)
    return float(value)


def _rgba(data: Mapping[str, Any], where: str) -> tuple[float, float, float, float] | None:
    value = data.get("rgba")
    if value is None:
        return None
    ok = isinstance(value, list) and len(value) == 4
    if not ok or not all(isinstance(v, int | float) and 0 <= v <= 1 for v in value):
        raise ObjectDBError("must be four numbers in [0, 1]", where, "rgba")
    r, g, b, a = (float(v) for v in value)
    return r, g, b, a
