"""POS tagging as a lattice: every reading a token may have, with P(tag | word).

Closed-class words come from our lexicon; open-class words from WordNet (through the cached
lexicon): the parts of speech it lists for the word's base forms, weighted by WordNet's
sense-tagged counts. Verbs split into frames by their WordNet group. The grammar then picks the
readings that fit together, so "drill" can be a noun in "use the drill" and a verb elsewhere.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from nlmanip_parser_nltk.closed_class import CLOSED
from nlmanip_parser_nltk.lexicon import Lexicon, VerbInfo
from nlmanip_parser_nltk.viterbi import LatticeEntry

_PARTICLES = frozenset({"up", "down", "on", "off", "out", "away", "back", "over", "in", "around"})
#: A closed-class particle after a verb that forms a WordNet phrasal verb with it is weighted up.
_PHRASAL_BOOST = 4.0
_CLAUSE_BREAKS = frozenset({"and", "then", "and_then", ",", ".", ";", "!", "?", "after_that"})
_UNKNOWN = (("N", 0.75), ("ADJ", 0.15), ("V_ACT", 0.10))


@dataclass(frozen=True)
class Reading:
    """One tag of one token, with the lemma that tag implies ("knives"/N → "knife")."""

    tag: str
    prob: float
    lemma: str


def verb_frames(info: VerbInfo | None) -> list[tuple[str, float]]:
    """Frame tags for a verb, weighted by how well each WordNet group fits (lower score better)."""
    if info is None or not info.groups:
        return [("V_ACT", 1.0)]
    frames: dict[str, float] = {}
    for group, score in info.groups:
        if group == "pick_and_place":
            tag = "V_TAKE" if info.take_frame else "V_GOAL"
        elif group == "use":
            tag = "V_USE"
        elif group == "navigation":
            tag = "V_NAV"
        else:
            tag = "V_ACT"
        weight = 1.0 / (1.0 + score / 10.0)
        frames[tag] = max(frames.get(tag, 0.0), weight)
    total = sum(frames.values())
    return [(t, w / total) for t, w in sorted(frames.items())]


class Tagger:
    """Builds the lattice for a token sequence from the closed-class lexicon and WordNet."""

    def __init__(self, lexicon: Lexicon) -> None:
        self.lexicon = lexicon

    def readings(self, words: Sequence[str]) -> list[list[Reading]]:
        out = [self._readings(w) for w in words]
        self._boost_particles(words, out)
        self._allow_initial_verbs(words, out)
        return out

    @staticmethod
    def _allow_initial_verbs(words: Sequence[str], out: list[list[Reading]]) -> None:
        """Imperatives start with their verb: at a clause start, a word WordNet knows only as
        a noun ("pipette the solution") may still be one."""
        for i in range(len(words)):
            starts = i == 0 or words[i - 1] in _CLAUSE_BREAKS
            if not starts or any(r.tag.startswith("V_") for r in out[i]):
                continue
            nominal = [r for r in out[i] if r.tag in ("N", "ADJ")]
            if nominal:
                out[i] = _reweighted([*out[i], Reading("V_ACT", 0.03, nominal[0].lemma)], {})

    @staticmethod
    def lattice(readings: Sequence[Sequence[Reading]]) -> list[LatticeEntry]:
        return [LatticeEntry(i, r.tag, r.prob) for i, rs in enumerate(readings) for r in rs]

    def _readings(self, word: str) -> list[Reading]:
        if word in CLOSED:
            return [Reading(tag, p, self._lemma_for(word, tag)) for tag, p in CLOSED[word]]
        if word[0].isdigit():
            return [Reading("NUM", 1.0, word)]
        weights: list[tuple[str, float, str]] = []
        lex = self.lexicon
        for pos, tag in (("n", "N"), ("a", "ADJ"), ("r", "ADV")):
            lemmas = lex.morphy(word, pos)
            if lemmas:
                # As NLTK's WordNetLemmatizer: the shortest base form ("shoes" → "shoe",
                # although WordNet also lists "shoes").
                lemma = min(lemmas, key=len)
                weights.append((tag, 1.0 + lex.count(lemma, pos), lemma))
        verbs = lex.morphy(word, "v")
        if verbs:
            lemma = verbs[0]
            verb_weight = 1.0 + lex.count(lemma, "v")
            for tag, share in verb_frames(lex.verb(lemma)):
                weights.append((tag, verb_weight * share, lemma))
            # Participles used as modifiers: "the grasped object", "the sliding door".
            if (
                word != lemma
                and word.endswith(("ed", "ing"))
                and not any(t == "ADJ" for t, *_ in weights)
            ):
                weights.append(("ADJ", 0.3 * verb_weight, word))
        if not weights:
            return [Reading(tag, p, word) for tag, p in _UNKNOWN]
        total = sum(w for _, w, _ in weights)
        return [Reading(tag, w / total, lemma) for tag, w, lemma in weights]

    def _lemma_for(self, word: str, tag: str) -> str:
        if tag == "N":
            found = self.lexicon.morphy(word, "n")
            return min(found, key=len) if found else word
        if word.startswith("let_go"):
            return "let go"
        return word

    def _boost_particles(self, words: Sequence[str], out: list[list[Reading]]) -> None:
        """Weight up phrasal-verb readings: "turn ... on" is `turn_on`, a device verb.

        The particle gets its PRT reading boosted, and the verb gets the frames of the phrasal
        verb ("turn" alone is mostly navigation; "turn on" never is).
        """
        for i, word in enumerate(words):
            if word not in _PARTICLES:
                continue
            # A particle right after its verb ("turn on the tv") or ending the clause ("turn the
            # tv on"); elsewhere the word heads a PP ("put the cup on the table").
            clause_final = i + 1 == len(words) or words[i + 1] in _CLAUSE_BREAKS
            for j in range(i - 1, max(-1, i - 5), -1) if clause_final else (i - 1,):
                if j < 0:
                    continue
                lemmas = {r.lemma for r in out[j] if r.tag.startswith("V_")}
                phrasal = [self.lexicon.verb(f"{v}_{word}") for v in sorted(lemmas)]
                # WordNet lists "go back" and "come back" but no group takes them: no evidence
                # of an action, so the verb keeps its own readings (navigation, for "go").
                infos = [p for p in phrasal if p is not None and p.groups]
                if not infos:
                    continue
                out[i] = _reweighted(out[i], {"PRT": _PHRASAL_BOOST})
                lemma = next(r.lemma for r in out[j] if r.tag.startswith("V_"))
                extra = [Reading(tag, share, lemma) for tag, share in verb_frames(infos[0])]
                out[j] = _reweighted(
                    _merge(out[j], extra), {t: _PHRASAL_BOOST for t, _ in verb_frames(infos[0])}
                )


def _merge(readings: list[Reading], extra: list[Reading]) -> list[Reading]:
    merged = {r.tag: r for r in readings}
    for r in extra:
        if r.tag not in merged or merged[r.tag].prob < r.prob:
            merged[r.tag] = r
    return list(merged.values())


def _reweighted(readings: list[Reading], factors: dict[str, float]) -> list[Reading]:
    weighted = [Reading(r.tag, r.prob * factors.get(r.tag, 1.0), r.lemma) for r in readings]
    total = sum(r.prob for r in weighted)
    return [Reading(r.tag, r.prob / total, r.lemma) for r in weighted]
