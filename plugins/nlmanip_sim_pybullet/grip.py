"""How hard each finger squeezes: grip forces that cancel out on the object.

Four fingers on one side of a bottle and the thumb on the other, all at full motor effort,
push it towards the thumb with three fingers' worth of force: standing on the table it tips
over in the hand before the lift begins. A grasp controller squeezes with internal forces —
the contact normal forces whose net force and torque on the object are zero (the grasp
matrix's null space), here also carrying the object's weight. `grip_shares` finds the
non-negative normal forces closest to that and scales each finger's motor effort by its
share; the finger pushing hardest keeps full effort.
The executor does so for picks (`pick_grip`) while the fingers close; for the lift it keeps
the balance only where its friction can stop the object pivoting in the hand (`lift_grip`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import nnls

from nlmanip.geometry import rotation_matrix
from nlmanip.stages.grasp import Grasp
from nlmanip_sim_pybullet.world import PybulletWorld

Array = NDArray[np.float64]
#: No contact finger squeezes with less than this share of its motor effort: a finger the
#: balance would leave slack is still the contact the grasp's force closure counts on.
MIN_SHARE = 0.3
#: About what a fingertip presses with at full motor effort in the simulator [N] (the
#: thumb measured 6.1-6.8 N on the bottle).
FINGER_FORCE_N = 7.0
#: The balanced grip is used only where its friction holds this many times the weight; a
#: heavier object (the drill, 0.8 kg) hangs on every finger's full effort instead — balanced,
#: it dropped on every seed tried.
WEIGHT_MARGIN = 3.0
#: Lifted, the balanced grip must resist a torque of the weight at this lever arm [m], by this
#: margin, about the line through its two hardest-pressing contacts: a mug held level — the
#: thumb low on one side, the fingers one above the other on the other — has its slack upper
#: fingers as the only brake about that line, and pivoted out of the hand on every seed.
PIVOT_LEVER_M = 0.05
PIVOT_MARGIN = 1.2
#: Weight of "the forces add up to half of full effort per finger" against "they cancel".
TOTAL_WEIGHT = 0.1


def grip_shares(
    grasp: Grasp,
    fingers: tuple[str, ...],
    weight_object_n: Array | None = None,
    com_object: Array | None = None,
    friction: float = 1.0,
) -> dict[str, float]:
    """Each of `fingers`' share (MIN_SHARE..1) of its motor effort; fingers of `fingers` with
    no contact in `grasp` get 1 (they are not squeezing anything). Given the object's weight
    (a force [N] in the object frame) and centre of mass, the forces carry the weight too;
    where the balanced grip's friction (coefficient `friction`) would hold less than
    `WEIGHT_MARGIN` times the weight, every finger keeps full effort."""
    contacts = [c for c in grasp.contacts if c.finger in fingers]
    shares = dict.fromkeys(fingers, 1.0)
    if len(contacts) < 2:
        return shares
    p = np.array([c.position_object for c in contacts], float)
    inward = -np.array([c.normal_object for c in contacts], float)
    centre = p.mean(axis=0) if com_object is None else np.asarray(com_object, float)
    weight = np.zeros(3) if weight_object_n is None else np.asarray(weight_object_n, float)
    scale = max(float(np.linalg.norm(p - centre, axis=1).max()), 1e-3)
    # the grasp matrix for pure normal forces [N]: net force, and net torque about the
    # centre of mass in force units; the weight pulls at the centre of mass (no torque)
    g = np.vstack([inward.T, np.cross(p - centre, inward).T / scale])
    k = len(contacts)
    a = np.vstack([g, np.full((1, k), TOTAL_WEIGHT)])
    b = np.concatenate([-weight, np.zeros(3), [TOTAL_WEIGHT * 0.5 * k * FINGER_FORCE_N]])
    forces, _ = nnls(a, b)
    if forces.max() <= 0:
        return shares
    balanced = {
        c.finger: max(MIN_SHARE, float(f))
        for c, f in zip(contacts, forces / forces.max(), strict=True)
    }
    holds_n = friction * FINGER_FORCE_N * sum(balanced.values())
    if holds_n < WEIGHT_MARGIN * float(np.linalg.norm(weight)):
        return shares
    return shares | balanced


def pick_grip(world: PybulletWorld, grasp: Grasp, object_id: str) -> dict[str, float]:
    """The fingers' shares of effort for `grasp` on `object_id` in `world` (`grip_shares`),
    carrying the object's weight as it stands now; none (full effort) for a use grasp: with
    the trigger finger left free for the press, the rest must hold the device as firmly as
    they can."""
    if grasp.task != "pick":
        return {}
    inertial = world.inertial(object_id)
    rotation = rotation_matrix(world.object_pose(object_id).orientation)
    weight = rotation.T @ np.array([0.0, 0.0, -inertial.gravity_m_s2 * inertial.mass_kg])
    fingers = tuple(f.name for f in world.hand.spec.fingers)
    com = np.asarray(inertial.com_object, float)
    return grip_shares(grasp, fingers, weight, com, inertial.friction)


def resists_pivot(
    grasp: Grasp, shares: dict[str, float], weight_n: float, friction: float = 1.0
) -> bool:
    """Whether the grip `shares` on `grasp` brakes a pivot about the line through its two
    hardest-pressing contacts: each other contact's friction (share of `FINGER_FORCE_N` times
    `friction`) at its distance from that line against the weight `weight_n` [N] at
    `PIVOT_LEVER_M`, with `PIVOT_MARGIN`."""
    contacts = sorted(
        (c for c in grasp.contacts if c.finger in shares), key=lambda c: -shares[c.finger]
    )
    if len(contacts) < 3:
        return True  # two contacts: there is no other finger to brake with, nor to firm up
    a = np.asarray(contacts[0].position_object, float)
    axis = np.asarray(contacts[1].position_object, float) - a
    length = float(np.linalg.norm(axis))
    if length < 1e-6:
        return True
    axis /= length
    brake = 0.0
    for c in contacts[2:]:
        r = np.asarray(c.position_object, float) - a
        brake += (
            friction
            * FINGER_FORCE_N
            * shares[c.finger]
            * float(np.linalg.norm(r - axis * (r @ axis)))
        )
    return brake >= PIVOT_MARGIN * weight_n * PIVOT_LEVER_M


def lift_grip(
    world: PybulletWorld, grasp: Grasp, object_id: str, shares: dict[str, float]
) -> dict[str, float]:
    """The grip to lift `object_id` with: the balanced `shares` it closed with where they
    resist a pivot (`resists_pivot`), else full effort (none)."""
    inertial = world.inertial(object_id)
    weight_n = inertial.gravity_m_s2 * inertial.mass_kg
    return shares if resists_pivot(grasp, shares, weight_n, inertial.friction) else {}
