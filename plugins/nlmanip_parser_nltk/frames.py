"""Reading a verb phrase off the tree: the verb, its particle and its arguments (`VerbFrame`).

This is syntax only; `clauses.py` decides what the arguments mean for the action.
"""

from __future__ import annotations

from dataclasses import dataclass

from nlmanip_parser_nltk.lexicon import Lexicon
from nlmanip_parser_nltk.phrases import Node, Phrase, PhraseReader

_VERB_GROUPS = frozenset({"VG", "VT", "VA", "VU", "VN"})


@dataclass(frozen=True)
class VerbFrame:
    """One verb phrase: `action` as the contract spells it ("pick up"), `lemma` for WordNet.

    `goal` is (relation or None, phrase) for a goal PP; `goal_directional` tells "to/into the X"
    (P_DIR) from "on the X"; `source` is (relation or None, phrase) for where the object is taken
    from; `span` the phrase's token indices. `elided` marks a clause after another whose object
    is left unsaid ("... and turn on"): the clause builder supplies it from context.
    """

    action: str
    lemma: str
    tag: str
    span: tuple[int, int]
    obj: Phrase | None = None
    recipient: str | None = None
    goal: tuple[str | None, Phrase] | None = None
    goal_directional: bool = False
    source: tuple[str | None, Phrase] | None = None
    instrument: Phrase | None = None
    direction: str | None = None
    deictic: str | None = None
    purpose: VerbFrame | None = None
    elided: bool = False


def read_frame(vp: Node, reader: PhraseReader, lexicon: Lexicon, elided: bool = False) -> VerbFrame:
    group = next(c for c in vp.children if c.label in _VERB_GROUPS)
    verb = next(p for p in group.preterminals() if p.label.startswith("V_"))
    particles = [reader.word(p) for p in group.preterminals() if p.label == "PRT"]
    fields: dict[str, object] = {}
    for child in vp.children:
        if child is group:
            continue
        label = child.label
        if label == "PRT":
            particles.append(reader.word(child))
        elif label in ("NP", "NPO") and "obj" not in fields:
            fields["obj"] = reader.phrase(child)
        elif label == "REC":
            fields["recipient"] = reader.word(child)
        elif label in ("GOAL", "PPL", "PPD"):
            pp = child.children[0] if label == "GOAL" else child
            _goal(pp, reader, fields)
        elif label == "RES":
            goal = child.child("GOAL")
            if goal is not None:
                _goal(goal.children[0], reader, fields)
        elif label == "SRC":
            fields["source"] = reader.source(child)
        elif label == "INSTR":
            fields["instrument"] = reader.phrase(child.children[1])
        elif label == "DIRP":
            fields["direction"] = reader.side_word(child)
        elif label == "HERE":
            fields["deictic"] = reader.word(child)
        elif label == "PURP":
            inner = child.child("VP")
            if inner is not None:
                fields["purpose"] = read_frame(inner, reader, lexicon)
    lemma = reader.lemma(verb)
    particle = particles[0] if particles else None
    phrasal = f"{lemma}_{particle}"
    lookup = phrasal if particle and lexicon.verb(phrasal) is not None else lemma
    action = lemma.replace("_", " ") + (f" {particle}" if particle else "")
    return VerbFrame(
        action=action,
        lemma=lookup.replace(" ", "_"),
        tag=verb.label,
        span=vp.span(),
        elided=elided,
        **fields,  # type: ignore[arg-type]
    )


def _goal(pp: Node, reader: PhraseReader, fields: dict[str, object]) -> None:
    if pp.label == "PPD" and pp.children[1].label == "REC":
        fields["recipient"] = reader.word(pp.children[1])
        return
    found = reader.relation(pp)
    if found is not None and "goal" not in fields:
        fields["goal"] = found
        fields["goal_directional"] = pp.label == "PPD"
