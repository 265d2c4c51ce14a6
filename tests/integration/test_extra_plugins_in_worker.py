"""A plugin given to `Pipeline(extra_plugins=…)` as a module reaches the motion worker; one
given as a bare object is refused before anything plans, saying what works; the worker's
stderr goes to the log file its errors name."""

from __future__ import annotations

import importlib
import sys
import textwrap
import uuid
from pathlib import Path
from types import SimpleNamespace

import pytest

from nlmanip.errors import NlmanipError
from nlmanip.hookspecs import hookimpl
from nlmanip.pipeline import Pipeline
from nlmanip.registry import ComponentRegistry

pytestmark = pytest.mark.slow

GATED = '''
import sys

from nlmanip.hookspecs import hookimpl


@hookimpl
def nlmanip_register_components(registry):
    icr = registry.component("grasp", "icr")  # the built-in, to wrap

    class GatedIcr(icr):
        """The built-in ICR planner, telling its log each grasp's quality."""

        def plan(self, request):
            grasp = super().plan(request)
            print(f"gated_icr: {request.object} epsilon {grasp.epsilon:.4f}", file=sys.stderr)
            return grasp

    registry.add_grasp_planner("gated_icr", GatedIcr)
'''


def test_a_module_plugin_plans_in_the_worker_and_its_stderr_is_logged(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    # a source of its own each run: the grasp store keys planned grasps by the planner's code,
    # and a grasp read back from an earlier run's store is never planned (nor printed)
    source = textwrap.dedent(GATED) + f"# run {uuid.uuid4().hex}\n"
    (tmp_path / "gated_icr_plugin.py").write_text(source)
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.setenv("PYTHONPATH", str(tmp_path))  # the worker is a fresh interpreter
    module = importlib.import_module("gated_icr_plugin")
    pipe = Pipeline(extra_plugins=[("gated", module)])
    pipe.settings = pipe.settings.with_components(grasp="gated_icr")
    try:
        result = pipe.execute("take the spray", "tabletop", seed=0, attempts=1)
        assert result.error is None, result.error
        assert result.simulation is not None and result.simulation.success
        log = pipe.motion_planner._worker.log_path  # type: ignore[attr-defined]
    finally:
        pipe.close()
        sys.modules.pop("gated_icr_plugin", None)
    assert "gated_icr: spray_bottle epsilon" in log.read_text()


def test_a_plugin_object_the_worker_cannot_import_is_refused_up_front() -> None:
    icr = Pipeline().registry.component("grasp", "icr")

    @hookimpl
    def nlmanip_register_components(registry: ComponentRegistry) -> None:
        registry.add_grasp_planner("inline_icr", icr)

    plugin = SimpleNamespace(nlmanip_register_components=nlmanip_register_components)
    pipe = Pipeline(extra_plugins=[("inline", plugin)])
    pipe.settings = pipe.settings.with_components(grasp="inline_icr")
    assert pipe.plan_grasp("spray_bottle", "pick").epsilon > 0  # in this process it works
    result = pipe.execute("take the spray", "tabletop", attempts=1)
    pipe.close()
    assert isinstance(result.error, NlmanipError)
    assert "worker process" in result.error.message and "module" in result.error.message
    assert result.simulation is None


def test_observers_hear_every_stage_that_runs_once_with_its_attempt() -> None:
    seen: list[tuple[str, str, int]] = []

    class Observer:
        @hookimpl
        def nlmanip_stage_started(self, run_id: str, stage: str, attempt: int) -> None:
            seen.append(("started", stage, attempt))

        @hookimpl
        def nlmanip_stage_finished(self, stage: str, output: object, attempt: int) -> None:
            seen.append(("finished", stage, attempt))
            if stage == "grasp":
                assert output and all(g.epsilon > 0 for g in output)  # type: ignore[attr-defined]

    pipe = Pipeline(extra_plugins=[("observer", Observer())])
    try:
        result = pipe.execute("take the spray", "tabletop", attempts=1)
    finally:
        pipe.close()
    assert result.exit_status == 0
    started = [stage for what, stage, _ in seen if what == "started"]
    assert started == ["parse", "ground", "spatial", "motion", "regions", "grasp", "simulate"]
    assert {attempt for *_, attempt in seen} == {1}
    assert len([s for s in seen if s[0] == "finished"]) == len(started)
