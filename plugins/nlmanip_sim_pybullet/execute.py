"""Executing a motion plan in pybullet physics, and measuring what happened.

The arm follows each phase's trajectory under position control at the Panda's torque limits.
Fingers close by ramping their targets past the contact configuration so the motors saturate
on the object (0.5/0.4/0.3 N·m, base to tip; in a pick each finger's flexion scaled to a
grip whose forces cancel out, see `grip`), the coupled distal joint following its partner's
measured angle (pybullet ignores `mimic`); they open by ramping from where they are. Nothing
welds the object to the hand: it is held by friction or not at all. Contacts are watched all
along (`contacts`) — a finger on an area the task forbids is recorded, the trigger finger's
force on A is integrated — and at the end the world settles and the end states are checked.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from numpy.typing import NDArray

from nlmanip.errors import ExecutionCancelled
from nlmanip.geometry import Pose
from nlmanip.stages.grasp import Grasp
from nlmanip.stages.motion import MotionPlan, MotionStep
from nlmanip.stages.simulate import (
    InHand,
    PhysicsProgress,
    ProgressReport,
    RobotState,
    SimulationOutcome,
)
from nlmanip_sim_pybullet.contacts import ContactWatch
from nlmanip_sim_pybullet.fingers import (
    FingerDrive,
    closing_targets,
    meeting_points,
    ramp_at,
)
from nlmanip_sim_pybullet.grip import lift_grip, pick_grip
from nlmanip_sim_pybullet.quiet import pb
from nlmanip_sim_pybullet.world import SOLVER_ITERATIONS, TIME_STEP_S, PybulletWorld

Array = NDArray[np.float64]
ARM_FORCES_NM = (87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0)
ARM_GAIN = 0.3
CLOSE_S = 0.6
OPEN_S = 0.4
#: Hold still this long after a trajectory, and let the world settle at the start and end [s].
TAIL_S = 0.15
SETTLE_S = 0.4
#: How far past the contact configuration the closing targets go, as a share of open→contact:
#: a use grasp holds the device with all it has (the drill dropped on 5 of 5 seeds at 0.3);
#: a pick squeezes with balanced shares, and a finger that meets its contact a little off
#: where planned, closing on far past it, tips a light object over in the hand (the kitchen
#: glass, 8°, into the thumb's link on every seed at 0.6, upright on every one at 0.3).
OVERSHOOT = 0.6
PICK_OVERSHOOT = 0.3
PRESS_OVERSHOOT = 1.2
#: Solver iterations while the robot touches nothing (`world.SOLVER_ITERATIONS` otherwise).
FREE_SOLVER_ITERATIONS = 20
#: A request to stop is looked for every this many simulation steps (0.05 s simulated).
STOP_EVERY = 12
#: Contacts are looked at every this many simulation steps.
WATCH_EVERY = 4
#: A watcher is told how far the run is every this many simulation steps (0.1 s simulated).
REPORT_EVERY = 24


def execute(
    world: PybulletWorld,
    plan: MotionPlan,
    start: RobotState | None = None,
    should_stop: Callable[[], bool] | None = None,
    progress: ProgressReport | None = None,
) -> SimulationOutcome:
    runner = _Runner(world, plan, start, should_stop, progress)
    return runner.run()


class _Runner:
    def __init__(
        self,
        world: PybulletWorld,
        plan: MotionPlan,
        start: RobotState | None,
        should_stop: Callable[[], bool] | None = None,
        progress: ProgressReport | None = None,
    ) -> None:
        self.world, self.plan, self.start = world, plan, start
        self.should_stop = should_stop
        self.progress = progress
        self._phase = ("settling", 0)  # what `progress` is told the run is doing
        self._expected_s = expected_s(plan)
        #: what the hand held when this run began (the last run left it there)
        self.in_hand = start.in_hand if start is not None else None
        self.c = world.client
        self.contacts = ContactWatch(world)
        self.pressing = False
        self._ticks = 0
        self._iterations = 0  # the first tick sets the solver
        self.fingers = FingerDrive(
            world.client,
            world.robot,
            world.hand.spec,
            world.joint_index,
            world.finger_joints,
            world.open_hand(),
        )
        self.time_s = 0.0
        #: the phase by whose end an object carried in it had left the hand
        self.dropped: dict[str, str] = {}

    # --- the run -----------------------------------------------------------------------------

    def run(self) -> SimulationOutcome:
        w = self.world
        first = self.plan.steps[0].trajectory.waypoints_rad[0] if self.plan.steps else None
        if self.start is not None:
            first = np.asarray(self.start.arm_q_rad, float)
        in_hand = self.in_hand
        # a run going on in the world the last one left (the set-down after the look) is not
        # put back there, nor settled again: teleporting the fingers and the object stops
        # them dead, and on paper seeds 2 and 18 of "put the drill to the right of the spray"
        # the drill then dropped in the transport or tipped over as it was set down
        going_on = first is not None and in_hand is not None and self._left_as(first, in_hand)
        if first is not None and not going_on:
            w.reset_robot(np.asarray(first), in_hand.hand_q_rad if in_hand else None)
        if in_hand is not None:
            # as the last run left it: the object where the hand held it, the fingers
            # squeezing as they were, so friction alone carries it on
            if not going_on:
                hand = w.hand_pose(np.asarray(first))
                w.place_object(in_hand.object_id, hand.compose(in_hand.object_in_hand))
            # the grip it was carried with, not one computed afresh for an object standing
            # on the table: a lift may have firmed it up to full effort (`lift_grip`)
            self.fingers.grip = dict(in_hand.grip_shares)
            self.fingers.set(in_hand.finger_targets_rad)
        self._hold_arm(np.asarray(first) if first is not None else w.kinematics.current())
        if not going_on:  # it settled as the last run ended
            self._simulate(SETTLE_S, None)
        w.rest(keep_awake=(in_hand.object_id,) if in_hand is not None else ())
        initial = {oid: w.object_pose(oid) for oid in w.bodies}
        for number, step in enumerate(self.plan.steps, 1):
            self._phase = (step.phase, number)
            self._report()
            self._step(step)
        self._phase = ("settling", 0)
        self._simulate(SETTLE_S, None)
        self._report()
        final = {oid: w.object_pose(oid) for oid in w.bodies}
        held = self.held()
        return SimulationOutcome(
            success=False,  # the caller checks the end states against the tasks
            failure=None,
            initial_poses=initial,
            final_poses=final,
            held=held,
            trigger_pressed=self.contacts.seen.pressed,
            tool_at_target=None,
            forbidden_contacts=tuple(self.contacts.seen.forbidden),
            simulated_s=self.time_s,
            details={"touching_support": self.touching_support(held), "dropped_in": self.dropped},
            robot_end=self.robot_end(held, initial),
        )

    def _left_as(self, q_arm: Array, in_hand: InHand) -> bool:
        """Whether the world stands as `q_arm` and `in_hand` say: the arm there and the object
        where the hand holds it, to a micrometre (the last run measured them here)."""
        w = self.world
        if not np.allclose(w.kinematics.current(), q_arm, rtol=0.0, atol=1e-9):
            return False
        held = w.kinematics.measured().compose(in_hand.object_in_hand)
        now = w.object_pose(in_hand.object_id)
        return bool(np.allclose(now.position, held.position, rtol=0.0, atol=1e-6))

    def _step(self, step: MotionStep) -> None:
        traj = step.trajectory
        if step.phase == "lift" and self.fingers.grip and step.grasp is not None:
            # balanced while the fingers close on a standing object, then as firm as the
            # lift needs: a grip that cannot stop the object pivoting goes to full effort
            assert step.object_id is not None
            self.fingers.grip = lift_grip(self.world, step.grasp, step.object_id, self.fingers.grip)
            self.fingers.drive()
        if step.hand == "close" and step.grasp is not None:
            self._follow(traj.waypoints_rad, traj.times_s, step)
            overshoot = PICK_OVERSHOOT if step.grasp.task == "pick" else OVERSHOOT
            self._close(step, overshoot, CLOSE_S)
        elif step.hand == "press" and step.grasp is not None:
            self._press(step, traj.duration_s)
        elif step.hand == "release":
            self._follow(traj.waypoints_rad, traj.times_s, step)
            self._open(OPEN_S, step)
        else:
            if step.hand == "open":
                self.fingers.set(dict(step.hand_q or self.world.open_hand()))
            self._follow(traj.waypoints_rad, traj.times_s, step)
        oid = step.object_id
        carried = step.hand == "hold" and oid is not None and oid not in self.dropped
        if carried and oid is not None and not self.contacts.in_hand(oid):
            # the end state then says where it landed; this says why it is there
            self.dropped[oid] = step.phase

    # --- arm -----------------------------------------------------------------------------

    def _follow(self, waypoints: Array, times: Array, step: MotionStep) -> None:
        if len(times) == 0:
            return
        duration = float(times[-1])
        steps = int(np.ceil(duration / TIME_STEP_S))
        t = np.minimum(np.arange(steps + 1) * TIME_STEP_S, duration)
        path = np.stack([np.interp(t, times, column) for column in waypoints.T], axis=1)
        for q in path:
            self._hold_arm(q)
            self._tick(step)
        end = waypoints[-1]
        self._hold_arm(end)
        self._simulate(TAIL_S, step)

    def _hold_arm(self, q: Array) -> None:
        pb.setJointMotorControlArray(
            self.world.robot,
            self.world.arm,
            pb.POSITION_CONTROL,
            targetPositions=list(q),
            forces=list(ARM_FORCES_NM),
            positionGains=[ARM_GAIN] * len(q),
            physicsClientId=self.c,
        )

    # --- fingers -------------------------------------------------------------------------

    def _close(self, step: MotionStep, overshoot: float, ramp_s: float) -> None:
        """Fingers to past their contacts. On a device the trigger finger waits until the
        others hold the body — as a person does — then only touches A: reaching for the
        trigger first tips the object out of the planned grasp."""
        assert step.grasp is not None
        labels = {c.finger: c.label for c in step.grasp.contacts}
        trigger = self.world.hand.spec.trigger_finger
        last = trigger if step.grasp.task == "use" and labels.get(trigger) == "A" else None
        assert step.object_id is not None
        self.fingers.grip = pick_grip(self.world, step.grasp, step.object_id)
        target = closing_targets(self.world.hand.spec, step.grasp, overshoot, spare=last)
        via = meeting_points(step.grasp, self.fingers.targets, self.world.open_hand(), last)
        if last is not None:
            holding = {n: v for n, v in target.items() if n != last}
            self._ramp(holding, ramp_s, step, via, overshoot)
            self._simulate(TAIL_S, step)
            self._ramp({last: target[last]}, ramp_s / 2, step)
        else:
            self._ramp(target, ramp_s, step, via, overshoot)
        self._simulate(TAIL_S, step)

    def _press(self, step: MotionStep, hold_s: float) -> None:
        assert step.grasp is not None
        trigger = self.world.hand.spec.trigger_finger
        f = self.world.hand.spec.finger(trigger)
        q = np.asarray(step.grasp.joints[trigger], float)
        lo, hi = f.limits()
        pressed = dict(self.fingers.targets)
        pressed[trigger] = tuple(
            float(v) for v in np.clip(q + PRESS_OVERSHOOT * (q - f.open_q()), lo, hi)
        )
        self.pressing = True
        self._ramp(pressed, 0.2, step)
        self._simulate(max(hold_s, 0.4), step)
        self.pressing = False

    def _open(self, ramp_s: float, step: MotionStep) -> None:
        """Let go: fingers to the release step's shape (fully open when it has none)."""
        self.fingers.grip = {}
        self._ramp(dict(step.hand_q or self.world.open_hand()), ramp_s, step)

    def _ramp(
        self,
        target: Mapping[str, tuple[float, ...]],
        ramp_s: float,
        step: MotionStep | None,
        via: Mapping[str, tuple[float, ...]] | None = None,
        overshoot: float = 0.0,
    ) -> None:
        """Finger targets from where the fingers are to `target`, joint-linear over `ramp_s`;
        a finger in `via` passes its contact there at the same moment as every other
        (`synchronised`)."""
        start = {f: np.asarray(self.fingers.measured(f)) for f in target}
        n = max(1, int(ramp_s / TIME_STEP_S))
        for k in range(1, n + 1):
            a = k / n
            self.fingers.set(ramp_at(start, target, a, via, overshoot))
            self._tick(step)

    # --- time and contacts -------------------------------------------------------------------

    def _simulate(self, seconds: float, step: MotionStep | None) -> None:
        for _ in range(int(seconds / TIME_STEP_S)):
            self._tick(step)

    def _tick(self, step: MotionStep | None) -> None:
        self.fingers.drive()
        # friction grasps need the full solver; an arm touching nothing converges in a few
        # iterations, and most of a run is free motion
        touching = bool(pb.getContactPoints(bodyA=self.world.robot, physicsClientId=self.c))
        iterations = SOLVER_ITERATIONS if touching else FREE_SOLVER_ITERATIONS
        if iterations != self._iterations:
            pb.setPhysicsEngineParameter(numSolverIterations=iterations, physicsClientId=self.c)
            self._iterations = iterations
        pb.stepSimulation(physicsClientId=self.c)
        self.time_s += TIME_STEP_S
        self._ticks += 1
        if self.should_stop is not None and self._ticks % STOP_EVERY == 0 and self.should_stop():
            raise ExecutionCancelled(self.time_s)
        if self._ticks % REPORT_EVERY == 0:
            self._report()
        if step is not None and step.object_id is not None and self._ticks % WATCH_EVERY == 0:
            self.contacts.look(step, self.pressing, WATCH_EVERY * TIME_STEP_S)

    def _report(self) -> None:
        if self.progress is None:
            return
        phase, number = self._phase
        self.progress(
            PhysicsProgress(phase, number, len(self.plan.steps), self.time_s, self._expected_s)
        )

    # --- the end -------------------------------------------------------------------------------

    def held(self) -> str | None:
        """The object two or more parts of the hand touch (a finger and the thumb, say)."""
        return next((oid for oid in self.world.bodies if self.contacts.in_hand(oid)), None)

    def robot_end(self, oid: str | None, initial: Mapping[str, Pose]) -> RobotState:
        """The arm as it ends and `oid`, the object still in the hand, measured, for the next
        run."""
        w = self.world
        q = w.kinematics.current()
        grasp = self._grasp_of(oid) if oid is not None else None
        if oid is None or grasp is None:
            return RobotState(tuple(float(v) for v in q))
        before = self.in_hand
        picked_from = before.picked_from if before and before.object_id == oid else initial[oid]
        in_hand = InHand(
            object_id=oid,
            grasp=grasp,
            object_in_hand=w.kinematics.measured().inverse().compose(w.object_pose(oid)),
            hand_q_rad={f.name: self.fingers.measured(f.name) for f in w.hand.spec.fingers},
            finger_targets_rad=dict(self.fingers.targets),
            grip_shares=dict(self.fingers.grip),
            picked_from=picked_from,
        )
        return RobotState(tuple(float(v) for v in q), in_hand)

    def _grasp_of(self, object_id: str) -> Grasp | None:
        """The grasp the hand last took `object_id` with (in this run or the one before)."""
        for step in reversed(self.plan.steps):
            if step.object_id == object_id and step.grasp is not None:
                return step.grasp
        before = self.in_hand
        return before.grasp if before is not None and before.object_id == object_id else None

    def touching_support(self, held: str | None) -> bool:
        """Whether the held object (`held()`'s answer) still rests on something."""
        return held is not None and self._supported(self.world.bodies[held])

    def _supported(self, body: int) -> bool:
        w = self.world
        others = [w.table] + [b for b in w.bodies.values() if b != body]
        return any(pb.getContactPoints(body, o, physicsClientId=self.c) for o in others)


def object_pose(world: PybulletWorld, object_id: str) -> Pose:
    return world.object_pose(object_id)


def expected_s(plan: MotionPlan) -> float:
    """About how long [s, simulated] `_Runner` takes over `plan`: its trajectories, the holds
    after them, the fingers' ramps and the settling at both ends (a watcher's estimate)."""
    total = 2 * SETTLE_S
    for step in plan.steps:
        moving = step.trajectory.duration_s
        if step.hand == "press":
            total += 0.2 + max(moving, 0.4)
            continue
        total += moving + TAIL_S
        if step.hand == "close":
            total += 1.5 * CLOSE_S + 2 * TAIL_S
        elif step.hand == "release":
            total += OPEN_S
    return total
