"""Grasps checked in physics before they are chosen: the `grasp_checker` component kind.

Force closure (ε > 0) says the contacts could hold the object; whether the fingers, closing as
the executor closes them, really do is a physics question. As dexterous-grasp datasets
validate theirs (DexGraspNet, BODex), a checker closes the hand alone on the object in a
simulation of its own, then pulls on it with gravity from several directions, and tells
whether the object stayed in the hand. The motion planners ask it about the grasps they
propose and try the ones that hold first.

It is a component of its own, not an entry of `STAGES`: it serves the grasp and motion
stages, which never import a simulator plugin; the pipeline hands it to them. Its time is
reported apart (`timings_s.grasp_check`). Frames: `Grasp.hand_pose_object` is the hand frame
in the object frame, as everywhere.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from nlmanip.objectdb.catalog import ObjectEntry
from nlmanip.stages.grasp import Grasp, SupportPlane
from nlmanip.stages.hand import Hand


@dataclass(frozen=True)
class GraspCheckContext:
    """What a checker is built with: the folder its verdicts may be cached in."""

    cache_dir: Path


@dataclass(frozen=True)
class GraspVerdict:
    """Whether a grasp held in the checker's trials, and how it went.

    `slip_m` is the largest distance the object's frame moved in the hand over the trials
    [m]; `why` says what went wrong (None when it held); `trials` counts the loads applied;
    `simulated_s` and `wall_s` are what the check cost (zero when it came from the cache,
    `cached` then true).
    """

    holds: bool
    slip_m: float
    why: str | None
    trials: int
    simulated_s: float = 0.0
    wall_s: float = 0.0
    cached: bool = False

    def to_json(self) -> dict[str, Any]:
        return {
            "holds": self.holds,
            "slip_m": round(self.slip_m, 4),
            "why": self.why,
            "trials": self.trials,
            "simulated_s": round(self.simulated_s, 3),
            "wall_s": round(self.wall_s, 3),
            "cached": self.cached,
        }


class GraspChecker(ABC):
    """A grasp-checker component: `check(grasp, object, hand)` → `GraspVerdict`.

    It must be deterministic for a grasp (the planners' plans stay reproducible) and may
    cache its verdicts, keyed by the object's geometry and the grasp.
    """

    name = "grasp_checker"

    def __init__(self, context: GraspCheckContext | None = None) -> None:
        self.context = context

    @abstractmethod
    def check(
        self,
        grasp: Grasp,
        entry: ObjectEntry,
        hand: Hand,
        down_hand: tuple[float, float, float] | None = None,
        support: SupportPlane | None = None,
    ) -> GraspVerdict:
        """Close `hand` on `entry` as `grasp` says, load it, and say whether it held.

        `down_hand` is the way gravity will pull in the hand frame when the grasp is used (a
        unit vector): the object is then loaded that way and a little either side of it, as
        a carried object is when the arm swings; None loads it from every side, as a grasp
        in free space is tried. `support` is the plane the object stands on while the hand
        closes (object frame): the fingers then close on it standing there, free, as the
        executor's do, and a finger that shoves it over before the others hold it shows.
        Without one the object is held in place while the fingers close. A checker written
        before `support` existed is not given it (the planners look at the signature)."""

    def close(self) -> None:  # noqa: B027 - optional: most checkers keep nothing open
        """Release what the checker keeps (a physics client)."""
