"""While physics runs, the run tells its watcher how far it is: each phase as it begins, and
the simulated time within it, so a card can show a bar instead of nothing for 10–30 s."""

from __future__ import annotations

from collections.abc import Callable

import pytest

from nlmanip.border import takes
from nlmanip.pipeline import Pipeline
from nlmanip.stages.simulate import PhysicsProgress

pytestmark = pytest.mark.slow


def test_physics_reports_each_phase_in_order_with_its_simulated_time() -> None:
    pipe = Pipeline()
    try:
        told: list[PhysicsProgress] = []

        def watch(stage: str, output: object) -> None:
            if stage == "physics":
                assert isinstance(output, PhysicsProgress)
                told.append(output)

        result = pipe.execute("take the spray", "tabletop", seed=1, attempts=1, on_stage=watch)
        assert result.error is None and result.plan is not None and result.simulation is not None
        planned = [s.phase for s in result.plan.steps]
        begun = [p.phase for p in told if p.phase_number]
        assert list(dict.fromkeys(begun)) == planned  # every phase, in the plan's order
        numbers = [p.phase_number for p in told]
        during = numbers[numbers.index(1) : len(numbers) - numbers[::-1].index(len(planned))]
        assert during == sorted(during), "phases went back"
        assert numbers[0] == 0 and numbers[-1] == 0  # the world settles before and after
        times = [p.simulated_s for p in told]
        assert times == sorted(times) and times[-1] == pytest.approx(result.simulation.simulated_s)
        assert len(told) >= 10 * times[-1] * 0.8  # about every 0.1 s simulated
        # the estimate a bar is drawn against is near what the run took
        assert told[-1].expected_s == pytest.approx(times[-1], rel=0.3)
        assert all(0.0 <= p.fraction <= 1.0 for p in told)
    finally:
        pipe.close()


def test_a_simulator_written_before_progress_existed_is_not_given_it() -> None:
    def old(world: object, plan: object, start: object = None, should_stop: object = None) -> None:
        """The `Simulator.execute` of the interface before `progress`."""

    def new(world: object, plan: object, start: object = None, progress: object = None) -> None:
        """One that takes it."""

    def open_ended(world: object, plan: object, **options: object) -> None:
        """One that takes anything by name."""

    methods: tuple[Callable[..., None], ...] = (old, new, open_ended)
    assert [takes(m, "progress") for m in methods] == [False, True, True]
