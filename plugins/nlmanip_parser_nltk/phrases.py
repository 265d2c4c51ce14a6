"""Reading noun phrases and prepositional phrases off the parse tree.

The tree's leaves are replaced by token indices (`Node.index`) so each word's lemma for the tag
the parser chose can be looked up; `Phrase` is the noun phrase as the clause builder needs it.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field, replace

from nltk.tree import Tree

from nlmanip_parser_nltk.closed_class import (
    DIRECTIONS,
    PREPOSITIONS,
    SIDES,
    SOURCE_RELATIONS,
    UNIT_NOUNS,
)
from nlmanip_parser_nltk.tagger import Reading

_PLURAL_DETERMINERS = frozenset({"these", "those", "both", "all"})


@dataclass
class Node:
    """A parse-tree node; preterminals carry the index of their token."""

    label: str
    children: list[Node] = field(default_factory=list)
    index: int | None = None

    def child(self, label: str) -> Node | None:
        return next((c for c in self.children if c.label == label), None)

    def labels(self) -> list[str]:
        return [c.label for c in self.children]

    def preterminals(self) -> Iterator[Node]:
        if self.index is not None:
            yield self
        for c in self.children:
            yield from c.preterminals()

    def span(self) -> tuple[int, int]:
        indices = [p.index for p in self.preterminals() if p.index is not None]
        return min(indices), max(indices)


def to_nodes(tree: Tree) -> Node:
    counter = iter(range(10**6))

    def convert(t: Tree) -> Node:
        if len(t) == 1 and isinstance(t[0], str):
            return Node(t.label(), index=next(counter))
        return Node(t.label(), [convert(c) for c in t])

    return convert(tree)


@dataclass(frozen=True)
class Phrase:
    """A noun phrase: head lemma, attributes as written, and what locates it.

    `pronoun` is set for "it"/"them"/"one" until anaphora resolution fills `head`.
    `locate` is (relation, phrase) from a relative or reduced-relative clause.
    """

    head: str | None
    attributes: tuple[str, ...] = ()
    plural: bool = False
    pronoun: str | None = None
    locate: tuple[str, Phrase] | None = None
    numeral: bool = False
    conjuncts: tuple[Phrase, ...] = ()

    def resolved(self, antecedent: Phrase, keep_locate: bool) -> Phrase:
        attributes = self.attributes if self.pronoun == "one" else antecedent.attributes
        return replace(
            self,
            head=antecedent.head,
            attributes=attributes or antecedent.attributes,
            plural=self.plural or antecedent.plural,
            locate=antecedent.locate if keep_locate else self.locate,
        )


class PhraseReader:
    """Turns NP/PP subtrees into `Phrase`s and relations, given the chosen readings."""

    def __init__(self, words: Sequence[str], readings: Sequence[Sequence[Reading]]) -> None:
        self.words = words
        self.readings = readings

    def word(self, node: Node) -> str:
        assert node.index is not None
        return self.words[node.index]

    def lemma(self, node: Node) -> str:
        assert node.index is not None
        for r in self.readings[node.index]:
            if r.tag == node.label:
                return r.lemma
        return self.words[node.index]

    # --- noun phrases -------------------------------------------------------------------------

    def phrase(self, np: Node) -> Phrase:
        labels = np.labels()
        if labels == ["PRP"]:
            word = self.word(np.children[0])
            return Phrase(None, pronoun=word, plural=word in ("them", "they", "these", "those"))
        if "CC" in labels and labels[0] in ("NP", "NPO"):
            parts = (self.phrase(np.children[0]), self.phrase(np.children[2]))
            flat = tuple(c for p in parts for c in (p.conjuncts or (p,)))
            return replace(flat[0], conjuncts=flat)
        base = self.base(np.children[0]) if labels[0] == "NPB" else Phrase(None)
        for c in np.children[1:]:
            if c.label == "PPL":
                rel = self.relation(c)
                if rel is not None and rel[0] is not None:
                    base = replace(base, locate=_own_one(base, rel[0], rel[1]))
            elif c.label == "REL":
                found = self.relative(c)
                base = replace(base, locate=_own_one(base, *found) if found else None)
            elif c.label == "SIDEA":
                base = replace(base, attributes=(*base.attributes, self.side_word(c)))
        return base

    def base(self, npb: Node) -> Phrase:
        labels = npb.labels()
        if labels[0] == "NPB":  # NPB OFP: "a glass of water", "the top drawer of the cabinet"
            inner = self.base(npb.children[0])
            of_np = npb.children[1].children[1]
            if inner.head in UNIT_NOUNS:  # "5 ml of the solution" is the solution
                return replace(self.phrase(of_np), numeral=inner.numeral)
            return inner
        if labels == ["DT", "NPB"]:
            inner = self.base(npb.children[1])
            first = self.word(npb.children[0])
            return replace(inner, plural=inner.plural or first in _PLURAL_DETERMINERS)
        det = self.word(npb.children[0]) if labels[0] == "DT" else None
        numeral = "NUM" in labels
        plural = det in _PLURAL_DETERMINERS
        if numeral:
            num = npb.children[labels.index("NUM")]
            plural = plural or self.word(num) not in ("one", "1")
        if labels[-1] == "ONE":
            mods = npb.child("MODS")
            word = self.word(npb.children[-1])
            return Phrase(
                None,
                self.modifiers(mods) if mods else (),
                plural=word == "ones",
                pronoun="one",
            )
        nom = npb.child("NOM")
        assert nom is not None
        head_node = nom.children[-1]
        head = self.lemma(head_node)
        plural = plural or self.word(head_node) != head
        mods = nom.child("MODS")
        return Phrase(head, self.modifiers(mods) if mods else (), plural=plural, numeral=numeral)

    def modifiers(self, mods: Node) -> tuple[str, ...]:
        out: list[str] = []
        for c in mods.children:
            if c.label == "MOD":
                out.append(self.word(c.children[-1]))
            elif c.label == "MODS":
                out.extend(self.modifiers(c))
        return tuple(out)

    # --- prepositional phrases ----------------------------------------------------------------

    def relation(self, pp: Node) -> tuple[str | None, Phrase] | None:
        """(canonical relation or None, reference phrase) of a PPL/PPD/SIDEPP node."""
        if pp.label == "PPL" and pp.children[0].label == "SIDEPP":
            return self.relation(pp.children[0])
        if pp.label == "SIDEPP":
            side = pp.child("SIDE")
            np = pp.children[-1]
            assert side is not None
            return SIDES[self.word(side)], self.phrase(np)
        prep = self.word(pp.children[0])
        if len(pp.children) == 1:  # "put the bowl inside": the reference is elided
            return PREPOSITIONS.get(prep), Phrase(None, pronoun="elided")
        np = pp.children[1]
        if np.label == "NPB":  # "between the plate and the ramekin": both are references
            first, second = self.base(np), self.base(pp.children[3])
            return PREPOSITIONS.get(prep), replace(first, conjuncts=(first, second))
        if np.label != "NP":
            return None
        return PREPOSITIONS.get(prep), self.phrase(np)

    def source(self, src: Node) -> tuple[str | None, Phrase]:
        """(relation or None, reference) of a SRC node: "from under the pizza" says where the
        object is as a locating PP would, "off the plate" says it by itself."""
        inner = src.children[1]
        if inner.label == "PPL":
            return self.relation(inner) or (None, Phrase(None))
        return SOURCE_RELATIONS.get(self.word(src.children[0])), self.phrase(inner)

    def relative(self, rel: Node) -> tuple[str, Phrase] | None:
        side = rel.child("SIDEPP")
        if side is not None:
            found = self.relation(side)
            return (found[0], found[1]) if found and found[0] else None
        prep = rel.child("P_LOC")
        nps = rel.child("NPS")
        if prep is None or nps is None:
            return None
        relation = PREPOSITIONS.get(self.word(prep))
        if relation is None:
            return None
        return relation, self.phrase(nps)

    def side_word(self, node: Node) -> str:
        """The direction a DIRP/SIDEA names: "left", "front", "up" (for "upwards")."""
        side = next(p for p in node.preterminals() if p.label in ("SIDE", "DIR"))
        word = self.word(side)
        return DIRECTIONS.get(word, word)


def _own_one(located: Phrase, relation: str, reference: Phrase) -> tuple[str, Phrase]:
    """ "the block on the other one": a "one" in a phrase's own locating relation is of the
    phrase's own noun, the nearest before it."""
    if reference.pronoun == "one" and located.head is not None:
        reference = reference.resolved(located, keep_locate=False)
    return relation, reference
