"""`GraspStore`: scene-independent grasps kept on disk, read back to the last bit, planned
again when the object, the hand or the key changes, and when an entry is damaged."""

from __future__ import annotations

import json
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from nlmanip_motion_ompl.grasp_store import GraspStore, support_key

from nlmanip.config import Settings
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def pipe(tmp_path: Path) -> Pipeline:
    db = tmp_path / "objectdb"
    shutil.copytree(REPO / "objectdb" / "mug", db / "mug")
    shutil.copytree(REPO / "objectdb" / "robots", db / "robots")
    settings = Settings.load()
    paths = replace(settings.paths, objectdb=db, cache=tmp_path / "cache")
    return Pipeline(replace(settings, paths=paths))


def test_a_stored_grasp_is_read_back_exactly_by_a_new_store(pipe: Pipeline) -> None:
    planned: list[Grasp] = []
    down = np.array([[0.0, 0.0, -1.0]])

    def plan() -> Grasp:
        planned.append(pipe.plan_grasp("mug", "pick", approach_object=down))
        return planned[-1]

    first = GraspStore().get(pipe, "mug", "dlr_hit_ii", ("along", "pick", (0.0, 0.0, -1.0)), plan)
    again = GraspStore().get(pipe, "mug", "dlr_hit_ii", ("along", "pick", (0.0, 0.0, -1.0)), plan)
    assert len(planned) == 1  # the second store, as a new worker process would, read the disk
    assert again.hand_pose_object == first.hand_pose_object
    assert again.joints == first.joints and again.epsilon == first.epsilon
    assert len(list((pipe.settings.paths.cache / "grasps").glob("*.json.z"))) == 1


def test_another_key_a_changed_object_or_a_damaged_entry_plans_again(pipe: Pipeline) -> None:
    calls: list[str] = []

    def plan(what: str) -> str:
        calls.append(what)
        return what

    def get(parts: tuple[object, ...], hand: str = "dlr_hit_ii") -> str:
        return GraspStore().get(pipe, "mug", hand, parts, lambda: plan(repr((hand, parts))))

    get(("along", "pick", 1))
    get(("along", "pick", 1))
    get(("along", "pick", 2))
    get(("along", "pick", 1), hand="three_finger")
    assert len(calls) == 3
    yaml_path = pipe.catalog.get("mug").yaml_path
    yaml_path.write_text(yaml_path.read_text() + "\n# relabelled\n")
    fresh = Pipeline(pipe.settings)  # a new worker's pipeline reads the changed files
    assert (
        GraspStore().get(fresh, "mug", "dlr_hit_ii", ("along", "pick", 1), lambda: "new") == "new"
    )
    for entry in (pipe.settings.paths.cache / "grasps").glob("*.json.z"):
        entry.write_bytes(b"not an entry")
    assert GraspStore().get(fresh, "mug", "dlr_hit_ii", ("along", "pick", 1), lambda: "again") == (
        "again"
    )
    assert GraspStore().get(fresh, "mug", "dlr_hit_ii", ("along", "pick", 1), lambda: "x") == (
        "again"  # rewritten whole
    )


def test_a_plane_turned_about_the_vertical_keys_like_an_upright_one() -> None:
    """A yawed object's support normal comes out as (-0.0, 0.0, 1.0): equal to the upright
    one as a number but not as text, and a key that told them apart missed every stored
    grasp (the decoupled database was planned again for each layout)."""
    from nlmanip.stages.grasp import SupportPlane

    turned, upright = SupportPlane((-0.0, 0.0, 1.0), -0.0), SupportPlane((0.0, 0.0, 1.0), 0.0)
    assert repr(support_key(turned)) == repr(support_key(upright)) == "(0.0, 0.0, 1.0, 0.0)"


def test_a_stored_value_comes_back_with_every_type_and_bit() -> None:
    """What a plan's digest hashes is the repr of its numbers: a numpy float must come back
    a numpy float, a tuple a tuple, and nothing but the known dataclasses is ever built."""
    from nlmanip_motion_ompl.grasp_codec import CodecError, decode, encode

    from nlmanip.geometry import Pose

    value = (
        Pose((np.float64(0.1) / 3, 0.2, -0.0), (0.0, 0.0, np.float32(0.5), 1.0)),
        {"thumb": (1 / 3, np.int64(7)), "index": ()},
        [np.arange(6, dtype=np.int64).reshape(2, 3), np.array([True, False]), "why", None, 2],
    )
    back = decode(json.loads(json.dumps(encode(value))))
    assert repr(back) == repr(value)
    assert np.array_equal(back[2][0], value[2][0]) and back[2][0].dtype == np.int64
    for hostile in (
        {"dataclass": "Popen", "fields": {}},
        {"ndarray": ["|O", [1], "AAAAAAAAAAA="]},
    ):
        with pytest.raises(CodecError):
            decode(hostile)
