"""`NltkParser`: tokenise, tag, parse with the PCFG, read clauses off the tree."""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from dataclasses import replace

from nltk.tree import Tree

from nlmanip.errors import NoActionFound, ParseError, UnknownVerb
from nlmanip.stages.parse import Clause, Parser, ParserContext, ParseResult
from nlmanip_parser_nltk.clauses import ClauseBuilder
from nlmanip_parser_nltk.closed_class import CLOSED
from nlmanip_parser_nltk.frames import read_frame
from nlmanip_parser_nltk.grammar import grammar
from nlmanip_parser_nltk.lexicon import load_lexicon
from nlmanip_parser_nltk.phrases import Node, PhraseReader, to_nodes
from nlmanip_parser_nltk.prefaces import REQUEST_VERBS, Prefaces, take_prefaces
from nlmanip_parser_nltk.tagger import Reading, Tagger
from nlmanip_parser_nltk.tokens import Tokenised, tokenise
from nlmanip_parser_nltk.viterbi import LatticeViterbiParser

#: Unparseable sentences are retried with one token left out, up to this length.
_RECOVERY_MAX_TOKENS = 25


class NltkParser(Parser):
    """NLTK PCFG parser with a WordNet lexicon (the paper's language module)."""

    def __init__(self, context: ParserContext) -> None:
        super().__init__(context)
        self.lexicon = load_lexicon(context.cache_dir)
        self.tagger = Tagger(self.lexicon)
        self._viterbi = LatticeViterbiParser(grammar())
        self._noun_phrase = LatticeViterbiParser(grammar("NP"))

    def parse(self, text: str) -> ParseResult:
        if not isinstance(text, str):
            raise ParseError(f"an instruction must be text, not {type(text).__name__}")
        tokenised, said = take_prefaces(
            tokenise(text, self.context.max_tokens), self._is_action_verb, CLOSED
        )
        words = [t.text for t in tokenised.tokens]
        readings = self.tagger.readings(words)
        _refuse_negation(words, readings)
        tree, kept = self._best_tree(words, readings)
        reader = PhraseReader([words[i] for i in kept], [readings[i] for i in kept])
        clauses, ignored = self._interpret(to_nodes(tree), reader, tokenised, kept, said)
        for clause in clauses:
            self._refuse_unknown_verb(clause.action)
        return ParseResult(
            text=text,
            clauses=tuple(clauses),
            ignored=tuple([*tokenised.greetings, *ignored]),
            tree=_flat(tree),
            tokens=tuple(words),
        )

    def _is_action_verb(self, word: str) -> bool:
        """A verb that can start a command: WordNet's, or one of the closed class's."""
        tags = CLOSED.get(word, ())
        if tags:
            return any(tag.startswith("V_") for tag, _ in tags)
        return bool(self.lexicon.morphy(word, "v"))

    def _refuse_unknown_verb(self, action: str) -> None:
        """An action word WordNet knows in no part of speech and our closed class not at all
        is one nobody taught the parser ("asdf", "tkae"): refused with close verbs, never a
        pick. A noun used as a verb ("pipette 5 ml …") is English, and keeps the category
        its instrument gives it."""
        word = action.split(" ")[0]
        lex = self.lexicon
        if word in CLOSED or any(lex.morphy(word, pos) for pos in ("v", "n", "a", "r")):
            return
        raise UnknownVerb(word, lex.close_verbs(word))

    def noun_similarity(self, word: str, other: str, artifact: bool = True) -> float:
        from nlmanip_parser_nltk.taxonomy import load_taxonomy

        return load_taxonomy(self.context.cache_dir).similarity(word, other, artifact)

    def _best_tree(self, words: list[str], readings: list[list[Reading]]) -> tuple[Tree, list[int]]:
        kept = list(range(len(words)))
        tree = self._viterbi.parse_lattice(words, Tagger.lattice(readings))
        if tree is not None:
            return tree, kept
        lattice = Tagger.lattice(readings)
        if not any(r.tag.startswith("V_") for rs in readings for r in rs) or (
            self._noun_phrase.parse_lattice(words, lattice) is not None
        ):
            raise NoActionFound(
                f"no action verb in {' '.join(words)!r}; say what to do, "
                "e.g. 'take the mug' or 'put the bottle on the tray'"
            )
        best: tuple[float, Tree, list[int]] | None = None
        if len(words) <= _RECOVERY_MAX_TOKENS:
            for skip in range(len(words)):
                sub = [i for i in kept if i != skip]
                candidate = self._viterbi.parse_lattice(
                    [words[i] for i in sub], Tagger.lattice([readings[i] for i in sub])
                )
                if candidate is not None and (best is None or candidate.prob() > best[0]):
                    best = (candidate.prob(), candidate, sub)
        if best is None:
            raise ParseError(
                f"could not understand {' '.join(words)!r}; instructions look like "
                "'take the red mug that is behind the plate and put it on the tray'"
            )
        return best[1], best[2]

    def _interpret(
        self,
        root: Node,
        reader: PhraseReader,
        tokenised: Tokenised,
        kept: Sequence[int],
        said: Prefaces,
    ) -> tuple[list[Clause], list[str]]:
        builder = ClauseBuilder(self.lexicon, self.context.vocabulary)
        clauses: list[Clause] = []
        ignored: list[str] = []
        for cl in _clause_nodes(root):
            if cl.label == "TOPIC":  # "the cup on the table, give it to me"
                builder.introduce(reader.phrase(cl.children[0]))
                continue
            body = (
                cl
                if cl.label == "VPE"
                else next(c for c in cl.children if c.label not in ("ADVP", "PPL"))
            )
            if body.label in ("VP", "VPE"):
                fronted = cl.child("PPL")
                frame = read_frame(body, reader, self.lexicon, elided=body.label == "VPE")
                built = builder.build(frame, reader.relation(fronted) if fronted else None)
                first, last = frame.span
                clauses.extend(_with_prefaces(c, said, kept[first], kept[last]) for c in built)
                continue
            first, last = body.span()
            ignored.append(tokenised.quote(kept[first], kept[last]))
            for np in _mentioned(body):
                builder.introduce(reader.phrase(np))
        return clauses, ignored


def _with_prefaces(clause: Clause, said: Prefaces, first: int, last: int) -> Clause:
    """A request's speaker as the recipient where none is said ("I need the drill" → me), a
    distance said within the clause's words as its `distance_m` where it has a goal, and an
    amount as its `quantity`."""
    if said.requester and clause.recipient is None and clause.action in REQUEST_VERBS:
        clause = replace(clause, recipient=said.requester)
    for d in said.distances:
        if first <= d.before <= last + 1 and clause.relation_role == "goal":
            clause = replace(clause, distance_m=round(d.metres, 4))
    for a in said.amounts:
        if first <= a.before <= last + 1 and clause.quantity is None:
            clause = replace(clause, quantity=a.said)
    return clause


def _clause_nodes(node: Node) -> Iterator[Node]:
    """Clauses (and topic phrases) in sentence order; a `VPE` is a clause whose object is
    left unsaid, only ever after another clause."""
    if node.label in ("CL", "VPE", "TOPIC"):
        yield node
        return
    for child in node.children:
        if child.label in ("S", "CL", "VPE", "TOPIC"):
            yield from _clause_nodes(child)


def _mentioned(node: Node) -> Iterator[Node]:
    """Noun phrases an ignored part mentions: "go towards [the red block in the drawer]"."""
    for child in node.children:
        if child.label == "NP":
            yield child
        elif child.label in ("PPD", "PPL", "PPO", "SRC"):
            yield from (c for c in child.children if c.label == "NP")


def _refuse_negation(words: Sequence[str], readings: Sequence[Sequence[Reading]]) -> None:
    for word, rs in zip(words, readings, strict=True):
        if any(r.tag == "NEG" for r in rs):
            raise ParseError(
                f"negated instructions ({word!r}) are not supported; "
                "say what to do instead, e.g. 'put the knife on the tray'"
            )


def _flat(tree: Tree) -> str:
    def render(t: Tree | str) -> str:
        if isinstance(t, str):
            return t
        return f"({t.label()} {' '.join(render(c) for c in t)})"

    return render(tree)
