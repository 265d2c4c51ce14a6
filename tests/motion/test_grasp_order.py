"""The integrated planner's grasp source: which grasp along which approach is tried first."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest
from nlmanip_motion_ompl.approaches import FAMILY_CONE_DEG
from nlmanip_motion_ompl.grasp_order import CARRY_MARGIN, FIRM_EPSILON
from nlmanip_motion_ompl.grasp_store import GraspStore
from nlmanip_motion_ompl.solve import Solver

from nlmanip.errors import NoGraspFound
from nlmanip.geometry import Pose
from nlmanip.stages.simulate import Inertial


def grasp_source(
    directions: list[Any],
    plan_grasp: Any,
    name: str,
    kind: str,
    task: str,
    world: Any = None,
    checker: Any = None,
) -> Any:
    """The integrated planner's grasp source for one object at (0.5, 0, 0), with the capability
    map giving `directions` and `plan_grasp` standing in for the pipeline's (and `world`, when
    given, for the planning world)."""
    solver = Solver("integrated")
    solver.world = world
    solver._grasps = GraspStore(on_disk=False)  # the stand-in pipeline has no database to hash
    solver._capability = SimpleNamespace(approaches=lambda centre: directions)  # type: ignore[assignment]
    obj = SimpleNamespace(name=name, entry=SimpleNamespace(kind=kind))
    table = SimpleNamespace(top_z=0.0)
    request = SimpleNamespace(scene=SimpleNamespace(get=lambda oid: obj, table=table), seed=0)
    # no physics checks, and no hand model: carry margins assume what a finger presses
    pipe = SimpleNamespace(plan_grasp=plan_grasp, grasp_checker=checker, hand=lambda name: None)
    pose = Pose((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0))
    return solver._integrated(pipe, request, f"{name}_1", pose, task, "dlr_hit_ii")  # type: ignore[arg-type]


def _key(direction: Any) -> tuple[float, ...]:
    """A direction as the stand-in planners look it up (the source hands them object-frame
    directions; the object here is not turned, so they are the map's)."""
    return tuple(round(float(v), 6) + 0.0 for v in direction)


def proposals(epsilons: list[float]) -> list[float]:
    """ε of the grasps the source yields, in order, when approach k gives ε `epsilons[k]`."""
    directions = [np.array([1.0, 0.0, -float(k) / len(epsilons)]) for k in range(len(epsilons))]
    by_direction = {_key(d): e for d, e in zip(directions, epsilons, strict=True)}

    def plan_grasp(
        name: str, kind: str, seed: int, approach_object: Any, support: Any, edge_contacts: bool
    ) -> Any:
        key = _key(approach_object[0])
        if key not in by_direction:  # a family member near a map direction: none there
            raise NoGraspFound("none along this direction")
        return SimpleNamespace(epsilon=by_direction[key])

    return [g.epsilon for g in grasp_source(directions, plan_grasp, "drill", "device", "pick")]


def test_a_weak_grasp_waits_for_the_firm_ones_of_later_approaches() -> None:
    weak, firm = FIRM_EPSILON / 2, 2 * FIRM_EPSILON
    assert proposals([weak, firm, weak / 2, firm * 1.5]) == [firm, firm * 1.5, weak, weak / 2]


def test_firm_grasps_keep_the_capability_map_order() -> None:
    assert proposals([0.04, 0.09, 0.05]) == [0.04, 0.09, 0.05]


def test_when_no_direction_gives_a_grasp_the_error_says_what_the_grasp_planner_said() -> None:
    def plan_grasp(
        name: str, kind: str, seed: int, approach_object: Any, support: Any, edge_contacts: bool
    ) -> Any:
        raise NoGraspFound("no force-closure use grasp of screwdriver: none above the table")

    directions = [np.array([0.3, 0.0, -0.95]), np.array([0.0, 0.3, -0.95])]
    source = grasp_source(directions, plan_grasp, "screwdriver", "tool", "use")
    with pytest.raises(NoGraspFound, match=r"2 approach directions.*none above the table"):
        list(source)


def test_pick_grasps_that_cannot_carry_the_weight_wait_and_the_strongest_comes_first(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # (ε, how many times over it carries the weight) per approach, in capability-map order
    offers = [(0.05, 1.0), (0.02, 3.0), (0.06, 4.0), (0.04, 0.5), (0.05, 1.4)]
    directions = [np.array([1.0, 0.0, -float(k) / len(offers)]) for k in range(len(offers))]
    by_direction = {_key(d): o for d, o in zip(directions, offers, strict=True)}

    def plan_grasp(
        name: str, kind: str, seed: int, approach_object: Any, support: Any, edge_contacts: bool
    ) -> Any:
        key = _key(approach_object[0])
        if key not in by_direction:  # a family member near a map direction: none there
            raise NoGraspFound("none along this direction")
        eps, margin = by_direction[key]
        return SimpleNamespace(epsilon=eps, margin=margin)

    import nlmanip_motion_ompl.solve as solve

    monkeypatch.setattr(
        solve, "carry_margin", lambda grasp, inertial, gravity, **given: grasp.margin
    )
    world = SimpleNamespace(inertial=lambda oid: Inertial(0.8, (0.0, 0.0, 0.05), 1.0))
    source = grasp_source(directions, plan_grasp, "drill", "device", "pick", world)
    order = [(g.epsilon, g.margin) for g in source]
    assert CARRY_MARGIN == 1.5
    # firm and carrying, then weak and carrying, then the rest by what they carry
    assert order == [(0.06, 4.0), (0.02, 3.0), (0.05, 1.4), (0.05, 1.0), (0.04, 0.5)]


def test_a_picks_family_members_come_only_after_every_map_direction_was_offered() -> None:
    """A bystander may stand in the way of every map direction's pick (a cube beside the
    bottle): the family members near them follow, planned only once the phase planner has
    taken every grasp along the map's own directions."""
    map_directions = [np.array([0.0, 0.0, -1.0]), np.array([0.6, 0.0, -0.8])]
    planned: list[tuple[float, ...]] = []

    def plan_grasp(
        name: str, kind: str, seed: int, approach_object: Any, support: Any, edge_contacts: bool
    ) -> Any:
        d = tuple(round(float(v), 6) for v in approach_object[0])
        planned.append(d)
        on_map = any(np.allclose(d, m, atol=1e-6) for m in map_directions)
        return SimpleNamespace(epsilon=0.05, on_map=on_map)

    source = grasp_source(map_directions, plan_grasp, "cube", "passive", "pick")
    first = [next(source), next(source)]
    assert [g.on_map for g in first] == [True, True] and len(planned) == 2
    rest = list(source)
    assert rest and not any(g.on_map for g in rest)
    # the family: first the members near a map direction, then the rest, each once
    assert len(set(planned)) == len(planned) == 2 + len(rest)
    cone = np.cos(np.radians(FAMILY_CONE_DEG))
    near = [max(float(np.dot(d, m)) for m in map_directions) >= cone for d in planned[2:]]
    assert any(near) and not all(near)  # a blocked pick asks beyond the map's cones too
    assert near == sorted(near, reverse=True)  # ... but only after the members near them


def test_a_use_keeps_its_family_interleaved_with_the_map_directions() -> None:
    map_directions = [np.array([0.0, 0.0, -1.0]), np.array([0.6, 0.0, -0.8])]

    def plan_grasp(
        name: str, kind: str, seed: int, approach_object: Any, support: Any, edge_contacts: bool
    ) -> Any:
        return SimpleNamespace(epsilon=0.05, d=tuple(approach_object[0]))

    use = [g.d for g in grasp_source(map_directions, plan_grasp, "knife", "tool", "use")]
    pick = [g.d for g in grasp_source(map_directions, plan_grasp, "knife", "tool", "pick")]
    # both end up asking the whole family once; a use goes through it with the map's
    # directions, a pick only once every grasp along those was offered
    on_map = pick[: len(map_directions)]
    assert set(use[: len(on_map)]) == set(on_map)
    assert set(use) == set(pick) and len(set(use)) == len(use) == len(pick)


def test_grasps_that_hold_in_physics_come_first_and_the_checks_stop_at_the_budget() -> None:
    from nlmanip_motion_ompl.grasp_order import CheckTally, physics_first

    from nlmanip.stages.grasp_check import GraspVerdict

    grasps = [SimpleNamespace(name=n) for n in "abcdef"]
    slips = {"a": 0.09, "b": 0.0, "c": 0.06, "d": 0.0}  # e, f are never checked
    asked: list[str] = []

    def check(grasp: Any) -> GraspVerdict:
        asked.append(grasp.name)
        slip = slips[grasp.name]
        return GraspVerdict(slip < 0.05, slip, None if slip < 0.05 else "slipped", 5)

    tally = CheckTally()
    order = [g.name for g in physics_first(grasps, check, tally, budget=4)]  # type: ignore[arg-type]
    assert asked == ["a", "b", "c", "d"]
    assert order == ["b", "d", "e", "f", "c", "a"]  # holders, the unchecked, then least slip
    assert (tally.checks, tally.held) == (4, 2) and tally.seconds >= 0.0
    assert [g.name for g in physics_first(grasps, None, CheckTally())] == list("abcdef")


def test_only_grasps_the_arm_can_get_to_use_up_the_checks() -> None:
    """Near a bystander most grasps cannot be reached: they come untried, where the planner
    passes them by, and the budget goes to grasps it will use."""
    from nlmanip_motion_ompl.grasp_order import CheckTally, physics_first

    from nlmanip.stages.grasp_check import GraspVerdict

    grasps = [SimpleNamespace(name=n) for n in "abcdef"]
    asked: list[str] = []

    def check(grasp: Any) -> GraspVerdict:
        asked.append(grasp.name)
        return GraspVerdict(grasp.name != "c", 0.0 if grasp.name != "c" else 0.2, None, 5)

    def reachable(grasp: Any) -> bool:
        return grasp.name in "cdf"

    tally = CheckTally()
    order = physics_first(grasps, check, tally, budget=2, worth=reachable)  # type: ignore[arg-type]
    assert [g.name for g in order] == ["a", "b", "d", "e", "f", "c"]
    assert asked == ["c", "d"] and tally.checks == 2  # f comes after the budget, untried


def test_only_pick_grasps_are_tried_in_physics() -> None:
    """The checker's trial agrees with the arm on picks; on a device's use it refused the
    drill grasp that holds on the arm, so a use's grasps come unchecked."""
    from nlmanip.stages.grasp_check import GraspVerdict

    asked: list[str] = []

    class Checker:
        def check(self, grasp: Any, entry: Any, hand: Any, down_hand: Any) -> GraspVerdict:
            asked.append(grasp.task)
            return GraspVerdict(True, 0.0, None, 1)

    def plan_grasp(
        name: str, kind: str, seed: int, approach_object: Any, support: Any, edge_contacts: bool
    ) -> Any:
        return SimpleNamespace(
            epsilon=0.05,
            task=kind,
            hand="dlr_hit_ii",
            contacts=(),
            hand_pose_object=Pose((0.0, 0.0, 0.1)),
        )

    down = [np.array([0.0, 0.0, -1.0])]
    assert len(list(grasp_source(down, plan_grasp, "mug", "container", "pick", None, Checker())))
    assert asked and set(asked) == {"pick"}
    asked.clear()
    assert len(list(grasp_source(down, plan_grasp, "knife", "tool", "use", None, Checker())))
    assert asked == []


def test_held_back_grasps_are_offered_once_patience_runs_out_not_after_all_are_planned() -> None:
    from nlmanip_motion_ompl.grasp_order import PATIENCE, preferred

    planned: list[int] = []

    def family() -> Any:
        for k in range(3 * PATIENCE):
            planned.append(k)
            yield SimpleNamespace(epsilon=FIRM_EPSILON / 2, k=k)  # all weak: all held back

    order = preferred(family())  # type: ignore[arg-type]
    first = next(order)
    assert first.k == 0 and len(planned) == PATIENCE  # offered before the rest were planned
    assert [g.k for g in order] == list(range(1, 3 * PATIENCE))  # then everything, in order
    # fewer than PATIENCE held back (a pick's directions): the full preferred order
    few = [SimpleNamespace(epsilon=e) for e in (0.01, 0.05, 0.02, 0.06)]
    assert [g.epsilon for g in preferred(few)] == [0.05, 0.06, 0.01, 0.02]  # type: ignore[arg-type]
