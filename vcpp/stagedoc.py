"""`vcpp stages [KIND [NAME]]`: the installed stages and their options, read from the Options
dataclasses themselves (type, unit, default, allowed values, attribute docstring), so the
listing cannot drift."""

from __future__ import annotations

import inspect

from vcpp.errors import UnknownStageError
from vcpp.kinds import KINDS, words
from vcpp.registry import did_you_mean

SINGULAR = {w: k for w, k in words().items() if w not in KINDS and " " not in w}
"""Kind names as a mission file spells its tables (``[sampler]``, ``[[outputs]]``) or singular."""


def kind_of(word: str) -> str:
    """The registry kind a user means by ``word`` ('solver', 'solvers', '[[outputs]]' ...)."""
    key = word.strip("[]").replace("-", "_").lower()
    if key in KINDS:
        return key
    if key in SINGULAR:
        return SINGULAR[key]
    raise UnknownStageError(f"no stage kind '{word}'{did_you_mean(key, [*KINDS, *SINGULAR])} "
                            f"(kinds: {', '.join(KINDS)})")


MISSION_TABLES = {"camera": "vcpp.model.camera_table:CameraTable", "requirement": "vcpp.model.requirement:Requirement",
                  "origin": "vcpp.model.scene:GeoOrigin"}
"""The mission's own tables (not stages), listed like a stage's options: ``vcpp stages camera``."""


def describe(plugins, kind: str | None = None, name: str | None = None) -> str:
    """Names (and one line each) of all stages, or the full option tables of KIND [NAME], or
    the keys of a mission table of its own ([camera], [requirement], [origin])."""
    if kind is None:
        return "\n".join([_kind_overview(plugins, k) for k in KINDS if len(plugins.registries[k])]
                         + [f"mission tables: {', '.join(MISSION_TABLES)} (vcpp stages camera, ...)"])
    if kind.strip("[]").lower() in MISSION_TABLES and name is None:
        return table_text(kind.strip("[]").lower())
    registry = plugins.registries[kind_of(kind)]
    entries = [registry.entry(name)] if name is not None else list(registry)
    return "\n\n".join(stage_text(e, registry.kind) for e in entries)


def _kind_overview(plugins, kind: str) -> str:
    names = ", ".join(plugins.registries[kind].names())
    return f"{kind}: {names}"


def stage_text(entry, label: str) -> str:
    """A stage's heading, summary, and one line per option (name, type, unit, default, allowed
    values, meaning)."""
    cls = entry.cls
    summary = (inspect.getdoc(cls) or "").split("\n\n")[0].replace("\n", " ")
    lines = [f"{label} '{entry.name}' (plugin {entry.plugin}): {summary}".rstrip(": ")]
    return "\n".join(lines + option_lines(cls.Options))


def table_text(table: str) -> str:
    """A mission table's heading, summary and one line per key, as for a stage's options."""
    import importlib

    module, _, attr = MISSION_TABLES[table].partition(":")
    cls = getattr(importlib.import_module(module), attr)
    summary = (inspect.getdoc(cls) or "").split("\n\n")[0].replace("\n", " ")
    return "\n".join([f"mission table [{table}]: {summary}"] + option_lines(cls))


def option_lines(options: type) -> list[str]:
    """One line per option of a dataclass: name, type, unit, default, allowed values, meaning."""
    from vcpp.options import option_docs  # not for the overview: it imports no stage and no options

    docs = option_docs(options)
    if not docs:
        return ["  (no options)"]
    width = max(len(d.name) for d in docs)
    lines = []
    for d in docs:
        unit = f" [{d.unit}]" if d.unit else ""
        allowed = f", {d.allowed}" if d.allowed else ""
        lines.append(f"  {d.name:<{width}}  {d.type}{unit}, default {d.default}{allowed}"
                     + (f": {d.help}" if d.help else ""))
    return lines
