"""The semantic module (paper §3.2): verb frames → clauses C = (action, [object:role], relation).

Roles depend on the action's WordNet group: the object of "put" is moved (active), the object of
"cut" is acted upon (passive) by a tool that may be implicit, the object of "turn on" is the
device itself, and "use X to V Y" is the action V with X active. Pronouns are resolved here, to
the previous clause's objects or to an object introduced by an ignored part ("go to the red
block and pick it up"), and so are objects left unsaid after a clause ("... and turn on").
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from nlmanip.stages.parse import Clause, LocateRelation, ObjectVocabulary
from nlmanip_parser_nltk.closed_class import (
    CONTROL_NOUNS,
    FILL_VERBS,
    OPENING_VERBS,
    PRESSING_VERBS,
    RECIPROCALS,
    RESULT_NOUNS,
    SWITCHING_PHRASES,
    UNIT_NOUNS,
)
from nlmanip_parser_nltk.frames import VerbFrame
from nlmanip_parser_nltk.lexicon import Lexicon
from nlmanip_parser_nltk.phrases import Phrase

_TOOL_KINDS = frozenset({"tool", "device"})
#: A move with a direction and no reference object: the relation to where the object stood.
_RELATIVE_MOVES = {
    "left": "left_of",
    "right": "right_of",
    "forward": "behind",
    "front": "in_front_of",
    "back": "in_front_of",
    "backward": "in_front_of",
}
#: Verbs that name a new place for the object: "move the mug to the left" puts it left of
#: where it stood. A push, slide or sweep ("push the red block to the right") gives the
#: direction of the push, and "rotate it to the left" turns it where it stands: neither has
#: a reference (the shared corpora annotate them so).
_RELOCATING_VERBS = frozenset(
    {"move", "shift", "relocate", "reposition", "place", "put", "set", "position", "carry"}
)


@dataclass
class _Context:
    """What earlier clauses of the sentence offer as antecedents."""

    history: list[tuple[Phrase | None, Phrase | None, str | None]] = field(default_factory=list)
    floating: list[Phrase] = field(default_factory=list)
    #: Every object so far, clauses' and ignored parts' alike, in the order they were said.
    mentioned: list[Phrase] = field(default_factory=list)

    def remember(self, active: Phrase | None, passive: Phrase | None, relation: str | None) -> None:
        self.history.append((active, passive, relation))
        self.mentioned.extend(p for p in (active, passive) if p is not None and p.head)


class ClauseBuilder:
    """Builds contract clauses from verb frames, in order, resolving anaphora as it goes."""

    def __init__(self, lexicon: Lexicon, vocabulary: ObjectVocabulary) -> None:
        self.lexicon = lexicon
        self.vocabulary = vocabulary
        self._ctx = _Context()

    # --- entry points -------------------------------------------------------------------------

    def introduce(self, phrase: Phrase) -> None:
        """An object an ignored part mentions ("there is a cup ..."): a possible antecedent."""
        if phrase.head is not None:
            self._ctx.floating.append(phrase)
            self._ctx.mentioned.append(phrase)

    def group(self, frame: VerbFrame) -> str | None:
        if frame.tag == "V_USE":
            return "use"
        if frame.action in SWITCHING_PHRASES:
            return "device_use"
        if frame.lemma in PRESSING_VERBS and frame.instrument is None and frame.goal is None:
            # a verb's class follows its object: push a box moves it, push a button presses it
            obj = frame.obj
            if obj is not None and (obj.head in CONTROL_NOUNS or self.kind(obj) == "device"):
                return "device_use"
        info = self.lexicon.verb(frame.lemma) or self.lexicon.verb(frame.lemma.split("_")[0])
        return info.best(exclude=("navigation",)) if info else None

    def build(
        self, frame: VerbFrame, fronted: tuple[str | None, Phrase] | None = None
    ) -> list[Clause]:
        """Clauses of one verb phrase; `fronted` is a locating PP before the verb ("in the
        slider grasp the blue block")."""
        obj = frame.obj
        fronts = fronted is not None and fronted[0] is not None
        if fronts and obj is not None and obj.locate is None and obj.pronoun is None:
            assert fronted is not None and fronted[0] is not None
            frame = replace(frame, obj=replace(obj, locate=(fronted[0], fronted[1])))
        group = self.group(frame)
        if group == "use" and frame.purpose is not None:
            return self._use_to(frame)
        objects = frame.obj.conjuncts if frame.obj and frame.obj.conjuncts else (frame.obj,)
        clauses = [self._clause(frame, group, obj) for obj in objects]
        if frame.purpose is not None:
            # "move the light switch to turn on the bulb": the purpose is an action of its own,
            # done after the first.
            clauses.extend(self.build(frame.purpose))
        return clauses

    # --- roles --------------------------------------------------------------------------------

    def _clause(self, frame: VerbFrame, group: str | None, obj: Phrase | None) -> Clause:
        goal = frame.goal
        if goal is not None and _is_quantity(goal[1]):
            goal = None  # "cut the pizza into 4 pieces", "preheat the oven to 180 degrees"
        active: Phrase | None = obj
        passive: Phrase | None = None
        relation = role = None
        implicit = False
        # "pour the milk into the glass", "sweep the block to the left": the object itself moves.
        moves_object = (
            group in ("pick_and_place", None)
            or (goal is not None and frame.goal_directional)
            or frame.direction is not None
        )
        if group == "tool_use" and frame.direction is not None and frame.instrument is None:
            group = "pick_and_place"
        if group == "device_use" and frame.instrument is None:
            pass  # "turn on the tv": the object is the device
        elif frame.instrument is not None:
            active, passive = frame.instrument, obj  # "clean the table with the sponge"
            if group == "pick_and_place" and self.kind(active) in _TOOL_KINDS:
                group = "use"  # "flip the pancake with the spatula": the spatula is used
            if frame.lemma in FILL_VERBS or frame.action in FILL_VERBS:
                role = "goal"  # "fill the kettle with water": the water goes into the kettle
        elif group in ("tool_use", "device_instrument") and not moves_object:
            active, passive, implicit = None, obj, True
        elif group == "use" and goal is not None:
            passive = goal[1]  # "use the spray on the table"
            goal = None
        if goal is not None:
            passive, relation, role = goal[1], goal[0], "goal"
            if active is obj:
                active = _from_source(active, frame.source)
        elif frame.source is not None and passive is None:
            (relation, passive), role = frame.source, "locate"

        said = active  # "clean with it": the pronoun said, before resolution replaces it
        active = self._resolve(active, "active", frame, group, passive)
        if frame.elided and obj is None and frame.instrument is None:
            unsaid = self._elided(group)
            if not implicit:
                active = unsaid
            elif self.kind(unsaid) not in _TOOL_KINDS:
                # "take the mug and wash" washes the mug; after "take the knife and cut", the
                # knife is the tool in hand and what is cut stays unsaid.
                passive = unsaid
        if passive is not None:
            passive = self._resolve(passive, "passive", frame, group, active)
        elif (
            active is not None
            and moves_object
            and frame.direction in _RELATIVE_MOVES
            and frame.lemma in _RELOCATING_VERBS
        ):
            # "move the bottle to the left": from where it stands now (CONTRACT.md)
            passive, relation, role = active, _RELATIVE_MOVES[frame.direction], "goal"
        candidates = self._tool_candidates(frame, passive) if implicit else ()
        if implicit:
            active = self._tool_in_hand()  # "take the knife and cut the bread"
        category = self._category(group, active, candidates)
        self._ctx.remember(active, passive, relation)
        second = _second_reference(relation, passive)
        return Clause(
            action=frame.action,
            category=category,
            active=active.head if active else None,
            active_attributes=active.attributes if active else (),
            passive=passive.head if passive else None,
            passive_attributes=passive.attributes if passive else (),
            relation=relation,
            relation_role=role,
            active_locate=_locate(active),
            passive_2=second.head if second else None,
            passive_2_attributes=second.attributes if second else (),
            implicit_tool=implicit,
            tool_candidates=candidates,
            plural=bool(active and active.plural),
            recipient=frame.recipient,
            direction=frame.direction,
            deictic_goal=frame.deictic,
            anaphor=said.pronoun if said is not None and said is active else None,
        )

    def _use_to(self, frame: VerbFrame) -> list[Clause]:
        """ "use X to V Y": one clause, action V, X active, Y passive (acted upon or goal)."""
        purpose = frame.purpose
        assert purpose is not None
        tool = self._resolve(frame.obj, "active", frame, "use", None)
        inner_group = self.group(purpose)
        passive, relation, role = purpose.obj, None, None
        if purpose.goal is not None:
            passive, relation, role = purpose.goal[1], purpose.goal[0], "goal"
        if passive is not None:
            passive = self._resolve(passive, "passive", purpose, inner_group, tool)
        # A switching purpose ("to turn on the bulb") is device use whatever X is; otherwise X's
        # kind decides, as for a bare "use X".
        category = "device_use" if inner_group == "device_use" else self._category("use", tool, ())
        self._ctx.remember(tool, passive, relation)
        second = _second_reference(relation, passive)
        return [
            Clause(
                action=purpose.action,
                category=category,
                active=tool.head if tool else None,
                active_attributes=tool.attributes if tool else (),
                passive=passive.head if passive else None,
                passive_attributes=passive.attributes if passive else (),
                relation=relation,
                relation_role=role,
                active_locate=_locate(tool),
                passive_2=second.head if second else None,
                passive_2_attributes=second.attributes if second else (),
                plural=bool(tool and tool.plural),
                recipient=purpose.recipient,
                direction=purpose.direction,
            )
        ]

    # --- categories and kinds -----------------------------------------------------------------

    def kind(self, phrase: Phrase | None) -> str | None:
        if phrase is None or phrase.head is None:
            return None
        return self.vocabulary.kind_of(phrase.head, phrase.attributes) or self.lexicon.noun_kind(
            phrase.head
        )

    def _category(
        self, group: str | None, active: Phrase | None, candidates: tuple[str, ...]
    ) -> str:
        if group in ("pick_and_place", None):
            return "pick_and_place"
        if group in ("device_use", "device_instrument"):
            return "device_use"
        kind = self.kind(active)
        if kind == "device":
            return "device_use"
        if kind is None and candidates:
            kinds = {self.vocabulary.kind_of(c.replace("_", " ")) for c in candidates}
            if kinds == {"device"}:
                return "device_use"
        return "tool_use"

    def _tool_candidates(self, frame: VerbFrame, passive: Phrase | None) -> tuple[str, ...]:
        names = self.vocabulary.affordances.get(frame.action, ())
        acted_on = passive.head if passive else None
        return tuple(
            n
            for n in names
            if self.vocabulary.kind_of(n.replace("_", " ")) in _TOOL_KINDS and n != acted_on
        )

    # --- anaphora -----------------------------------------------------------------------------

    def _resolve(
        self,
        phrase: Phrase | None,
        position: str,
        frame: VerbFrame,
        group: str | None,
        other: Phrase | None,
    ) -> Phrase | None:
        if phrase is None or phrase.pronoun is None:
            return phrase
        if phrase.pronoun in RECIPROCALS:
            return phrase.resolved(other, keep_locate=False) if other is not None else phrase
        if phrase.pronoun == "one":
            # "put the red block on the blue one": the nearest noun may be this clause's own.
            if position == "passive" and other is not None and other.head:
                antecedent: Phrase | None = other
            else:
                antecedent = self._last_mentioned()
            return phrase.resolved(antecedent, keep_locate=False) if antecedent else phrase
        if self._ctx.history:
            antecedent = self._from_history(position, frame, group, other)
            return phrase.resolved(antecedent, keep_locate=False) if antecedent else phrase
        if self._ctx.floating:
            # The antecedent's own clause is not reported, so its locating relation comes along.
            return phrase.resolved(self._ctx.floating[-1], keep_locate=True)
        return phrase

    def _from_history(
        self, position: str, frame: VerbFrame, group: str | None, other: Phrase | None
    ) -> Phrase | None:
        last_active, last_passive, last_relation = self._ctx.history[-1]
        candidates = [p for p in (last_active, last_passive) if p is not None and p.head]
        if not candidates:
            return None
        if position == "passive":
            if last_active is not None and (other is None or last_active.head != other.head):
                return last_active
            return last_passive or last_active
        if (
            frame.lemma in OPENING_VERBS
            and last_passive is not None
            and last_relation
            in (
                "inside_of",
                "on",
            )
        ):
            return last_passive  # "put the mug in the microwave and close it"
        if group == "device_use":
            devices = [p for p in candidates if self.kind(p) == "device"]
            artifacts = [p for p in candidates if self.kind(p) is not None]
            if devices or artifacts:
                return (devices or artifacts)[0]
        return last_active or last_passive

    def _elided(self, group: str | None) -> Phrase | None:
        """The object a clause after another leaves unsaid, as a listener supplies it: a device
        verb switches the latest-mentioned device ("place the pan on the stove and turn on":
        the stove), any other verb acts on what the clause before handled ("take the mug and
        put on the tray"), or on what an ignored part went to ("go to the cup and pick up")."""
        if group == "device_use":
            devices = [p for p in self._ctx.mentioned if self.kind(p) == "device"]
            if devices:
                return _unsaid(devices[-1])
        if self._ctx.history:
            last_active, last_passive, _ = self._ctx.history[-1]
            handled = last_active if last_active is not None and last_active.head else last_passive
            return _unsaid(handled) if handled is not None else None
        return _unsaid(self._ctx.floating[-1]) if self._ctx.floating else None

    def _tool_in_hand(self) -> Phrase | None:
        """The previous clause's active object, when it is a tool or device."""
        if not self._ctx.history:
            return None
        last_active = self._ctx.history[-1][0]
        return last_active if self.kind(last_active) in _TOOL_KINDS else None

    def _last_mentioned(self) -> Phrase | None:
        for active, passive, _ in reversed(self._ctx.history):
            for p in (active, passive):
                if p is not None and p.head:
                    return p
        return self._ctx.floating[-1] if self._ctx.floating else None


def _unsaid(antecedent: Phrase) -> Phrase:
    """An elided object: its antecedent without the locating relation it was said with, as for
    a pronoun (CONTRACT.md)."""
    return Phrase(None).resolved(antecedent, keep_locate=False)


def _from_source(active: Phrase | None, source: tuple[str | None, Phrase] | None) -> Phrase | None:
    """ "move the mug from behind the plate to the tray": with a goal taking the clause's own
    relation, a source PP on the same verb says which object is meant, as a locating relation
    of the object would; a locate the object was said with is kept."""
    if active is None or active.locate is not None or source is None or source[0] is None:
        return active
    return replace(active, locate=(source[0], source[1]))


def _is_quantity(phrase: Phrase) -> bool:
    return phrase.head in UNIT_NOUNS or (
        phrase.head in RESULT_NOUNS and (phrase.numeral or phrase.plural)
    )


def _locate(phrase: Phrase | None) -> LocateRelation | None:
    if phrase is None or phrase.locate is None:
        return None
    relation, ref = phrase.locate
    if ref.head is None:
        return None
    second = _second_reference(relation, ref)
    return LocateRelation(
        relation,
        ref.head,
        ref.attributes,
        second.head if second else None,
        second.attributes if second else (),
    )


def _second_reference(relation: str | None, reference: Phrase | None) -> Phrase | None:
    """The second object of "between the plate and the tray" (its phrase's second conjunct)."""
    if relation != "between" or reference is None or len(reference.conjuncts) < 2:
        return None
    return reference.conjuncts[1]
