"""Files nlmanip reads are data, and paths in them stay where they belong.

Session files are JSON, settings, scenes and `object.yaml` are read with `yaml.safe_load`, caches
are numpy arrays without pickles; paths an `object.yaml` names (`mesh`, `cloud`, `urdf`) cannot
leave the object's folder, by `..`, an absolute path or a symbolic link.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from nlmanip.errors import ObjectDBError
from nlmanip.objectdb.catalog import load_entry
from nlmanip.sessions import SessionFileError, create, list_sessions

ROOT = Path(__file__).resolve().parents[2]
SOURCES = sorted(
    p
    for folder in ("nlmanip", "plugins")
    for p in (ROOT / folder).rglob("*.py")
    if "build" not in p.relative_to(ROOT).parts
)
#: Where objects cross as pickles between processes (the planner's worker, the benchmark's
#: executors), never through a file.
PICKLE_ALLOWED = {"plugins/nlmanip_motion_ompl/worker.py", "nlmanip/benchmark/executors.py"}
UNSAFE = {
    "yaml.load(": re.compile(r"\byaml\.load\("),
    "yaml.unsafe_load / full_load": re.compile(r"\byaml\.(unsafe_load|full_load|load_all)\("),
    "a YAML Loader other than SafeLoader": re.compile(r"Loader\s*=\s*yaml\.(Full|Unsafe)?Loader\b"),
    "np.load(..., allow_pickle=True)": re.compile(r"allow_pickle\s*=\s*True"),
    "marshal / shelve": re.compile(r"^\s*(import|from)\s+(marshal|shelve)\b", re.M),
    "eval / exec of text": re.compile(r"(?<![\w.])(eval|exec)\("),
}


def _code(path: Path) -> str:
    """The file without comments and docstring lines, so prose may name what code may not do."""
    return "\n".join(line.split("#", 1)[0] for line in path.read_text().splitlines())


def test_the_scan_sees_the_loaders() -> None:
    names = {p.relative_to(ROOT).as_posix() for p in SOURCES}
    assert {"nlmanip/scene.py", "nlmanip/sessions.py", "nlmanip/objectdb/catalog.py"} <= names


@pytest.mark.parametrize("what", UNSAFE)
def test_no_loader_can_run_code_from_a_file(what: str) -> None:
    hits = [p.relative_to(ROOT).as_posix() for p in SOURCES if UNSAFE[what].search(_code(p))]
    assert not hits, f"{what} in {hits}"


def test_pickle_is_used_only_between_processes_never_on_files() -> None:
    users = {
        p.relative_to(ROOT).as_posix()
        for p in SOURCES
        if re.search(r"^\s*(import|from)\s+(c?pickle|dill|joblib)\b", _code(p), re.M)
        or "pickle.load" in _code(p)
    }
    assert users <= PICKLE_ALLOWED, f"pickle used in {sorted(users - PICKLE_ALLOWED)}"


def test_yaml_files_are_read_with_safe_load() -> None:
    for name in ("nlmanip/scene.py", "nlmanip/config.py", "nlmanip/objectdb/catalog.py"):
        assert "yaml.safe_load(" in (ROOT / name).read_text(), name


def test_a_yaml_tag_that_would_build_an_object_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "thing"
    folder.mkdir()
    (folder / "object.yaml").write_text(
        "name: !!python/object/apply:os.system ['touch pwned']\nkind: tool\n"
    )
    with pytest.raises(ObjectDBError, match="not valid YAML"):
        load_entry(folder)
    assert not (tmp_path / "pwned").exists() and not Path("pwned").exists()


def test_session_files_are_json_and_a_pickle_is_refused(tmp_path: Path) -> None:
    import pickle

    session = create(tmp_path, "tabletop")
    (session.folder / "session.json").write_bytes(pickle.dumps({"scene": "tabletop"}))
    with pytest.raises(SessionFileError) as info:
        list_sessions(tmp_path)
    assert info.value.file.endswith("session.json")


@pytest.mark.parametrize("field", ["mesh", "cloud", "urdf"])
@pytest.mark.parametrize(
    "value", ["../other/cloud.ply", "../../etc/passwd", "/etc/passwd", "sub/../../x.ply", ".."]
)
def test_object_paths_cannot_leave_the_object_folder(
    tmp_path: Path, field: str, value: str
) -> None:
    folder = tmp_path / "thing"
    folder.mkdir()
    (folder / "object.yaml").write_text(f"name: thing\nkind: tool\n{field}: {value!r}\n")
    with pytest.raises(ObjectDBError, match="escapes") as info:
        load_entry(folder)
    assert info.value.field == field


def test_a_symbolic_link_out_of_the_folder_is_refused(tmp_path: Path) -> None:
    folder = tmp_path / "thing"
    folder.mkdir()
    (tmp_path / "secret.ply").write_text("ply\n")
    (folder / "cloud.ply").symlink_to(tmp_path / "secret.ply")
    (folder / "object.yaml").write_text("name: thing\nkind: tool\ncloud: cloud.ply\n")
    with pytest.raises(ObjectDBError, match="escapes"):
        load_entry(folder)
    (folder / "inside.ply").write_text("ply\n")
    (folder / "cloud.ply").unlink()
    (folder / "cloud.ply").symlink_to(folder / "inside.ply")
    assert load_entry(folder).cloud_path == (folder / "inside.ply").resolve()
