"""Letting go in physics: an object set down stays as it was put when the hand opens — real
parser, ICR, OMPL worker and pybullet physics."""

from __future__ import annotations

import numpy as np
import pytest

from nlmanip.benchmark.layouts import LayoutGenerator
from nlmanip.benchmark.options import BenchOptions
from nlmanip.benchmark.workload import layouts
from nlmanip.geometry import rotation_matrix
from nlmanip.instruction import tasks_of
from nlmanip.pipeline import Pipeline
from nlmanip.recovery import execute_with_recovery

pytestmark = pytest.mark.slow


def test_a_spray_set_down_on_the_tray_stays_upright_as_the_hand_lets_go() -> None:
    """Layout 3 of the bench's seed 0: the spray comes to the tray in a grasp whose ring
    finger is spread. Swinging that spread back to centre as the hand opened pushed the spray
    sideways (12 N), turned it 48° and tipped it 29°; a hand that lets go keeping its spread
    leaves it standing."""
    pipe = Pipeline()
    try:
        generator = LayoutGenerator.of(pipe.scene("tabletop"), margin_m=BenchOptions().margin_m)
        layout = layouts(generator, 0, 4)[3]
        assert layout.instruction == "put the spray on top of the tray"
        ground = pipe.ground(layout.instruction, layout.scene, seed=layout.seed)
        run = execute_with_recovery(
            pipe, layout.scene, ground, tasks_of(ground), layout.seed, attempts=1
        )
        outcome = run.simulation
        assert outcome is not None and outcome.success, run.attempts[-1].failure
        up = rotation_matrix(outcome.final_poses["spray_bottle_1"].orientation)[:, 2]
        assert np.degrees(np.arccos(np.clip(up[2], -1.0, 1.0))) < 10.0
    finally:
        pipe.close()
