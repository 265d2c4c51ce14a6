"""The views of the field, the grasp regions and the trajectory, on the real meshcat viewer,
and the stage observer that draws them as a real run goes (`take the spray` on tabletop)."""

from __future__ import annotations

import time
from collections.abc import Iterator

import numpy as np
import pytest
from scene_tree import animation, commands, paths

from nlmanip.errors import ResourceMissing
from nlmanip.grounding.resolver import Grounder
from nlmanip.instruction import InstructionResult
from nlmanip.objectdb.ply import read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.scene import Scene
from nlmanip.stages.ground import GroundResult
from nlmanip.stages.motion import MotionPlan
from nlmanip.stages.simulate import SimulationOutcome
from nlmanip.stages.view import Viewer
from nlmanip.stages.view_data import field_points, finger_regions
from nlmanip.stages.view_updates import LiveView

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def pipe() -> Iterator[Pipeline]:
    pipe = Pipeline()
    yield pipe
    pipe.close()


@pytest.fixture(scope="module")
def scene(pipe: Pipeline) -> Scene:
    return pipe.scene("tabletop")


@pytest.fixture(scope="module")
def viewer(pipe: Pipeline) -> Iterator[Viewer]:
    viewer = pipe.viewer()
    yield viewer
    viewer.close()


@pytest.fixture(scope="module")
def run(
    pipe: Pipeline, scene: Scene, viewer: Viewer
) -> tuple[InstructionResult, list[tuple[str, object]], LiveView, float]:
    """`take the spray`, executed for real with a LiveView and a recorder watching."""
    live = LiveView(viewer, pipe, scene)
    told: list[tuple[str, object]] = []
    drawing = [0.0]

    def observe(stage: str, output: object) -> None:
        told.append((stage, output))
        start = time.perf_counter()
        live(stage, output)
        drawing[0] += time.perf_counter() - start

    result = pipe.execute("take the spray", scene, seed=1, on_stage=observe)
    live.close()
    return result, told, live, drawing[0]


def test_the_observer_hears_each_stage_in_order_with_its_output(
    run: tuple[InstructionResult, list[tuple[str, object]], LiveView, float],
) -> None:
    result, told, live, _ = run
    # "take the spray" on seed 1 succeeds (tests/integration): the views show a real run
    assert result.error is None and result.simulation is not None, result.error
    assert result.simulation.success, result.simulation.failure
    stages = [stage for stage, _ in told]
    # physics tells how far it is between the plan and its judged outcome
    physics = [k for k, stage in enumerate(stages) if stage == "physics"]
    assert physics and stages.index("motion") < physics[0] < physics[-1] < stages.index("simulate")
    told = [(stage, output) for stage, output in told if stage != "physics"]
    assert [stage for stage, _ in told] == ["ground", "motion", "simulate", "attempt"]
    assert told[0][1] is result.ground and isinstance(told[0][1], GroundResult)
    assert told[1][1] is result.plan and isinstance(told[1][1], MotionPlan)
    assert told[2][1] is result.simulation and isinstance(told[2][1], SimulationOutcome)
    assert told[2][1].success and told[2][1].failure is None  # judged, not the raw outcome
    assert live.errors == []
    assert [stage for stage, _ in live.drawn] == ["ground", "motion", "simulate"]


def test_grounding_draws_the_scene_the_robot_and_the_spray_cloud(
    run: tuple[InstructionResult, list[tuple[str, object]], LiveView, float],
    viewer: Viewer,
    scene: Scene,
) -> None:
    drawn = paths(viewer)
    assert {f"/scene/objects/{i}" for i in scene.ids()} <= drawn
    assert "/clouds/spray_bottle_1" in drawn
    robot = {p for p in drawn if p.startswith("/scene/robot/")}
    assert any("panda_link7" in p for p in robot) and any("index_distal" in p for p in robot)


def test_motion_draws_the_grasp_and_every_fingers_regions(
    run: tuple[InstructionResult, list[tuple[str, object]], LiveView, float],
    viewer: Viewer,
    scene: Scene,
) -> None:
    result, _, _, _ = run
    assert result.plan is not None
    grasp = next(s.grasp for s in result.plan.steps if s.grasp is not None)
    cloud = read_ply(scene.get("spray_bottle_1").entry.require_cloud())
    regions = finger_regions(grasp, cloud)
    contacts = {c.finger for c in grasp.contacts}
    assert contacts <= {r.finger for r in regions}
    for r in regions:
        assert len(r.graspable_object) > 0
        # the ICR is part of the graspable region, around the finger's chosen contact
        assert {tuple(p) for p in r.icr_object} <= {tuple(p) for p in r.graspable_object}
        assert (r.finger in contacts) == (len(r.icr_object) > 0)
    drawn = paths(viewer)
    assert {f"/grasp/contacts/{f}" for f in contacts} | {"/grasp/hand"} <= drawn
    assert {f"/regions/{f}/graspable" for f in contacts} <= drawn
    assert {f"/regions/{f}/icr" for f in contacts} <= drawn


def test_the_trajectory_animates_the_robot_and_carries_the_spray(
    run: tuple[InstructionResult, list[tuple[str, object]], LiveView, float],
    viewer: Viewer,
    scene: Scene,
) -> None:
    result, _, _, drawing_s = run
    assert result.plan is not None
    clips = animation(viewer)
    robot = {p for p in clips if p.startswith("/scene/robot/")}
    pieces = {p.removesuffix("/shape") for p in paths(viewer) if p.startswith("/scene/robot/")}
    assert robot == pieces and len(robot) > 20, "every robot piece show_scene drew is animated"
    keys = {t["name"]: t["keys"] for t in clips["/scene/robot/panda_link7_7"]["tracks"]}
    frames = len(keys[".position"])
    assert frames >= result.plan.duration_s * clips["/scene/robot/panda_link7_7"]["fps"]
    wrist = np.array([k["value"] for k in keys[".position"]])
    assert np.linalg.norm(wrist[-1] - wrist[0]) > 0.05, "the arm moves"
    spray = {t["name"]: t["keys"] for t in clips["/scene/objects/spray_bottle_1"]["tracks"]}
    carried = np.array([k["value"] for k in spray[".position"]])
    start = np.asarray(scene.get("spray_bottle_1").pose.position)
    # held from the grasp on: where it stood when the fingers closed, then lifted with the hand
    assert np.linalg.norm(carried[0] - start) < 0.02
    assert carried[-1][2] - start[2] > 0.04
    assert "/clouds/spray_bottle_1" in clips and "/scene/objects/drill_1" not in clips
    # the grasp's contacts and regions ride on the spray, not left standing where it was
    for layer in ("/grasp", "/regions"):
        rides = {t["name"]: t["keys"] for t in clips[layer]["tracks"]}
        assert [k["value"] for k in rides[".position"]] == [k["value"] for k in spray[".position"]]
    assert drawing_s < 10.0, f"drawing the stages took {drawing_s:.1f} s"


def test_the_field_is_drawn_as_weighted_points_on_its_reference(
    pipe: Pipeline, scene: Scene, viewer: Viewer
) -> None:
    ground = pipe.ground("put the spray on the tray", scene)
    live = LiveView(viewer, pipe, scene)
    live("ground", ground)
    live.close()
    assert live.errors == []
    assert "/field" in paths(viewer) and "/goals" in paths(viewer)
    field = Grounder(scene, pipe.spatial).goal_field(ground.parse.clauses[0], ground.grounding[0])
    assert field is not None and field.relation == "on" and field.reference_id == "tray_1"
    shown = field_points(field, scene.table)
    assert 0.9 < shown.weights.max() <= 1.0 and shown.weights.min() > 0
    tray = np.asarray(scene.get("tray_1").pose.position)
    best = shown.points_world[int(np.argmax(shown.weights))]
    assert np.linalg.norm(best[:2] - tray[:2]) < 0.05
    assert all(scene.table.contains_xy(float(x), float(y)) for x, y, _ in shown.points_world)


def test_a_closed_viewer_says_so_instead_of_starting_again(pipe: Pipeline) -> None:
    viewer = pipe.viewer()
    viewer.close()
    with pytest.raises(ResourceMissing, match="closed"):
        viewer.show_goals([])


def test_drawing_an_attempts_plan_is_the_view_stage_the_hooks_hear(
    scene: Scene, viewer: Viewer
) -> None:
    from nlmanip.hookspecs import hookimpl

    heard: list[tuple[str, int]] = []

    class Observer:
        @hookimpl
        def nlmanip_stage_finished(self, stage: str, output: object, attempt: int) -> None:
            heard.append((stage, attempt))

    watched = Pipeline(extra_plugins=[("observer", Observer())])
    live = LiveView(viewer, watched, scene)
    try:
        result = watched.execute("take the spray", scene, seed=1, on_stage=live, attempts=1)
    finally:
        live.close()
        watched.close()
    assert result.exit_status == 0
    stages = [s for s, _ in heard]
    assert stages == [
        "parse",
        "ground",
        "spatial",
        "motion",
        "regions",
        "grasp",
        "view",
        "simulate",
    ]
    assert {a for _, a in heard} == {1}


def test_a_new_scene_is_a_new_picture_with_a_legend_and_the_table_in_frame(
    run: tuple[InstructionResult, list[tuple[str, object]], LiveView, float],
    pipe: Pipeline,
    scene: Scene,
) -> None:
    result, _, _, _ = run
    assert result.ground is not None and result.plan is not None
    fresh = pipe.viewer()
    live = LiveView(fresh, pipe, scene)
    try:
        live("ground", result.ground)
        live("motion", result.plan)
        drawn = paths(fresh)
        assert {"/clouds/spray_bottle_1", "/grasp/hand"} <= drawn
        moved = scene.with_pose("spray_bottle_1", result.simulation.final_poses["spray_bottle_1"])
        live("observe", moved)  # a retry's world: the run's layers go, the cloud is redrawn
        drawn = paths(fresh)
        assert "/grasp/hand" not in drawn and not any(p.startswith("/regions") for p in drawn)
        assert "/clouds/spray_bottle_1" in drawn
        transforms = {
            c["path"].removeprefix("/meshcat"): c["matrix"]
            for c in commands(fresh)
            if c["type"] == "set_transform"
        }
        at = np.asarray(transforms["/clouds/spray_bottle_1"]).reshape(4, 4).T[:3, 3]
        assert np.allclose(at, moved.get("spray_bottle_1").pose.position, atol=1e-6)
        live.draw_scene()
        drawn = paths(fresh)
        assert not any(p.startswith(("/clouds", "/goals", "/field")) for p in drawn)
        legend = [c for c in commands(fresh) if c["path"].startswith("/meshcat/legend/")]
        words = [
            c["object"]["textures"][0]["text"]
            for c in legend
            if c["type"] == "set_object" and c["object"].get("textures")
        ]
        assert any(w.startswith("A: action") for w in words) and len(words) == 5, words
        camera = [
            c["value"]
            for c in commands(fresh)
            if c["type"] == "set_property" and c["path"].endswith("/default/rotated/<object>")
        ]
        assert camera, "the camera is left where meshcat puts it"
        # the table spans the view: the camera stands within two table diagonals of it
        diagonal = float(np.hypot(*scene.table.size[:2]))
        assert 0.5 * diagonal < np.linalg.norm(camera[-1]) < 2 * diagonal
    finally:
        live.close()
        fresh.close()
