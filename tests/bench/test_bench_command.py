"""`nlmanip bench`: options checked up front, the report's JSON shape, and a real short run.

Nothing here is asserted on time: timings are measurements and only their types are checked.
"""

from __future__ import annotations

import json
import pickle
import subprocess
import sys

import pytest

from nlmanip.benchmark.executors import _parse_chunk
from nlmanip.benchmark.options import BenchOptionError, BenchOptions, parse_stages
from nlmanip.benchmark.planning import PlanningRun
from nlmanip.benchmark.report import to_json, to_text
from nlmanip.benchmark.runner import BenchReport
from nlmanip.benchmark.stages import TimedCall
from nlmanip.cli import main
from nlmanip.pipeline import Pipeline

NLMANIP = [sys.executable, "-m", "nlmanip"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--layouts", "0"], "give 1 to 10000 layouts, not 0"),
        (["--layouts", "many"], "the number of layouts is a whole number, not 'many'"),
        (["--seed", "-1"], "the seed is zero or positive, not -1"),
        (["--stages", "language,physics"], "unknown stage physics; stages: language,grounding"),
        (["--stages", ","], "unknown stage (none given)"),
        (["--executor", "dask"], "invalid choice: 'dask'"),
    ],
)
def test_a_bad_option_is_exit_2_naming_what_is_allowed(
    args: list[str], message: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["bench", *args])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "nlmanip bench: error:" in err and message in err


def test_ray_missing_is_a_typed_error_saying_how_to_install_it(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # what a machine without the extra has
    assert main(["bench", "--executor", "ray", "--stages", "language"]) == 2
    err = capsys.readouterr().err
    assert "ResourceMissing" in err and "pip install 'nlmanip[ray]'" in err


def test_options_are_checked_in_the_api_too() -> None:
    assert parse_stages("planning, language") == ("language", "planning")
    for bad in (
        {"layouts": 0},
        {"seed": -3},
        {"executor": "dask"},
        {"stages": ("x",)},
        {"executor": "ray", "workers": 0},
        {"workers": 2},  # workers and an address only mean something on Ray
        {"address": "10.0.0.1:6379"},
    ):
        with pytest.raises(BenchOptionError):
            BenchOptions(**bad)  # type: ignore[arg-type]


def _run(
    layout: int, planner: str, planned: bool, planning_s: float | None, **kw: object
) -> PlanningRun:
    return PlanningRun(
        layout,
        "use the drill",
        planner,
        planned,
        "done" if planned else "motion",
        0.01,
        planning_s,
        **kw,
    )  # type: ignore[arg-type]


def test_the_report_compares_planners_and_lists_every_failure_with_its_reason() -> None:
    runs = (
        _run(0, "integrated", True, 1.0, steps=4),
        _run(0, "decoupled", True, 3.0, steps=4),
        _run(1, "integrated", True, 2.0, steps=4),
        _run(1, "decoupled", False, 0.5, exit_status=3, error_type="NoGraspFound",
             error_message="no reachable use grasp"),
    )  # fmt: skip
    options = BenchOptions(layouts=2, stages=("language", "planning"))
    language = (TimedCall("take the spray", 0.002), TimedCall("?", 0.001, "EmptyInput", "empty"))
    data = to_json(BenchReport(options, language=language, planning=runs))
    assert data["medians"]["language_ms"] == pytest.approx(1.5)
    assert data["language"]["errors"] == {"EmptyInput": 1}
    planners = data["planning"]["planners"]
    assert planners["integrated"]["success_rate"] == 1.0
    assert planners["decoupled"]["success_rate"] == 0.5
    assert planners["decoupled"]["errors"] == {"NoGraspFound": 1}
    # all attempts: 1.75 / 1.5; plans found only: 3.0 / 1.5
    assert data["ratios"]["planning_median_decoupled_over_integrated"] == pytest.approx(
        1.75 / 1.5, abs=1e-4
    )
    assert data["ratios"]["found_median_decoupled_over_integrated"] == pytest.approx(2.0)
    assert data["planning"]["failures"] == [
        {"layout": 1, "instruction": "use the drill", "planner": "decoupled", "stage": "motion",
         "exit_status": 3, "type": "NoGraspFound", "message": "no reachable use grasp"}
    ]  # fmt: skip
    assert [(r["layout"], r["planner"], r["planned"]) for r in data["planning"]["runs"]] == [
        (0, "integrated", True), (0, "decoupled", True),
        (1, "integrated", True), (1, "decoupled", False),
    ]  # fmt: skip
    by = data["planning"]["by_instruction"]["use the drill"]
    assert (by["integrated"]["planned"], by["decoupled"]["planned"]) == (2, 1)
    assert planners["decoupled"]["causes"] == {"NoGraspFound": 1}
    assert planners["integrated"]["causes"] == {}
    text = to_text(BenchReport(options, language=language, planning=runs))
    assert "NoGraspFound: no reachable use grasp" in text and "1/2 (50%)" in text
    assert "decoupled    NoGraspFound 1" in text


def test_physics_failures_are_counted_by_their_kind_commonest_first() -> None:
    fell = "dropped: drill_1 fell out of the hand during lift (missed the goal: …)"
    runs = (
        _run(0, "integrated", True, 1.0, physics_success=False, physics_failure=fell),
        _run(1, "integrated", True, 1.0, physics_success=False,
             physics_failure="trigger not pressed: the trigger finger did not press A"),
        _run(2, "integrated", True, 1.0, physics_success=False,
             physics_failure="dropped: drill_1 is not in the hand"),
        _run(3, "integrated", True, 1.0, physics_success=True),
        _run(0, "decoupled", True, 1.0, physics_success=True),
    )  # fmt: skip
    options = BenchOptions(layouts=4, stages=("planning",), physics=True)
    data = to_json(BenchReport(options, planning=runs))
    causes = data["planning"]["planners"]["integrated"]["causes"]
    assert list(causes.items()) == [("dropped", 2), ("trigger not pressed", 1)]
    text = to_text(BenchReport(options, planning=runs))
    assert "integrated   dropped 2, trigger not pressed 1" in text
    assert "decoupled    none" in text
    assert "4/4, 1 ok" in text  # use the drill: all four planned, one executed successfully


def test_grasps_tried_in_physics_are_counted_and_their_time_reported_apart() -> None:
    runs = (
        _run(0, "integrated", True, 3.0, grasp_checks=2, grasp_check_s=2.5),
        _run(1, "integrated", True, 1.0),
        _run(2, "integrated", False, 4.0),  # failed before its checks were reported
        _run(0, "decoupled", True, 0.5, grasp_checks=1, grasp_check_s=0.25),
    )
    options = BenchOptions(layouts=3, stages=("planning",))
    data = to_json(BenchReport(options, planning=runs))
    integrated = data["planning"]["planners"]["integrated"]
    assert integrated["grasp_checks"] == {"tried": 2, "seconds": 2.5}
    assert integrated["planning"]["median_s"] == 3.0
    assert integrated["planning_without_checks"]["median_s"] == 1.0  # 0.5, 1.0 and 4.0
    assert data["medians"]["planning_integrated_without_checks_s"] == 1.0
    assert data["medians"]["planning_decoupled_without_checks_s"] == 0.25
    assert [r["grasp_check_s"] for r in data["planning"]["runs"]] == [2.5, 0.0, 0.0, 0.25]
    text = to_text(BenchReport(options, planning=runs))
    assert "grasps tried in physics / their s" in text


def _number_or_none(value: object) -> bool:
    return value is None or isinstance(value, int | float)


@pytest.mark.slow
def test_a_short_real_run_prints_one_json_object_with_medians_counts_and_ratios() -> None:
    out = subprocess.run(
        [*NLMANIP, "bench", "--json", "--layouts", "2", "--stages", "language,planning"],
        capture_output=True, text=True, timeout=900,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    assert "Traceback" not in out.stderr
    data = json.loads(out.stdout)
    assert set(data) == {
        "options", "medians", "counts", "ratios", "stage_wall_s", "language", "planning"
    }  # fmt: skip
    assert data["options"]["stages"] == ["language", "planning"]
    assert set(data["medians"]) == {
        "language_ms", "planning_integrated_s", "planning_decoupled_s",
        "pipeline_integrated_s", "pipeline_decoupled_s",
        "planning_integrated_without_checks_s", "planning_decoupled_without_checks_s",
    }  # fmt: skip
    assert all(_number_or_none(v) for v in data["medians"].values())
    assert data["counts"]["language_instructions"] >= 200
    assert data["counts"]["planning_layouts"] == 2
    assert data["counts"]["planning_integrated_runs"] == 2
    assert data["counts"]["planning_decoupled_runs"] == 2
    assert set(data["ratios"]) == {
        "planning_median_decoupled_over_integrated", "found_median_decoupled_over_integrated"
    }  # fmt: skip
    assert all(_number_or_none(v) for v in data["ratios"].values())
    planning = data["planning"]
    assert set(planning["planners"]) == {"integrated", "decoupled"}
    for summary in planning["planners"].values():
        assert set(summary) >= {"runs", "planned", "success_rate", "errors", "planning", "found"}
        assert 0.0 <= summary["success_rate"] <= 1.0
        assert set(summary["planning"]) == {"count", "median_s", "p90_s"}
    assert sum(len(v) for v in planning["by_instruction"].values()) == 2 * len(
        planning["by_instruction"]
    )
    assert len(planning["runs"]) == 4
    for failure in planning["failures"]:
        assert failure["type"] and failure["message"] and failure["exit_status"] in (1, 2, 3, 4)


def test_a_ray_task_parses_its_chunk_with_the_drivers_settings(pipeline: Pipeline) -> None:
    """The body of a Ray task, run here: it must work from the pickled settings alone."""
    settings = pickle.loads(pickle.dumps(pipeline.settings))
    assert settings == pipeline.settings
    calls = _parse_chunk(["take the spray", "   "], settings)
    assert [c.label for c in calls] == ["take the spray", "   "]
    assert calls[0].ok and calls[1].error_type == "EmptyInput"


@pytest.mark.slow
def test_a_real_physics_run_counts_first_attempts_final_successes_and_the_real_time_factor() -> (
    None
):
    """`--physics` for real (one layout, both planners): every plan found is executed with
    the observe-and-replan loop, and the contract's counts are there."""
    out = subprocess.run(
        [*NLMANIP, "bench", "--json", "--layouts", "1", "--stages", "planning", "--physics"],
        capture_output=True, text=True, timeout=900,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    counts = data["counts"]
    for planner in ("integrated", "decoupled"):
        for key in ("planning_{}_runs", "planning_{}_planned", "physics_{}_succeeded",
                    "physics_{}_first_attempt_succeeded"):  # fmt: skip
            assert isinstance(counts[key.format(planner)], int), key
        assert (
            counts[f"physics_{planner}_first_attempt_succeeded"]
            <= counts[f"physics_{planner}_succeeded"]
        )
        physics = data["planning"]["planners"][planner]["physics"]
        assert physics["executed"] == counts[f"planning_{planner}_planned"]
        if physics["executed"]:
            assert physics["real_time_factor"] > 0.1
            assert sum(physics["attempts"].values()) == physics["executed"]
    for run in data["planning"]["runs"]:
        if run["planned"]:
            assert run["physics_success"] is not None and run["attempts"] >= 1
            assert run["simulated_s"] > 1.0
