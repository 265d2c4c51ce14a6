"""How the executor closes the hand: every finger on its contact at one moment, then the
squeeze — from open and from a pre-shape alike (real pybullet world, commands recorded)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from nlmanip_sim_pybullet.execute import CLOSE_S, OVERSHOOT, _Runner

from nlmanip.errors import NoGraspFound
from nlmanip.geometry import Pose
from nlmanip.pipeline import Pipeline
from nlmanip.stages.grasp import Grasp, SupportPlane
from nlmanip.stages.motion import MotionPlan, MotionStep, Trajectory


@pytest.fixture(scope="module")
def knife_grasp(pipeline: Pipeline) -> Grasp:
    """A use grasp of the knife lying flat that needs a pre-shape to get down to it."""
    plane = SupportPlane.under(Pose((0.5, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0)), 0.0)
    for x, y in [(0.3, 0.0), (-0.3, 0.0), (0.3, -0.1), (-0.3, -0.1), (0.48, -0.21)]:
        down = np.array([[x, y, -0.9]]) / np.linalg.norm([x, y, -0.9])
        try:
            g = pipeline.plan_grasp("knife", "use", approach_object=down, support=plane)
        except NoGraspFound:  # some directions give none: try the next
            continue
        if g.approach_joints:
            return g
    raise AssertionError("no pre-shaped knife grasp")


def commands(pipeline: Pipeline, grasp: Grasp, start: dict[str, tuple[float, ...]]) -> list[Any]:
    """The finger targets the executor sends, tick by tick, closing `grasp` from `start`."""
    world = pipeline.world("kitchen")
    try:
        runner = _Runner(world, MotionPlan((), "test", 0.0), None)
        world.set_hand(start)  # type: ignore[attr-defined]
        runner._set_fingers(start)
        sent: list[dict[str, tuple[float, ...]]] = []
        record = runner._set_fingers

        def spy(targets: Any) -> None:
            record(targets)
            sent.append(dict(runner.finger_targets))

        runner._set_fingers = spy  # type: ignore[method-assign]
        q = np.zeros((2, 7))
        step = MotionStep("grasp", Trajectory(q, np.array([0.0, 0.1])), "close", 0, None, grasp)
        runner._close(step, OVERSHOOT, CLOSE_S)
        return sent
    finally:
        world.close()


def first_at(sent: list[Any], finger: str, q: tuple[float, ...]) -> int:
    return next(k for k, s in enumerate(sent) if np.allclose(s[finger], q, atol=1e-9))


@pytest.mark.parametrize("start", ["pre-shape", "open"])
def test_every_touching_finger_is_sent_to_its_contact_at_the_same_tick(
    pipeline: Pipeline, knife_grasp: Grasp, start: str
) -> None:
    """From a pre-shape the fingers start at different distances from their contacts; sent
    straight to the squeeze, the nearest pushed alone and shoved a light knife round."""
    hand = pipeline.hand(knife_grasp.hand)
    opened = {f.name: tuple(float(v) for v in f.open_q()) for f in hand.spec.fingers}
    begin = dict(knife_grasp.approach_joints) if start == "pre-shape" else opened
    sent = commands(pipeline, knife_grasp, begin)
    touching = [c.finger for c in knife_grasp.contacts]
    ticks = {f: first_at(sent, f, tuple(knife_grasp.joints[f])) for f in touching}
    assert len(set(ticks.values())) == 1, ticks
    # and then on past the contact: the squeeze
    for f in touching:
        contact = np.asarray(knife_grasp.joints[f])
        opened_q = hand.spec.finger(f).open_q()
        assert np.dot(np.asarray(sent[-1][f]) - contact, contact - opened_q) > 0, f
