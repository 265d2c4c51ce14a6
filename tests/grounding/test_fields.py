"""Semantic fields as properties (after Logan & Sadler's spatial templates), per relation."""

from __future__ import annotations

import itertools
import math
from dataclasses import replace

import numpy as np
import pytest

from nlmanip.errors import NotExecutable
from nlmanip.geometry import Pose
from nlmanip.grounding import goals as goals_module
from nlmanip.grounding.goals import sample_goals
from nlmanip.grounding.resolver import Grounder
from nlmanip.pipeline import Pipeline
from nlmanip.relations import relation_holds
from nlmanip.stages.outcome import Facts, end_state
from nlmanip.stages.spatial import GoalPose, Placement, Viewpoint

DIRECTIONAL = {"left_of": (0, 1), "right_of": (0, -1), "behind": (1, 0), "in_front_of": (-1, 0)}
GOAL_RELATIONS = ["left_of", "right_of", "behind", "in_front_of", "close_to", "far_from", "above"]


@pytest.fixture(scope="module")
def tabletop() -> Grounder:
    pipe = Pipeline()
    return Grounder(pipe.scene("tabletop"), pipe.spatial)


def _field(
    g: Grounder, relation: str, active: str = "bottle_1", reference: str = "plate_1", viewer=None
):  # type: ignore[no-untyped-def]
    return g.spatial.field(
        relation, g.placement(reference), g.placement(active), viewer or Viewpoint(), 0.0
    )


@pytest.mark.parametrize("relation", DIRECTIONAL)
def test_directional_mass_lies_on_the_right_side(tabletop: Grounder, relation: str) -> None:
    field = _field(tabletop, relation)
    points = field.sample(2000, np.random.default_rng(0))
    ref = tabletop.placement("plate_1").center_xy
    axis = np.array(DIRECTIONAL[relation], float)
    along = (points[:, :2] - ref) @ axis
    assert (along > 0.05).mean() > 0.95
    across = (points[:, :2] - ref) @ np.array([-axis[1], axis[0]])
    assert (np.abs(across) < 0.25).mean() > 0.95


@pytest.mark.parametrize("relation", ["left_of", "behind", "close_to", "on", "above"])
def test_weight_falls_off_with_distance_from_the_best_point(
    tabletop: Grounder, relation: str
) -> None:
    field = _field(tabletop, relation)
    best = np.asarray(field.mean_xy)
    if field.radius_m > 0:
        best = best + np.array([field.radius_m, 0.0])
    steps = np.array([best + np.array([d, d]) for d in (0.0, 0.02, 0.05, 0.1, 0.2)])
    w = field.weight(steps)
    assert w[0] == pytest.approx(1.0, abs=1e-6)
    assert np.all(np.diff(w) < 0)


def test_moving_the_viewer_to_the_other_side_swaps_left_and_right(tabletop: Grounder) -> None:
    opposite = Viewpoint((1.2, 0.0), math.pi)
    ref = tabletop.placement("plate_1").center_xy
    robot_left = np.asarray(_field(tabletop, "left_of").mean_xy) - ref
    their_left = np.asarray(_field(tabletop, "left_of", viewer=opposite).mean_xy) - ref
    their_right = np.asarray(_field(tabletop, "right_of", viewer=opposite).mean_xy) - ref
    assert robot_left[1] > 0 > their_left[1]
    assert np.allclose(their_right, robot_left, atol=1e-9)
    behind_them = np.asarray(_field(tabletop, "behind", viewer=opposite).mean_xy) - ref
    assert behind_them[0] < 0  # beyond the plate seen from the far side is towards the robot


SCENE_SMALL = {"tabletop": ("bottle_1", "mug_1"), "kitchen": ("glass_1", "mug_1")}


@pytest.mark.parametrize("scene", ["tabletop", "kitchen"])
def test_every_object_has_room_for_every_relation_and_goals_satisfy_the_end_state(
    scene: str,
) -> None:
    """CONTRACT: scenes leave room around each object for every relation; every sampled goal
    passes the simulator's judge (`end_state`, the object set down there and let go) and the
    contract's own words, written out here apart from the code that samples and judges."""
    pipe = Pipeline()
    g = Grounder(pipe.scene(scene), pipe.spatial)
    small, spare = SCENE_SMALL[scene]
    for reference in g.scene.ids():
        ref = g.placement(reference)
        act = g.placement(small if reference != small else spare)
        relations = GOAL_RELATIONS + (["on"] if ref.kind in ("support", "container") else [])
        for relation in dict.fromkeys(relations):
            field = g.spatial.field(relation, ref, act, Viewpoint(), 0.0)
            goals = sample_goals(
                field, act, ref, g.placements(), g.scene.table, np.random.default_rng(1),
                g.scene.reach, Viewpoint(), candidates=300,
            )  # fmt: skip
            assert all(a.weight >= b.weight for a, b in itertools.pairwise(goals))
            for goal in goals:
                moved = Placement(act.object_id, goal.pose, act.extent, act.kind)
                assert _contract_says(relation, moved, ref, act), (relation, goal)
                assert _judged(relation, act, ref, goal.pose) is None, (relation, goal)
                assert goal.pose.is_upright()


def _contract_says(relation: str, x: Placement, y: Placement, start: Placement) -> bool:
    """CONTRACT.md's end states in its own words (robot's frame: +x away, +y left; centres
    are bounding-box centres): no code shared with `nlmanip.relations`."""
    dx, dy = (float(v) for v in x.center_xy - y.center_xy)
    plane = math.hypot(dx, dy)
    before = math.hypot(*(float(v) for v in start.center_xy - y.center_xy))
    return {
        "left_of": dy > 0.05 and abs(dx) < 0.25,
        "right_of": dy < -0.05 and abs(dx) < 0.25,
        "in_front_of": dx < -0.05 and abs(dy) < 0.25,
        "behind": dx > 0.05 and abs(dy) < 0.25,
        "close_to": plane < 0.25 and plane < before,
        "far_from": plane > 0.35 and plane > before,
        "above": plane <= 0.10 and x.pose.position[2] + x.extent.aabb_min[2] > y.top_z,
        "on": plane <= 0.20 and x.center[2] > y.center[2],
    }[relation]


def _judged(relation: str, act: Placement, ref: Placement, goal: Pose) -> str | None:
    """What the simulator's judge says of `act` set down at `goal` and let go (held above Y
    for `above`)."""
    held = act.object_id if relation == "above" else None
    facts = Facts(
        held, held is not None, False, None,
        extents={act.object_id: act.extent, ref.object_id: ref.extent},
    )  # fmt: skip
    initial = {act.object_id: act.pose, ref.object_id: ref.pose}
    final = {act.object_id: goal, ref.object_id: ref.pose}
    return end_state(
        "pick_and_place", relation, act.object_id, ref.object_id, initial, final, facts
    )


def test_under_a_flat_object_is_not_executable(tabletop: Grounder) -> None:
    with pytest.raises(NotExecutable, match="no room under tray_1"):
        _field(tabletop, "under", "bottle_1", "tray_1")


def test_under_a_shelf_goals_stand_beneath_its_board_between_its_panels() -> None:
    pipe = Pipeline()
    g = Grounder(pipe.scene("pantry"), pipe.spatial)
    shelf, mug = g.placement("shelf_1"), g.placement("mug_1")
    assert shelf.extent.underside_z == pytest.approx(0.22, abs=0.005)
    assert mug.extent.underside_z is None  # solid down to its base: no room under a mug
    field = _field(g, "under", "mug_1", "shelf_1")
    others = [p for p in g.placements() if p.object_id != "mug_1"]
    goals = sample_goals(field, mug, shelf, others, g.scene.table, np.random.default_rng(0))
    assert goals
    assert shelf.extent.under_span_min_xy is not None and shelf.extent.under_span_max_xy
    y0, y1 = shelf.extent.under_span_min_xy[1], shelf.extent.under_span_max_xy[1]
    assert y1 - y0 == pytest.approx(0.37, abs=0.01)  # between the panels' inner faces
    for goal in goals:
        dx, dy = np.subtract(goal.pose.position[:2], shelf.pose.position[:2])
        # the whole footprint, handle and all, keeps off the panels
        assert abs(dx) < 0.08 and y0 + 0.04 <= dy <= y1 - 0.065
        moved = Placement("mug_1", goal.pose, mug.extent, mug.kind)
        assert relation_holds("under", moved, shelf, Viewpoint())


def test_goals_are_reproducible_with_a_seed(tabletop: Grounder) -> None:
    ref, act = tabletop.placement("tray_1"), tabletop.placement("mug_1")
    field = tabletop.spatial.field("on", ref, act, Viewpoint(), 0.0)
    a = sample_goals(
        field, act, ref, tabletop.placements(), tabletop.scene.table, np.random.default_rng(5)
    )
    b = sample_goals(
        field, act, ref, tabletop.placements(), tabletop.scene.table, np.random.default_rng(5)
    )
    assert a == b


def _block(at_xy: np.ndarray, half_m: float, like: Placement) -> Placement:
    """A square blocker `half_m` across each way, standing at `at_xy` (world) [m]."""
    extent = replace(like.extent, aabb_min=(-half_m, -half_m, 0.0), aabb_max=(half_m, half_m, 0.1))
    pose = Pose((float(at_xy[0]), float(at_xy[1]), 0.0), (0.0, 0.0, 0.0, 1.0))
    return Placement("crate_9", pose, extent, "container")


def test_a_blocked_best_spot_widens_the_draw_to_the_free_space_beyond(tabletop: Grounder) -> None:
    ref, act = tabletop.placement("plate_1"), tabletop.placement("bottle_1")
    field = _field(tabletop, "left_of")
    mean = np.asarray(field.mean_xy)
    # covers the field's own 3σ and a little more, so only a wider draw finds room
    sigma = math.sqrt(max(field.covariance_xy[0][0], field.covariance_xy[1][1]))
    crate = _block(mean, 3 * sigma + act.reach_along(np.array([0.0, 1.0])), ref)
    others = [*tabletop.placements(), crate]
    for seed in range(3):
        goals = sample_goals(
            field, act, ref, others, tabletop.scene.table, np.random.default_rng(seed)
        )
        assert goals
        assert all(a.weight >= b.weight for a, b in itertools.pairwise(goals))
        for goal in goals:
            moved = Placement(act.object_id, goal.pose, act.extent, act.kind)
            assert relation_holds("left_of", moved, ref, Viewpoint())
            assert np.linalg.norm(moved.center_xy - mean) > 3 * sigma  # beyond the crate


def test_a_few_free_spots_near_the_reference_are_joined_by_the_wider_draws(
    tabletop: Grounder, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Where only a few of the field's own draw fit, the arm may reach none of them (a
    neighbour in the hand's way): the wider draws' goals join them, all ranked by weight."""
    ref, act = tabletop.placement("plate_1"), tabletop.placement("bottle_1")
    field = _field(tabletop, "left_of")
    sigma = math.sqrt(max(field.covariance_xy[0][0], field.covariance_xy[1][1]))
    # the field's best half σ blocked: a few of its own draw fall beyond the crate
    half = 0.5 * sigma + act.reach_along(np.array([0.0, 1.0]))
    crate = _block(np.asarray(field.mean_xy), half, ref)
    others = [*tabletop.placements(), crate]
    spreads_all = goals_module.SPREADS

    def goals(spreads: tuple[float, ...]) -> list[GoalPose]:
        monkeypatch.setattr(goals_module, "SPREADS", spreads)
        return sample_goals(
            field, act, ref, others, tabletop.scene.table, np.random.default_rng(0), keep=10
        )

    own, all_ = goals((1.0,)), goals(spreads_all)
    assert 0 < len(own) < 10
    assert len(all_) == 10 and set(own) <= set(all_)
    assert all(a.weight >= b.weight for a, b in itertools.pairwise(all_))
    for goal in all_:
        moved = Placement(act.object_id, goal.pose, act.extent, act.kind)
        assert relation_holds("left_of", moved, ref, Viewpoint())


def test_no_room_says_what_took_the_places_and_what_would_free_one(tabletop: Grounder) -> None:
    ref, act = tabletop.placement("plate_1"), tabletop.placement("bottle_1")
    crate = _block(np.asarray(_field(tabletop, "left_of").mean_xy), 0.6, ref)
    with pytest.raises(NotExecutable) as caught:
        sample_goals(
            _field(tabletop, "left_of"), act, ref, [*tabletop.placements(), crate],
            tabletop.scene.table, np.random.default_rng(0),
        )  # fmt: skip
    message = str(caught.value)
    assert "no room for bottle_1 left of plate_1: none of 300 sampled places fits" in message
    listed = message.split("wider (", 1)[1].split(")", 1)[0]
    counts = {why: int(n) for n, why in (part.split(" ", 1) for part in listed.split(", "))}
    assert sum(counts.values()) == 300
    assert max(counts, key=lambda k: counts[k]) == "overlap crate_9"
    assert message.endswith("move crate_9 out of the way")


def test_inside_a_container_needs_the_object_to_fit(tabletop: Grounder) -> None:
    ref, act = tabletop.placement("mug_1"), tabletop.placement("drill_1")
    field = tabletop.spatial.field("inside_of", ref, act, Viewpoint(), 0.0)
    with pytest.raises(NotExecutable, match="does not fit inside mug_1"):
        sample_goals(
            field, act, ref, tabletop.placements(), tabletop.scene.table, np.random.default_rng(0)
        )


def test_pose_round_trip() -> None:
    pose = Pose.from_yaw(0.1, 0.2, 0.3, 1.0)
    assert Pose.from_json(pose.to_json()).yaw_rad == pytest.approx(1.0, abs=1e-5)
    assert np.allclose(Pose.from_matrix(pose.matrix()).matrix(), pose.matrix(), atol=1e-9)
    with pytest.raises(ValueError, match="unit quaternion"):
        Pose.from_json({"position": [0, 0, 0], "orientation": [0, 0, 0, 2]})


def _board(at_xy: np.ndarray, half_m: float, like: Placement) -> Placement:
    """A flat support `half_m` across each way standing at `at_xy`: a big tray, its floor 1 cm
    up and as wide as it is."""
    block = _block(at_xy, half_m, like)
    extent = replace(
        block.extent,
        aabb_max=(half_m, half_m, 0.03),
        support_z=0.01,
        support_min_xy=(-half_m, -half_m),
        support_max_xy=(half_m, half_m),
    )
    return Placement("board_9", block.pose, extent, "support")


def test_with_no_room_on_the_table_the_object_stands_on_a_support_there(
    tabletop: Grounder,
) -> None:
    ref, act = tabletop.placement("plate_1"), tabletop.placement("bottle_1")
    field = _field(tabletop, "left_of")
    board = _board(np.asarray(field.mean_xy), 0.6, ref)  # covers all the table to the left
    others = [*tabletop.placements(), board]
    goals = sample_goals(field, act, ref, others, tabletop.scene.table, np.random.default_rng(0))
    assert goals
    hx, hy = act.extent.half_size_xy
    for goal in goals:
        assert goal.pose.position[2] == pytest.approx(0.01)  # on the board's floor
        moved = Placement(act.object_id, goal.pose, act.extent, act.kind)
        assert relation_holds("left_of", moved, ref, Viewpoint())
        # wholly on it, kept in from its edge
        offset = np.abs(moved.center_xy - np.asarray(board.pose.position[:2]))
        assert np.all(offset + max(hx, hy) <= 0.6)
    # the same thing as a crate, which nothing stands on, leaves no room at all
    crate = replace(board, kind="container")
    with pytest.raises(NotExecutable, match="no room for bottle_1 left of plate_1"):
        sample_goals(
            field, act, ref, [*tabletop.placements(), crate], tabletop.scene.table,
            np.random.default_rng(0),
        )  # fmt: skip


def test_where_the_table_has_room_the_object_stays_on_it(tabletop: Grounder) -> None:
    ref, act = tabletop.placement("plate_1"), tabletop.placement("bottle_1")
    field = _field(tabletop, "left_of")
    # a support on the field's best spot, the table free round it
    board = _board(np.asarray(field.mean_xy), 0.06, ref)
    others = [*tabletop.placements(), board]
    goals = sample_goals(field, act, ref, others, tabletop.scene.table, np.random.default_rng(0))
    assert goals and all(g.pose.position[2] == pytest.approx(0.0) for g in goals)
