"""Why a phase could not be planned, said once per reason with what was in the way.

A clause tries many grasps or goals, and each way that fails adds its reason; the error the
person reads lists each reason once, naming the objects the hand, the arm or the held
object ran into ("the pre-grasp pose collides (drill_1, the table)"), so they know what to
move out of the way.
"""

from __future__ import annotations

from collections.abc import Iterable

from nlmanip.errors import NotExecutable


class Blocked(NotExecutable):
    """A motion that collides: `reason` and what is in its way (`RobotWorld.in_the_way`)."""

    def __init__(self, reason: str, in_the_way: Iterable[str] = ()) -> None:
        self.reason, self.in_the_way = reason, tuple(in_the_way)
        super().__init__(_said(reason, set(self.in_the_way)))


class Reasons:
    """The reasons met, each once, with everything named in the way of each."""

    def __init__(self) -> None:
        self._seen: dict[str, set[str]] = {}

    def add(self, reason: str, in_the_way: Iterable[str] = ()) -> None:
        self._seen.setdefault(reason, set()).update(in_the_way)

    def add_error(self, exc: NotExecutable) -> None:
        if isinstance(exc, Blocked):
            self.add(exc.reason, exc.in_the_way)
        else:
            self.add(str(exc))

    def __bool__(self) -> bool:
        return bool(self._seen)

    def text(self, otherwise: str) -> str:
        """The reasons joined, in a fixed order; `otherwise` when there are none."""
        said = [_said(reason, names) for reason, names in sorted(self._seen.items())]
        return "; ".join(said) or otherwise


def _said(reason: str, names: set[str]) -> str:
    return f"{reason} ({', '.join(sorted(names))})" if names else reason
