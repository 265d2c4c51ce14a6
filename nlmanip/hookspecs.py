"""Every hook a plugin may implement, grouped by when it runs (in the spirit of datasette's).

Hooks are for registering components, provisioning offline data and observing runs — never for
the hot loop: the pipeline calls the chosen component directly. Each hook is documented in
`plugins/README.md` (a test checks that no hook is missing there).

A plugin is any importable module or object with `@hookimpl`-decorated functions, registered in
the `nlmanip` entry-point group::

    [project.entry-points.nlmanip]
    my_parser = "my_package"
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import pluggy

if TYPE_CHECKING:
    from nlmanip.config import Settings
    from nlmanip.errors import NlmanipError
    from nlmanip.registry import ComponentRegistry

PROJECT = "nlmanip"
hookspec = pluggy.HookspecMarker(PROJECT)
hookimpl = pluggy.HookimplMarker(PROJECT)


# --- registration -----------------------------------------------------------------------------


@hookspec
def nlmanip_register_components(registry: ComponentRegistry) -> None:
    """Register this plugin's components, e.g. `registry.add_parser("nltk", NltkParser)`.

    Called once per plugin when a `Pipeline` is created. Raising here disables this plugin only:
    the error is reported as a warning and the other plugins still load.
    """


# --- set-up -----------------------------------------------------------------------------------


@hookspec
def nlmanip_provision(settings: Settings) -> str | None:
    """Build this plugin's offline data (caches, maps) under `settings.paths.cache`.

    Called by `nlmanip setup` (and so by `make setup`). Must be idempotent and quick when the data
    is already there; must not download anything. Returns a one-line report, or None.
    Raise `nlmanip.errors.ResourceMissing` with instructions when a prerequisite is absent.
    """


@hookspec
def nlmanip_prestart(settings: Settings) -> None:
    """Start now what takes long to boot — a planner's worker process — for a command that is
    about to plan with `settings`, before the pipeline is built: it boots while the caller
    imports and parses. Called once, first thing, by `nlmanip plan`; plugin modules are
    imported, their components not yet registered. Return at once; never raise (a failure
    here only loses the head start: the component starts itself when first used).
    """


# --- observing runs ---------------------------------------------------------------------------


@hookspec
def nlmanip_stage_started(run_id: str, stage: str, inputs: dict[str, Any], attempt: int) -> None:
    """A stage of run `run_id` is about to start; `stage` is one of `pipeline.STAGES`.

    `inputs` holds the stage's named inputs (e.g. `{"text": ...}` for `parse`). Observers must not
    mutate them and must return quickly: they run on the pipeline's thread. `attempt` is which
    try of the instruction this is (1, then 2… after a slip: `plan --attempts`); an observer
    may leave it out of its signature.
    """


@hookspec
def nlmanip_stage_finished(
    run_id: str, stage: str, output: Any, elapsed_s: float, attempt: int
) -> None:
    """A stage of run `run_id` finished with `output` (its frozen dataclass) after `elapsed_s`.

    `regions` and `grasp` run inside the motion planner (its worker process, for the built-in
    ones): they are reported once the motion plan is back, with the grasps the plan uses (and
    their areas) and the time the planner spent on grasps, after `motion` itself."""


@hookspec
def nlmanip_stage_failed(run_id: str, stage: str, error: NlmanipError, attempt: int) -> None:
    """A stage of run `run_id` ended with a typed error (what the caller will receive)."""
