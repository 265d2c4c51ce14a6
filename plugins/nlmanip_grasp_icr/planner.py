"""`IcrGraspPlanner`: hand poses → usable contacts → ICR → fingers placed → the best grasp.

Hand poses come from the request's approach directions (the capability map's, in the motion
stage) or, for an object alone in free space, from directions all around it
(`nlmanip_grasp_icr.poses`). Cheap reachability counts rank the poses; the best few get the full
treatment — sight lines, a force-closure prototype, independent contact regions grown around
it, fingers placed well inside their regions — and the grasp with the highest ε wins.
"""

from __future__ import annotations

import time
from dataclasses import replace

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import cKDTree

from nlmanip.errors import NoGraspFound
from nlmanip.geometry import Pose
from nlmanip.objectdb.ply import LABEL_A, LABEL_E
from nlmanip.stages.grasp import (
    LABEL_NAMES,
    Contact,
    Grasp,
    GraspPlanner,
    GraspRegions,
    GraspRequest,
)
from nlmanip.stages.regions import (
    allowed_mask,
    graspable,
    near_forbidden,
    press_face,
    reachable,
)
from nlmanip_grasp_icr.edges import EdgedCloud, plain, with_edge_contacts
from nlmanip_grasp_icr.fingers import park, preshape
from nlmanip_grasp_icr.icr import Regions, central, grow_regions, prototype
from nlmanip_grasp_icr.poses import (
    HandPose,
    candidate_poses,
    keep_off_tree,
    keep_out_m,
    presses_trigger,
    refine,
)
from nlmanip_grasp_icr.quality import ContactModel

Array = NDArray[np.float64]
#: Poses taken through the full treatment, at most.
FULL_EVALUATIONS = 3
#: Ranked poses looked at to find those (many fail the sight lines).
LOOK_AT = 80
#: Stop once a grasp this good is found (ε, Ferrari–Canny L1).
GOOD_ENOUGH_EPSILON = 0.03


class IcrGraspPlanner(GraspPlanner):
    """Reachable Independent Contact Regions on the task's graspable area (paper §4.2)."""

    name = "icr"
    respects_labels = True

    def plan(self, request: GraspRequest) -> Grasp:
        start = time.perf_counter()
        try:
            best = self._plan(request, plain(request.cloud))
        except NoGraspFound:
            # A fingertip on an edge is the last resort: on a face it sits where the
            # collision shape's face is, on an edge only to within the shape's decomposition.
            # Offered everywhere, edges gave the drill firmer-looking picks that it fell out
            # of in transport (paper's "put the drill to the right of the spray", 4 seeds of
            # 20); offered where faces give no grasp, they pick a screwdriver lying flat.
            if not request.edge_contacts:
                raise
            best = self._plan(request, with_edge_contacts(request.cloud))
        return Grasp(**{**best.__dict__, "time_s": time.perf_counter() - start})

    def _plan(self, request: GraspRequest, edged: EdgedCloud) -> Grasp:
        """The best grasp with contacts on `edged` (the request's cloud, with or without
        its edge contacts), or `NoGraspFound`."""
        pts = request.cloud.points_object
        centre = pts.mean(axis=0)
        model = ContactModel(
            request.friction,
            centre,
            float(np.linalg.norm(pts - centre, axis=1).max()),
            request.hand.spec.pad_radius_m,
        )
        # links keep clear of the sampled surface itself, whatever contacts are offered
        tree = cKDTree(pts)
        spacing = float(np.median(tree.query(pts, 2)[0][:, 1]))
        request = replace(request, cloud=edged.cloud)
        contacts = tree if len(edged.cloud) == len(pts) else cKDTree(edged.cloud.points_object)
        neighbours = contacts.query_pairs(2.5 * spacing, output_type="ndarray")
        names = [f.name for f in request.hand.spec.fingers]
        poses, tried = candidate_poses(request, names, self.respects_labels)
        if not poses:
            raise NoGraspFound(
                self._why(request, tried, "no hand pose lets enough fingers reach allowed area")
            )
        keep_off = keep_off_tree(request, self.respects_labels)
        best: Grasp | None = None
        force_closure = False
        # A pick prefers fingers that reach their contacts clear of the object: one that
        # strikes it on the way shoves it before the others hold it (the drill then slid out
        # of its planned grasp). So does a tool's. A device's use keeps the contacts its
        # trigger needs, and an object no sweep-clear grasp fits (a glass) is still grasped.
        for sweep in (
            (True, False) if request.task == "pick" or request.kind != "device" else (False,)
        ):
            best, found = self._best(
                request, poses, names, model, (tree, keep_off), neighbours, sweep, edged
            )
            force_closure = force_closure or found
            if best is not None:
                break
        if best is None:
            reason = (
                "no finger placement both reachable and collision-free"
                if force_closure
                else "no force-closure combination of allowed contacts"
            )
            raise NoGraspFound(self._why(request, tried, reason))
        return best

    def _best(
        self,
        request: GraspRequest,
        poses: list[HandPose],
        names: list[str],
        model: ContactModel,
        trees: tuple[cKDTree, cKDTree | None],
        neighbours: NDArray[np.int64],
        sweep: bool,
        edged: EdgedCloud,
    ) -> tuple[Grasp | None, bool]:
        """The highest-ε grasp over the best-ranked poses, and whether any was in force
        closure at all. `trees` hold the cloud and the points no link may touch; `edged`
        says which of the request's points (its edge contacts) stand for which original."""
        tree, keep_off = trees
        pts, nrm = request.cloud.points_object, request.cloud.normals_object
        best: Grasp | None = None
        evaluated = 0
        force_closure = False
        for pose in sorted(poses, key=lambda p: -p.score)[:LOOK_AT]:
            refined = refine(request, pose, names, self.respects_labels, tree, sweep, keep_off)
            if refined is None:
                continue
            evaluated += 1
            sets = list(refined.sets)
            proto, eps = prototype(sets, pts, nrm, model, self._preference(request, refined))
            if eps <= 0:
                continue
            force_closure = True
            regions = grow_regions(sets, proto, pts, nrm, model, neighbours)
            grasp = self._realise(request, refined, regions, names, model, trees, edged)
            if grasp is not None and (best is None or grasp.epsilon > best.epsilon):
                best = grasp
            if evaluated >= FULL_EVALUATIONS or (
                best is not None and best.epsilon >= GOOD_ENOUGH_EPSILON
            ):
                break
        return best, force_closure

    def _preference(self, request: GraspRequest, pose: HandPose) -> list[Array]:
        """Per finger, how squarely it would press on each point, in its own plane; a device's
        trigger finger also prefers the face of A a press goes into (its front)."""
        pts, nrm = request.cloud.points_object, request.cloud.normals_object
        trigger = request.hand.spec.trigger_finger
        device = presses_trigger(request, self.respects_labels)
        front = press_face(request.cloud.labels, nrm, pts) if device else None
        out = []
        for finger, s in zip(pose.fingers, pose.sets, strict=True):
            f = request.hand.spec.finger(finger)
            ph = pose.to_hand(pts[s])
            push = -(nrm[s] @ pose.rotation) @ np.asarray(f.closing_hand)
            sideways = np.abs(ph[:, 1] - f.base_position_m[1]) / 0.02
            score = push - 0.5 * sideways
            if front is not None and finger == trigger:
                score = score + 2.0 * front[s]
            out.append(score)
        return out

    def _realise(
        self,
        request: GraspRequest,
        pose: HandPose,
        regions: Regions,
        names: list[str],
        model: ContactModel,
        trees: tuple[cKDTree, cKDTree | None],
        edged: EdgedCloud,
    ) -> Grasp | None:
        hand = request.hand
        tree, keep_off = trees
        pts, nrm, labels = (
            request.cloud.points_object,
            request.cloud.normals_object,
            request.cloud.labels,
        )
        chosen: dict[str, int] = {}
        joints: dict[str, tuple[float, ...]] = {}
        allowed = self._allowed_by_finger(request, names)
        for finger, s, q, region in zip(
            pose.fingers, pose.sets, pose.joints, regions.regions, strict=True
        ):
            best = self._well_inside(region, pts, allowed[finger])
            chosen[finger] = best
            joints[finger] = tuple(float(v) for v in q[int(np.searchsorted(s, best))])
        for finger in names:
            if finger not in joints:
                parked = park(
                    hand, finger, pose.rotation, pose.origin, tree, request.support, keep_off
                )
                if parked is None:
                    return None
                joints[finger] = tuple(float(v) for v in parked)
        used = [n for n in names if n in chosen]
        idx = [chosen[n] for n in used]
        eps = model.epsilon(pts[idx], nrm[idx])
        if eps <= 0:
            return None
        approach = self._approach_shape(
            request, pose, joints, dict(zip(used, idx, strict=True)), tree
        )
        transform = np.eye(4)
        transform[:3, :3], transform[:3, 3] = pose.rotation, pose.origin
        sizes = dict(zip(pose.fingers, (len(r) for r in regions.regions), strict=True))
        hand_pose = Pose.from_matrix(transform)
        reach = reachable(request.hand, pose.to_hand(pts), nrm @ pose.rotation)
        touchable = (
            graspable(reach, labels, request.task, request.kind, hand.spec.trigger_finger)
            if self.respects_labels
            else reach
        )
        # the views show the areas on the object's own cloud, edge contacts by their source
        areas = GraspRegions(
            hand_pose,
            {f: edged.originals(r) for f, r in reach.items()},
            {f: edged.originals(r) for f, r in touchable.items()},
            contact_regions={
                f: edged.originals(np.asarray(r, np.int64))
                for f, r in zip(pose.fingers, regions.regions, strict=True)
                if f in used
            },
        )
        return Grasp(
            object=request.object,
            task=request.task,
            hand=request.hand_name,
            friction=request.friction,
            hand_pose_object=hand_pose,
            joints={n: joints[n] for n in names},
            contacts=tuple(
                Contact(n, _xyz(pts[i]), _xyz(nrm[i]), LABEL_NAMES[int(labels[i])])
                for n, i in zip(used, idx, strict=True)
            ),
            epsilon=eps,
            regions=tuple((n, sizes[n]) for n in used),
            planner=self.name,
            areas=areas,
            approach_joints=approach,
        )

    def _approach_shape(
        self,
        request: GraspRequest,
        pose: HandPose,
        joints: dict[str, tuple[float, ...]],
        contact_of: dict[str, int],
        tree: cKDTree,
    ) -> dict[str, tuple[float, ...]]:
        """The fingers' shape to approach in where an open hand reaching down would meet the
        support ({} without one): each touching finger waiting out from its contact
        (`preshape`) — where it has no room there, half-way from open — the others as they
        end. The motion planner checks the whole shape against the world before using it."""
        hand, support = request.hand, request.support
        if support is None:
            return {}
        pts, nrm = request.cloud.points_object, request.cloud.normals_object
        shape = dict(joints)
        for finger, i in contact_of.items():
            shaped = preshape(
                hand,
                finger,
                np.asarray(joints[finger]),
                pose.to_hand(pts[i][None])[0],
                nrm[i] @ pose.rotation,
                pose.rotation,
                pose.origin,
                tree,
                support,
            )
            if shaped is None:
                shaped = 0.5 * (hand.spec.finger(finger).open_q() + np.asarray(joints[finger]))
            shape[finger] = tuple(float(v) for v in shaped)
        return shape

    def _allowed_by_finger(
        self, request: GraspRequest, names: list[str]
    ) -> dict[str, NDArray[np.bool_]]:
        labels = request.cloud.labels
        if not self.respects_labels:
            return {n: np.ones(len(labels), bool) for n in names}
        trigger = request.hand.spec.trigger_finger
        cloud = request.cloud
        mask = allowed_mask(
            labels,
            request.task,
            request.kind,
            tuple(names),
            trigger,
            cloud.normals_object,
            cloud.points_object,
        )
        margin = near_forbidden(cloud.points_object, labels, request.task, keep_out_m(request))
        return {n: mask[:, k] & ~margin for k, n in enumerate(names)}

    @staticmethod
    def _well_inside(region: NDArray[np.int64], pts: Array, allowed: NDArray[np.bool_]) -> int:
        """The region point deepest inside the finger's allowed area, ties to the most
        central: a contact on the edge of a small trigger slides off it when the hand closes
        (every region point keeps force closure and is reachable, so any may be chosen)."""
        order = central(region, pts)
        if allowed.all():
            return order[0]
        tree = cKDTree(pts[~allowed])
        depth, _ = tree.query(pts[order])
        rank = np.argsort(-np.round(depth, 3), kind="stable")
        return order[int(rank[0])]

    def _why(self, request: GraspRequest, tried: int, reason: str) -> str:
        return (
            f"no force-closure {request.task} grasp of {request.object} with "
            f"{request.hand_name}: {reason} ({tried} hand poses tried){_missing_area(request)}"
        )


class LabelBlindPlanner(IcrGraspPlanner):
    """Baseline: the same ICR planner ignoring the A/E/F labels (one grasp whatever the task)."""

    name = "label_blind"
    respects_labels = False


def _missing_area(request: GraspRequest) -> str:
    """Why a use grasp may have no allowed area: the labels lack the part the task needs (a
    device's A, where a finger must press; a tool's E, its working end)."""
    if request.task != "use":
        return ""
    labels = request.cloud.labels
    if request.kind == "device" and not (labels == LABEL_A).any():
        return (
            f"; {request.object} has no action area (A) for a finger to press: mark its "
            f"trigger or button A (`nlmanip labels relabel {request.object} SEGMENT A`)"
        )
    if request.kind == "tool" and not (labels == LABEL_E).any():
        return (
            f"; {request.object} has no environment area (E), the working end the hand keeps "
            f"off: mark it E (`nlmanip labels relabel {request.object} SEGMENT E`)"
        )
    return ""


def _xyz(v: Array) -> tuple[float, float, float]:
    return (float(v[0]), float(v[1]), float(v[2]))
