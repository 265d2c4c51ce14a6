"""Which scene objects a noun phrase can mean, by the contract's matching rule.

A phrase matches an object when its head noun *with its compound modifiers* is the object's
name or a synonym: "the spray bottle" is the spray bottle, "the bottle" is the object called
bottle (the spray bottle's synonyms never include a bare "bottle"). The longest matching tail
of (modifiers + head) wins and the words before it stay attributes ("red" in "the red bottle").
When no name matches, WordNet is asked whether the word is a synonym or a hypernym of an
object's name ("the container" may mean the mug) — never a mere sibling ("fork" is not "spoon").
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from nlmanip.scene import Scene, SceneObject

#: Similarity at or above which WordNet evidence counts (1.0 same synset, 0.9 hypernym).
WORDNET_MATCH = 0.9
TABLE_WORDS = frozenset({"table", "counter", "desk", "worktop", "countertop", "surface"})


@dataclass(frozen=True)
class Match:
    """Objects a phrase may mean, the attribute words left over, and how they matched."""

    objects: tuple[SceneObject, ...]
    attributes: tuple[str, ...]
    how: str
    table: bool = False


def match_phrase(
    head: str,
    attributes: tuple[str, ...],
    scene: Scene,
    similarity: Callable[[str, str, bool], float] | None = None,
) -> Match:
    words = (*attributes, head)
    for start in range(len(words)):
        phrase = " ".join(words[start:])
        named = tuple(o for o in scene if phrase == o.name.replace("_", " "))
        synonym = tuple(o for o in scene if phrase in o.entry.synonyms)
        if named or synonym:
            return Match(named or synonym, words[:start], "name" if named else "synonym")
    if head in TABLE_WORDS:
        return Match((), attributes, "name", table=True)
    if similarity is not None:
        scored = []
        for o in scene:
            artifact = o.entry.kind != "passive"
            best = max(similarity(head, p.split()[-1], artifact) for p in o.entry.phrases())
            if best >= WORDNET_MATCH:
                scored.append((best, o))
        if scored:
            top = max(s for s, _ in scored)
            return Match(tuple(o for s, o in scored if s == top), attributes, "wordnet")
    return Match((), attributes, "none")
