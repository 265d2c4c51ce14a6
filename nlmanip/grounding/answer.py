"""The person's answer to "which mug — the red one or the blue one?", as one of the tied ids.

An answer is read with the grounder's own attribute words (`narrow`), so "the red one", "the
left one" and "the bigger mug" mean what they would mean inside an instruction; an object id
("mug_2", "mug 2") picks directly. A line that describes none of the candidates is no answer at
all (None): the person moved on to a new instruction.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from nlmanip.errors import AmbiguityError, GroundingError
from nlmanip.grounding.attributes import narrow
from nlmanip.scene import Scene
from nlmanip.stages.spatial import Viewpoint

_WORD = re.compile(r"[a-z0-9_]+")


@dataclass(frozen=True)
class Question:
    """A tie the grounder could not break: the instruction, what to ask and the tied ids."""

    text: str
    asked: str
    candidates: tuple[str, ...]

    @classmethod
    def of(cls, text: str, error: AmbiguityError) -> Question:
        return cls(text, error.message, error.candidates)


def pick(
    question: Question, answer: str, scene: Scene, viewer: Viewpoint | None = None
) -> str | None:
    """The candidate `answer` means, or None when it describes none of them.

    An answer that describes a candidate's kind of thing but fits none ("the green one") or
    still fits several raises a `GroundingError` / `AmbiguityError` the person can act on.
    """
    words = tuple(_WORD.findall(answer.lower()))
    joined = "_".join(words)
    for candidate in question.candidates:
        if candidate in words or joined.endswith(candidate):
            return candidate
    objects = tuple(scene.get(c) for c in question.candidates if c in scene.ids())
    if not objects:
        return None
    noun = objects[0].name.replace("_", " ")
    chosen, used = narrow(objects, words, viewer or Viewpoint(), noun)
    if not used:
        return None
    if len(chosen) > 1:
        raise AmbiguityError(
            f"that still fits {' and '.join(o.id for o in chosen)}; {question.asked}",
            [o.id for o in chosen],
        )
    if not chosen:  # narrow keeps at least one or raises, but say so rather than index blindly
        raise GroundingError(f"that fits none of them; {question.asked}", question.candidates)
    return chosen[0].id
