"""Solving a `MotionRequest` inside the planner's process: world, grasp source, phases.

`Solver` keeps what is expensive to rebuild between requests — the pipeline (lexicon-free:
only the object database, hands and grasp planner are used), the capability map, a robot
world per scene layout, the decoupled planner's grasp database — and turns each request into
a `MotionPlan`.
"""

from __future__ import annotations

import time
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.config import PlanningLimits, Settings
from nlmanip.errors import NoGraspFound, ResourceMissing
from nlmanip.geometry import Pose, rotation_matrix, sphere_directions
from nlmanip.objectdb.ply import LABEL_E, read_ply
from nlmanip.pipeline import Pipeline
from nlmanip.scene import Scene
from nlmanip.stages.grasp import Grasp, SupportPlane
from nlmanip.stages.motion import MotionPlan, MotionRequest, MotionStep
from nlmanip.stages.regions import press_face, reach_grid
from nlmanip.stages.simulate import RobotWorld
from nlmanip_motion_ompl.capability import CapabilityMap
from nlmanip_motion_ompl.capability_store import load_capability_map
from nlmanip_motion_ompl.phases import SIDEWAYS_SIN, PhasePlanner
from nlmanip_motion_ompl.weight import carry_margin

Array = NDArray[np.float64]
#: Approach directions of the capability map tried per object, best first.
APPROACHES_TRIED = 10
#: The table is below: directions pointing up more than this cannot approach [unit z].
MAX_UPWARD = 0.2
#: Grasps kept per object and task in the decoupled planner's database.
DATABASE_SIZE = 12
#: A grasp below this ε (Ferrari–Canny L1) is tried only after the approaches that give a
#: firmer one: the first reachable direction is not worth a grasp the object slips out of.
FIRM_EPSILON = 0.03
#: A pick grasp should hold this many times the object's weight (`weight.carry_margin`). The
#: drill picks that swung out of the hand on the bench layouts had 0.2-2.1, the picks that hold
#: in the paper's scene (drill, spray, bottle) 2.96 and more; waiting at 2.5 went looking for a
#: stronger grasp so often that the drill's planning took twice as long, while 1.5 keeps its
#: time and two of the drops.
CARRY_MARGIN = 1.5


class Solver:
    """Plans requests with one strategy: `integrated` or `decoupled` (see the planners)."""

    def __init__(self, strategy: str) -> None:
        self.strategy = strategy
        self.pipe: Pipeline | None = None
        self.world: RobotWorld | None = None
        self._layout: Any = None
        self._capability: CapabilityMap | None = None
        self._database: dict[tuple[str, str, str], list[Grasp]] = {}
        self._clouds: dict[str, Any] = {}
        self._fronts: dict[str, tuple[cKDTree, NDArray[np.bool_]]] = {}

    def warm(self, components: Mapping[str, str], scene: Scene | None = None) -> None:
        """Build what any first plan needs: the pipeline, the hand's capability map, its
        fingers' reach grid and, given a scene, its world."""
        pipe = self._pipeline(components)
        hand = pipe.settings.component("hand")
        self._capability_map(pipe, hand)
        reach_grid(pipe.hand(hand))
        if scene is not None:
            self._layout_world(pipe, scene)

    def solve(self, request: MotionRequest) -> MotionPlan:
        start = time.perf_counter()
        pipe = self._pipeline(request.components)
        world = self._world(pipe, request)
        hand = pipe.settings.component("hand")
        source = self._integrated if self.strategy == "integrated" else self._decoupled
        grasp_s = [0.0]

        def timed(oid: str, pose: Pose, kind: str, q: Array, level: bool) -> Iterator[Grasp]:
            proposals = source(pipe, request, oid, pose, kind, hand, level)
            while True:
                t = time.perf_counter()
                grasp = next(proposals, None)
                grasp_s[0] += time.perf_counter() - t
                if grasp is None:
                    return
                yield grasp

        planner = PhasePlanner(
            world,
            timed,
            world.open_hand(),  # type: ignore[attr-defined]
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
            {"rrt_queries": planner.queries, "grasp_s": grasp_s[0]},
        )

    # --- state kept between requests -------------------------------------------------------------

    def _pipeline(self, components: Mapping[str, str]) -> Pipeline:
        if self.pipe is None or dict(self.pipe.settings.components) != dict(components):
            self.close()  # the old world's physics client would outlive its pipeline
            self.pipe = Pipeline(Settings.load().with_components(**components))
            self._capability = None
            self._database.clear()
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
    ) -> Iterator[Grasp]:
        """Capability-map approach directions, best first; an ICR grasp along each. Weak
        grasps (ε under `FIRM_EPSILON`) wait for the firm ones, pick grasps that cannot carry
        the weight `CARRY_MARGIN` times over wait for both, and a device's grasps that press
        its trigger from the side come last. `level`: only directions close to the
        table plane (`SIDEWAYS_SIN`), for an object that goes in under something."""
        capability = self._capability_map(pipe, hand)
        name = request.scene.get(object_id).name
        centre = np.asarray(pose.position) + np.array([0.0, 0.0, 0.05])
        directions = [d for d in capability.approaches(centre) if d[2] <= MAX_UPWARD]
        if level:
            directions = [d for d in directions if abs(d[2]) <= SIDEWAYS_SIN]
        r = rotation_matrix(pose.orientation)
        device = kind == "use" and request.scene.get(object_id).entry.kind == "device"
        # the hand stays above the table: a knife lying flat is held just clear of it
        support = SupportPlane.under(pose, request.scene.table.top_z)
        weak: list[Grasp] = []
        heavy: list[tuple[float, Grasp]] = []
        later: list[Grasp] = []
        why: list[str] = []
        pick = kind == "pick" and self.world is not None
        if pick:
            assert self.world is not None
            inertial = self.world.inertial(object_id)
            gravity = r.T @ np.array([0.0, 0.0, -inertial.gravity_m_s2])
        for d in directions[:APPROACHES_TRIED]:
            try:
                along = (r.T @ d)[None]
                grasp = pipe.plan_grasp(
                    name, kind, seed=request.seed, approach_object=along, support=support
                )
            except NoGraspFound as exc:
                why.append(str(exc))
                continue
            if device and not self._presses_front(pipe, name, grasp):
                later.append(grasp)  # a trigger pressed from the side slips: try those last
            elif pick and (margin := carry_margin(grasp, inertial, gravity)) < CARRY_MARGIN:
                heavy.append((margin, grasp))  # lifted, the object would swing out of it
            elif grasp.epsilon < FIRM_EPSILON:
                weak.append(grasp)
            else:
                yield grasp
        yield from weak
        # the one that carries most first: ε says nothing about the weight
        yield from (g for _, g in sorted(heavy, key=lambda mg: -mg[0]))
        yield from later
        if len(why) == min(len(directions), APPROACHES_TRIED):
            # no direction gave a grasp at all: say what the grasp planner said, not "none"
            raise NoGraspFound(
                f"no {kind} grasp of {object_id} from the {len(why)} approach directions the "
                f"capability map gives there, with the hand above the table"
                + (f" (e.g. {why[0]})" if why else "")
            )

    def _decoupled(
        self,
        pipe: Pipeline,
        request: MotionRequest,
        object_id: str,
        pose: Pose,
        kind: str,
        hand: str,
        level: bool = False,
    ) -> Iterator[Grasp]:
        """A precomputed grasp database (free space, all around), best ε first (`level` is
        left to the phase planner's check: the database does not know the world)."""
        name = request.scene.get(object_id).name
        key = (name, kind, hand)
        if key not in self._database:
            grasps = []
            for d in sphere_directions(20):
                try:
                    grasps.append(
                        pipe.plan_grasp(name, kind, seed=request.seed, approach_object=d[None])
                    )
                except NoGraspFound:
                    continue
            self._database[key] = sorted(grasps, key=lambda g: -g.epsilon)[:DATABASE_SIZE]
        yield from self._database[key]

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
