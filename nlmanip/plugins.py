"""Loading plugins: entry points of the `nlmanip` group, one warning per broken plugin.

Built-in components come through exactly this path (harlequin ships its own adapters the same
way), so `nlmanip plugins` lists them beside third-party ones.
"""

from __future__ import annotations

import os
import sys
import warnings
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Any

import pluggy

from nlmanip import hookspecs

if TYPE_CHECKING:
    from nlmanip.config import Settings
    from nlmanip.registry import ComponentRegistry

ENTRY_POINT_GROUP = "nlmanip"


class PluginLoadWarning(UserWarning):
    """A plugin failed to import or to register; the others still load."""


@dataclass(frozen=True)
class PluginInfo:
    """One loaded plugin: its entry-point name, the module it lives in and its distribution."""

    name: str
    module: str
    distribution: str | None
    version: str | None


def make_plugin_manager(
    extra_plugins: Iterable[tuple[str, Any]] = (), load_entry_points: bool = True
) -> pluggy.PluginManager:
    """A plugin manager with the hookspecs, the installed plugins and `extra_plugins`.

    `extra_plugins` are (name, plugin object) pairs, for tests and scripts that bring a plugin
    without installing it. Misspelt hook names fail here (`check_pending`).
    """
    pm = pluggy.PluginManager(hookspecs.PROJECT)
    pm.add_hookspecs(hookspecs)
    if load_entry_points:
        # this distribution's own plugins first: they keep their names whatever else is installed
        found = sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda e: (not _ours(e), e.name))
        for ep in found:
            if pm.get_plugin(ep.name) is not None:
                taken = _DISTRIBUTIONS.get(ep.name, ("?", ""))[0]
                _warn(
                    f"plugin name {ep.name!r} of distribution {_dist_name(ep)!r} ({ep.value}) "
                    f"is taken by distribution {taken!r}: skipped; rename its entry point"
                )
                continue
            try:
                plugin = ep.load()
                pm.register(plugin, name=ep.name)
            except Exception as exc:  # a broken third-party plugin must not take the others down
                _warn(
                    f"plugin {ep.name!r} ({ep.value}) failed to load: {type(exc).__name__}: {exc}"
                )
                continue
            if ep.dist is not None:
                _DISTRIBUTIONS[ep.name] = (ep.dist.name, ep.dist.version)
            if not pm.get_hookcallers(plugin):
                _warn(
                    f"plugin {ep.name!r} implements no hook (none marked @hookimpl): it registers "
                    f"nothing; imported from {getattr(plugin, '__file__', None) or plugin!r}"
                    " (a folder of that name on sys.path shadows the installed package)"
                )
    for name, plugin in extra_plugins:
        pm.register(plugin, name=name)
    while True:
        try:
            pm.check_pending()
            break
        except pluggy.PluginValidationError as exc:
            _warn(f"plugin {pm.get_name(exc.plugin)!r} implements an unknown hook: {exc}")
            pm.unregister(exc.plugin)
    if os.environ.get("NLMANIP_TRACE_PLUGINS"):
        _enable_tracing(pm)
    return pm


_DISTRIBUTIONS: dict[str, tuple[str, str]] = {}
#: The distribution whose plugins are the built-ins.
BUILTIN_DISTRIBUTION = "nlmanip"


def _dist_name(ep: Any) -> str:
    return ep.dist.name if ep.dist is not None else "?"


def _ours(ep: Any) -> bool:
    return _dist_name(ep) == BUILTIN_DISTRIBUTION


def is_builtin(plugin_name: str) -> bool:
    """The plugin came with this distribution (its components keep their names)."""
    return _DISTRIBUTIONS.get(plugin_name, ("", ""))[0] == BUILTIN_DISTRIBUTION


def plugin_infos(pm: pluggy.PluginManager) -> list[PluginInfo]:
    infos = []
    for name, plugin in sorted(pm.list_name_plugin(), key=lambda np: np[0]):
        dist = _DISTRIBUTIONS.get(name)
        module = getattr(plugin, "__name__", type(plugin).__name__)
        infos.append(PluginInfo(name, module, dist[0] if dist else None, dist[1] if dist else None))
    return infos


def prestart(settings: Settings) -> None:
    """Let the installed plugins start booting what a command planning with `settings` will
    need (`nlmanip_prestart`), before the pipeline — whose imports and registry take most of
    a second — exists. A failing plugin only loses its head start: a warning, never an error."""
    try:
        pm = make_plugin_manager()
    except Exception as exc:  # the pipeline reports a broken plugin set properly
        _warn(f"plugins could not be loaded to start early: {type(exc).__name__}: {exc}")
        return
    for impl in pm.hook.nlmanip_prestart.get_hookimpls():
        try:
            impl.function(settings=settings)
        except Exception as exc:
            _warn(f"plugin {impl.plugin_name!r} failed to start early: {type(exc).__name__}: {exc}")


def fill_registry(pm: pluggy.PluginManager, registry: ComponentRegistry) -> None:
    """Let each plugin register its components; one failing plugin becomes a warning."""
    caller = pm.hook.nlmanip_register_components
    # Called one plugin at a time, past pluggy's monitoring, so traced here.
    trace = bool(os.environ.get("NLMANIP_TRACE_PLUGINS"))
    impls = sorted(
        caller.get_hookimpls(), key=lambda i: (not is_builtin(i.plugin_name), i.plugin_name)
    )
    for impl in impls:
        done = registry.registering_for(impl.plugin_name, is_builtin(impl.plugin_name))
        if trace:
            _trace(f"nlmanip_register_components(registry) → {impl.plugin_name}")
        try:
            impl.function(registry=registry)
        except Exception as exc:
            registry.rollback()
            if trace:
                _trace("nlmanip_register_components raised")
            _warn(
                f"plugin {impl.plugin_name!r} failed to register its components (none of them "
                f"is registered): {type(exc).__name__}: {exc}"
            )
        else:
            if trace:
                _trace("nlmanip_register_components ok")
        finally:
            done()
    for (kind, name), plugins in registry.clashes.items():
        _warn(
            f"{kind} {name!r} is registered by plugins {', '.join(map(repr, plugins))}: refused "
            f"for all of them; uninstall all but one, or have them register different names and "
            f"choose one with NLMANIP_{kind.upper()}=NAME"
        )


def _trace(line: str) -> None:
    print(f"[nlmanip trace] {line}", file=sys.stderr)


def _warn(message: str) -> None:
    warnings.warn(message, PluginLoadWarning, stacklevel=3)


def _enable_tracing(pm: pluggy.PluginManager) -> None:
    def before(hook_name: str, hook_impls: Sequence[Any], kwargs: Mapping[str, Any]) -> None:
        names = ", ".join(i.plugin_name for i in hook_impls) or "no plugin implements it"
        stage = f"[{kwargs['stage']}]" if "stage" in kwargs else ""  # which stage it is about
        _trace(f"{hook_name}{stage}({', '.join(kwargs)}) → {names}")

    def after(
        outcome: Any, hook_name: str, hook_impls: Sequence[Any], kwargs: Mapping[str, Any]
    ) -> None:
        status = "raised" if outcome.exception is not None else "ok"
        stage = f"[{kwargs['stage']}]" if "stage" in kwargs else ""
        _trace(f"{hook_name}{stage} {status}")

    pm.add_hookcall_monitoring(before, after)
