"""WordNet's noun hierarchy for grounding: is "container" a word for this mug?

Kept apart from the lexicon and loaded on first use, since parsing never needs it.
Only tangible senses count (artifacts, food, natural objects: "mug" the vessel, not the face).
`similarity` is 1.0 when two words share a sense, 0.9 when a sense of the first is an ancestor
(hypernym, up to six levels) of a sense of the second ("container" → "mug"), else 0.0 —
deliberately not a graded similarity, which would call a fork a spoon.
"""

from __future__ import annotations

import json
import threading
from pathlib import Path
from typing import Any

from nlmanip.atomic import write_atomic
from nlmanip_parser_nltk.lexicon import live_wordnet
from nlmanip_parser_nltk.lexicon_build import BUILDER_VERSION, build_taxonomy, source_fingerprint

_DEPTH = 6
_LOCK = threading.Lock()
_LOADED: dict[Path, Taxonomy] = {}


class Taxonomy:
    def __init__(self, data: dict[str, Any]) -> None:
        self._senses: dict[str, list[list[int]]] = data["senses"]
        self._parents: list[list[int]] = data["parents"]

    def _ancestors(self, synset: int) -> set[int]:
        seen, frontier = set(), [synset]
        for _ in range(_DEPTH):
            frontier = [p for s in frontier for p in self._parents[s] if p not in seen]
            seen.update(frontier)
        return seen

    def similarity(self, word: str, other: str, artifact: bool = True) -> float:
        """`artifact`: `other` names a made thing, so only its artifact senses count ("blade"
        the knife, not the leaf)."""
        a_art, a_other = self._senses.get(word, [[], []])
        b_art, b_other = self._senses.get(other, [[], []])
        a = a_art + a_other
        b = b_art if artifact else b_art + b_other
        if word == other or set(a) & set(b):
            return 1.0
        if any(s in self._ancestors(t) for s in a for t in b):
            return 0.9
        return 0.0


def taxonomy_path(cache_dir: Path) -> Path:
    return cache_dir / "parser_nltk" / f"wordnet-taxonomy-{source_fingerprint()}.json"


def load_taxonomy(cache_dir: Path) -> Taxonomy:
    path = taxonomy_path(cache_dir)
    with _LOCK:
        if path in _LOADED:
            return _LOADED[path]
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            fresh = data.get("builder_version") == BUILDER_VERSION
        except (OSError, ValueError):
            data, fresh = None, False
        if not fresh or data is None:
            data = build_taxonomy(live_wordnet(cache_dir))
            write_atomic(path, json.dumps(data, separators=(",", ":")))
            for stale in path.parent.glob("wordnet-taxonomy-*.json"):
                if stale != path:
                    stale.unlink(missing_ok=True)
        _LOADED[path] = Taxonomy(data)
        return _LOADED[path]
