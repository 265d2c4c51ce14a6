"""Letting go of a set-down object: the shape the fingers open to and the hand's way back.

Opened, the fingers must keep out of the object and draw back clear of it: a little finger
that opened into the spray it had let go of and was then drawn back pulled it over, and a
glass let go deep in a bowl was knocked 9 cm by fingers sweeping through the bowl's wall.
"""

from __future__ import annotations

from collections.abc import Callable

from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.simulate import HandQ
from nlmanip_motion_ompl.arm_motions import ArmAt, ArmMotions, Line
from nlmanip_motion_ompl.hand_paths import shift, shift_local

RETREAT_M = 0.08
#: How far the fingers are from their grasp to the shape they let go into where the opening
#: is checked for collisions (the shape itself is checked with the retreat).
OPENING_SHARES = (0.25, 0.5, 0.75)


class LettingGo:
    """Plans the release and draw-back with `motions`; `open_hand` is the fully opened
    hand, `let_go` the hand opened from a grasp keeping its spread (`HandModel.let_go`)."""

    def __init__(
        self, motions: ArmMotions, open_hand: HandQ, let_go: Callable[[HandQ], HandQ]
    ) -> None:
        self.motions = motions
        self.open_hand = open_hand
        self.let_go = let_go

    def retreat(
        self,
        active: str,
        at: ArmAt,
        grasp: Grasp,
        way_out: tuple[float, float, float] | None = None,
    ) -> tuple[Line, HandQ] | None:
        """The hand drawing back after letting go, and the shape it lets go into: the way
        it came, else straight up; from under the reference, out the way it went in
        (`way_out`, level); None where it can do none of these (its fingers open into a
        bowl's wall, say). It opens its fingers keeping their spread, else fully, else — an
        object lying flat, whose open hand's fingertips would reach into the table — only to
        the pre-shape it approached in. Opened, its fingers keep out of the object and draw
        back clear of it where any shape and way lets them."""
        if way_out is not None:
            backs = [shift(at.hand, way_out)]
        else:
            backs = [shift_local(at.hand, (0, 0, -RETREAT_M)), shift(at.hand, (0, 0, RETREAT_M))]
        shapes = [
            self.let_go(grasp.joints),
            self.open_hand,
            *([grasp.approach_joints] if grasp.approach_joints else []),
        ]
        # first a way on which no finger ends in the object or drags it: a little finger
        # opening into the spray it let go of, then drawn back, tipped it over; else, as
        # before, the object let go of is passed through
        opening: list[HandQ] = []  # the shapes the fingers open to touching nothing else
        for shape in shapes:
            if not self._opens_clear(at, grasp.joints, shape, active):
                continue
            opening.append(shape)
            if self.motions.validity(shape)(at.q):
                found = self._draw_back(at, backs, shape, ())
                if found is not None:
                    return found
        for shape in opening:
            found = self._draw_back(at, backs, shape, (active,))
            if found is not None:
                return found
        return None

    def _draw_back(
        self, at: ArmAt, backs: list[Pose], shape: HandQ, ignore: tuple[str, ...]
    ) -> tuple[Line, HandQ] | None:
        """The first of `backs` the hand, opened to `shape`, draws back to in a straight line
        passing through `ignore` only, with the shape; None if it reaches none."""
        for back in backs:
            line = self.motions.try_line(at, back, shape, None, ignore)
            if line is not None:
                return line, dict(shape)
        return None

    def _opens_clear(self, at: ArmAt, held: HandQ, shape: HandQ, active: str) -> bool:
        """Whether the fingers open from `held` to `shape` at `at` touching nothing but the
        object they let go of: the shape alone may be clear of a bowl's wall that the fingers
        sweep through on their way there (a glass let go deep in a bowl knocked it 9 cm)."""
        for share in OPENING_SHARES:
            between = {
                name: tuple(
                    float(a + share * (b - a)) for a, b in zip(held.get(name, q), q, strict=True)
                )
                for name, q in shape.items()
            }
            if not self.motions.validity(between, None, (active,))(at.q):
                return False
        return True
