"""`nlmanip plan` end to end: real parser, ICR, OMPL in its worker, pybullet physics."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Iterator, Mapping

import pytest

from nlmanip.instruction import tasks_of
from nlmanip.judge import judge
from nlmanip.pipeline import Pipeline
from nlmanip.scene import Scene
from nlmanip.stages.motion import MotionPlan, MotionRequest, TaskGoal

NLMANIP = [sys.executable, "-m", "nlmanip"]
pytestmark = pytest.mark.slow


def plan(*args: str, env: dict[str, str] | None = None) -> tuple[int, dict]:  # type: ignore[type-arg]
    out = subprocess.run(
        [*NLMANIP, "plan", *args], capture_output=True, text=True, timeout=300, env=env
    )
    assert "Traceback" not in out.stderr, out.stderr
    return out.returncode, json.loads(out.stdout)


def test_take_the_spray_is_executed_and_judged() -> None:
    code, data = plan("--scene", "tabletop", "--json", "--seed", "1", "take the spray")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert set(data) == {
        "text", "scene", "clauses", "grounding", "steps", "simulation", "timings_s", "error",
        "digests", "attempts", "warnings", "grasp_checks",
    }  # fmt: skip
    checks = data["grasp_checks"]
    assert set(checks) == {"tried", "held", "cached"} and checks["tried"] >= 1  # picks checked
    assert data["attempts"] == [{"attempt": 1, "failure": None, "steps": 3}]
    assert data["grounding"] == [{"active": "spray_bottle_1", "passive": None}]
    phases = [s["phase"] for s in data["steps"]]
    assert phases == ["approach", "grasp", "lift"]
    assert all(s["kind"] == "pick" and s["trajectory"]["waypoints"] >= 1 for s in data["steps"])
    grasp = data["steps"][1]["grasp"]
    assert grasp["frame"] == "object" and grasp["epsilon"] > 0
    assert {c["label"] for c in grasp["contacts"]} == {"F"}
    sim = data["simulation"]
    assert sim["success"] and sim["failure"] is None and sim["held"] == "spray_bottle_1"
    assert sim["forbidden_contacts"] == []
    lift = (
        sim["final_poses"]["spray_bottle_1"]["position"][2]
        - sim["initial_poses"]["spray_bottle_1"]["position"][2]
    )
    assert lift >= 0.05
    for oid, before in sim["initial_poses"].items():
        if oid != "spray_bottle_1":
            after = sim["final_poses"][oid]["position"]
            assert max(abs(a - b) for a, b in zip(after, before["position"], strict=True)) < 0.03
    assert set(data["timings_s"]) >= {"parse", "ground", "grasp", "motion", "simulate", "total"}


def test_put_the_drill_right_of_the_spray_places_it_there() -> None:
    code, data = plan("--scene", "tabletop", "--json", "put the drill to the right of the spray")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    sim = data["simulation"]
    drill = sim["final_poses"]["drill_1"]["position"]
    spray = sim["final_poses"]["spray_bottle_1"]["position"]
    assert drill[1] - spray[1] < -0.05 and abs(drill[0] - spray[0]) < 0.25
    assert sim["held"] is None
    assert [s["kind"] for s in data["steps"]].count("place") >= 3


def test_the_contracts_example_puts_the_bottle_upright_on_the_tray() -> None:
    """A side grasp with four fingers against the thumb: squeezed at full effort the bottle
    tipped over in the hand on most seeds (seed 0 among them); a balanced grip holds it."""
    code, data = plan("--scene", "tabletop", "--json", "--seed", "0", "put the bottle on the tray")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    sim = data["simulation"]
    bottle, tray = sim["final_poses"]["bottle_1"], sim["final_poses"]["tray_1"]
    dx, dy = (bottle["position"][k] - tray["position"][k] for k in (0, 1))
    assert (dx**2 + dy**2) ** 0.5 < 0.2 and sim["held"] is None
    qx, qy = bottle["orientation"][:2]
    assert 2 * (qx**2 + qy**2) < 0.02  # upright: the z axis tilted by under 11 degrees


def test_in_the_tray_is_inside_of_and_ends_within_its_rim() -> None:
    code, data = plan("--scene", "tabletop", "--json", "--seed", "1", "put the bottle in the tray")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert data["clauses"][0]["relation"] == "inside_of"
    sim = data["simulation"]
    bottle, tray = sim["final_poses"]["bottle_1"]["position"], sim["final_poses"]["tray_1"]
    # the tray stands turned by 90 degrees: its 36 cm side runs along y
    dx, dy = bottle[0] - tray["position"][0], bottle[1] - tray["position"][1]
    assert abs(dx) < 0.13 and abs(dy) < 0.18 and sim["held"] is None


def test_under_the_shelf_the_mug_goes_in_level_and_stands_beneath_its_board() -> None:
    """Held level, the mug sits tilted in the hand: let go low, its edge met the table first
    and it tipped over; balanced as it was lifted, it pivoted out of the hand."""
    code, data = plan("--scene", "pantry", "--json", "--seed", "0", "put the mug under the shelf")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert data["clauses"][0]["relation"] == "under"
    phases = [s["phase"] for s in data["steps"]]
    assert phases[-4:] == ["transport", "place", "release", "retreat"]
    sim = data["simulation"]
    mug, shelf = sim["final_poses"]["mug_1"], sim["final_poses"]["shelf_1"]
    dx, dy = (mug["position"][k] - shelf["position"][k] for k in (0, 1))
    assert abs(dx) < 0.08 and abs(dy) < 0.18 and sim["held"] is None
    qx, qy = mug["orientation"][:2]
    assert 2 * (qx**2 + qy**2) < 0.02  # upright
    assert sim["final_poses"]["shelf_1"]["position"][:2] == pytest.approx([0.68, -0.15], abs=0.01)


def test_between_the_plate_and_the_tray_the_mug_stands_on_the_line_joining_them() -> None:
    """`between` (beyond the paper): 5 of 5 seeds (0–4) succeed in the tabletop."""
    text = "put the mug between the plate and the tray"
    code, data = plan("--scene", "tabletop", "--json", "--seed", "2", text)
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert data["grounding"] == [{"active": "mug_1", "passive": "plate_1", "passive_2": "tray_1"}]
    (place,) = [s for s in data["steps"] if s["goal"]]
    assert place["goal"]["relation"] == "between"
    assert (place["goal"]["reference"], place["goal"]["reference_2"]) == ("plate_1", "tray_1")
    final = data["simulation"]["final_poses"]
    mug, plate, tray = (final[k]["position"][:2] for k in ("mug_1", "plate_1", "tray_1"))
    # loose bounds: these are frame origins, the judge takes bounding-box centres
    seg = [tray[0] - plate[0], tray[1] - plate[1]]
    t = ((mug[0] - plate[0]) * seg[0] + (mug[1] - plate[1]) * seg[1]) / (seg[0] ** 2 + seg[1] ** 2)
    assert 0.2 < t < 0.8
    assert data["simulation"]["held"] is None


def test_move_the_mug_ten_centimetres_to_the_left_of_where_it_stood() -> None:
    """A relative move with a measured distance: 3 of 3 seeds (0–2) succeed."""
    code, data = plan("--scene", "tabletop", "--json", "--seed", "1",
                      "move the mug 10 cm to the left")  # fmt: skip
    assert code == 0, data["error"] or data["simulation"]["failure"]
    (clause,) = data["clauses"]
    assert (clause["passive"], clause["relation"], clause["distance_m"]) == ("mug", "left_of", 0.1)
    assert data["grounding"] == [{"active": "mug_1", "passive": "mug_1"}]
    sim = data["simulation"]
    before, after = (
        sim["initial_poses"]["mug_1"]["position"],
        sim["final_poses"]["mug_1"]["position"],
    )
    assert abs(after[1] - before[1] - 0.10) < 0.03 and abs(after[0] - before[0]) < 0.05


def test_an_unknown_object_is_exit_2_and_nothing_runs() -> None:
    code, data = plan("--scene", "tabletop", "--json", "take the hammer")
    assert code == 2
    assert data["error"]["type"] == "GroundingError" and data["simulation"] is None
    assert data["steps"] == [] and data["clauses"]


def test_export_writes_the_trajectory(tmp_path) -> None:  # type: ignore[no-untyped-def]
    args = ["--scene", "tabletop", "--json", "--export", str(tmp_path), "take the spray"]
    out = subprocess.run([*NLMANIP, "plan", *args], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and json.loads(out.stdout)["error"] is None
    # it says what it wrote, on standard error: standard output stays one JSON object
    assert f"wrote {tmp_path / 'trajectory.csv'}, {tmp_path / 'plan.json'}" in out.stderr
    assert (tmp_path / "plan.json").stat().st_mode & 0o777 == 0o666 & ~_umask()
    rows = (tmp_path / "trajectory.csv").read_text().splitlines()
    assert rows[0].startswith("phase,t_s,joint1_rad") and len(rows) > 50
    phases = json.loads((tmp_path / "plan.json").read_text())["phases"]
    assert [p["phase"] for p in phases] == ["approach", "grasp", "lift"]
    grasp = phases[1]["grasp"]
    closing = phases[1]["hand_joints_rad"]  # what the fingers close to: the grasp's joints
    assert closing.keys() == grasp["joints"].keys()
    for finger, q in closing.items():
        assert q == pytest.approx(grasp["joints"][finger], abs=1e-4)


def _umask() -> int:
    old = os.umask(0o022)
    os.umask(old)
    return old


def test_clean_with_the_spray_presses_its_trigger_with_the_index_finger() -> None:
    """Device use (paper Fig. 1): the index on A, no finger on E, the trigger pressed in physics."""
    code, data = plan("--scene", "tabletop", "--json", "--seed", "2", "clean with the spray")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert data["clauses"][0]["category"] == "device_use"
    grasp = next(s["grasp"] for s in data["steps"] if s["grasp"])
    labels = {c["finger"]: c["label"] for c in grasp["contacts"]}
    assert labels["index"] == "A" and "E" not in labels.values()
    assert "press" in [s["phase"] for s in data["steps"]]
    sim = data["simulation"]
    assert sim["trigger_pressed"] and sim["held"] == "spray_bottle_1"
    assert sim["forbidden_contacts"] == []


def test_two_clauses_on_one_object_keep_it_in_the_hand() -> None:
    """'take X and put it on Y': the second clause goes on from the lift, it does not let go
    and grasp again (that dropped the spray)."""
    code, data = plan("--scene", "tabletop", "--json", "take the spray and put it on the tray")
    assert code == 0, data["error"] or data["simulation"]["failure"]
    phases = [(s["clause"], s["phase"]) for s in data["steps"]]
    assert phases[:3] == [(0, "approach"), (0, "grasp"), (0, "lift")]
    assert next(p for c, p in phases if c == 1) == "transport"
    assert not any(p in ("approach", "grasp") for c, p in phases if c == 1)
    assert data["simulation"]["held"] is None


def test_a_clause_on_another_object_while_holding_one_is_not_executable() -> None:
    """One hand: grasping the drill would mean dropping the spray in mid-air (exit 3, why)."""
    code, data = plan("--scene", "tabletop", "--json", "take the spray and grab the drill")
    assert code == 3
    assert data["error"]["type"] == "NotExecutable" and data["simulation"] is None
    assert "still holds spray_bottle_1" in data["error"]["message"]
    assert "put it down first" in data["error"]["message"]


def test_the_hand_draws_back_after_letting_go_even_where_it_cannot_back_out() -> None:
    """Seed 6 sets the spray on the tray where backing out along the approach has no IK; the
    hand rises instead — left round the spray, it kept touching it and 'never let go'."""
    code, data = plan(
        "--scene", "tabletop", "--json", "--seed", "6", "put the spray on top of the tray"
    )
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert [s["phase"] for s in data["steps"]][-2:] == ["release", "retreat"]
    assert data["simulation"]["held"] is None


@pytest.fixture(scope="module")
def knife_plan() -> Iterator[tuple[Pipeline, Scene, tuple[TaskGoal, ...], MotionPlan]]:
    pipe = Pipeline()
    try:
        scene = pipe.scene("kitchen")
        tasks = tasks_of(pipe.ground("cut the bread with the knife", scene, seed=0))
        world = pipe.world(scene)
        start = tuple(float(v) for v in world.arm_q())
        world.close()
        request = MotionRequest(scene, tasks, start, dict(pipe.settings.components), seed=0)
        yield pipe, scene, tasks, pipe.plan_motion(request)
    finally:
        pipe.close()


def test_cut_the_bread_plans_the_flat_knife_with_every_hand_link_above_the_table(
    knife_plan: tuple[Pipeline, Scene, tuple[TaskGoal, ...], MotionPlan],
) -> None:
    """Tool use in the kitchen: the knife lies flat, so an open hand reaching down for its
    handle puts fingertips into the table; the grasp keeps every link above the table and the
    hand approaches pre-shaped round the handle, blade (E) untouched."""
    pipe, scene, tasks, plan = knife_plan
    assert tasks[0].category == "tool_use" and tasks[0].active == "knife_1"
    grasp = next(s.grasp for s in plan.steps if s.grasp is not None)
    assert grasp.contacts and "E" not in {c.label for c in grasp.contacts}
    assert plan.steps[-1].phase == "apply"
    world = pipe.world(scene)
    try:
        objects = tuple(o.id for o in scene)
        shape: Mapping[str, tuple[float, ...]] = world.open_hand()  # type: ignore[attr-defined]
        checked = 0
        for step in plan.steps:
            if step.hand == "open":
                shape = step.hand_q or world.open_hand()  # type: ignore[attr-defined]
            elif step.grasp is not None and step.hand in ("hold", "press"):
                shape = step.grasp.joints
            for q in step.trajectory.waypoints_rad:
                hits = world.collisions(q, shape, ignore=objects)  # type: ignore[attr-defined]
                into_table = [h for h in hits if "table" in h[:2]]
                assert not into_table, f"{step.phase}: {into_table[0]}"
                checked += 1
            if step.hand == "close" and step.grasp is not None:
                shape = step.grasp.joints  # closed on the handle at the phase's end
                end = step.trajectory.waypoints_rad[-1]
                hits = world.collisions(end, shape, ignore=objects)  # type: ignore[attr-defined]
                assert not [h for h in hits if "table" in h[:2]], f"grasp: {hits}"
        assert checked > 20
    finally:
        world.close()


def test_cut_the_bread_with_a_knife_lying_flat_brings_its_blade_to_the_bread(
    knife_plan: tuple[Pipeline, Scene, tuple[TaskGoal, ...], MotionPlan],
) -> None:
    """The same plan in physics: the knife stays in the hand, its blade within 5 cm of the
    bread, no finger on the blade. The fingers wait round it pre-shaped, each its own way
    out, and meet their contacts together (`fingers.synchronised`): closing straight from
    the pre-shape, the nearest touched first and the knife was dropped."""
    pipe, scene, tasks, plan = knife_plan
    world = pipe.world(scene)
    try:
        outcome = judge(pipe, scene, tasks, pipe.simulate(world, plan))
    finally:
        world.close()
    assert outcome.success, outcome.failure
    assert outcome.tool_at_target and outcome.held == "knife_1"
    assert outcome.forbidden_contacts == ()


def test_a_light_glass_picked_from_the_side_stays_upright_and_its_rim_untouched() -> None:
    """Squeezed far past its contacts, a finger that meets the glass a little off where planned
    tipped it 8° into the thumb's proximal link, which then touched the rim (E) on every seed;
    a pick closes only a little past its contacts."""
    code, data = plan(
        "--scene", "kitchen", "--json", "--seed", "1", "put the glass next to the bread"
    )
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert data["simulation"]["forbidden_contacts"] == []
    grasp = next(s["grasp"] for s in data["steps"] if s["grasp"])
    assert {c["label"] for c in grasp["contacts"]} == {"F"}


def test_a_knife_lying_flat_is_put_down_next_to_the_bread_and_let_go() -> None:
    """Set down flat, the knife is let go into the pre-shape the fingers approached in: fully
    opened, the fingertips reach into the table and the hand could not draw back (no goal of
    the field was executable)."""
    code, data = plan(
        "--scene", "kitchen", "--json", "--seed", "0", "--attempts", "1",
        "put the knife next to the bread",
    )  # fmt: skip
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert [s["phase"] for s in data["steps"]][-2:] == ["release", "retreat"]
    assert data["simulation"]["held"] is None
    assert data["simulation"]["forbidden_contacts"] == []


def test_the_planner_tries_pick_grasps_in_physics_first_unless_told_not_to() -> None:
    args = ("--scene", "tabletop", "--json", "--seed", "1", "--attempts", "1", "take the bottle")
    code, data = plan(*args)
    assert code == 0, data["error"] or data["simulation"]["failure"]
    checks = data["grasp_checks"]
    assert checks["tried"] >= 1 and checks["held"] >= 1, checks
    if checks["cached"] < checks["tried"]:  # a verdict not from the cache cost real time
        assert data["timings_s"]["grasp_check"] > 0.1
    code, data = plan(*args, env={**os.environ, "NLMANIP_GRASP_CHECKER": "none"})
    assert code == 0, data["error"] or data["simulation"]["failure"]
    assert data["grasp_checks"] == {"tried": 0, "held": 0, "cached": 0}
