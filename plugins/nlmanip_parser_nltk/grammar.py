"""The probabilistic grammar G (paper §3.2, Fig. 4), grown from V, N, PP, NP → N PP, SP → NP PP.

Preterminals are the tagger's tags (no lexical productions: see `viterbi.py`). Verbs come in
frames that say how a trailing prepositional phrase attaches, so ambiguity is settled by
preference, not by first match:

* `V_GOAL` (put, place, bring, move): "put the book on the chair" — the PP is the goal.
* `V_TAKE` (take, grasp, pick up): "take the phone on the couch" — the PP says which phone.
* `V_ACT` (cut, clean, open, turn on), `V_USE` (use X to V Y), `V_NAV` (go, wait: ignored).

Weights below are relative within one left-hand side and normalised to probabilities. `NPO`, the
object of a goal verb, rarely takes a locating PP of its own (the PP is its goal), and the object
of a relative clause, `NPS`, takes none ("the laptop that is on the table on the couch" — the
second PP is the goal). A source may carry a locating PP of its own ("from under the pizza").

`VPE` is a verb phrase whose object is left unsaid ("... and turn on", "... and put on the
tray"). Only a clause after another may leave it out, as the earlier clause is what a listener
takes it from; first in a sentence the same words stay what they were (navigation, or a verb
with no object).
"""

from __future__ import annotations

from functools import lru_cache

from nltk.grammar import PCFG, Nonterminal, ProbabilisticProduction

RULES = """
TOP    -> S 8 | S END 2
S      -> CL 55 | CL SEP S 30 | CL S 3 | TOPIC S 1 | CL SEP VPE 3 | CL SEP VPE SEP S 2
TOPIC  -> NP COMMA 1
SEP    -> CC 40 | CCS 25 | COMMA 15 | COMMA CC 5 | COMMA CCS 5 | END 5 | CC CCS 5
CL     -> VP 80 | VPN 10 | EXIST 4 | ADVP VP 3 | VP ADVP 3 | PPL VP 1
EXIST  -> EX BE NP 1
ADVP   -> ADV 9 | ADV ADV 1 | NUM N 1

VP     -> VG NPO GOAL 40 | VG NPO 14 | VG NPO SRC GOAL 4 | VG NPO SRC 4 | VG NPO GOAL SRC 1
VP     -> VG REC NP 6 | VG NPO DIRP 6 | VG NPO HERE 4 | VG NPO PRT 4 | VG NPO PRT GOAL 3
VP     -> VG NPO RES 1 | VG NPO ADVP 1 | VG REC NP GOAL 1 | VG NPO PURP 2 | VG NPO INSTR 2
VP     -> VT NP 45 | VT NP SRC 10 | VT NP PPL 3 | VT NP PPD 8 | VT NP SRC PPD 3 | VT REC NP 8
VP     -> VT NP PRT 10 | VT NP PRT SRC 2 | VT NP PRT PPD 1 | VT NP HERE 2 | VT NP PURP 2
VP     -> VT NP INSTR 2 | VG REC NP SRC 2 | VT REC NP SRC 2
VP     -> VA NP 42 | VA NP INSTR 14 | VA INSTR 8 | VA INSTR NP 1 | VA 1 | VA NP PPD 8
VP     -> VA NP PPL 3 | VA NP PRT 6 | VA NP SRC 2 | VA NP DIRP 5 | VA NP HERE 1 | VA NP PURP 2
VP     -> VU NP 50 | VU NP PURP 35 | VU NP PPL 8
PURP   -> TO VP 1
VPE    -> VA 30 | VG 15 | VG GOAL 40 | VT 10 | VU 5
VPN    -> VN 12 | VN PPD 30 | VN PPL 12 | VN NP 14 | VN PPO 10 | VN HERE 6 | VN ADVP 4
VPN    -> VN PRT 4 | VN PRT PPD 3 | VN SRC 4 | VN PPD PPD 1

VG     -> V_GOAL 85 | V_GOAL PRT 15
VT     -> V_TAKE 85 | V_TAKE PRT 15
VA     -> V_ACT 85 | V_ACT PRT 15
VU     -> V_USE 1
VN     -> V_NAV 1
VANY   -> V_GOAL 1 | V_TAKE 1 | V_ACT 1 | V_NAV 1

NP     -> NPB 55 | NPB PPL 14 | NPB REL 5 | NPB PART PPL 2 | NPB SIDEA 4 | PRP 12 | NP CC NP 4
NPO    -> NPB 65 | NPB PPL 3 | NPB REL 6 | NPB PART PPL 2 | NPB SIDEA 4 | PRP 16 | NPO CC NPO 4
NPS    -> NPB 85 | PRP 10 | NPB SIDEA 5
NPB    -> DT NOM 55 | NOM 22 | DT NUM NOM 3 | NUM NOM 4 | NPB OFP 7 | DT ONE 2 | DT MODS ONE 5
NPB    -> DT NPB 2
NOM    -> N 60 | MODS N 40
MODS   -> MOD 70 | MOD MODS 25 | MOD CC MODS 5
MOD    -> ADJ 50 | N 38 | SIDE 7 | ADV ADJ 5
OFP    -> P_OF NP 1

GOAL   -> PPL 6 | PPD 4
PPL    -> P_LOC NP 80 | SIDEPP 20 | P_BETWEEN NPB CC NPB 3 | P_LOC 1
PPD    -> P_DIR NP 95 | P_DIR REC 5
SRC    -> P_SRC NP 10 | P_SRC PPL 2
INSTR  -> P_WITH NP 1
PPO    -> P_OTHER NP 1
PSIDE  -> P_LOC 55 | P_DIR 45
SIDEPP -> PSIDE DT SIDE P_OF NP 55 | PSIDE DT SIDE SIDE_N P_OF NP 15 | SIDE P_OF NP 10
SIDEPP -> PSIDE SIDE P_OF NP 10 | PSIDE SIDE SIDE_N P_OF NP 5 | DT SIDE P_OF NP 5
SIDEA  -> PSIDE DT SIDE 70 | PSIDE DT SIDE SIDE_N 20 | PSIDE SIDE 10
DIRP   -> P_DIR DT SIDE 60 | P_DIR DT SIDE SIDE_N 15 | P_DIR SIDE 8 | SIDE 8 | DIR 8 | ADVP DIRP 2
REL    -> WDT BE P_LOC NPS 45 | WDT BE SIDEPP 12 | WDT BE PART P_LOC NPS 10 | WDT BE PART SIDEPP 3
RES    -> WDT PRP VANY GOAL 1
"""


def productions(rules: str = RULES) -> list[ProbabilisticProduction]:
    """Parse `RULES` (relative weights per left-hand side) into normalised productions."""
    weighted: dict[str, list[tuple[tuple[str, ...], float]]] = {}
    for line in rules.strip().splitlines():
        if not line.strip():
            continue
        lhs, _, body = line.partition("->")
        for alternative in body.split("|"):
            *symbols, weight = alternative.split()
            weighted.setdefault(lhs.strip(), []).append((tuple(symbols), float(weight)))
    out = []
    for lhs, alternatives in weighted.items():
        total = sum(w for _, w in alternatives)
        for rhs, w in alternatives:
            out.append(
                ProbabilisticProduction(
                    Nonterminal(lhs), [Nonterminal(s) for s in rhs], prob=w / total
                )
            )
    return out


@lru_cache(maxsize=2)
def grammar(start: str = "TOP") -> PCFG:
    """The grammar; `start="NP"` recognises a bare noun phrase (an instruction missing its verb)."""
    return PCFG(Nonterminal(start), productions())


def preterminals() -> frozenset[str]:
    """Symbols that appear only on right-hand sides: the tags the lattice must supply."""
    prods = productions()
    lhs = {p.lhs().symbol() for p in prods}
    return frozenset(s.symbol() for p in prods for s in p.rhs() if s.symbol() not in lhs)
