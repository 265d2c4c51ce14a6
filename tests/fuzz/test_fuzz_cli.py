"""Fuzzing the CLI's argument paths: `nlmanip.cli.main` with random argv (and random standard
input for `parse --jsonl`) exits with a typed status — 0, 2, 3 or 4, or argparse's 2 — never 1
(a bug, or a component's `StageFailed`) and never with an exception.

Commands run against a copy of the object database and an empty sessions folder, from a scratch
working directory, and the argument pool holds no option that writes a file (`--png`,
`--export`, `--html`): fuzzing must not touch the repository. Commands that run for minutes or
serve forever (`plan`, `view`, `capmap build`, `sessions replay`, `setup`, the TUI) are left out.
"""

from __future__ import annotations

import contextlib
import io
import shutil
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest
from budget import budget
from hypothesis import event, given
from hypothesis import strategies as st

from nlmanip.cli import main
from nlmanip.config import Settings

#: Commands and the fixed words that pick a sub-command (so no random word can reach a slow one).
COMMANDS = [
    ["parse"], ["ground"], ["plugins"], ["objects"], ["sessions", "list"], ["sessions", "show"],
    ["labels", "review"], ["capmap", "show"], ["eval", "parse"], ["objects", "add"],
]  # fmt: skip
FLAGS = [
    "--json", "--jsonl", "--scene", "--seed", "--viewer", "--object", "--task", "--hand",
    "--planner", "--friction", "--name", "--kind", "--synonyms", "--verbs", "--scale", "--mass",
    "--keep-frame", "-h", "--", "-", "--nope",
]  # fmt: skip
VALUES = [
    "tabletop", "kitchen", "nope", "mug", "spray", "spray_bottle", "drill", "banana", "pick",
    "use", "dance", "nltk", "keyword", "icr", "dlr_hit_ii", "0", "-1", "7", "1e309", "nan",
    "-inf", "0.5", "3", "99999999999999999999", "1,2", "0,0,90", "a,b,c", "../../etc/passwd",
    "missing.yaml", "scene.yml", "mesh.obj", "mesh.stl", "tool", "put the mug on the tray",
    "take the red mug", "", " ", "🙂", "\x00", "it",
]  # fmt: skip
argvs = st.tuples(
    st.sampled_from(COMMANDS),
    st.lists(st.one_of(st.sampled_from(FLAGS), st.sampled_from(VALUES), st.text(max_size=12)),
             max_size=7),
).map(lambda cv: [*cv[0], *cv[1]])  # fmt: skip
stdins = st.lists(
    st.one_of(
        st.sampled_from(["take the mug", '{"text": "put the mug on the tray", "id": 3}', "{}",
                         '{"text": 5}', "[1]", '{"id": null}', "null", ""]),
        st.text(max_size=40),
    ),
    max_size=5,
).map("\n".join)  # fmt: skip


@pytest.fixture(scope="module")
def sandbox(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """Database copy, sessions and cwd in a scratch folder; the shared cache stays (read)."""
    root = tmp_path_factory.mktemp("cli-fuzz")
    shutil.copytree(Settings.load(environ={}).paths.objectdb, root / "objectdb")
    (root / "sessions").mkdir()
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("NLMANIP_OBJECTDB", str(root / "objectdb"))
        mp.setenv("NLMANIP_SESSIONS", str(root / "sessions"))
        for name in ("NLMANIP_SETTINGS", "NLMANIP_PARSER", "NLMANIP_SPATIAL"):
            mp.delenv(name, raising=False)
        mp.chdir(root)
        # files the argument pool names, each broken in its own way
        (root / "mesh.obj").write_text("v 0 0\nf 1 2 3\n")
        (root / "mesh.stl").write_bytes(b"\x00" * 90)
        (root / "scene.yml").write_text("table: {center: [0, 0]}\nobjects: [{name: mug}]\n")
        yield root


def _run(argv: list[str], stdin: str) -> tuple[int, str]:
    out, err = io.StringIO(), io.StringIO()
    saved = sys.stdin
    sys.stdin = io.StringIO(stdin)
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = main(argv)
            except SystemExit as exc:  # argparse: 2 for bad usage, 0 for --help
                status = exc.code if isinstance(exc.code, int) else 2
    finally:
        sys.stdin = saved
    return status, err.getvalue()


@budget(200)
@given(argvs, stdins)
def test_random_arguments_exit_with_a_typed_status(
    sandbox: Path, argv: list[str], stdin: str
) -> None:
    status, err = _run(argv, stdin)
    event(f"{argv[0]} exit {status}")  # --hypothesis-show-statistics: how far arguments got
    assert status in (0, 2, 3, 4), f"nlmanip {argv!r} exited {status}:\n{err}"
    assert "internal error" not in err and "Traceback" not in err, err


@pytest.mark.parametrize(
    "argv",
    [
        ["eval", "parse", "gold\x00.jsonl"],
        ["objects", "add", "--name", "zz", "--kind", "passive", "mesh\x00.obj"],
        ["ground", "--json", "--scene", "a/\x00.yaml", "take the spray"],
    ],
)
def test_a_nul_in_a_file_path_is_a_typed_error(sandbox: Path, argv: list[str]) -> None:
    """The fuzzer once drew `eval parse '\x00'`: opening such a path raises ValueError, not
    OSError, and it came out as an internal error (exit 1)."""
    status, err = _run(argv, "")
    assert status == 2, err
    assert "internal error" not in err and "Traceback" not in err, err


# each biased towards values that work, so that some runs get past the argument checks
words = st.lists(st.sampled_from([*VALUES, "put", "the", "on", "left", "of", "plate"]), max_size=8)
texts = st.one_of(
    st.sampled_from(["put the mug left of the plate", "take the spray", "put it in the bottle"]),
    words.map(" ".join),
    st.text(max_size=40),
)
numbers = st.one_of(
    st.integers(0, 9).map(str), st.integers(-5, 2**70).map(str), st.sampled_from(VALUES)
)
viewers = st.one_of(
    st.sampled_from(["0,0,0", "1.2,0,180", "0.5,-0.5,90"]),
    st.lists(st.one_of(st.floats().map(str), st.sampled_from(VALUES)), max_size=4).map(",".join),
)
scenes = st.sampled_from(["tabletop", "kitchen", "scene.yml", "missing.yaml", "nope", "", "."])
#: Argument lists that argparse accepts, so the fuzzing reaches the commands themselves.
well_formed = st.one_of(
    st.tuples(st.sampled_from([["parse"], ["parse", "--json"]]), texts).map(
        lambda a: [*a[0], a[1]]
    ),
    st.builds(
        lambda scene, seed, viewer, text: [
            "ground", "--json", "--scene", scene, "--seed", seed, "--viewer", viewer, text
        ],
        scenes, numbers, viewers, texts,
    ),
    st.builds(
        lambda name, kind, mesh, scale: [
            "objects", "add", "--name", name, "--kind", kind, "--scale", scale, mesh
        ],
        st.sampled_from(["mug", "new_thing", "Bad Name", "", "scenes"]),
        st.sampled_from(["tool", "device", "passive"]),
        st.sampled_from(["mesh.obj", "mesh.stl", "missing.ply", "scene.yml", "."]),
        numbers,
    ),
    st.tuples(st.sampled_from([["labels", "review", "--json"], ["sessions", "show"],
                               ["cluster", "--json"]]), st.sampled_from(VALUES)).map(
        lambda a: [*a[0], a[1]]
    ),
)  # fmt: skip


@budget(120)
@given(well_formed)
def test_well_formed_commands_with_random_values_exit_with_a_typed_status(
    sandbox: Path, argv: list[str]
) -> None:
    status, err = _run(argv, "")
    event(f"{argv[0]} exit {status}")
    assert status in (0, 2, 3, 4), f"nlmanip {argv!r} exited {status}:\n{err}"
    assert "internal error" not in err and "Traceback" not in err, err


@budget(12)
@given(
    st.sampled_from(["mug", "spray", "banana", "", "plate"]),
    st.sampled_from(["pick", "use", "dance"]),
    st.lists(st.sampled_from(["--seed", "-1", "3", "--friction", "nan", "2.5", "0.3",
                              "--hand", "parallel_jaw", "nope", "--planner", "label_blind"]),
             max_size=4),
)  # fmt: skip
def test_random_grasp_arguments_exit_with_a_typed_status(
    sandbox: Path, name: str, task: str, extra: list[str]
) -> None:
    argv = ["grasp", "--json", "--object", name, "--task", task, *extra]
    status, err = _run(argv, "")
    assert status in (0, 2, 3), f"nlmanip {argv!r} exited {status}:\n{err}"
    assert "internal error" not in err and "Traceback" not in err, err
