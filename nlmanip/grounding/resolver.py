"""Grounding clauses in a scene: phrases → object ids, then goal poses for goal relations.

Order of evidence for a phrase: name or synonym (contract rule), WordNet, then attributes
(colour, size, side), then a locating relation ("the mug that is behind the plate": candidates
for which the relation holds, the semantic field ranking them). A pronoun keeps the previous
clause's object, or across instructions the session's last handled object. What remains must be
one object: none is a `GroundingError` listing what is there, several an `AmbiguityError`
listing them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from nlmanip.errors import AmbiguityError, GroundingError
from nlmanip.geometry import Pose
from nlmanip.grounding.attributes import narrow
from nlmanip.grounding.goals import at_distance, sample_goals
from nlmanip.grounding.match import closest_word, match_phrase
from nlmanip.objectdb.extents import extent_of, table_extent
from nlmanip.relations import relation_holds
from nlmanip.scene import TABLE_ID, Scene, SceneObject
from nlmanip.stages.ground import GroundedClause, GroundingSession
from nlmanip.stages.parse import Clause
from nlmanip.stages.spatial import (
    GoalPose,
    Placement,
    SemanticField,
    SpatialModel,
    Viewpoint,
    field_of,
    named_references,
)

_RESTING_KINDS = frozenset({"support", "container"})


@dataclass(frozen=True)
class _Phrase:
    head: str
    attributes: tuple[str, ...]
    locate: _Locate | None = None


@dataclass(frozen=True)
class _Locate:
    """ "the one `relation` the `reference`" (and `reference_2`, for between)."""

    relation: str
    reference: _Phrase
    reference_2: _Phrase | None = None


def placement_of(obj: SceneObject) -> Placement:
    """A scene object as the spatial stage sees it: its pose, its cloud's extent, its kind."""
    return Placement(obj.id, obj.pose, extent_of(obj.entry.require_cloud()), obj.entry.kind)


class Grounder:
    """Grounds the clauses of one instruction in `scene`."""

    def __init__(
        self,
        scene: Scene,
        spatial: SpatialModel,
        viewer: Viewpoint | None = None,
        similarity: Callable[[str, str, bool], float] | None = None,
        session: GroundingSession | None = None,
    ) -> None:
        self.scene = scene
        self.spatial = spatial
        self.viewer = viewer or Viewpoint()
        self.similarity = similarity
        self.session = session or GroundingSession()

    # --- placements ---------------------------------------------------------------------------

    def placement(self, object_id: str) -> Placement:
        if object_id == TABLE_ID:
            t = self.scene.table
            top = Pose((t.center[0], t.center[1], t.top_z))
            return Placement(TABLE_ID, top, table_extent(t.size), "support")
        return placement_of(self.scene.get(object_id))

    def placements(self) -> list[Placement]:
        return [self.placement(o.id) for o in self.scene]

    # --- clauses ------------------------------------------------------------------------------

    def ground(self, clauses: tuple[Clause, ...]) -> tuple[GroundedClause | None, ...]:
        out: list[GroundedClause | None] = []
        previous: GroundedClause | None = None
        for clause in clauses:
            grounded = self._clause(clause, previous)
            out.append(grounded)
            previous = grounded or previous
            if grounded is not None and grounded.active is not None:
                self.session.last_handled = grounded.active
        return tuple(out)

    def _clause(self, clause: Clause, previous: GroundedClause | None) -> GroundedClause | None:
        active, how_active = self._active(clause, previous)
        passive = how_passive = None
        relative = clause.direction is not None and clause.passive == clause.active
        if relative and active is not None:
            passive, how_passive = active, "itself"  # "move the mug to the left": from here
        elif clause.passive is not None:
            passive, how_passive = self._resolve(_Phrase(clause.passive, clause.passive_attributes))
        passive_2 = None
        if clause.passive_2 is not None:
            passive_2, _ = self._resolve(_Phrase(clause.passive_2, clause.passive_2_attributes))
        if active is None and passive is None:
            return None
        if active is not None and not relative and active in (passive, passive_2):
            raise GroundingError(
                f"{clause.action} {active} {clause.relation or ''} itself? Name two objects",
                self.scene.ids(),
            )
        if passive_2 is not None and passive_2 == passive:
            raise GroundingError(
                f"between {passive} and itself? Name two different objects",
                self.scene.ids(),
            )
        return GroundedClause(active, passive, how_active, how_passive, passive_2)

    def _active(
        self, clause: Clause, previous: GroundedClause | None
    ) -> tuple[str | None, str | None]:
        if clause.anaphor is not None and clause.anaphor != "one":
            kept = self._antecedent(clause, previous)
            if kept is not None:
                return kept
        if clause.active is None:
            if clause.implicit_tool:
                return self._implicit_tool(clause)
            return None, None
        locate = None
        if clause.active_locate is not None:
            loc = clause.active_locate
            second = None
            if loc.passive_2 is not None:
                second = _Phrase(loc.passive_2, loc.passive_2_attributes)
            locate = _Locate(loc.relation, _Phrase(loc.passive, loc.passive_attributes), second)
        elif clause.relation_role == "locate" and clause.relation and clause.passive:
            # "take the mug from behind the plate": where it is taken from says which mug
            second = None
            if clause.passive_2 is not None:
                second = _Phrase(clause.passive_2, clause.passive_2_attributes)
            where = _Phrase(clause.passive, clause.passive_attributes)
            locate = _Locate(clause.relation, where, second)
        return self._resolve(_Phrase(clause.active, clause.active_attributes, locate))

    def _antecedent(
        self, clause: Clause, previous: GroundedClause | None
    ) -> tuple[str, str] | None:
        if previous is not None:
            for candidate in (previous.active, previous.passive):
                if candidate is None or candidate == TABLE_ID:
                    continue
                if clause.active is None or self._names(candidate, clause.active):
                    return candidate, "anaphor"
        if clause.active is None:
            if (
                self.session.last_handled is not None
                and self.session.last_handled in self.scene.ids()
            ):
                return self.session.last_handled, "session"
            raise GroundingError(
                f"{clause.anaphor!r} refers to nothing yet; say which object, e.g. "
                f"'{clause.action} the {self.scene.objects[0].name.replace('_', ' ')}'",
                self.scene.ids(),
            )
        return None

    def _names(self, object_id: str, head: str) -> bool:
        o = self.scene.get(object_id)
        return any(phrase.split()[-1] == head for phrase in o.entry.phrases())

    def _implicit_tool(self, clause: Clause) -> tuple[str, str]:
        tools = [o for o in self.scene if o.name in clause.tool_candidates]
        if len(tools) == 1:
            return tools[0].id, "implicit_tool"
        if not tools:
            wanted = ", ".join(clause.tool_candidates) or "a tool"
            raise GroundingError(
                f"to {clause.action} this needs {wanted}, and there is none here; "
                f"objects here: {', '.join(self.scene.ids())}",
                self.scene.ids(),
            )
        chosen = self.session.chosen(o.id for o in tools)
        if chosen is not None:
            return chosen, "chosen"
        raise AmbiguityError(
            f"which tool should {clause.action} it — {' or '.join(o.id for o in tools)}?",
            [o.id for o in tools],
        )

    # --- phrases ------------------------------------------------------------------------------

    def _resolve(self, phrase: _Phrase) -> tuple[str, str]:
        match = match_phrase(phrase.head, phrase.attributes, self.scene, self.similarity)
        if match.table:
            return TABLE_ID, "name"
        noun = phrase.head
        if not match.objects:
            meant = closest_word(noun, self.scene)
            guess = f"did you mean {meant}? " if meant else ""
            raise GroundingError(
                f"there is no {' '.join((*phrase.attributes, noun))} here; {guess}"
                f"objects here: {', '.join(self.scene.ids())}",
                self.scene.ids(),
                (noun, meant) if meant else None,
            )
        candidates, used = narrow(match.objects, match.attributes, self.viewer, noun)
        how = "attribute" if used else match.how
        if phrase.locate is not None and len(candidates) >= 1:
            candidates = self._located(candidates, phrase.locate, noun)
            how = "locate"
        if len(candidates) > 1:
            chosen = self.session.chosen(o.id for o in candidates)
            if chosen is not None:
                return chosen, "chosen"
            raise AmbiguityError(self._which(noun, candidates), [o.id for o in candidates])
        return candidates[0].id, how

    def _located(
        self,
        candidates: tuple[SceneObject, ...],
        locate: _Locate,
        noun: str,
    ) -> tuple[SceneObject, ...]:
        relation = locate.relation
        ref_id, _ = self._resolve(locate.reference)
        ref = self.placement(ref_id)
        ref_2 = None
        if locate.reference_2 is not None:
            ref_2 = self.placement(self._resolve(locate.reference_2)[0])
        holding = [
            o
            for o in candidates
            if relation_holds(relation, self.placement(o.id), ref, self.viewer, reference_2=ref_2)
        ]
        if not holding:
            refs = named_references(ref_id, None if ref_2 is None else ref_2.object_id)
            raise GroundingError(
                f"no {noun} is {relation.replace('_', ' ')} {refs}; {noun}s here: "
                f"{', '.join(o.id for o in candidates)}",
                [o.id for o in candidates],
            )
        weights = []
        for o in holding:
            field = field_of(
                self.spatial,
                relation,
                ref,
                self.placement(o.id),
                self.viewer,
                self.scene.table.top_z,
                ref_2,
            )
            weights.append(float(field.weight(self.placement(o.id).center_xy[None, :])[0]))
        order = np.argsort(weights)[::-1]
        best = holding[int(order[0])]
        if len(holding) > 1 and weights[int(order[1])] > 0.8 * weights[int(order[0])]:
            return tuple(holding[int(i)] for i in order[:2])
        return (best,)

    def _which(self, noun: str, candidates: tuple[SceneObject, ...]) -> str:
        def describe(o: SceneObject) -> str:
            return f"the {o.color} one ({o.id})" if o.color else o.id

        return f"which {noun} — {' or '.join(describe(o) for o in candidates)}?"

    # --- goals --------------------------------------------------------------------------------

    def goal_relation(self, clause: Clause, grounded: GroundedClause | None) -> str | None:
        """The relation the active object's goal must satisfy: the clause's, or for a bare
        destination `on` a support or container and `close_to` anything else; None without
        a goal."""
        if grounded is None or grounded.active is None or grounded.passive is None:
            return None
        if clause.relation_role != "goal":
            return None
        if clause.relation:
            return clause.relation
        kind = self.placement(grounded.passive).kind
        return "on" if kind in _RESTING_KINDS else "close_to"

    def goal_field(self, clause: Clause, grounded: GroundedClause | None) -> SemanticField | None:
        """The semantic field the clause's goal is sampled from (None without a goal)."""
        relation = self.goal_relation(clause, grounded)
        if relation is None or grounded is None or grounded.active is None:
            return None
        assert grounded.passive is not None
        reference = self.placement(grounded.passive)
        active = self.placement(grounded.active)
        top = self.scene.table.top_z
        field = field_of(
            self.spatial, relation, reference, active, self.viewer, top, self._second(grounded)
        )
        if clause.distance_m is None:
            return field
        return at_distance(field, reference, self.viewer, clause.distance_m)

    def _second(self, grounded: GroundedClause) -> Placement | None:
        return None if grounded.passive_2 is None else self.placement(grounded.passive_2)

    def goals(
        self, clause: Clause, grounded: GroundedClause | None, rng: np.random.Generator
    ) -> list[GoalPose]:
        """Goal poses of the clause's active object, best first ([] without a goal)."""
        field = self.goal_field(clause, grounded)
        if field is None or grounded is None or grounded.active is None:
            return []
        assert grounded.passive is not None
        reference = self.placement(grounded.passive)
        active = self.placement(grounded.active)
        return sample_goals(
            field, active, reference, self.placements(), self.scene.table, rng, self.scene.reach,
            self.viewer, reference_2=self._second(grounded), distance_m=clause.distance_m,
        )  # fmt: skip
