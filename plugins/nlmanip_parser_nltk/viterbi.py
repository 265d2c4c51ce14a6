"""NLTK's Viterbi parser over a tag lattice, indexed so that a parse takes milliseconds.

NLTK's `ViterbiParser` expects lexical productions in the grammar; ours come from the tagger
instead, as a lattice of (position, tag, P(tag | word)) entries seeded straight into the most-
likely-constituents table, so one fixed PCFG serves every sentence. The algorithm is NLTK's —
bottom-up over spans of growing length, keeping the most probable tree per (span, symbol), with
a unary closure — and so are its trees (`ProbabilisticTree`). What changes is bookkeeping, as
NLTK re-matches every production against every split point until nothing changes (≈ 25 ms for
a 13-word instruction; ≈ 3 ms here):

* productions are looked up by their first right-hand symbol among the constituents found at
  the span's start, and a split point is tried only where such a constituent ends;
* productions of two or more symbols combine strictly shorter, already final spans, so they
  are matched once per span; only unary chains iterate to a fixpoint;
* the table is keyed by plain strings, not `Nonterminal`s, whose Python-level `__hash__`
  dominated the profile.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

from nltk.grammar import PCFG
from nltk.parse.viterbi import ViterbiParser
from nltk.tree import ProbabilisticTree

_Rule = tuple[str, tuple[str, ...], float]  # (lhs, rhs, probability)


@dataclass(frozen=True)
class LatticeEntry:
    """A candidate reading of token `index`: preterminal `tag` with probability `prob`."""

    index: int
    tag: str
    prob: float


class _Table:
    """Most likely constituent per (start, end, symbol), indexed by start and by span."""

    def __init__(self) -> None:
        self.best: dict[tuple[int, int, str], ProbabilisticTree] = {}
        self.ends: defaultdict[tuple[int, str], list[int]] = defaultdict(list)
        self.starting: defaultdict[int, set[str]] = defaultdict(set)
        self.ending: defaultdict[int, set[str]] = defaultdict(set)
        self.at_span: defaultdict[tuple[int, int], set[str]] = defaultdict(set)

    def offer(self, start: int, end: int, symbol: str, tree: ProbabilisticTree) -> bool:
        key = (start, end, symbol)
        current = self.best.get(key)
        if current is not None and current.prob() >= tree.prob():
            return False
        if current is None:
            self.ends[start, symbol].append(end)
            self.starting[start].add(symbol)
            self.ending[end].add(symbol)
            self.at_span[start, end].add(symbol)
        self.best[key] = tree
        return True


class LatticeViterbiParser(ViterbiParser):  # type: ignore[misc]
    """`ViterbiParser` over a tag lattice; `parse_lattice` returns the best tree or None."""

    def __init__(self, grammar: PCFG) -> None:
        super().__init__(grammar, trace=0)
        self._start = grammar.start().symbol()
        by_first: defaultdict[str, list[_Rule]] = defaultdict(list)
        unary: defaultdict[str, list[_Rule]] = defaultdict(list)
        for p in grammar.productions():
            rule = (p.lhs().symbol(), tuple(s.symbol() for s in p.rhs()), p.prob())
            (unary if len(rule[1]) == 1 else by_first)[rule[1][0]].append(rule)
        self._by_first = dict(by_first)
        self._unary = dict(unary)

    def parse(self, tokens: Sequence[str]) -> Iterator[ProbabilisticTree]:
        raise TypeError("LatticeViterbiParser parses tag lattices: call parse_lattice()")

    def parse_lattice(
        self, words: Sequence[str], lattice: Sequence[LatticeEntry]
    ) -> ProbabilisticTree | None:
        table = _Table()
        for entry in lattice:
            leaf = ProbabilisticTree(entry.tag, [words[entry.index]], prob=entry.prob)
            table.offer(entry.index, entry.index + 1, entry.tag, leaf)
        n = len(words)
        for length in range(1, n + 1):
            for start in range(n - length + 1):
                self._span(table, start, start + length)
        return table.best.get((0, n, self._start))

    def _span(self, table: _Table, start: int, end: int) -> None:
        ending = table.ending.get(end, set())
        for symbol in tuple(table.starting.get(start, ())):
            for lhs, rhs, prob in self._by_first.get(symbol, ()):
                if rhs[-1] not in ending:
                    continue
                for children in self._match(rhs, start, end, table):
                    p = prob
                    for child in children:
                        p *= child.prob()
                    table.offer(start, end, lhs, ProbabilisticTree(lhs, children, prob=p))
        # Unary closure as a worklist: only a constituent that just improved can improve its
        # parents, so a longer unary chain costs its own links, not another pass over the span.
        agenda = list(table.at_span.get((start, end), ()))
        while agenda:
            symbol = agenda.pop()
            child = table.best[start, end, symbol]
            for lhs, _rhs, prob in self._unary.get(symbol, ()):
                tree = ProbabilisticTree(lhs, [child], prob=prob * child.prob())
                if table.offer(start, end, lhs, tree):
                    agenda.append(lhs)

    def _match(
        self, rhs: tuple[str, ...], start: int, end: int, table: _Table
    ) -> list[list[ProbabilisticTree]]:
        """Every list of table constituents that spells `rhs` and covers [start, end)."""
        if len(rhs) == 1:
            found = table.best.get((start, end, rhs[0]))
            return [[found]] if found is not None else []
        out: list[list[ProbabilisticTree]] = []
        first, rest = rhs[0], rhs[1:]
        if len(rest) == 1:  # binary rules dominate: no recursion for them
            second = rest[0]
            for split in table.ends.get((start, first), ()):
                right = table.best.get((split, end, second))
                if right is not None:
                    out.append([table.best[start, split, first], right])
            return out
        for split in table.ends.get((start, first), ()):
            if split + len(rest) > end:
                continue
            rights = self._match(rest, split, end, table)
            if rights:
                left = table.best[start, split, first]
                out.extend([left, *right] for right in rights)
        return out
