"""Stopping a run while its physics runs: the simulator sees the request within a few steps,
the result says cancelled (never succeeded), and the next run is normal."""

from __future__ import annotations

import threading
import time

import pytest

from nlmanip.errors import ExecutionCancelled
from nlmanip.pipeline import Pipeline

pytestmark = pytest.mark.slow


def test_cancel_during_physics_stops_the_simulation_and_says_so() -> None:
    pipe = Pipeline()
    try:
        told: list[str] = []
        stopped_at: list[float] = []

        def cancel_soon() -> None:
            time.sleep(0.3)
            stopped_at.append(time.perf_counter())
            pipe.cancel()

        def observe(stage: str, output: object) -> None:
            told.append(stage)
            if stage == "motion":  # the plan is made: physics starts now
                threading.Thread(target=cancel_soon, daemon=True).start()

        result = pipe.execute("put the spray on top of the tray", "tabletop", on_stage=observe)
        returned = time.perf_counter()
        assert isinstance(result.error, ExecutionCancelled), result.error
        assert result.exit_status == 3 and result.simulation is None
        assert "simulate" not in told  # nothing judged
        assert returned - stopped_at[0] < 2.0, "the simulation went on after the request"
        assert result.error.simulated_s < 10.0  # the plan is over 12 s long
        again = pipe.execute("take the spray", "tabletop", seed=1, attempts=1)
        assert again.error is None and again.simulation is not None and again.simulation.success
    finally:
        pipe.close()
