from __future__ import annotations

import os
from pathlib import Path

import pytest

from nlmanip.atomic import write_atomic
from nlmanip.stages.parse import Clause, LocateRelation, indented_tree


def test_atomic_write_replaces_whole_file(tmp_path: Path) -> None:
    target = tmp_path / "sub" / "labels.yaml"
    write_atomic(target, "old: 1\n")
    write_atomic(target, "new: 2\n")
    assert target.read_text() == "new: 2\n"
    assert [p.name for p in target.parent.iterdir()] == ["labels.yaml"]


def test_a_new_file_honours_the_umask_and_a_replaced_one_keeps_its_mode(tmp_path: Path) -> None:
    fresh = tmp_path / "plan.json"
    old = os.umask(0o022)
    try:
        write_atomic(fresh, "{}")
        assert fresh.stat().st_mode & 0o777 == 0o644  # mkstemp alone leaves 0600
        os.umask(0o077)
        write_atomic(tmp_path / "private.json", "{}")
        assert (tmp_path / "private.json").stat().st_mode & 0o777 == 0o600
    finally:
        os.umask(old)
    fresh.chmod(0o640)
    write_atomic(fresh, "{}\n")
    assert fresh.stat().st_mode & 0o777 == 0o640


def test_a_failed_atomic_write_keeps_the_old_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "labels.yaml"
    write_atomic(target, "old: 1\n")

    def broken_replace(src: str, dst: str) -> None:
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken_replace)
    with pytest.raises(OSError):
        write_atomic(target, "new: 2\n")
    assert target.read_text() == "old: 1\n"
    assert [p.name for p in tmp_path.iterdir()] == ["labels.yaml"]


def test_indented_tree_keeps_short_phrases_inline() -> None:
    tree = "(TOP (S (CL (VP (VT (V_TAKE take)) (NP (NPB (DT the) (NOM (N spray))))))))"
    assert indented_tree(tree, width=100) == tree
    lines = indented_tree(tree, width=30).splitlines()
    assert lines[0] == "(TOP" and any("(V_TAKE take)" in line for line in lines)
    assert indented_tree(tree, width=30).replace("\n", " ").count("(") == tree.count("(")


def test_clause_rejects_non_canonical_values() -> None:
    with pytest.raises(ValueError):
        Clause("put", "placing")
    with pytest.raises(ValueError):
        Clause("put", "pick_and_place", relation="on top of")
    with pytest.raises(ValueError):
        LocateRelation("beside", "plate")
