"""Derive the parser's lexicon from live WordNet, once, at set-up.

WordNet's first look-up costs 2–3 s, more than the whole cold-start budget of `nlmanip parse`, so
everything the parser asks of WordNet is computed here and cached as JSON (see `lexicon.py`):
the lemma index and exception lists (for morphy), tag counts (for POS preferences), verb groups
(pick and place, tool, device, use, navigation) with their PP frames, and noun kinds.
A test checks that the cache agrees with live WordNet.
"""

from __future__ import annotations

import hashlib
from collections import defaultdict
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from nlmanip_parser_nltk import seeds

#: Bump when the cache layout or the derivation rules change.
BUILDER_VERSION = 4
POS_TAGS = ("n", "v", "a", "r")
_GROUPS = {
    "pick_and_place": seeds.PICK_AND_PLACE,
    "tool_use": seeds.TOOL_USE,
    "device_use": seeds.DEVICE_USE,
    "device_instrument": seeds.DEVICE_INSTRUMENT,
    "use": seeds.USE,
    "navigation": seeds.NAVIGATION,
}
#: Synset kept at this many hops below a seed still counts; deeper troponyms drift in meaning.
_MAX_DEPTH = 6
#: Sense rank weighs ten times more than distance below the seed: WordNet orders senses by use.
_SENSE_WEIGHT = 10
#: A sense that *is* a seed outranks any sense merely below one: "stack" is a seed sense of
#: pick and place (arrange in stacks) although its first sense sits below tool-use "fill".
_BELOW_SEED_PENALTY = 1000
#: Hypernym hops between a verb and a group's seed for "related" membership of unlisted verbs.
_RELATED_HOPS = 2


def source_fingerprint() -> str:
    """Hash of the rules the cache derives from: changes when seeds or builder change."""
    text = Path(seeds.__file__).read_bytes() + Path(__file__).read_bytes()
    return hashlib.sha256(text).hexdigest()[:16]


def build_lexicon(wn: Any, wordnet_dir: Path) -> dict[str, Any]:
    """The cache's content, from NLTK's WordNet reader `wn` rooted at `wordnet_dir`."""
    lemmas = {pos: sorted(wn.all_lemma_names(pos=pos)) for pos in POS_TAGS}
    return {
        "builder_version": BUILDER_VERSION,
        "source": source_fingerprint(),
        "wordnet_version": wn.get_version(),
        "lemmas": lemmas,
        "counts": _tag_counts(wordnet_dir / "index.sense"),
        "exceptions": {pos: _exceptions(wn, pos) for pos in POS_TAGS},
        "verbs": _verb_table(wn, lemmas["v"]),
        "noun_kinds": _noun_kinds(wn, lemmas["n"]),
    }


#: Noun senses grounding may use: things one can put on a table (not "mug" the face).
_TANGIBLE = frozenset({"noun.artifact", "noun.food", "noun.object", "noun.plant", "noun.substance"})


def build_taxonomy(wn: Any) -> dict[str, Any]:
    """Noun hypernym graph for grounding: lemma → first senses, synset → parents (by index)."""
    index: dict[str, int] = {}
    parents: list[list[int]] = []

    def ident(s: Any) -> int:
        name = s.name()
        if name not in index:
            index[name] = len(parents)
            parents.append([])
        return index[name]

    for s in wn.all_synsets("n"):
        i = ident(s)
        parents[i] = [ident(h) for h in s.hypernyms() + s.instance_hypernyms()]
    senses: dict[str, list[list[int]]] = {}
    for lemma in sorted(wn.all_lemma_names(pos="n")):
        synsets = wn.synsets(lemma, pos="n")
        artifact = [index[s.name()] for s in synsets if s.lexname() == "noun.artifact"]
        other = [index[s.name()] for s in synsets if s.lexname() in _TANGIBLE - {"noun.artifact"}]
        if artifact or other:
            senses[lemma] = [artifact, other]
    return {
        "builder_version": BUILDER_VERSION,
        "source": source_fingerprint(),
        "senses": senses,
        "parents": parents,
    }


def _tag_counts(index_sense: Path) -> dict[str, dict[str, int]]:
    """Sense-tagged corpus counts per (pos, lemma), read straight from `index.sense`.

    NLTK's `Lemma.count()` binary-searches the file once per lemma; one pass is much faster.
    """
    counts: dict[str, dict[str, int]] = {pos: defaultdict(int) for pos in POS_TAGS}
    if not index_sense.is_file():
        return {pos: {} for pos in POS_TAGS}
    ss_pos = {"1": "n", "2": "v", "3": "a", "4": "r", "5": "a"}
    with index_sense.open(encoding="utf-8") as fh:
        for line in fh:
            key, _offset, _sense_number, tag_count = line.split()
            lemma, _, rest = key.partition("%")
            count = int(tag_count)
            if count:
                counts[ss_pos[rest[0]]][lemma] += count
    return {pos: dict(sorted(c.items())) for pos, c in counts.items()}


def _exceptions(wn: Any, pos: str) -> dict[str, list[str]]:
    return {form: list(bases) for form, bases in sorted(wn._exception_map[pos].items())}


def _closure(wn: Any, names: Iterable[str], step: Callable[[Any], list[Any]]) -> dict[str, int]:
    """Synset name → hops from the nearest of `names`, following `step` (hyponyms, ...)."""
    dist: dict[str, int] = {}
    frontier = [wn.synset(n) for n in names]
    for s in frontier:
        dist[s.name()] = 0
    depth = 0
    while frontier and depth < _MAX_DEPTH:
        depth += 1
        nxt = []
        for s in frontier:
            for t in step(s):
                if t.name() not in dist:
                    dist[t.name()] = depth
                    nxt.append(t)
        frontier = nxt
    return dist


def _ancestors(synset: Any) -> dict[str, int]:
    dist = {synset.name(): 0}
    frontier, depth = [synset], 0
    while frontier and depth < _RELATED_HOPS:
        depth += 1
        frontier = [h for s in frontier for h in s.hypernyms() if h.name() not in dist]
        for h in frontier:
            dist.setdefault(h.name(), depth)
    return dist


def _verb_table(wn: Any, verb_lemmas: list[str]) -> dict[str, dict[str, Any]]:
    """Verb lemma → {"groups": {group: score}, "take_frame": bool, "related": bool}.

    A lower score is a better fit: a seed sense before a sense below a seed, then sense rank,
    then hops below the seed. Verbs in no group get
    one by relatedness: a derivationally related instrument noun ("hammer", "vacuum") or a seed
    within two hypernym hops (siblings of a seed's sense).
    """
    closures = {g: _closure(wn, names, lambda s: s.hyponyms()) for g, names in _GROUPS.items()}
    take = _closure(wn, seeds.TAKE_FRAME, lambda s: s.hyponyms())
    seed_ancestors: dict[str, dict[str, int]] = {}
    for group, names in _GROUPS.items():
        merged: dict[str, int] = {}
        for name in names:
            for anc, d in _ancestors(wn.synset(name)).items():
                merged[anc] = min(d, merged.get(anc, d))
        seed_ancestors[group] = merged
    kinds = _noun_kind_sets(wn)

    table: dict[str, dict[str, Any]] = {}
    for lemma in verb_lemmas:
        synsets = wn.synsets(lemma, pos="v")
        groups: dict[str, int] = {}
        take_frame: bool | None = None
        for rank, s in enumerate(synsets):
            for group, closure in closures.items():
                if s.name() in closure:
                    depth = closure[s.name()]
                    score = (depth > 0) * _BELOW_SEED_PENALTY + rank * _SENSE_WEIGHT + depth
                    if score < groups.get(group, 10**6):
                        groups[group] = score
                        if group == "pick_and_place":
                            take_frame = s.name() in take
        related = False
        if not groups:
            groups = _related_groups(wn, synsets, seed_ancestors, kinds)
            related = bool(groups)
        entry: dict[str, Any] = {"groups": groups}
        if take_frame:
            entry["take_frame"] = True
        if related:
            entry["related"] = True
        table[lemma] = entry
    return table


def _related_groups(
    wn: Any,
    synsets: list[Any],
    seed_ancestors: dict[str, dict[str, int]],
    kinds: dict[str, set[str]],
) -> dict[str, int]:
    """Groups of a verb in no group, from its first sense that gives clear evidence.

    Evidence, strongest first: a derivationally related instrument noun ("hammer", "vacuum");
    else the one group whose seeds are fewest hypernym hops away. A tie between groups is no
    evidence: such a verb is left ungrouped rather than guessed.
    """
    for rank, s in enumerate(synsets):
        base = 2 * _BELOW_SEED_PENALTY + rank * _SENSE_WEIGHT
        for lemma in s.lemmas():
            for noun in lemma.derivationally_related_forms():
                name = noun.synset().name()
                if noun.synset().pos() == "n" and name in kinds["device"]:
                    return {"device_instrument": base}
                if noun.synset().pos() == "n" and name in kinds["tool"]:
                    return {"tool_use": base}
        ancestors = _ancestors(s)
        hops: dict[str, int] = {}
        for group, seed_anc in seed_ancestors.items():
            found = [d + seed_anc[a] for a, d in ancestors.items() if a in seed_anc]
            if found and min(found) <= _RELATED_HOPS + 1:
                hops[group] = min(found)
        if hops:
            best = min(hops.values())
            closest = [g for g, h in hops.items() if h == best]
            if len(closest) == 1:
                return {closest[0]: base + best}
    return {}


def _noun_kind_sets(wn: Any) -> dict[str, set[str]]:
    """Kind → every noun synset below one of its seeds (hyponyms and instances, any depth)."""
    out = {}
    for kind, names in seeds.NOUN_KIND_ORDER:
        seen: set[str] = set()
        frontier = [wn.synset(n) for n in names]
        while frontier:
            fresh = [s for s in frontier if s.name() not in seen]
            seen.update(s.name() for s in fresh)
            frontier = [t for s in fresh for t in s.hyponyms() + s.instance_hyponyms()]
        out[kind] = seen
    return out


def _noun_kinds(wn: Any, noun_lemmas: list[str]) -> dict[str, str]:
    """Noun lemma → device/tool/container, from its first artifact sense below a kind seed."""
    sets = _noun_kind_sets(wn)
    out: dict[str, str] = {}
    for lemma in noun_lemmas:
        for s in wn.synsets(lemma, pos="n"):
            if s.lexname() != "noun.artifact":
                continue
            kind = next((k for k, _ in seeds.NOUN_KIND_ORDER if s.name() in sets[k]), None)
            if kind is not None:
                out[lemma] = kind
                break
    return out
