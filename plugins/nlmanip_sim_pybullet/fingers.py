"""Driving a hand's fingers in pybullet: position motors on every joint, coupled joints
following their partner's measured angle, each finger squeezing with its share of effort.

Shared by the executor (the hand on the arm) and the grasp checker (the hand alone), so a
grasp is closed the same way where it is tested and where it is used.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from nlmanip.stages.grasp import Grasp
from nlmanip.stages.hand import HandModel
from nlmanip_sim_pybullet.quiet import pb


class FingerDrive:
    """The fingers of `spec` on `body` in `client` (`joint_index`: joint name → index; a
    finger's joints in `finger_joints`). `targets` holds each finger's actuated targets
    [rad] and `grip` each finger's share of its flexion motors' effort (default 1)."""

    def __init__(
        self,
        client: int,
        body: int,
        spec: HandModel,
        joint_index: Mapping[str, int],
        finger_joints: Mapping[str, list[int]],
        open_q: Mapping[str, tuple[float, ...]],
    ) -> None:
        self.client, self.body, self.spec = client, body, spec
        self.joint_index = joint_index
        self.targets: dict[str, tuple[float, ...]] = dict(open_q)
        self._grip: dict[str, float] = {}
        self._joints = [i for f in spec.fingers for i in finger_joints[f.name]]
        self._partners = sorted(
            {joint_index[j.coupled_to] for f in spec.fingers for j in f.joints if j.coupled_to}
        )
        # goals and efforts as the targets and grip make them, kept until either changes:
        # most steps of a run only move the arm, and rebuilding them was a tenth of a step
        self._command: tuple[list[float], list[tuple[int, int, float]], list[float]] | None = None

    @property
    def grip(self) -> dict[str, float]:
        return self._grip

    @grip.setter
    def grip(self, shares: dict[str, float]) -> None:
        self._grip = shares
        self._command = None

    def set(self, targets: Mapping[str, tuple[float, ...]]) -> None:
        self.targets.update(targets)
        self._command = None
        self.drive()

    def drive(self) -> None:
        """Send every finger motor its goal and effort (once per simulation step: a coupled
        joint follows its partner as it is now)."""
        if self._command is None:
            self._command = self._compose()
        template, coupled, efforts = self._command
        goals = list(template)
        if coupled:
            states = pb.getJointStates(self.body, self._partners, physicsClientId=self.client)
            partner_q = dict(zip(self._partners, (state[0] for state in states), strict=True))
            for slot, partner, ratio in coupled:
                goals[slot] = ratio * partner_q[partner]
        pb.setJointMotorControlArray(
            self.body,
            self._joints,
            pb.POSITION_CONTROL,
            targetPositions=goals,
            forces=efforts,
            physicsClientId=self.client,
        )

    def _compose(self) -> tuple[list[float], list[tuple[int, int, float]], list[float]]:
        """The goals (coupled joints' slots filled at each step), the coupled slots (slot,
        partner joint, ratio) and the efforts the targets and grip ask for now."""
        goals: list[float] = []
        coupled: list[tuple[int, int, float]] = []
        efforts: list[float] = []
        for f in self.spec.fingers:
            actuated = dict(zip((j.name for j in f.actuated), self.targets[f.name], strict=True))
            share = self._grip.get(f.name, 1.0)
            for k, joint in enumerate(f.joints):
                # the base joint only aims the finger (abduction, swivel): full effort
                efforts.append(joint.max_effort * (share if k > 0 else 1.0))
                if joint.coupled_to is None:
                    goals.append(float(actuated[joint.name]))
                else:  # follow the partner's measured angle: the coupling lives here
                    coupled.append((len(goals), self.joint_index[joint.coupled_to], joint.ratio))
                    goals.append(0.0)
        return goals, coupled, efforts

    def measured(self, finger: str) -> tuple[float, ...]:
        f = self.spec.finger(finger)
        return tuple(
            pb.getJointState(self.body, self.joint_index[j.name], physicsClientId=self.client)[0]
            for j in f.actuated
        )


def closing_targets(
    spec: HandModel, grasp: Grasp, overshoot: float, spare: str | None = None
) -> dict[str, tuple[float, ...]]:
    """Finger targets past the grasp's contacts, `overshoot` of open→contact further (the
    motors then saturate on the object); `spare` and fingers without a contact go just to
    the planned configuration."""
    touching = {c.finger for c in grasp.contacts}
    target = {}
    for f in spec.fingers:
        q = np.asarray(grasp.joints[f.name], float)
        if f.name in touching and f.name != spare:
            lo, hi = f.limits()
            q = np.clip(q + overshoot * (q - f.open_q()), lo, hi)
        target[f.name] = tuple(float(v) for v in q)
    return target


def meeting_points(
    grasp: Grasp,
    shape: Mapping[str, tuple[float, ...]],
    open_q: Mapping[str, tuple[float, ...]],
    spare: str | None = None,
) -> dict[str, tuple[float, ...]]:
    """The contact configurations the touching fingers (but `spare`) must meet together
    when they close from `shape`, or {} when `shape` is the open hand. Closing from open,
    every finger meets its contact at the same share of its ramp, `1 / (1 + overshoot)`; from
    a pre-shape, each waits its own distance out, and the nearest touches first and shoves a
    light object lying flat away from the others (a screwdriver rolled off its contacts)."""
    if all(tuple(shape[f]) == tuple(open_q[f]) for f in open_q if f in shape):
        return {}
    touching = {c.finger for c in grasp.contacts} - {spare}
    return {f: tuple(float(v) for v in grasp.joints[f]) for f in touching}


def synchronised(
    start: np.ndarray,
    contact: tuple[float, ...],
    target: tuple[float, ...],
    share: float,
    overshoot: float,
) -> tuple[float, ...]:
    """A finger's target `share` (0..1) of the way through its closing: joint-linear from
    `start` to its `contact` over the first `1 / (1 + overshoot)` of the way, as a finger
    closing from open meets it, then on to `target`."""
    meet = 1.0 / (1.0 + overshoot)
    c, t = np.asarray(contact, float), np.asarray(target, float)
    if share <= meet:
        a = share / meet
        return tuple(float(v) for v in (1 - a) * start + a * c)
    a = (share - meet) / (1.0 - meet)
    return tuple(float(v) for v in (1 - a) * c + a * t)


def ramp_at(
    start: Mapping[str, np.ndarray],
    target: Mapping[str, tuple[float, ...]],
    share: float,
    via: Mapping[str, tuple[float, ...]] | None = None,
    overshoot: float = 0.0,
) -> dict[str, tuple[float, ...]]:
    """Every finger's target `share` (0..1) of the way from `start` to `target`, joint-linear;
    a finger in `via` passes its contact there as every other does (`synchronised`). The
    executor and the grasp checker close a hand with it alike."""
    return {
        f: synchronised(start[f], via[f], target[f], share, overshoot)
        if via and f in via
        else tuple((1 - share) * start[f] + share * np.asarray(target[f]))
        for f in target
    }
