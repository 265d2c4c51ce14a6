"""How many times over a grasp can carry its object's weight — what ε does not say.

The ICR grasp's ε is the radius of the largest wrench ball its contacts resist with unit
normal forces: it knows neither which way gravity pulls nor how hard a finger can press. A
drill held high on its housing had ε 0.05 and swung out of the hand as it rose: its centre of
mass hangs below and beside the contacts, and friction at five fingertips of a few newtons
each could not hold that torque. `carry_margin` is one linear programme: the largest factor
of the weight, pulling at the centre of mass, that contact forces can hold — each force in its
friction cone (a pyramid) with at most what its finger can press there: the joints' motor
efforts through the finger's levers, 4-5 N for fingers reaching out straight to a drill's
housing, not the 7 N a curled thumb presses (with those 7 N, drill picks that swung out of
the hand on the bench layouts counted 1.6-1.9 times their weight, as many as picks that hold).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import linprog

from nlmanip.stages.grasp import Grasp, press_capacity_n
from nlmanip.stages.hand import Hand
from nlmanip.stages.simulate import Inertial

Array = NDArray[np.float64]
#: What a fingertip presses with at full motor effort in the simulator [N].
FINGER_FORCE_N = 7.0
CONE_EDGES = 6
#: A margin above which the weight is certainly carried; the search stops there.
MARGIN_CAP = 10.0


def carry_margin(
    grasp: Grasp,
    inertial: Inertial,
    gravity_object: Array,
    finger_force_n: float = FINGER_FORCE_N,
    hand: Hand | None = None,
) -> float:
    """The largest factor (0..`MARGIN_CAP`) of the weight — mass times `gravity_object`, the
    world's gravity in the object frame [m/s²] — that `grasp`'s contacts can hold at the centre
    of mass, with the object's friction and at most `finger_force_n` [N] per contact; given
    the `hand`, at most what each finger can press there (`Finger.press_capacity_n`)."""
    contacts = grasp.contacts
    if not contacts:
        return 0.0
    limits_n = [
        min(finger_force_n, press_capacity_n(grasp, c, hand) if hand else finger_force_n)
        for c in contacts
    ]
    com = np.asarray(inertial.com_object, float)
    mu = inertial.friction
    columns, owner = [], []
    for i, c in enumerate(contacts):
        n = -np.asarray(c.normal_object, float)  # pressing into the object
        n /= max(float(np.linalg.norm(n)), 1e-12)
        t1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
        t1 /= np.linalg.norm(t1)
        t2 = np.cross(n, t1)
        r = np.asarray(c.position_object, float) - com
        for k in range(CONE_EDGES):
            a = 2 * math.pi * k / CONE_EDGES
            edge = n + mu * (math.cos(a) * t1 + math.sin(a) * t2)  # a unit of normal force
            columns.append(np.concatenate([edge, np.cross(r, edge)]))
            owner.append(i)
    weight = inertial.mass_kg * np.asarray(gravity_object, float)
    # unknowns: the edge weights, then the factor s; contact wrenches + s · weight = 0
    a_eq = np.column_stack([np.array(columns).T, np.concatenate([weight, np.zeros(3)])])
    a_ub = np.zeros((len(contacts), len(columns) + 1))
    for j, i in enumerate(owner):
        a_ub[i, j] = 1.0  # a contact's normal force is the sum of its edges' weights
    cost = np.zeros(len(columns) + 1)
    cost[-1] = -1.0  # maximise s
    bounds = [(0.0, None)] * len(columns) + [(0.0, MARGIN_CAP)]
    result = linprog(
        cost,
        A_ub=a_ub,
        b_ub=np.asarray(limits_n),
        A_eq=a_eq,
        b_eq=np.zeros(6),
        bounds=bounds,
        method="highs",
    )
    return float(result.x[-1]) if result.status == 0 else 0.0
