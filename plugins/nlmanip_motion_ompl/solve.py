"""Solving a `MotionRequest` inside the planner's process: world, grasp source, phases.

`Solver` keeps what is expensive to rebuild between requests — the pipeline (lexicon-free:
only the object database, hands and grasp planner are used), the capability map, a robot
world per scene layout, the decoupled planner's grasp database — and turns each request into
a `MotionPlan`.
"""

from __future__ import annotations

import importlib
import time
from collections.abc import Callable, Iterator, Mapping
from itertools import chain
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.border import takes
from nlmanip.config import PlanningLimits, Settings
from nlmanip.errors import NoGraspFound, ResourceMissing
from nlmanip.geometry import Pose, rotation_matrix, sphere_directions
from nlmanip.objectdb.ply import LABEL_E, read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp, SupportPlane, same_grasp
from nlmanip.stages.grasp_check import GraspVerdict
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep
from nlmanip.stages.regions import press_face, reach_grid
from nlmanip.stages.simulate import RobotWorld
from nlmanip_motion_ompl.approaches import MAX_UPWARD, approach_family, family_rest
from nlmanip_motion_ompl.capability import CapabilityMap
from nlmanip_motion_ompl.capability_store import load_capability_map
from nlmanip_motion_ompl.grasp_order import CheckTally, physics_first, preferred
from nlmanip_motion_ompl.grasp_store import GraspStore, rounded, support_key
from nlmanip_motion_ompl.phases import PhasePlanner
from nlmanip_motion_ompl.placing import SIDEWAYS_SIN
from nlmanip_motion_ompl.rrt import RRT_STATS
from nlmanip_motion_ompl.weight import carry_margin

Array = NDArray[np.float64]
#: Approach directions of the capability map tried per object, best first.
APPROACHES_TRIED = 10
#: Grasps kept per object and task in the decoupled planner's database.
DATABASE_SIZE = 12
#: The decoupled planner's grasp database is built with this seed, whatever the request's:
#: its grasps must not depend on which layout happened to need them first.
DATABASE_SEED = 0


class Solver:
    """Plans requests with one strategy: `integrated` or `decoupled` (see the planners)."""

    def __init__(self, strategy: str) -> None:
        self.strategy = strategy
        self.pipe: Pipeline | None = None
        self._pipe_key: tuple[dict[str, str], tuple[tuple[str, str], ...]] | None = None
        self.world: RobotWorld | None = None
        self._layout: Any = None
        self._capability: CapabilityMap | None = None
        self._grasps = GraspStore()
        self._clouds: dict[str, Any] = {}
        self._fronts: dict[str, tuple[cKDTree, NDArray[np.bool_]]] = {}
        #: the physics checks of the request being planned
        self.tally = CheckTally()

    def warm(self, components: Mapping[str, str], scene: Scene | None = None) -> None:
        """Build what any first plan needs: the pipeline, the hand's capability map, its
        fingers' reach grid and, given a scene, its world — and for the decoupled planner
        the grasp database of every object in it, so no plan's time includes building it."""
        pipe = self._pipeline(components)
        hand = pipe.settings.component("hand")
        self._capability_map(pipe, hand)
        reach_grid(pipe.hand(hand))
        if scene is None:
            return
        self._layout_world(pipe, scene)
        if self.strategy == "decoupled":
            for obj in scene:
                support = SupportPlane.under(obj.pose, scene.table.top_z)
                for kind in ("pick", "use") if obj.entry.kind in ("tool", "device") else ("pick",):
                    self._grasp_database(pipe, obj.name, kind, hand, support)

    def solve(self, request: MotionRequest) -> MotionPlan:
        start = time.perf_counter()
        self.tally = CheckTally()
        capped_before = RRT_STATS.capped
        planned_before, reused_before = self._grasps.planned, self._grasps.reused
        pipe = self._pipeline(request.components, request.plugins)
        world = self._world(pipe, request)
        hand = pipe.settings.component("hand")
        source = self._integrated if self.strategy == "integrated" else self._decoupled
        grasp_s = [0.0]

        def timed(oid: str, pose: Pose, kind: str, q: Array, level: bool) -> Iterator[Grasp]:
            # only grasps the arm can get to are worth trying in physics
            def reachable(grasp: Grasp) -> bool:
                return planner.reachable(grasp, pose, q)

            proposals = source(pipe, request, oid, pose, kind, hand, level, reachable)
            while True:
                t = time.perf_counter()
                grasp = next(proposals, None)
                grasp_s[0] += time.perf_counter() - t
                if grasp is None:
                    return
                if not any(same_grasp(grasp, failed) for failed in request.avoid):
                    yield grasp

        planner = PhasePlanner(
            world,
            timed,
            world.open_hand(),  # type: ignore[attr-defined]
            pipe.hand(hand).spec.let_go,
            request.seed,
            (request.limits or PlanningLimits()).rrt_timeout_s,
            lambda oid: self._points(request, oid),
            lambda oid: self._e_centroid(pipe, request, oid),
        )
        steps: list[MotionStep] = []
        q = np.asarray(request.start_q, float)
        if request.in_hand is not None:
            planner.start_holding(request.in_hand, q)
        for index, task in enumerate(request.tasks):
            clause_steps, q = planner.clause(index, task, q)
            steps += clause_steps
            self._settle_world(world, request, clause_steps)
        return MotionPlan(
            tuple(steps),
            self.strategy,
            time.perf_counter() - start,
            {
                "rrt_queries": planner.queries,
                # queries the wall-time cap stopped: a plan with any is machine-dependent
                "rrt_capped": RRT_STATS.capped - capped_before,
                # grasp-planner results planned for this request, and read back planned
                "grasps_planned": self._grasps.planned - planned_before,
                "grasps_reused": self._grasps.reused - reused_before,
                # the physics checks run inside the grasp source: their time is reported apart
                "grasp_s": max(0.0, grasp_s[0] - self.tally.seconds),
                "grasp_check_s": self.tally.seconds,
                "grasp_checks": self.tally.checks,
                "grasp_checks_held": self.tally.held,
                "grasp_checks_cached": self.tally.cached,
            },
        )

    # --- state kept between requests -------------------------------------------------------------

    def _pipeline(
        self, components: Mapping[str, str], plugins: tuple[tuple[str, str], ...] = ()
    ) -> Pipeline:
        key = (dict(components), plugins)
        if self.pipe is None or self._pipe_key != key:
            self.close()  # the old world's physics client would outlive its pipeline
            # plugins the caller was given as modules, not installed: imported here by name
            extra = [(name, importlib.import_module(module)) for name, module in plugins]
            self.pipe = Pipeline(Settings.load().with_components(**components), extra)
            self._pipe_key = key
            self._capability = None
            self._grasps.clear()
        return self.pipe

    def close(self) -> None:
        """Disconnect the robot world's physics client."""
        if self.world is not None:
            self.world.close()
        self.world, self._layout = None, None

    def _layout_world(self, pipe: Pipeline, scene: Scene) -> RobotWorld:
        """The world of the scene's objects (kept while the next scene has the same ones)."""
        layout = (
            scene.table,
            tuple((o.id, o.name) for o in scene),
            pipe.settings.component("hand"),
        )
        if self.world is None or layout != self._layout:
            if self.world is not None:
                self.world.close()
            self.world = pipe.world(scene)
            self._layout = layout
        return self.world

    def _world(self, pipe: Pipeline, request: MotionRequest) -> RobotWorld:
        world = self._layout_world(pipe, request.scene)
        for obj in request.scene:
            world.place_object(obj.id, obj.pose)
        world.reset_robot(np.asarray(request.start_q, float))  # type: ignore[attr-defined]
        return world

    def _settle_world(
        self, world: RobotWorld, request: MotionRequest, steps: list[MotionStep]
    ) -> None:
        """After a clause the moved object stands where the clause put it (for the next one)."""
        for step in steps:
            if step.phase == "place" and step.goal is not None and step.object_id is not None:
                world.place_object(step.object_id, Pose.from_json(step.goal["pose"]))

    # --- grasp sources -------------------------------------------------------------------------

    def _integrated(
        self,
        pipe: Pipeline,
        request: MotionRequest,
        object_id: str,
        pose: Pose,
        kind: str,
        hand: str,
        level: bool = False,
        reachable: Callable[[Grasp], bool] | None = None,
    ) -> Iterator[Grasp]:
        """Capability-map approach directions, best first; an ICR grasp along each, with the
        hand above the table, in the shared preferred order (`grasp_order`). `level`: only
        directions close to the table plane (`SIDEWAYS_SIN`), for an object that goes in
        under something."""
        capability = self._capability_map(pipe, hand)
        name = request.scene.get(object_id).name
        centre = np.asarray(pose.position) + np.array([0.0, 0.0, 0.05])
        directions = [d for d in capability.approaches(centre) if d[2] <= MAX_UPWARD]
        if level:
            directions = [d for d in directions if abs(d[2]) <= SIDEWAYS_SIN]
        r = rotation_matrix(pose.orientation)
        # the hand stays above the table: a knife lying flat is held just clear of it
        support = SupportPlane.under(pose, request.scene.table.top_z)
        tried = directions[:APPROACHES_TRIED]
        # a use grasp is one narrow family round the object: each map direction stands for
        # the family's members nearest it, so turning the object does not lose its grasp; a
        # pick turns to the same members only once its map directions are all blocked
        steep = SIDEWAYS_SIN if level else 1.0
        family = approach_family(np.asarray(tried), r, steep) if tried else []

        def members(edges: bool = False) -> Iterator[Grasp | str]:
            """The grasps along the family's members, map direction by map direction, or
            why there is none."""
            for group in family:
                for member in group[1:]:
                    yield self._grasp_along(pipe, name, kind, hand, support, member, edges)

        def rest(edges: bool = False) -> Iterator[Grasp | str]:
            """The grasps along the rest of the family, nearest a reachable map direction
            first: the coarse map is a ranking, not a verdict. A drill standing far out to
            the right had 6 reachable map directions there, whose cones held three use grasps,
            none firm and pressing the trigger from the front."""
            for member in family_rest(np.asarray(directions), family, r, steep):
                yield self._grasp_along(pipe, name, kind, hand, support, member, edges)

        def along(edges: bool = False) -> Iterator[Grasp | str]:
            """The grasps along the map's directions, then along a use's family members near
            each in turn, then along the rest of the family — each planned once per object
            and direction in its frame. The exact directions come first: a cold
            worker plans few grasps where one of them is reached."""
            for d in tried:
                yield self._grasp_along(pipe, name, kind, hand, support, r.T @ d, edges)
            if kind == "use":
                yield from members(edges)
                yield from rest(edges)

        def candidates() -> Iterator[Grasp]:
            why: list[str] = []
            found = 0
            for grasp in along():
                if isinstance(grasp, str):
                    why.append(grasp)
                    continue
                found += 1
                yield grasp
            if not found:
                # no direction gives a grasp on the faces (a screwdriver lying flat): the
                # map's directions again with fingertips also on the edges, a last resort
                # asked only here, as it costs a second plan of every direction
                for grasp in along(edges=True):
                    if not isinstance(grasp, str):
                        found += 1
                        yield grasp
            if not found:
                # no direction gave a grasp at all: say what the grasp planner said
                raise NoGraspFound(
                    f"no {kind} grasp of {object_id} from the {len(tried)} approach directions "
                    "the capability map gives there, with the hand above the table"
                    + (f" (e.g. {why[0]})" if why else "")
                )

        yield from self._ordered(
            pipe, request, object_id, pose, kind, candidates(), hand, reachable
        )
        if kind == "pick" and family:
            # every grasp along the map's own directions was tried and none could be
            # reached (a bystander in the way of each): the family members near them next,
            # then the rest of the family, in an order of their own, so the map's grasps
            # come first as they did
            found = (g for g in chain(members(), rest()) if not isinstance(g, str))
            yield from self._ordered(pipe, request, object_id, pose, kind, found, hand, reachable)

    def _decoupled(
        self,
        pipe: Pipeline,
        request: MotionRequest,
        object_id: str,
        pose: Pose,
        kind: str,
        hand: str,
        level: bool = False,
        reachable: Callable[[Grasp], bool] | None = None,
    ) -> Iterator[Grasp]:
        """A precomputed grasp database (all around the object, above its support, best ε
        first), in the same preferred order as the integrated planner's (`level` is left to
        the phase planner's check: the database does not know the world)."""
        name = request.scene.get(object_id).name
        support = SupportPlane.under(pose, request.scene.table.top_z)
        grasps = self._grasp_database(pipe, name, kind, hand, support)
        yield from self._ordered(
            pipe, request, object_id, pose, kind, iter(grasps), hand, reachable
        )

    def _grasp_along(
        self,
        pipe: Pipeline,
        name: str,
        kind: str,
        hand: str,
        support: SupportPlane,
        d: Array,
        edges: bool = False,
    ) -> Grasp | str:
        """The grasp of `name` for `kind` along `d` (object frame), or why there is none:
        planned once per object, hand, support and direction (the grasp planner does not
        depend on the scene; `GraspStore` keeps it on disk), so a retry, a family member met
        again at another yaw, a reorientation's candidates or the next worker ask for free.
        `edges`: fingertips may also go on the object's edges (`GraspRequest`)."""

        def plan() -> Grasp | str:
            return _plan_along(pipe, name, kind, support, d, edges)

        parts = ("along", kind, support_key(support), rounded(d, 6))
        return self._grasps.get(pipe, name, hand, (*parts, "edges") if edges else parts, plan)

    def _grasp_database(
        self, pipe: Pipeline, name: str, kind: str, hand: str, support: SupportPlane
    ) -> list[Grasp]:
        """The decoupled planner's grasps of `name` for `kind`: from 20 directions around it,
        above `support` (in the object frame), best ε first — built once, with a fixed seed,
        and kept on disk (`GraspStore`) for every later worker."""

        def build() -> list[Grasp]:
            grasps = []
            # on the faces; on the edges too only where the faces give none (as `_integrated`)
            for edges in (False, True):
                for d in sphere_directions(20):
                    grasp = _plan_along(pipe, name, kind, support, d, edges)
                    if not isinstance(grasp, str):
                        grasps.append(grasp)
                if grasps:
                    break
            return sorted(grasps, key=lambda g: -g.epsilon)[:DATABASE_SIZE]

        parts = ("database", kind, support_key(support), DATABASE_SIZE)
        return self._grasps.get(pipe, name, hand, parts, build)

    def _ordered(
        self,
        pipe: Pipeline,
        request: MotionRequest,
        object_id: str,
        pose: Pose,
        kind: str,
        candidates: Iterator[Grasp],
        hand: str,
        reachable: Callable[[Grasp], bool] | None = None,
    ) -> Iterator[Grasp]:
        """`candidates` in the order both planners share (`grasp_order`): preferred, then the
        first few that are `reachable` tried in physics, loaded the way gravity pulls with
        the object at `pose`."""
        obj = request.scene.get(object_id)
        device = kind == "use" and obj.entry.kind == "device"
        carry = None
        if kind == "pick" and self.world is not None:
            inertial = self.world.inertial(object_id)
            gravity = rotation_matrix(pose.orientation).T @ np.array(
                [0.0, 0.0, -inertial.gravity_m_s2]
            )

            model = pipe.hand(hand)

            def carry(grasp: Grasp) -> float:
                return carry_margin(grasp, inertial, gravity, hand=model)

        front = (lambda g: self._presses_front(pipe, obj.name, g)) if device else None
        checker = pipe.grasp_checker
        # the fingers close on the object standing on the table, as the executor's do
        standing = (
            {"support": SupportPlane.under(pose, request.scene.table.top_z)}
            if checker is not None and takes(checker.check, "support")
            else {}
        )

        def check(grasp: Grasp) -> GraspVerdict:
            assert checker is not None
            hand_world = pose.compose(grasp.hand_pose_object)
            down = rotation_matrix(hand_world.orientation).T @ np.array([0.0, 0.0, -1.0])
            return checker.check(
                grasp,
                obj.entry,
                pipe.hand(grasp.hand),
                (float(down[0]), float(down[1]), float(down[2])),
                **standing,
            )

        # only a pick's: the checker's trial and the arm agree on picks (a spray grasp that
        # slipped 7 cm in it touched A on the arm), not yet on uses (the drill's use grasp
        # that slipped 10.5 cm in it held on the arm)
        checked = checker is not None and kind == "pick"
        yield from physics_first(
            preferred(candidates, front, carry),
            check if checked else None,
            self.tally,
            worth=reachable,
        )

    def _presses_front(self, pipe: Pipeline, name: str, grasp: Grasp) -> bool:
        """Whether the trigger finger's contact is on the face of A a press goes into."""
        trigger = pipe.hand(grasp.hand).spec.trigger_finger
        contact = next((c for c in grasp.contacts if c.finger == trigger), None)
        if contact is None:
            return False
        if name not in self._fronts:
            cloud = self._cloud(pipe, name)
            front = press_face(cloud.labels, cloud.normals_object, cloud.points_object)
            self._fronts[name] = (cKDTree(cloud.points_object), front)
        tree, front = self._fronts[name]
        _, i = tree.query(contact.position_object)
        return bool(front[int(i)])

    def _capability_map(self, pipe: Pipeline, hand: str) -> CapabilityMap:
        if self._capability is None:
            self._capability = load_capability_map(pipe, hand)
            if self._capability is None:
                raise ResourceMissing(
                    f"no capability map for the {hand} hand: "
                    f"run `nlmanip capmap build --hand {hand}`"
                )
        return self._capability

    # --- object facts ----------------------------------------------------------------------

    def _cloud(self, pipe: Pipeline, name: str) -> Any:
        if name not in self._clouds:
            self._clouds[name] = read_ply(pipe.catalog.get(name).require_cloud())
        return self._clouds[name]

    def _points(self, request: MotionRequest, object_id: str) -> Array:
        """The object's cloud where the world has it now (world frame) [m]."""
        assert self.pipe is not None and self.world is not None
        obj = request.scene.get(object_id)
        cloud = self._cloud(self.pipe, obj.name)
        return self.world.object_pose(object_id).apply(cloud.points_object)

    def _e_centroid(self, pipe: Pipeline, request: MotionRequest, object_id: str) -> Array | None:
        cloud = self._cloud(pipe, request.scene.get(object_id).name)
        e = cloud.labels == LABEL_E
        return cloud.points_object[e].mean(axis=0) if e.any() else None


def _plan_along(
    pipe: Pipeline, name: str, kind: str, support: SupportPlane, d: Array, edges: bool
) -> Grasp | str:
    """The grasp planner's grasp of `name` for `kind` along `d` (object frame) above
    `support`, with the database's fixed seed, or why there is none."""
    try:
        return pipe.plan_grasp(
            name,
            kind,
            seed=DATABASE_SEED,
            approach_object=d[None],
            support=support,
            edge_contacts=edges,
        )
    except NoGraspFound as exc:
        return str(exc)
