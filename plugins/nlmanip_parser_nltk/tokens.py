"""Tokenising without downloaded models: NLTK's regexp and multiword-expression tokenizers.

Tokens keep their character spans in the original text so `ignored` can quote it as written.
"""

from __future__ import annotations

import unicodedata
from dataclasses import dataclass

from nltk.tokenize import MWETokenizer, RegexpTokenizer

from nlmanip.errors import EmptyInput, InputTooLong
from nlmanip_parser_nltk.closed_class import GREETINGS, MULTIWORD, POLITENESS

# Words (letters, inner apostrophes and hyphens), numbers, and single punctuation marks; emoji
# and other symbols come out as one-character tokens that are then dropped.
_WORDS = RegexpTokenizer(r"[^\W\d_]+(?:['-][^\W\d_]+)*|'s|\d+(?:[.,]\d+)?|[^\w\s]")
_MWE = MWETokenizer([tuple(p.split()) for p in (*MULTIWORD, *POLITENESS, *GREETINGS)], "_")
_POLITE = frozenset(p.replace(" ", "_") for p in POLITENESS)
_GREETING = frozenset(g.replace(" ", "_") for g in GREETINGS)
_KEPT_PUNCTUATION = frozenset(",;.!?")
#: Contractions spelled out before tagging ("the phone that's on the table").
_CONTRACTIONS = {
    "that's": ("that", "is"),
    "it's": ("it", "is"),
    "there's": ("there", "is"),
    "here's": ("here", "is"),
    "what's": ("what", "is"),
    "which's": ("which", "is"),
    "let's": ("let's",),
    "can't": ("not",),
    "won't": ("not",),
    "doesn't": ("not",),
    "isn't": ("is", "not"),
}


@dataclass(frozen=True)
class Token:
    """One token: normalised `text` (multiword units joined by "_") and its span in the input."""

    text: str
    start: int
    end: int


@dataclass(frozen=True)
class Tokenised:
    """Content tokens to parse, plus what was set aside (politeness, greetings)."""

    tokens: tuple[Token, ...]
    politeness: tuple[str, ...]
    greetings: tuple[str, ...]
    normalised: str

    def quote(self, first: int, last: int) -> str:
        """The normalised text from token `first` through token `last`."""
        return self.normalised[self.tokens[first].start : self.tokens[last].end]


def normalise(text: str) -> str:
    text = unicodedata.normalize("NFKC", text)
    for fancy, plain in (("\u2019", "'"), ("\u2018", "'"), ("\u201c", '"'), ("\u201d", '"')):
        text = text.replace(fancy, plain)
    return text.lower()


def _expand(
    words: list[str], spans: list[tuple[int, int]]
) -> tuple[list[str], list[tuple[int, int]]]:
    out_words: list[str] = []
    out_spans: list[tuple[int, int]] = []
    for word, span in zip(words, spans, strict=True):
        parts = _CONTRACTIONS.get(word, (word,))
        out_words.extend(parts)
        out_spans.extend([span] * len(parts))
    return out_words, out_spans


def tokenise(text: str, max_tokens: int) -> Tokenised:
    """Split `text` into tokens; `EmptyInput` / `InputTooLong` when there is nothing or too much."""
    lowered = normalise(text)
    spans = list(_WORDS.span_tokenize(lowered))
    words = [lowered[s:e] for s, e in spans]
    if len(words) > max_tokens:
        raise InputTooLong(len(words), max_tokens)
    keep = [i for i, w in enumerate(words) if w[0].isalnum() or w in _KEPT_PUNCTUATION or w == "'s"]
    words, spans = _expand([words[i] for i in keep], [spans[i] for i in keep])
    if not any(w[0].isalnum() for w in words):
        raise EmptyInput(
            "the instruction has no words; type an instruction such as 'put the mug on the tray'"
        )
    merged = _MWE.tokenize(words)
    tokens: list[Token] = []
    politeness: list[str] = []
    greetings: list[str] = []
    pos = 0
    for item in merged:
        parts = item.count("_") + 1
        start, end = spans[pos][0], spans[pos + parts - 1][1]
        pos += parts
        # "robot" is a vocative only at the start ("robot, put ..."), a noun elsewhere.
        if item in _POLITE and (item != "robot" or not tokens):
            politeness.append(item.replace("_", " "))
        elif item in _GREETING:
            greetings.append(lowered[start:end])
        else:
            tokens.append(Token(item, start, end))
    while tokens and tokens[0].text in _KEPT_PUNCTUATION:
        tokens.pop(0)
    if not any(t.text[0].isalnum() for t in tokens):
        raise EmptyInput(
            "the instruction holds only politeness or greetings; say what to do, "
            "e.g. 'please put the mug on the tray'"
        )
    return Tokenised(tuple(tokens), tuple(politeness), tuple(greetings), lowered)
