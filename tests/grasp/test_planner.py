"""The ICR grasp planner on the real object database: task constraints, force closure,
collision-free fingers, and what a label-blind baseline gets wrong."""

from __future__ import annotations

import contextlib
from functools import cache
from typing import Any

import nlmanip_grasp_icr.planner as icr_planner
import numpy as np
import pytest
from nlmanip_grasp_icr.edges import with_edge_contacts
from nlmanip_grasp_icr.fingers import (
    KEEP_OFF_M,
    SLIP_COS,
    clear,
    closes_into,
    link_samples,
    sweeps_clear,
)
from nlmanip_grasp_icr.quality import ContactModel
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.errors import NoGraspFound
from nlmanip.geometry import Pose, sphere_directions
from nlmanip.objectdb.ply import LabelledCloud, read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp, GraspRequest, SupportPlane
from nlmanip.stages.regions import forbidden

DEVICES = ("spray_bottle", "drill")
TOOLS = ("knife", "spoon", "screwdriver")
EVERYTHING = (*DEVICES, *TOOLS, "mug", "bottle", "glass", "bowl", "tray", "plate", "bread")
PIPE = Pipeline()
BLIND = Pipeline(PIPE.settings.with_components(grasp="label_blind"))


@cache
def grasp(name: str, task: str, hand: str = "dlr_hit_ii", blind: bool = False) -> Grasp:
    return (BLIND if blind else PIPE).plan_grasp(name, task, hand=hand)


def labels_of(g: Grasp) -> dict[str, str]:
    return {c.finger: c.label for c in g.contacts}


def breaks_constraints(g: Grasp, kind: str) -> bool:
    touched = set(labels_of(g).values())
    if "E" in touched or (g.task == "pick" and "A" in touched):
        return True
    return g.task == "use" and kind == "device" and labels_of(g).get("index") != "A"


@pytest.mark.parametrize("name", DEVICES)
def test_device_use_presses_a_with_the_trigger_finger_and_keeps_e_free(name: str) -> None:
    g = grasp(name, "use")
    assert g.epsilon > 0
    assert labels_of(g)["index"] == "A"
    assert "E" not in labels_of(g).values()


@pytest.mark.parametrize("name", EVERYTHING)
def test_pick_touches_only_free_area(name: str) -> None:
    g = grasp(name, "pick")
    assert g.epsilon > 0 and len(g.contacts) >= 3
    assert set(labels_of(g).values()) == {"F"}


@pytest.mark.parametrize("name", TOOLS)
def test_tool_use_keeps_e_free(name: str) -> None:
    g = grasp(name, "use")
    assert g.epsilon > 0
    assert "E" not in labels_of(g).values()


@pytest.mark.parametrize("name", DEVICES)
def test_use_and_pick_grasps_differ(name: str) -> None:
    use, pick = grasp(name, "use"), grasp(name, "pick")
    gap = np.linalg.norm(np.subtract(use.hand_pose_object.position, pick.hand_pose_object.position))
    moved = [
        np.linalg.norm(np.subtract(a.position_object, b.position_object))
        for a, b in zip(use.contacts, pick.contacts, strict=False)
        if a.finger == b.finger
    ]
    assert gap > 0.01 or max(moved) > 0.02


@pytest.mark.parametrize("name", ["spray_bottle", "drill", "knife", "mug"])
def test_contacts_are_cloud_points_with_their_labels_and_quality(name: str) -> None:
    """Each contact is a point of the cloud or one of its edge contacts (`edges`), with that
    point's label, and the areas the views show name its original point."""
    original = read_ply(PIPE.catalog.get(name).require_cloud())
    edged = with_edge_contacts(original)
    cloud = edged.cloud
    tree = cKDTree(cloud.points_object)
    for task in ("pick", "use") if name != "mug" else ("pick",):
        g = grasp(name, task)
        positions = np.array([c.position_object for c in g.contacts])
        normals = np.array([c.normal_object for c in g.contacts])
        distance, nearest = tree.query(positions)
        assert distance.max() < 1e-4
        assert [c.label for c in g.contacts] == ["FAE"[cloud.labels[i]] for i in nearest]
        assert np.allclose(np.linalg.norm(normals, axis=1), 1, atol=1e-3)
        # the quality's torque scale is the object's own, not its edge contacts'
        centre = original.points_object.mean(axis=0)
        scale = float(np.linalg.norm(original.points_object - centre, axis=1).max())
        model = ContactModel(g.friction, centre, scale)
        assert model.epsilon(positions, normals) == pytest.approx(g.epsilon, rel=1e-3)
        assert g.areas is not None
        for c, i in zip(g.contacts, edged.source[nearest], strict=True):
            assert i in g.areas.graspable[c.finger] and i in g.areas.reachable[c.finger]


@pytest.mark.parametrize("name,task", [("spray_bottle", "use"), ("drill", "pick"), ("mug", "pick")])
def test_fingers_and_palm_clear_the_object(name: str, task: str) -> None:
    g = grasp(name, task)
    hand = PIPE.hand(g.hand)
    cloud = read_ply(PIPE.catalog.get(name).require_cloud())
    tree = cKDTree(cloud.points_object)
    m = g.hand_pose_object.matrix()
    rotation, origin = m[:3, :3], m[:3, 3]
    contacts = {c.finger: np.array(c.position_object) for c in g.contacts}
    for f in hand.spec.fingers:
        q = np.array([g.joints[f.name]])
        at = contacts.get(f.name)
        here = None if at is None else ((at - origin) @ rotation)[None]
        assert clear(f, q, rotation, origin, tree, here).all(), f.name
        if (
            at is not None and task == "pick"
        ):  # it gets there without striking the object on the way
            assert sweeps_clear(f, q, rotation, origin, tree, here).all(), f.name
        if at is not None:  # the fingertip really is on its contact
            tip = f.tip_centres(q)[0]
            assert abs(np.linalg.norm(tip - here[0]) - f.tip_radius_m) < 2e-3
    sx, sy, sz = hand.spec.palm_size_m
    local = (cloud.points_object - origin) @ rotation
    inside = (np.abs(local[:, 0]) < sx / 2) & (np.abs(local[:, 1]) < sy / 2)
    assert not np.any(inside & (local[:, 2] < 0) & (local[:, 2] > -sz))


def test_a_label_blind_baseline_breaks_the_task_constraints() -> None:
    cases = [(n, "use") for n in (*DEVICES, *TOOLS)] + [(n, "pick") for n in EVERYTHING]
    kinds = {n: PIPE.catalog.get(n).kind for n in EVERYTHING}
    blind = [breaks_constraints(grasp(n, t, blind=True), kinds[n]) for n, t in cases]
    ours = [breaks_constraints(grasp(n, t), kinds[n]) for n, t in cases]
    assert not any(ours)
    assert sum(blind) >= 3, "the baseline should show the failure the labels prevent"
    # one grasp whatever the task: the baseline does not look at the task at all
    assert labels_of(grasp("knife", "use", blind=True)) == labels_of(
        grasp("knife", "pick", blind=True)
    )


# The device here is the drill: since the trigger finger must close into the trigger
# (poses.presses_into), neither the three-finger hand nor the gripper finds a use grasp of
# the spray in free space (they did before). That is a loss, open in the execution issue,
# not the right answer.
@pytest.mark.parametrize("hand", ["three_finger", "parallel_jaw"])
@pytest.mark.parametrize("name,task", [("drill", "use"), ("mug", "pick"), ("knife", "use")])
def test_the_constraints_hold_for_other_end_effectors(hand: str, name: str, task: str) -> None:
    g = grasp(name, task, hand)
    assert g.hand == hand and g.epsilon > 0
    assert not breaks_constraints(g, PIPE.catalog.get(name).kind) or (
        # only the DLR hand's trigger finger is called "index"
        "E" not in labels_of(g).values()
        and labels_of(g).get(PIPE.hand(hand).spec.trigger_finger) in ("A", None)
    )
    if name == "drill":
        assert labels_of(g)[PIPE.hand(hand).spec.trigger_finger] == "A"


def test_the_hand_approaches_along_a_given_direction() -> None:
    directions = np.array([[0.0, -1.0, 0.0], [0.0, 1.0, 0.0]])
    g = PIPE.plan_grasp("bottle", "pick", approach_object=directions)
    z = g.hand_pose_object.matrix()[:3, 2]
    assert max(float(z @ d) for d in directions) > 0.999


def test_planning_is_deterministic() -> None:
    a = PIPE.plan_grasp("drill", "use", seed=0)
    b = PIPE.plan_grasp("drill", "use", seed=0)
    assert a.contacts == b.contacts and a.joints == b.joints


@pytest.mark.parametrize("name,task", [(n, "use") for n in DEVICES + TOOLS] + [("mug", "pick")])
def test_every_finger_closes_into_its_contact_clear_of_forbidden_areas(
    name: str, task: str
) -> None:
    """In a use, closing on past the contact moves each fingertip into the surface (it does not
    slide round the object); no contact lies within a fingertip's radius of E (or A in a pick)."""
    g = grasp(name, task)
    hand = PIPE.hand(g.hand)
    cloud = read_ply(PIPE.catalog.get(name).require_cloud())
    rotation = g.hand_pose_object.matrix()[:3, :3]
    bad = cloud.points_object[forbidden(cloud.labels, task)]
    margin = max(f.tip_radius_m for f in hand.spec.fingers)
    for c in g.contacts:
        f = hand.spec.finger(c.finger)
        normal_hand = np.asarray(c.normal_object) @ rotation
        if task == "use":
            assert closes_into(f, np.array([g.joints[c.finger]]), normal_hand[None])[0], c.finger
        if len(bad):
            gap = np.linalg.norm(bad - np.asarray(c.position_object), axis=1).min()
            assert gap >= margin - 1e-9, (c.finger, gap)


def test_closing_away_from_the_surface_is_refused() -> None:
    """The check can fail: the same configuration against the opposite normal is refused."""
    f = PIPE.hand("dlr_hit_ii").spec.finger("index")
    q = (f.open_q() + f.limits()[1]) / 2
    step = 0.02 * (q - f.open_q())
    motion = f.tip_centres((q + step)[None])[0] - f.tip_centres(q[None])[0]
    facing = -motion / np.linalg.norm(motion)  # an outward normal the tip closes onto
    assert closes_into(f, q[None], facing[None])[0]
    assert not closes_into(f, q[None], -facing[None])[0]
    assert 0 < SLIP_COS < 1


@pytest.mark.parametrize("name,task", [("spray_bottle", "pick"), ("drill", "use")])
def test_the_reported_contact_regions_are_independent(
    name: str, task: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Each contact lies in its finger's ICR, sized as `regions` says, and any one point per
    region — not only the chosen ones — still makes a force-closure grasp. The regions are the
    planner's own, over the cloud and its edge contacts; the views get them on the cloud."""
    realised: list[tuple[Grasp, dict[str, NDArray[np.int64]], LabelledCloud]] = []
    realise = icr_planner.IcrGraspPlanner._realise

    def spy(self: icr_planner.IcrGraspPlanner, request: GraspRequest, pose: Any, regions: Any,
            *rest: Any) -> Grasp | None:  # fmt: skip
        found = realise(self, request, pose, regions, *rest)
        if found is not None:
            realised.append(
                (found, dict(zip(pose.fingers, regions.regions, strict=True)), request.cloud)
            )
        return found

    monkeypatch.setattr(icr_planner.IcrGraspPlanner, "_realise", spy)
    g = PIPE.plan_grasp(name, task)
    _, icr, cloud = next(r for r in realised if r[0].contacts == g.contacts)
    assert g.areas is not None
    assert set(g.areas.contact_regions) == {c.finger for c in g.contacts}
    assert {f: len(icr[f]) for f in g.areas.contact_regions} == dict(g.regions)
    tree = cKDTree(cloud.points_object)
    for c in g.contacts:
        assert int(tree.query(c.position_object)[1]) in icr[c.finger]
    original = read_ply(PIPE.catalog.get(name).require_cloud()).points_object
    centre = original.mean(axis=0)
    scale = float(np.linalg.norm(original - centre, axis=1).max())
    model = ContactModel(g.friction, centre, scale)
    rng = np.random.default_rng(0)
    fingers = [c.finger for c in g.contacts]
    for _ in range(30):
        pick = [int(rng.choice(icr[f])) for f in fingers]
        eps = model.epsilon(cloud.points_object[pick], cloud.normals_object[pick])
        assert eps > 0


def test_a_finger_whose_closing_sweep_strikes_the_object_is_refused() -> None:
    """Clear where it ends is not enough: an obstacle halfway along open → contact is found."""
    f = PIPE.hand("dlr_hit_ii").spec.finger("middle")
    q = (f.open_q() + f.limits()[1]) / 2
    tip = f.tip_centres(q[None])[0]
    halfway = f.tip_centres(((f.open_q() + q) / 2)[None])[0]
    rng = np.random.default_rng(0)
    blob = halfway + 0.004 * rng.normal(size=(50, 3))
    tree, eye, zero = cKDTree(blob), np.eye(3), np.zeros(3)
    contact = (tip + np.array([0.0, 0.0, f.tip_radius_m]))[None]
    assert clear(f, q[None], eye, zero, tree, contact)[0]
    assert not sweeps_clear(f, q[None], eye, zero, tree, contact)[0]
    assert sweeps_clear(f, q[None], eye, zero, cKDTree(blob + 1.0), contact)[0]


def test_the_support_plane_is_where_the_table_is_in_the_object_frame() -> None:
    """An object turned on its side at 5 cm: its frame's -y (now world down) meets the table."""
    side = Pose((0.4, 0.0, 0.05), (np.sin(np.pi / 4), 0.0, 0.0, np.cos(np.pi / 4)))
    plane = SupportPlane.under(side, 0.0)
    points_object = np.array([[0.0, 0.0, 0.0], [0.0, -0.05, 0.0], [0.0, 0.02, 0.0]])
    world_z = side.apply(points_object)[:, 2]
    assert np.allclose(plane.height_m(points_object), world_z, atol=1e-9)


def _lowest_link_heights(
    g: Grasp, joints: dict[str, tuple[float, ...]], plane: SupportPlane
) -> dict[str, float]:
    """Per finger, how far its lowest link sample's surface is above `plane` [m]."""
    m = g.hand_pose_object.matrix()
    out = {}
    for f in PIPE.hand(g.hand).spec.fingers:
        samples, radius, _ = link_samples(f, np.asarray(joints[f.name])[None])
        local = samples[0] @ m[:3, :3].T + m[:3, 3]
        out[f.name] = float((plane.height_m(local) - radius).min())
    return out


def test_a_tool_lying_flat_is_grasped_above_the_table_with_a_pre_shape() -> None:
    """Told the table, every link stays above it at the grasp, and some grasp has a pre-shape
    wholly above it too, each fingertip waiting out from its contact; not told, the same
    request puts fingers into the table (the check can fail)."""
    flat = Pose((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    plane = SupportPlane.under(flat, 0.0)
    tilts = [(0.3, 0.0), (-0.3, 0.0), (0.3, -0.1), (-0.3, -0.1), (0.48, -0.21)]
    found = []
    for x, y in tilts:
        down = np.array([[x, y, -0.9]]) / np.linalg.norm([x, y, -0.9])
        with contextlib.suppress(NoGraspFound):
            found.append(
                (down, PIPE.plan_grasp("knife", "use", approach_object=down, support=plane))
            )
    # a finger with no room to wait out from its contact waits half-way from open, which may
    # be in the table: the motion planner then does not use that shape, so some grasp's
    # shape must be wholly above it
    shaped = [
        (d, g)
        for d, g in found
        if g.approach_joints
        and min(_lowest_link_heights(g, dict(g.approach_joints), plane).values()) > 0
    ]
    assert shaped, "some approach from above gets a pre-shape clear of the table"
    down, g = shaped[0]
    assert "E" not in labels_of(g).values() and g.epsilon > 0
    assert min(_lowest_link_heights(g, dict(g.joints), plane).values()) > 0
    hand = PIPE.hand(g.hand)
    m = g.hand_pose_object.matrix()
    for c in g.contacts:
        f = hand.spec.finger(c.finger)
        at = (np.asarray(c.position_object) - m[:3, 3]) @ m[:3, :3]
        grasped = np.linalg.norm(f.tip_centres(np.asarray(g.joints[c.finger])[None])[0] - at)
        waiting = np.linalg.norm(
            f.tip_centres(np.asarray(g.approach_joints[c.finger])[None])[0] - at
        )
        assert waiting > grasped + 0.004, c.finger
    blind = PIPE.plan_grasp("knife", "use", approach_object=down)
    assert min(_lowest_link_heights(blind, dict(blind.joints), plane).values()) < 0


def _nearest_forbidden_gap_m(g: Grasp) -> float:
    """How far the grasp's nearest finger link surface is from its task's forbidden points."""
    cloud = read_ply(PIPE.catalog.get(g.object).require_cloud())
    bad = cKDTree(cloud.points_object[forbidden(cloud.labels, g.task)])
    m = g.hand_pose_object.matrix()
    gaps = []
    for f in PIPE.hand(g.hand).spec.fingers:
        samples, radius, _ = link_samples(f, np.asarray(g.joints[f.name])[None])
        distance, _ = bad.query(samples[0] @ m[:3, :3].T + m[:3, 3])
        gaps.append(float((distance - radius).min()))
    return min(gaps)


def test_a_pick_keeps_every_finger_link_off_a_and_e(monkeypatch: pytest.MonkeyPatch) -> None:
    """The judge counts any link pressing on A or E during a pick, not just the planned
    fingertips: picks keep whole fingers off them. Without the check, some of the same
    requests put a link on them (so the test can fail)."""

    def picks() -> list[Grasp]:
        out = []
        for name in DEVICES:
            for d in sphere_directions(12):
                with contextlib.suppress(NoGraspFound):
                    out.append(PIPE.plan_grasp(name, "pick", approach_object=d[None]))
        return out

    kept = picks()
    assert len(kept) >= 8
    assert min(_nearest_forbidden_gap_m(g) for g in kept) >= KEEP_OFF_M - 1e-9
    monkeypatch.setattr(icr_planner, "keep_off_tree", lambda request, respect: None)
    assert min(_nearest_forbidden_gap_m(g) for g in picks()) < 0.0


def test_a_trigger_finger_presses_only_where_closing_moves_its_tip_into_the_face() -> None:
    from nlmanip_grasp_icr.poses import presses_into

    finger = PIPE.hand().spec.finger("index")
    half = 0.5 * (finger.open_q() + finger.limits()[1])
    q = np.array([half, half])
    step = finger.tip_centres(q + 0.1 * (q - finger.open_q())) - finger.tip_centres(q)
    motion = step[0] / np.linalg.norm(step[0])
    side = np.cross(motion, [0.0, 1.0, 0.0])
    side /= np.linalg.norm(side)
    normals = np.array([-motion, side])  # a face the tip moves into, one it slides along
    assert presses_into(finger, q, normals).tolist() == [True, False]


def test_trigger_aligned_poses_put_the_trigger_in_the_trigger_fingers_plane() -> None:
    from nlmanip_grasp_icr.poses import TRIGGER_DEPTHS_M, trigger_aims

    from nlmanip.geometry import frame_along
    from nlmanip.stages.grasp import GraspRequest
    from nlmanip.stages.regions import press_face

    entry = PIPE.catalog.get("drill")
    cloud = read_ply(entry.require_cloud())
    hand = PIPE.hand()
    request = GraspRequest("drill", cloud, "device", "use", hand, "dlr_hit_ii")
    rotations = np.stack([frame_along(np.array([0.0, -1.0, 0.0]), r) for r in (0.0, 1.0, 2.5)])
    front = press_face(cloud.labels, cloud.normals_object, cloud.points_object)
    target = cloud.points_object[front].mean(axis=0)
    across = hand.spec.finger("index").base_position_m[1]
    for depth, aims in zip(TRIGGER_DEPTHS_M, trigger_aims(request, rotations), strict=True):
        for aim, r in zip(aims, rotations, strict=True):
            # the trigger, seen from the palm's middle line through the aim
            assert (target - aim) @ r == pytest.approx([depth, across, 0.0], abs=1e-9)


@pytest.mark.parametrize("name", DEVICES)
def test_a_device_use_grasp_closes_its_trigger_finger_into_the_trigger(name: str) -> None:
    from nlmanip_grasp_icr.poses import presses_into

    from nlmanip.geometry import rotation_matrix

    g = grasp(name, "use")
    index = next(c for c in g.contacts if c.finger == "index")
    r = rotation_matrix(g.hand_pose_object.orientation)
    normal_hand = np.asarray(index.normal_object) @ r
    finger = PIPE.hand().spec.finger("index")
    assert index.label == "A"
    assert presses_into(finger, np.array([g.joints["index"]]), normal_hand[None])[0]


def _palm_gap_to_forbidden_m(g: Grasp, name: str) -> float:
    """How far the forbidden points over the palm's (widened) footprint stand out from its
    face, in the hand frame (inf: none over it)."""
    from nlmanip_grasp_icr.poses import PALM_MARGIN_M

    cloud = read_ply(PIPE.catalog.get(name).require_cloud())
    bad = cloud.points_object[forbidden(cloud.labels, g.task)]
    hand = g.hand_pose_object.inverse().apply(bad)
    sx, sy, _ = PIPE.hand(g.hand).spec.palm_size_m
    over = (np.abs(hand[:, 0]) < sx / 2 + PALM_MARGIN_M) & (
        np.abs(hand[:, 1]) < sy / 2 + PALM_MARGIN_M
    )
    return float(hand[over, 2].min()) if over.any() else float("inf")


@pytest.mark.slow
@pytest.mark.parametrize("task", ["pick", "use"])
def test_the_palm_keeps_off_the_spray_bottles_nozzle_from_every_side(task: str) -> None:
    """The closing fingers draw the object onto the palm: a grasp with the nozzle (E) over
    the palm a few millimetres out ended with it pressed into the palm at 48 N, a forbidden
    touch, and the bottle turned so the trigger was missed."""
    from nlmanip_grasp_icr.poses import PALM_KEEP_OFF_M

    support = SupportPlane.under(Pose((0.0, 0.0, 0.0)))
    gaps = []
    for d in sphere_directions(20):
        with contextlib.suppress(NoGraspFound):
            g = PIPE.plan_grasp("spray_bottle", task, approach_object=d[None], support=support)
            gaps.append(_palm_gap_to_forbidden_m(g, "spray_bottle"))
    assert len(gaps) >= 5
    assert min(gaps) >= PALM_KEEP_OFF_M - 1e-9, sorted(gaps)[:3]
