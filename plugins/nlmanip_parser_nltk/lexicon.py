"""The WordNet-derived lexicon, loaded from its JSON cache in ~50 ms instead of WordNet's ~2.7 s.

`morphy` reproduces NLTK's `WordNetCorpusReader._morphy` (exception lists, then suffix rules,
filtered by the lemma index) over the cached index, so unseen nouns and verbs ("laptop",
"unplugging") are lemmatised exactly as WordNet would.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from nlmanip.atomic import write_atomic
from nlmanip.errors import ResourceMissing
from nlmanip.provision import wordnet as wordnet_files
from nlmanip_parser_nltk.lexicon_build import BUILDER_VERSION, build_lexicon, source_fingerprint

#: NLTK's suffix rules (wordnet.py, MORPHOLOGICAL_SUBSTITUTIONS).
_SUBSTITUTIONS: dict[str, tuple[tuple[str, str], ...]] = {
    "n": (
        ("s", ""),
        ("ses", "s"),
        ("ves", "f"),
        ("xes", "x"),
        ("zes", "z"),
        ("ches", "ch"),
        ("shes", "sh"),
        ("men", "man"),
        ("ies", "y"),
    ),
    "v": (
        ("s", ""),
        ("ies", "y"),
        ("es", "e"),
        ("es", ""),
        ("ed", "e"),
        ("ed", ""),
        ("ing", "e"),
        ("ing", ""),
    ),
    "a": (("er", ""), ("est", ""), ("er", "e"), ("est", "e")),
    "r": (),
}


@dataclass(frozen=True)
class VerbInfo:
    """What WordNet says of a verb lemma: its groups (lower score = better fit) and PP frame."""

    lemma: str
    groups: tuple[tuple[str, int], ...]
    take_frame: bool = False
    related: bool = False

    def best(self, exclude: tuple[str, ...] = ()) -> str | None:
        ranked = sorted((score, g) for g, score in self.groups if g not in exclude)
        return ranked[0][1] if ranked else None

    def has(self, group: str) -> bool:
        return any(g == group for g, _ in self.groups)


#: A verb seen this often in WordNet's sense-tagged corpus is one people say (`close_verbs`).
COMMON_VERB_COUNT = 5


class Lexicon:
    """Lemma index, counts, verb groups and noun kinds, as derived by `lexicon_build`."""

    def __init__(self, data: dict[str, Any]) -> None:
        self._lemmas = {pos: frozenset(words) for pos, words in data["lemmas"].items()}
        self._counts: dict[str, dict[str, int]] = data["counts"]
        self._exceptions: dict[str, dict[str, list[str]]] = data["exceptions"]
        self._verbs: dict[str, dict[str, Any]] = data["verbs"]
        self._noun_kinds: dict[str, str] = data["noun_kinds"]
        self.wordnet_version = str(data["wordnet_version"])

    def morphy(self, form: str, pos: str) -> list[str]:
        """Base forms of `form` as part of speech `pos` (n, v, a, r), best first."""
        index = self._lemmas[pos]
        exceptions = self._exceptions[pos]
        if form in exceptions:
            forms = list(exceptions[form])
        else:
            forms = [
                form[: -len(old)] + new for old, new in _SUBSTITUTIONS[pos] if form.endswith(old)
            ]
        seen: list[str] = []
        for candidate in [form, *forms]:
            if candidate in index and candidate not in seen:
                seen.append(candidate)
        return seen

    def is_lemma(self, word: str, pos: str) -> bool:
        return word in self._lemmas[pos]

    def count(self, lemma: str, pos: str) -> int:
        """Sense-tagged corpus count of `lemma` as `pos` (0 when WordNet never saw it tagged)."""
        return self._counts[pos].get(lemma, 0)

    def verb(self, lemma: str) -> VerbInfo | None:
        entry = self._verbs.get(lemma)
        if entry is None:
            return None
        return VerbInfo(
            lemma=lemma,
            groups=tuple(sorted(entry["groups"].items())),
            take_frame=bool(entry.get("take_frame")),
            related=bool(entry.get("related")),
        )

    def noun_kind(self, lemma: str) -> str | None:
        return self._noun_kinds.get(lemma)

    def close_verbs(self, word: str, n: int = 3) -> list[str]:
        """Manipulation verbs people use (a group other than navigation, seen at least
        `COMMON_VERB_COUNT` times in WordNet's tagged corpus) spelt most like `word`."""
        import difflib

        actions = [
            v.replace("_", " ")
            for v, e in self._verbs.items()
            if set(e["groups"]) - {"navigation"} and self.count(v, "v") >= COMMON_VERB_COUNT
        ]
        return difflib.get_close_matches(word, actions, n=n, cutoff=0.6)


_LOCK = threading.Lock()
_LOADED: dict[Path, Lexicon] = {}


def cache_path(cache_dir: Path) -> Path:
    return cache_dir / "parser_nltk" / f"wordnet-lexicon-{source_fingerprint()}.json"


def load_lexicon(cache_dir: Path, build_if_missing: bool = True) -> Lexicon:
    """The lexicon for `cache_dir`, built from WordNet first if its cache is missing or stale."""
    path = cache_path(cache_dir)
    with _LOCK:
        if path in _LOADED:
            return _LOADED[path]
        data = _read(path)
        if data is None:
            if not build_if_missing:
                raise ResourceMissing(
                    f"the WordNet lexicon cache {path} is missing; run make setup"
                )
            data = build_cache(cache_dir)
        _LOADED[path] = Lexicon(data)
        return _LOADED[path]


def _read(path: Path) -> dict[str, Any] | None:
    try:
        data: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if data.get("builder_version") != BUILDER_VERSION or data.get("source") != source_fingerprint():
        return None
    return data


def live_wordnet(cache_dir: Path) -> Any:
    """NLTK's WordNet reader over the provisioned files (slow first look-up: set-up time only)."""
    from nlmanip_parser_nltk.nltk_import import import_nltk

    import_nltk()
    import nltk

    root = wordnet_files.locate(cache_dir)
    if str(root) not in nltk.data.path:
        nltk.data.path.insert(0, str(root))
    from nltk.corpus import wordnet

    try:
        wordnet.ensure_loaded()
    except LookupError as exc:
        raise ResourceMissing(
            f"NLTK cannot open WordNet under {root}; {wordnet_files.HOW_TO_GET}"
        ) from exc
    return wordnet


def build_cache(cache_dir: Path) -> dict[str, Any]:
    """Derive the lexicon from live WordNet and write its cache atomically."""
    wn = live_wordnet(cache_dir)
    wordnet_dir = Path(wn.root.path) if hasattr(wn.root, "path") else Path(str(wn.root))
    data = build_lexicon(wn, wordnet_dir)
    path = cache_path(cache_dir)
    write_atomic(path, json.dumps(data, separators=(",", ":"), sort_keys=True))
    for stale in path.parent.glob("wordnet-lexicon-*.json"):
        if stale != path:
            stale.unlink(missing_ok=True)
    return data
