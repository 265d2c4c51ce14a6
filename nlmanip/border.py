"""Components' outputs, checked where the core receives them.

A plugin's NaN weight would otherwise come out of `nlmanip ground` as `"weight": NaN` — not
JSON — or a goal in the wrong frame would reach the motion planner. Each check raises
`ComponentOutputError` naming the component's class and module.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import ComponentOutputError

if TYPE_CHECKING:
    from nlmanip.stages.grasp import Grasp
    from nlmanip.stages.motion import MotionPlan
    from nlmanip.stages.parse import ParseResult
    from nlmanip.stages.simulate import SimulationOutcome
    from nlmanip.stages.spatial import SemanticField


def takes(method: Callable[..., object], parameter: str) -> bool:
    """Whether `method` accepts `parameter` by name: a third-party component written against
    an older interface keeps working without what was added since."""
    try:
        params = inspect.signature(method).parameters
    except (TypeError, ValueError):
        return False
    return parameter in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


#: Goals farther than this from the reference are in the wrong units or frame [m].
FIELD_REACH_M = 10.0


def checked_field(field: object, model: object, relation: str, reference_id: str) -> SemanticField:
    """A spatial model's field: the right type, relation and reference, finite, a covariance
    that is one (symmetric, positive semi-definite)."""
    from nlmanip.stages.spatial import SemanticField

    if not isinstance(field, SemanticField):
        raise ComponentOutputError(model, f"a {type(field).__name__}, not a SemanticField")
    if (field.relation, field.reference_id) != (relation, reference_id):
        raise ComponentOutputError(
            model,
            f"a field of {field.relation!r} {field.reference_id!r} when asked for "
            f"{relation!r} {reference_id!r}",
        )
    cov = np.asarray(field.covariance_xy, float)
    numbers = np.array([*field.mean_xy, field.z_m, field.radius_m, field.radial_sigma_m], float)
    if cov.shape != (2, 2) or not np.isfinite(cov).all() or not np.isfinite(numbers).all():
        raise ComponentOutputError(model, f"a field with non-finite numbers ({field})")
    if not np.allclose(cov, cov.T) or np.linalg.eigvalsh(cov).min() < -1e-12:
        raise ComponentOutputError(model, f"a covariance that is not one: {cov.tolist()}")
    return field


def checked_samples(points: object, count: int, field: SemanticField) -> NDArray[np.float64]:
    """`field.sample(count)`: finite world positions (count, 3) in metres."""
    array = np.asarray(points, dtype=float)
    if array.shape != (count, 3) or not np.isfinite(array).all():
        raise ComponentOutputError(
            field, f"samples of shape {array.shape} (or not finite); sample({count}) gives "
            f"({count}, 3) finite positions"
        )  # fmt: skip
    far = np.linalg.norm(array[:, :2] - np.asarray(field.mean_xy), axis=1).max(initial=0.0)
    if far > FIELD_REACH_M:
        raise ComponentOutputError(
            field, f"a sample {far:.0f} m from the field's mean: metres in the world frame?"
        )
    return array


def checked_weights(weights: object, count: int, field: SemanticField) -> NDArray[np.float64]:
    """`field.weight(points)`: one finite weight in [0, 1] per point."""
    array = np.asarray(weights, dtype=float)
    if array.shape != (count,) or not np.isfinite(array).all():
        raise ComponentOutputError(
            field, f"weights of shape {array.shape} (or not finite: NaN, inf); one per point"
        )
    if array.min(initial=0.0) < 0.0 or array.max(initial=0.0) > 1.0 + 1e-9:
        raise ComponentOutputError(
            field, f"weights from {array.min():.3g} to {array.max():.3g}; they lie in [0, 1]"
        )
    return array


def checked_grasp(grasp: object, planner: object) -> Grasp:
    """A grasp planner's grasp: finite contacts with unit normals and a finite quality."""
    from nlmanip.stages.grasp import Grasp

    if not isinstance(grasp, Grasp):
        raise ComponentOutputError(planner, f"a {type(grasp).__name__}, not a Grasp")
    numbers = [grasp.epsilon] + [v for c in grasp.contacts for v in c.position_object]
    if not np.isfinite(numbers).all():
        raise ComponentOutputError(planner, "a grasp with non-finite contacts or quality")
    for c in grasp.contacts:
        if abs(float(np.linalg.norm(c.normal_object)) - 1.0) > 1e-3:
            raise ComponentOutputError(planner, f"a contact normal that is not unit: {c}")
    return grasp


def checked_parse(result: object, parser: object) -> ParseResult:
    """A parser's result: a `ParseResult` (its clauses validate themselves)."""
    from nlmanip.stages.parse import ParseResult

    if not isinstance(result, ParseResult):
        raise ComponentOutputError(parser, f"a {type(result).__name__}, not a ParseResult")
    return result


def checked_plan(plan: object, planner: object) -> MotionPlan:
    """A motion plan: finite joint waypoints, one row per time, times that never go back."""
    from nlmanip.stages.motion import MotionPlan

    if not isinstance(plan, MotionPlan):
        raise ComponentOutputError(planner, f"a {type(plan).__name__}, not a MotionPlan")
    for step in plan.steps:
        q = np.asarray(step.trajectory.waypoints_rad, float)
        t = np.asarray(step.trajectory.times_s, float)
        if q.ndim != 2 or len(q) != len(t) or not (np.isfinite(q).all() and np.isfinite(t).all()):
            raise ComponentOutputError(
                planner, f"a {step.phase} trajectory of shape {q.shape} for {t.shape} times, "
                "or not finite"
            )  # fmt: skip
        if len(t) > 1 and (np.diff(t) < 0).any():
            raise ComponentOutputError(planner, f"a {step.phase} trajectory going back in time")
    return plan


def checked_outcome(outcome: object, simulator: object) -> SimulationOutcome:
    """A simulator's outcome: settled poses with finite positions and unit quaternions."""
    from nlmanip.stages.simulate import SimulationOutcome

    if not isinstance(outcome, SimulationOutcome):
        raise ComponentOutputError(
            simulator, f"a {type(outcome).__name__}, not a SimulationOutcome"
        )
    for which, poses in (("initial", outcome.initial_poses), ("final", outcome.final_poses)):
        for oid, pose in poses.items():
            q = np.asarray(pose.orientation, float)
            if not np.isfinite(pose.position).all() or abs(float(q @ q) - 1.0) > 1e-3:
                raise ComponentOutputError(simulator, f"a non-finite {which} pose of {oid}")
    return outcome
