"""Our closed-class lexicon: the function words WordNet does not cover, with their tags.

Open-class words (nouns, verbs, adjectives, adverbs) come from WordNet; everything here is a
small fixed list, so no downloaded tagger model is needed. Probabilities are P(tag | word) for
the words that have several readings ("that": determiner, pronoun or relative).
"""

from __future__ import annotations

from types import MappingProxyType

#: Multiword units merged into one token before tagging (NLTK's MWETokenizer, longest match).
MULTIWORD = (
    "on top of",
    "on the top of",
    "at the top of",
    "in front of",
    "in the front of",
    "next to",
    "close to",
    "closer to",
    "near to",
    "nearer to",
    "close by",
    "far from",
    "far away from",
    "away from",
    "inside of",
    "out of",
    "off of",
    "in between",
    "in the middle of",
    "in the center of",
    "in the centre of",
    "at the center of",
    "at the centre of",
    "in to",
    "on to",
    "let go of",
    "let go",
    "in order to",
    "so that",
    "and then",
    "after that",
    "and after that",
    "as well as",
    "a little bit",
    "a little",
    "a bit",
    "a few centimeters",
    "a few centimetres",
    "all the way",
    "each other",
    "one another",
)

#: Stripped before parsing: politeness and hedges carry no manipulation content.
POLITENESS = (
    "please",
    "kindly",
    "could you please",
    "could you",
    "can you please",
    "can you",
    "would you please",
    "would you kindly",
    "would you mind",
    "would you",
    "will you",
    "do you mind",
    "you should",
    "you could",
    "you can",
    "you must",
    "you need to",
    "you have to",
    "i'd like you to",
    "i would like you to",
    "i want you to",
    "i need you to",
    "i'd like to",
    "i would like to",
    "i want to",
    "i need to",
    "go ahead and",
    "try to",
    "make sure to",
    "be so kind as to",
    "robot",
    "hey",
    "ok",
    "okay",
    "now",
    "just",
    "first",
    "also",
    "let's",
)
#: Greetings are understood and reported in `ignored`.
GREETINGS = ("hello", "hi", "thanks", "thank you", "good morning", "good evening")

_DT = {
    w: (("DT", 1.0),)
    for w in ["the", "a", "an", "some", "any", "each", "every", "another", "both", "either"]
}
_POSSESSIVE = {w: (("DT", 1.0),) for w in ["my", "your", "our", "his", "its", "their"]}
_DEMONSTRATIVE = {
    "this": (("DT", 0.7), ("PRP", 0.3)),
    "these": (("DT", 0.7), ("PRP", 0.3)),
    "those": (("DT", 0.7), ("PRP", 0.3)),
    "that": (("WDT", 0.5), ("DT", 0.3), ("PRP", 0.2)),
    "all": (("DT", 0.8), ("PRP", 0.2)),
}
_NUMBERS = [
    "one",
    "two",
    "three",
    "four",
    "five",
    "six",
    "seven",
    "eight",
    "nine",
    "ten",
    "eleven",
    "twelve",
]

_BASE: MappingProxyType[str, tuple[tuple[str, float], ...]] = MappingProxyType(
    {
        **_DT,
        **_POSSESSIVE,
        **_DEMONSTRATIVE,
        "her": (("DT", 0.5), ("REC", 0.5)),
        **{w: (("NUM", 1.0),) for w in _NUMBERS[1:]},
        "one": (("ONE", 0.6), ("NUM", 0.4)),
        "ones": (("ONE", 1.0),),
        "it": (("PRP", 1.0),),
        "them": (("PRP", 0.8), ("REC", 0.2)),
        "they": (("PRP", 1.0),),
        "me": (("REC", 1.0),),
        "us": (("REC", 1.0),),
        "him": (("REC", 1.0),),
        "which": (("WDT", 1.0),),
        "who": (("WDT", 1.0),),
        "is": (("BE", 1.0),),
        "are": (("BE", 1.0),),
        "was": (("BE", 1.0),),
        "were": (("BE", 1.0),),
        "be": (("BE", 1.0),),
        "'s": (("BE", 1.0),),
        "there": (("EX", 0.6), ("HERE", 0.4)),
        "here": (("HERE", 1.0),),
        "and": (("CC", 1.0),),
        "or": (("CC", 1.0),),
        "as_well_as": (("CC", 1.0),),
        "then": (("CCS", 1.0),),
        "and_then": (("CCS", 1.0),),
        "after_that": (("CCS", 1.0),),
        "and_after_that": (("CCS", 1.0),),
        "afterwards": (("CCS", 1.0),),
        "next": (("CCS", 0.6), ("ADJ", 0.4)),
        "finally": (("CCS", 1.0),),
        ",": (("COMMA", 1.0),),
        ";": (("CCS", 1.0),),
        ".": (("END", 1.0),),
        "!": (("END", 1.0),),
        "?": (("END", 1.0),),
        "to": (("P_DIR", 0.6), ("TO", 0.4)),
        "in_order_to": (("TO", 1.0),),
        "so_that": (("WDT", 1.0),),
        "into": (("P_DIR", 1.0),),
        "in_to": (("P_DIR", 1.0),),
        "onto": (("P_DIR", 1.0),),
        "on_to": (("P_DIR", 1.0),),
        "towards": (("P_DIR", 1.0),),
        "toward": (("P_DIR", 1.0),),
        "from": (("P_SRC", 1.0),),
        "out_of": (("P_SRC", 1.0),),
        "off_of": (("P_SRC", 1.0),),
        "off": (("P_SRC", 0.5), ("PRT", 0.5)),
        "with": (("P_WITH", 1.0),),
        "using": (("P_WITH", 1.0),),
        "of": (("P_OF", 1.0),),
        "for": (("P_OTHER", 1.0),),
        "until": (("P_OTHER", 1.0),),
        "about": (("P_OTHER", 1.0),),
        "on": (("P_LOC", 0.8), ("PRT", 0.2)),
        "in": (("P_LOC", 0.85), ("PRT", 0.15)),
        "inside": (("P_LOC", 1.0),),
        "within": (("P_LOC", 1.0),),
        "under": (("P_LOC", 1.0),),
        "underneath": (("P_LOC", 1.0),),
        "beneath": (("P_LOC", 1.0),),
        "below": (("P_LOC", 1.0),),
        "above": (("P_LOC", 1.0),),
        "over": (("P_LOC", 0.8), ("PRT", 0.2)),
        "behind": (("P_LOC", 1.0),),
        "near": (("P_LOC", 1.0),),
        "nearby": (("P_LOC", 1.0),),
        "beside": (("P_LOC", 1.0),),
        "besides": (("P_LOC", 1.0),),
        "by": (("P_LOC", 1.0),),
        "at": (("P_LOC", 1.0),),
        "between": (("P_BETWEEN", 1.0),),
        "in_between": (("P_BETWEEN", 1.0),),
        "among": (("P_LOC", 1.0),),
        "against": (("P_LOC", 1.0),),
        "up": (("PRT", 0.9), ("P_LOC", 0.1)),
        "down": (("PRT", 0.9), ("P_LOC", 0.1)),
        "out": (("PRT", 1.0),),
        "away": (("PRT", 1.0),),
        "back": (("PRT", 0.5), ("SIDE", 0.45), ("N", 0.05)),
        "around": (("PRT", 0.5), ("P_LOC", 0.5)),
        "aside": (("PRT", 1.0),),
        "together": (("PRT", 1.0),),
        "apart": (("PRT", 1.0),),
        "left": (("SIDE", 0.6), ("ADJ", 0.3), ("V_NAV", 0.1)),
        "right": (("SIDE", 0.6), ("ADJ", 0.4)),
        "front": (("SIDE", 0.85), ("N", 0.15)),
        "rear": (("SIDE", 0.6), ("ADJ", 0.4)),
        "top": (("SIDE", 0.6), ("ADJ", 0.3), ("N", 0.1)),
        "bottom": (("SIDE", 0.6), ("ADJ", 0.3), ("N", 0.1)),
        "middle": (("SIDE", 0.7), ("ADJ", 0.2), ("N", 0.1)),
        "center": (("SIDE", 0.8), ("N", 0.2)),
        "centre": (("SIDE", 0.8), ("N", 0.2)),
        "side": (("SIDE_N", 0.7), ("N", 0.3)),
        "part": (("SIDE_N", 0.5), ("N", 0.5)),
        "corner": (("SIDE_N", 0.5), ("N", 0.5)),
        "end": (("SIDE_N", 0.5), ("N", 0.5)),
        "edge": (("SIDE_N", 0.5), ("N", 0.5)),
        "not": (("NEG", 1.0),),
        "don't": (("NEG", 1.0),),
        "never": (("NEG", 1.0),),
        "located": (("PART", 1.0),),
        "placed": (("PART", 0.6), ("ADJ", 0.4)),
        "sitting": (("PART", 1.0),),
        "lying": (("PART", 1.0),),
        "standing": (("PART", 1.0),),
        "resting": (("PART", 1.0),),
        "kept": (("PART", 1.0),),
        "stored": (("PART", 1.0),),
        **{w: (("ADV", 1.0),) for w in ("a_little_bit", "a_little", "a_bit", "a_few_centimeters")},
        "a_few_centimetres": (("ADV", 1.0),),
        "all_the_way": (("ADV", 1.0),),
        "each_other": (("PRP", 1.0),),
        "one_another": (("PRP", 1.0),),
        **{w: (("DIR", 1.0),) for w in ("upwards", "upward", "downwards", "downward")},
        **{w: (("DIR", 1.0),) for w in ("forwards", "forward", "backwards", "backward")},
        "sideways": (("DIR", 1.0),),
        "what": (("WDT", 1.0),),
        "let_go_of": (("V_TAKE", 1.0),),
        "let_go": (("V_TAKE", 1.0),),
    }
)

#: Surface form of a static or directional preposition → canonical relation (None: no relation).
PREPOSITIONS = MappingProxyType(
    {
        "on": "on",
        "onto": "on",
        "on_to": "on",
        "upon": "on",
        "on_top_of": "on",
        "on_the_top_of": "on",
        "at_the_top_of": "on",
        "over": "above",
        "above": "above",
        "in": "inside_of",
        "into": "inside_of",
        "in_to": "inside_of",
        "inside": "inside_of",
        "inside_of": "inside_of",
        "within": "inside_of",
        "under": "under",
        "underneath": "under",
        "beneath": "under",
        "below": "below",
        "behind": "behind",
        "in_front_of": "in_front_of",
        "in_the_front_of": "in_front_of",
        "near": "close_to",
        "nearby": "close_to",
        "near_to": "close_to",
        "nearer_to": "close_to",
        "next_to": "close_to",
        "close_to": "close_to",
        "closer_to": "close_to",
        "close_by": "close_to",
        "beside": "close_to",
        "besides": "close_to",
        "by": "close_to",
        "at": "close_to",
        "against": "close_to",
        "between": "between",
        "among": "close_to",
        "in_between": "between",
        "around": "close_to",
        "far_from": "far_from",
        "far_away_from": "far_from",
        "away_from": "far_from",
        "in_the_middle_of": "on",
        "in_the_center_of": "on",
        "in_the_centre_of": "on",
        "at_the_center_of": "on",
        "at_the_centre_of": "on",
        "to": None,
        "towards": None,
        "toward": None,
        "up": "above",
        "down": "below",
    }
)

#: Source prepositions that say where the object stood: what comes "off" the plate stood on it.
#: "from" and "out of" say no more than where it comes from (out of a drawer, out of a grill).
SOURCE_RELATIONS = MappingProxyType({"off": "on", "off_of": "on"})

#: Prepositions are static (P_LOC) unless listed above ("into": P_DIR, "on": also a particle).
CLOSED = MappingProxyType(
    {
        **{p: (("P_LOC", 1.0),) for p in PREPOSITIONS},
        **_BASE,
    }
)

#: "to the left of", "at the back of": the side noun picks the relation.
SIDES = MappingProxyType(
    {
        "left": "left_of",
        "right": "right_of",
        "front": "in_front_of",
        "back": "behind",
        "rear": "behind",
        "top": "on",
        "bottom": "under",
        "middle": "on",
        "center": "on",
        "centre": "on",
    }
)

#: Nouns of a result phrase, not a goal: "cut the pizza into 4 pieces".
RESULT_NOUNS = frozenset(
    [
        "piece",
        "slice",
        "half",
        "halves",
        "cube",
        "chunk",
        "strip",
        "wedge",
        "quarter",
        "bit",
        "portion",
        "part",
        "segment",
        "round",
        "ring",
        "stick",
    ]
)
#: Units of measure: "5 ml of the solution" is the solution; "to 180 degrees" is no place.
UNIT_NOUNS = frozenset(
    "ml milliliter millilitre l liter litre cl dl gram g mg kg kilogram ounce oz pound lb "
    "pinch dash drop degree minute second hour cm centimeter centimetre mm millimeter inch "
    "meter metre percent".split()
)

#: Locative-alternation verbs: "fill the kettle with water" moves the water into the kettle.
FILL_VERBS = frozenset({"fill", "refill", "load", "stuff", "top up", "fill up"})
#: Direction adverbs by the direction they name.
DIRECTIONS = MappingProxyType(
    {
        "upwards": "up",
        "upward": "up",
        "downwards": "down",
        "downward": "down",
        "forwards": "forward",
        "backwards": "backward",
    }
)
#: Reciprocal pronouns refer to the clause's own active objects ("stack the blocks on top of
#: each other").
RECIPROCALS = frozenset({"each_other", "one_another"})
#: Verbs acting on something that opens: "put the mug in the microwave and close it".
OPENING_VERBS = frozenset({"open", "close", "shut", "lock", "unlock", "open up"})
#: Verbs whose class follows their object: a control or a device is pressed (device use),
#: anything else is moved ("push the button" / "push the box").
PRESSING_VERBS = frozenset({"push", "press", "squeeze", "pull", "hit", "tap", "click", "depress"})
#: Parts one presses or flips, whatever they belong to.
CONTROL_NOUNS = frozenset({"button", "switch", "trigger", "key", "lever", "pedal", "toggle"})
#: Particle verbs that switch a device, beyond those WordNet groups so ("turn on").
SWITCHING_PHRASES = frozenset(
    {"shut off", "shut down", "power on", "power off", "power up", "power down", "start up"}
)
