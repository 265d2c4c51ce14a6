"""Example third-party parser: keywords instead of a grammar, one clause per instruction.

The action is the first known verb, the objects are the noun phrases that follow a determiner
("the red mug" → `mug`, attribute `red`), the relation the first preposition of a fixed list.
It exists to show the plugin interface (`plugins/README.md`), not to parse well.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from nlmanip.errors import EmptyInput, InputTooLong, NoActionFound
from nlmanip.hookspecs import hookimpl
from nlmanip.stages.parse import Clause, Parser, ParseResult

if TYPE_CHECKING:
    from nlmanip.registry import ComponentRegistry

VERBS = dict.fromkeys(("take", "pick", "grab", "put", "place", "move", "bring"), "pick_and_place")
VERBS |= dict.fromkeys(("use", "spray", "drill", "press"), "device_use")
VERBS |= dict.fromkeys(("cut", "stir", "clean", "pour"), "tool_use")
# The first one in the sentence wins; at the same place the longer ("in front of" over "in").
PREPOSITIONS = (("to the left of", "left_of"), ("to the right of", "right_of"),
                ("left of", "left_of"), ("right of", "right_of"), ("in front of", "in_front_of"),
                ("on top of", "on"), ("next to", "close_to"), ("close to", "close_to"),
                ("far from", "far_from"), ("inside", "inside_of"), ("into", "inside_of"),
                ("in", "inside_of"), ("onto", "on"), ("on", "on"), ("behind", "behind"),
                ("above", "above"), ("over", "above"), ("below", "below"), ("under", "under"),
                ("near", "close_to"))  # fmt: skip
DETERMINERS = frozenset({"the", "a", "an", "this", "that", "my"})
STOP = DETERMINERS | {"and", "then", "with", "to", "from", "of", "it", "is", "please"}
STOP |= {w for p, _ in PREPOSITIONS for w in p.split()}


class KeywordParser(Parser):
    """Keyword spotting: first known verb, nouns after determiners, a preposition list."""

    def parse(self, text: str) -> ParseResult:
        words = re.findall(r"[a-z]+", text.lower())
        if not words:
            raise EmptyInput(f"no words in {text[:40]!r}; try 'take the mug'")
        if len(words) > self.context.max_tokens:
            raise InputTooLong(len(words), self.context.max_tokens)
        verb = next((i for i, w in enumerate(words) if w in VERBS), None)
        if verb is None:
            raise NoActionFound(f"none of {', '.join(sorted(VERBS))} in {text[:40]!r}")
        joined = " " + " ".join(words[verb:]) + " "
        found = [(joined.find(f" {p} "), -len(p), r) for p, r in PREPOSITIONS if f" {p} " in joined]
        relation = min(found)[2] if found else None
        phrases = [_phrase(words, i + 1) for i, w in enumerate(words) if w in DETERMINERS]
        nouns = [p for p in phrases if p is not None]
        active, passive = [*nouns, None, None][:2]
        clause = Clause(
            action=words[verb] + (" up" if words[verb + 1 : verb + 2] == ["up"] else ""),
            category=VERBS[words[verb]],
            active=active[0] if active else None,
            active_attributes=active[1] if active else (),
            passive=passive[0] if passive else None,
            passive_attributes=passive[1] if passive else (),
            relation=relation if passive else None,
            relation_role=("goal" if relation else "locate") if passive else None,
        )
        tree = "(S " + " ".join(words) + ")"  # no grammar, so one flat constituent
        return ParseResult(text=text, clauses=(clause,), tree=tree, tokens=tuple(words))


def _phrase(words: list[str], start: int) -> tuple[str, tuple[str, ...]] | None:
    """The noun phrase from `start` to the next stop word: its head (singular) and modifiers."""
    end = start
    while end < len(words) and words[end] not in STOP:
        end += 1
    if end == start:
        return None
    head = words[end - 1]
    if len(head) > 3 and head.endswith("s") and not head.endswith("ss"):
        head = head[:-1]  # "mugs" → "mug"; enough English for an example
    return head, tuple(words[start : end - 1])


@hookimpl
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    registry.add_parser("keyword", KeywordParser)
