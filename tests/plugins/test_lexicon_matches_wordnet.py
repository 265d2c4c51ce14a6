"""The cached lexicon agrees with live WordNet (the cache exists only for start-up speed)."""

from __future__ import annotations

import random
from typing import Any

import pytest
from nlmanip_parser_nltk.lexicon import Lexicon, live_wordnet, load_lexicon
from nlmanip_parser_nltk.lexicon_build import POS_TAGS

from nlmanip.config import Settings


@pytest.fixture(scope="module")
def wn() -> Any:
    return live_wordnet(Settings.load().paths.cache)


@pytest.fixture(scope="module")
def lexicon() -> Lexicon:
    return load_lexicon(Settings.load().paths.cache)


INFLECTED = [
    "knives", "glasses", "napkins", "mice", "boxes", "dishes", "grabbed", "putting", "picked",
    "lying", "taken", "went", "brought", "bigger", "best", "laptops", "controllers", "stirring",
    "sliced", "cups", "shelves", "batteries", "leaves", "left", "men", "geese", "data",
]  # fmt: skip


@pytest.mark.parametrize("pos", POS_TAGS)
def test_morphy_matches_nltk_on_inflected_and_sampled_forms(
    wn: Any, lexicon: Lexicon, pos: str
) -> None:
    rng = random.Random(7)
    sample = rng.sample(sorted(wn.all_lemma_names(pos=pos)), 300)
    forms = INFLECTED + sample + [w + "s" for w in sample[:100]] + [w + "ing" for w in sample[:50]]
    for form in forms:
        assert lexicon.morphy(form, pos) == wn._morphy(form, pos), (form, pos)


def test_lemma_index_and_version_match(wn: Any, lexicon: Lexicon) -> None:
    assert lexicon.wordnet_version == wn.get_version() == "3.0"
    for pos in POS_TAGS:
        for lemma in ("drill", "spray_bottle", "pick_up", "remote_control", "clean", "quickly"):
            assert lexicon.is_lemma(lemma, pos) == (
                lemma in wn._lemma_pos_offset_map and pos in wn._lemma_pos_offset_map[lemma]
            )


def test_tag_counts_match_nltk_lemma_counts(wn: Any, lexicon: Lexicon) -> None:
    for word, pos in [("drill", "n"), ("drill", "v"), ("take", "v"), ("cup", "n"), ("clean", "a")]:
        expected = sum(
            lem.count() for s in wn.synsets(word, pos) for lem in s.lemmas() if lem.name() == word
        )
        assert lexicon.count(word, pos) == expected


def test_verb_groups_follow_the_seed_synsets(wn: Any, lexicon: Lexicon) -> None:
    from nlmanip_parser_nltk import seeds

    for name in seeds.PICK_AND_PLACE + seeds.TOOL_USE + seeds.DEVICE_USE:
        for lemma in wn.synset(name).lemma_names():
            info = lexicon.verb(lemma)
            assert info is not None and info.groups, lemma
    assert lexicon.verb("put").best() == "pick_and_place"  # type: ignore[union-attr]
    assert lexicon.verb("cut").best() == "tool_use"  # type: ignore[union-attr]
    assert lexicon.verb("turn_on").best() == "device_use"  # type: ignore[union-attr]


def test_noun_kinds_follow_wordnet_hypernyms(wn: Any, lexicon: Lexicon) -> None:
    assert lexicon.noun_kind("screwdriver") == "tool"
    assert lexicon.noun_kind("toaster") == "device"
    assert lexicon.noun_kind("mug") == "container"
    assert lexicon.noun_kind("bread") is None
    hypernyms = {h.name() for h in wn.synset("screwdriver.n.01").closure(lambda s: s.hypernyms())}
    assert "hand_tool.n.01" in hypernyms
