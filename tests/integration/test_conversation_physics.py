"""A conversation's world persists: after "take the spray" the spray is in the hand, and the
next instruction goes on from there — real parser, ICR, OMPL worker and pybullet physics."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from nlmanip.conversation import Conversation
from nlmanip.pipeline import Pipeline

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def pipe() -> Iterator[Pipeline]:
    pipeline = Pipeline()
    yield pipeline
    pipeline.close()


#: The carry after a taken spray drops it on some seeds (issue 18's sweep: 4 of seeds 0-4 on a
#: 2-core EPYC): the test asserts the rate over seeds, not one seed's outcome.
SEEDS = range(5)
SUCCEEDED_AT_LEAST = 4


def test_the_spray_taken_stays_in_hand_and_the_next_instruction_puts_it_down(
    pipe: Pipeline,
) -> None:
    done, one_hand_checked = 0, False
    for seed in SEEDS:
        talk = Conversation(pipe, "tabletop")
        taken = talk.execute("take the spray", seed=seed)
        if taken.exit_status != 0:
            continue
        assert talk.holding == "spray_bottle_1" and talk.robot is not None
        in_hand = talk.robot.in_hand
        assert in_hand is not None and in_hand.grasp.task == "pick"
        # the balanced grip it was lifted with goes on into the next run, finger by finger
        assert {c.finger for c in in_hand.grasp.contacts} <= set(in_hand.grip_shares)
        assert in_hand.grip_shares and all(0.3 <= v <= 1.0 for v in in_hand.grip_shares.values())
        start = taken.simulation.initial_poses["spray_bottle_1"]  # type: ignore[union-attr]
        assert math.dist(in_hand.picked_from.position, start.position) < 1e-6
        # the world keeps the spray where the hand holds it, in the air
        assert talk.scene.get("spray_bottle_1").pose.position[2] > 0.05

        if not one_hand_checked:  # one hand: another object waits, and nothing moves
            one_hand_checked = True
            other = talk.execute("take the drill", seed=seed)
            assert other.exit_status == 3
            assert "still holds spray_bottle_1" in other.error.message  # type: ignore[union-attr]
            assert talk.holding == "spray_bottle_1"

        placed = talk.execute("now put it on the tray", seed=seed)
        assert placed.ground is not None
        assert placed.ground.grounding[0].active == "spray_bottle_1"  # type: ignore[union-attr]
        assert placed.plan is not None, placed.error
        # its first attempt goes on from the hand; after a drop a later one picks it up again
        first = placed.attempts[0].plan
        assert first is not None
        phases = [s.phase for s in first.steps]
        assert phases[0] == "transport" and "approach" not in phases and "grasp" not in phases
        if placed.exit_status != 0:
            continue
        assert placed.simulation is not None and placed.simulation.held is None
        assert talk.holding is None and talk.robot is None  # the arm goes home, the hand empty
        spray = talk.scene.get("spray_bottle_1").pose.position
        tray = talk.scene.get("tray_1").pose.position
        assert math.hypot(spray[0] - tray[0], spray[1] - tray[1]) < 0.2 and spray[2] > tray[2]
        done += 1

        talk.reset()
        assert (
            talk.scene.get("spray_bottle_1").pose.position
            == pipe.scene("tabletop").get("spray_bottle_1").pose.position
        )
    assert one_hand_checked
    assert done >= SUCCEEDED_AT_LEAST, f"{done} of {len(SEEDS)} seeds took and put the spray down"
