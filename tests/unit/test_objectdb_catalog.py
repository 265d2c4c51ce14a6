from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from nlmanip.config import Settings
from nlmanip.errors import ObjectDBError, UnknownObject
from nlmanip.objectdb.catalog import ObjectCatalog
from nlmanip.objectdb.ply import LabelledCloud, label_counts, read_ply, write_ply

PAPER_OBJECTS = {"spray_bottle", "drill", "tray", "mug", "plate", "bottle", "glass", "knife",
                 "bread", "screwdriver", "spoon"}  # fmt: skip


def _object(root: Path, name: str, body: str) -> Path:
    folder = root / name
    folder.mkdir(parents=True)
    (folder / "object.yaml").write_text(body)
    return folder


def test_the_repository_database_has_the_paper_objects() -> None:
    catalog = ObjectCatalog.load(Settings.load(environ={}).paths.objectdb)
    assert set(catalog.names()) >= PAPER_OBJECTS
    spray = catalog.get("spray")
    assert spray.name == "spray_bottle" and spray.kind == "device"
    assert "bottle" not in spray.synonyms  # CONTRACT: "the bottle" is not the spray bottle
    assert catalog.get("spray bottle").name == "spray_bottle"
    vocab = catalog.vocabulary()
    assert vocab.kind_of("bottle", ("spray",)) == "device"
    assert vocab.kind_of("bottle") == "container"
    assert "knife" in vocab.affordances["cut"]


def test_unknown_object_lists_the_known_ones() -> None:
    catalog = ObjectCatalog.load(Settings.load(environ={}).paths.objectdb)
    with pytest.raises(UnknownObject) as info:
        catalog.get("banana")
    assert "spray_bottle" in info.value.message and "drill" in info.value.candidates


@pytest.mark.parametrize(
    ("body", "field"),
    [
        ("name: cup\nkind: tool\n", "name"),  # differs from folder name "thing"
        ("name: thing\nkind: gadget\n", "kind"),
        ("name: thing\nkind: tool\nsynonyms: a string\n", "synonyms"),
        ("name: thing\nkind: tool\nmesh: ../../etc/passwd\n", "mesh"),
        ("name: thing\nkind: tool\nlabels: {validated: maybe}\n", "labels.validated"),
        ("kind: tool\n", "name"),
    ],
)
def test_malformed_entries_name_file_and_field(tmp_path: Path, body: str, field: str) -> None:
    """A bad folder is left out and reported — file and field named — and never hides the
    other objects."""
    _object(tmp_path, "thing", body)
    _object(tmp_path, "cup", "name: cup\nkind: container\n")
    catalog = ObjectCatalog.load(tmp_path)
    assert catalog.names() == ["cup"]
    [problem] = catalog.problems
    assert problem.field == field
    assert problem.file.endswith("thing/object.yaml")


def test_invalid_yaml_and_missing_file_are_typed(tmp_path: Path) -> None:
    _object(tmp_path, "thing", "name: [unclosed\n")
    [problem] = ObjectCatalog.load(tmp_path).problems
    assert isinstance(problem, ObjectDBError) and "not valid YAML" in problem.message
    (tmp_path / "other").mkdir()
    (tmp_path / "thing" / "object.yaml").unlink()
    messages = [p.message for p in ObjectCatalog.load(tmp_path).problems]
    assert len(messages) == 2 and all("missing object.yaml" in m for m in messages)


def test_reserved_folders_are_not_objects(tmp_path: Path) -> None:
    (tmp_path / "scenes").mkdir()
    (tmp_path / "robots").mkdir()
    _object(tmp_path, "cup", "name: cup\nkind: container\n")
    assert ObjectCatalog.load(tmp_path).names() == ["cup"]


def _cloud(n: int = 50) -> LabelledCloud:
    rng = np.random.default_rng(0)
    points = rng.normal(size=(n, 3)) * 0.05
    normals = points / np.linalg.norm(points, axis=1, keepdims=True)
    labels = rng.integers(0, 3, size=n).astype(np.uint8)
    return LabelledCloud(points, normals, labels)


def test_ply_round_trip_binary(tmp_path: Path) -> None:
    cloud = _cloud()
    write_ply(tmp_path / "cloud.ply", cloud)
    back = read_ply(tmp_path / "cloud.ply")
    assert np.allclose(back.points_object, cloud.points_object, atol=1e-6)
    assert np.array_equal(back.labels, cloud.labels)
    counts = label_counts(tmp_path / "cloud.ply")
    assert sum(counts.values()) == 50 and counts["A"] == int((cloud.labels == 1).sum())


def test_ply_ascii_is_read(tmp_path: Path) -> None:
    path = tmp_path / "a.ply"
    path.write_text(
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
        "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
        "property uchar label\nend_header\n0 0 0 0 0 1 0\n0.1 0 0 1 0 0 2\n"
    )
    cloud = read_ply(path)
    assert cloud.labels.tolist() == [0, 2] and cloud.points_object[1, 0] == pytest.approx(0.1)


def test_ply_without_normals_is_rejected_naming_the_field(tmp_path: Path) -> None:
    path = tmp_path / "n.ply"
    path.write_text(
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
        "property float z\nproperty uchar label\nend_header\n0 0 0 1\n"
    )
    with pytest.raises(ObjectDBError) as info:
        read_ply(path)
    assert info.value.field == "nx"


def test_truncated_binary_ply_is_rejected(tmp_path: Path) -> None:
    write_ply(tmp_path / "c.ply", _cloud())
    data = (tmp_path / "c.ply").read_bytes()
    (tmp_path / "c.ply").write_bytes(data[:-100])
    with pytest.raises(ObjectDBError, match="truncated"):
        read_ply(tmp_path / "c.ply")
