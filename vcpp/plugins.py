"""The plugin manager: loads the ``vcpp`` entry points, fills one registry per stage kind."""

from __future__ import annotations

import os
import sys
import traceback
from dataclasses import dataclass, field
from importlib import metadata
from types import ModuleType
from typing import Any, Iterable

import pluggy

from vcpp import hookspecs
from vcpp.kinds import BY_KEY, KINDS
from vcpp.registry import Registry

GROUP = "vcpp"
DISABLE_ENV = "VCPP_DISABLE_PLUGINS"
TRACE_ENV = "VCPP_TRACE_PLUGINS"


@dataclass
class PluginInfo:
    """One entry point: loaded (with its stages) or failed (with its error); ``failed`` holds
    the stages whose module could not be imported, filled by ``check_plugins``."""

    name: str
    module: str
    distribution: str
    version: str
    error: str | None = None
    stages: dict[str, list[str]] = field(default_factory=dict)
    failed: dict[str, str] = field(default_factory=dict)


@dataclass
class Plugins:
    """The registries of one run, plus what each plugin provided."""

    registries: dict[str, Registry]
    plugins: list[PluginInfo]

    def __getattr__(self, kind: str) -> Registry:
        try:
            return self.__dict__["registries"][kind]
        except KeyError:
            raise AttributeError(kind) from None


def disabled_names() -> set[str]:
    """Entry-point names listed in VCPP_DISABLE_PLUGINS (comma separated; '*' or 'all': every one)."""
    raw = os.environ.get(DISABLE_ENV, "")
    return {n.strip() for n in raw.split(",") if n.strip()}


def load_plugins(extra: Iterable[tuple[str, ModuleType | Any]] = ()) -> Plugins:
    """A fresh manager for this run: entry points (minus disabled ones) plus ``extra`` objects."""
    pm = pluggy.PluginManager(GROUP)
    pm.add_hookspecs(hookspecs)
    if os.environ.get(TRACE_ENV):
        pm.trace.root.setwriter(lambda msg: print(msg, end="", file=sys.stderr))
        pm.enable_tracing()
    infos: list[PluginInfo] = []
    off = disabled_names()
    for ep in sorted(metadata.entry_points(group=GROUP), key=lambda e: e.name):
        if ep.name in off or "*" in off or "all" in off:
            continue
        info = _info(ep)
        infos.append(info)
        try:
            module = ep.load()
            pm.register(module, name=ep.name)
        except Exception as exc:  # a broken plugin must never break vcpp
            info.error = f"{type(exc).__name__}: {exc}"
            if os.environ.get(TRACE_ENV):
                traceback.print_exc()
    for name, obj in extra:
        pm.register(obj, name=name)
        infos.append(PluginInfo(name=name, module=getattr(obj, "__name__", name),
                                distribution="(in process)", version=""))
    pm.check_pending()
    return Plugins(registries=_fill(pm, infos), plugins=infos)


def check_plugins(plugins: Plugins) -> int:
    """Import every registered stage; a stage that fails is recorded in its plugin's ``failed``
    (``"kind/name": error``). Returns the number of failures."""
    by_name = {i.name: i for i in plugins.plugins}
    failures = 0
    for kind, registry in plugins.registries.items():
        for entry in registry:
            try:
                entry.cls
            except Exception as exc:  # report it, never crash the listing
                failures += 1
                info = by_name.get(entry.plugin)
                if info is not None:
                    hint = ""
                    if isinstance(exc.__cause__, ModuleNotFoundError) and info.distribution not in ("?", "(in process)"):
                        hint = f" (a missing dependency: pip install '{info.distribution}[all]')"
                    info.failed[f"{kind}/{entry.name}"] = f"{exc}{hint}"
    return failures


def _fill(pm: pluggy.PluginManager, infos: list[PluginInfo]) -> dict[str, Registry]:
    by_name = {i.name: i for i in infos}
    registries: dict[str, Registry] = {}
    for kind in KINDS:
        registry: Registry = Registry(BY_KEY[kind].label)
        hook = getattr(pm.hook, f"vcpp_register_{kind}")
        for impl in reversed(hook.get_hookimpls()):
            info = by_name.get(impl.plugin_name)
            if info is not None and info.error:
                continue
            before = set(registry.names())
            try:
                impl.function(register=registry._as_plugin(impl.plugin_name))
            except Exception as exc:  # a broken hook disables its plugin, never vcpp
                for name in set(registry.names()) - before:
                    registry._remove(name)
                if info is None:
                    raise
                info.error = f"{type(exc).__name__} in {impl.function.__name__}: {exc}"
                _drop_plugin(registries, info)
                continue
            added = sorted(set(registry.names()) - before)
            if info is not None and added:
                info.stages.setdefault(kind, []).extend(added)
        registry._as_plugin("<direct>")
        registries[kind] = registry
    return registries


def _drop_plugin(registries: dict[str, Registry], info: PluginInfo) -> None:
    """Forget what a plugin registered in earlier hooks once one of its hooks failed."""
    for kind, names in info.stages.items():
        for name in names:
            registries[kind]._remove(name)
    info.stages.clear()


def _info(ep: metadata.EntryPoint) -> PluginInfo:
    dist = getattr(ep, "dist", None)
    return PluginInfo(
        name=ep.name,
        module=ep.value,
        distribution=dist.metadata["Name"] if dist is not None else "?",
        version=dist.version if dist is not None else "?",
    )
