"""Checking a stage class against its kind's Protocol, and calling its optional capabilities.

A kind's Protocol (``vcpp.stages.<kind>``) lists what every stage of the kind has: ClassVar
attributes (``name``, ``Options``, ...) and methods; a method decorated ``@optional`` is a
capability a stage may leave out (``Platform.prepare``, ``Sampler.rounds``), and the pipeline
reaches it only through ``capability``. ``check_stage_class`` runs when a stage is registered
eagerly or first imported lazily, so a plugin written for an older shape of the contract is
refused with one line naming the plugin, the stage and what does not match.
"""

from __future__ import annotations

import importlib
import inspect
from typing import Any, Callable

from vcpp.errors import PluginError
from vcpp.kinds import BY_KEY, BY_LABEL

CONTRACT_DOC = "docs/architecture.md"
_OPTIONAL = "__vcpp_optional__"
_WAS = "__vcpp_was__"


def optional(method: Callable) -> Callable:
    """Mark a Protocol method as an optional capability (a stage may leave it out)."""
    setattr(method, _OPTIONAL, True)
    return method


def was(*parameters: str) -> Callable:
    """Mark a Protocol method with the parameters of its former shape, so a stage written for
    it is refused by name even where the count of parameters did not change."""
    def mark(method: Callable) -> Callable:
        setattr(method, _WAS, parameters)
        return method
    return mark


def protocol_of(kind: str) -> type:
    """The Protocol class of ``kind`` (registry key or label)."""
    spec = (BY_KEY.get(kind) or BY_LABEL[kind]).protocol
    module, _, attr = spec.partition(":")
    return getattr(importlib.import_module(module), attr)


def members(protocol: type) -> tuple[list[str], dict[str, Callable]]:
    """(ClassVar attribute names, public methods) a Protocol declares, its bases' included."""
    attrs: list[str] = []
    methods: dict[str, Callable] = {}
    for klass in reversed(protocol.__mro__):
        if klass is object or not getattr(klass, "_is_protocol", False) or klass.__module__ == "typing":
            continue
        attrs += [a for a in vars(klass).get("__annotations__", {}) if a not in attrs]
        methods.update({n: f for n, f in vars(klass).items()
                        if callable(f) and not n.startswith("_") and inspect.isfunction(f)})
    return attrs, methods


def is_optional(method: Callable) -> bool:
    """Whether a Protocol method was marked ``@optional``."""
    return bool(getattr(method, _OPTIONAL, False))


def _positional(fn: Callable) -> tuple[int, int, bool] | None:
    """(required, total, takes *args) positional parameters after ``self``; None if unknown."""
    try:
        params = list(inspect.signature(fn).parameters.values())[1:]
    except (TypeError, ValueError):
        return None
    pos = [p for p in params if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)]
    required = sum(1 for p in pos if p.default is p.empty)
    return required, len(pos), any(p.kind == p.VAR_POSITIONAL for p in params)


def _names(fn: Callable) -> tuple[str, ...]:
    try:
        return tuple(inspect.signature(fn).parameters)[1:]
    except (TypeError, ValueError):
        return ("...",)


def _call_shape(name: str, fn: Callable) -> str:
    return f"{name}({', '.join(_names(fn))})"


def mismatches(cls: type, kind: str) -> list[str]:
    """What ``cls`` lacks or gets wrong against ``kind``'s Protocol (empty: it conforms)."""
    attrs, methods = members(protocol_of(kind))
    problems = [f"no '{a}' attribute" for a in attrs if not hasattr(cls, a)]
    for name, spec in methods.items():
        impl = getattr(cls, name, None)
        if impl is None:
            if not is_optional(spec):
                problems.append(f"no {_call_shape(name, spec)} method")
            continue
        want, have = _positional(spec), _positional(impl)
        if want is None or have is None or have[2]:
            continue
        if have[0] > want[1] or have[1] < want[1] or _names(impl) == getattr(spec, _WAS, None):
            problems.append(f"{_call_shape(name, impl)} where vcpp calls {_call_shape(name, spec)}")
    return problems


def check_stage_class(cls: Any, kind: str, plugin: str) -> None:
    """Refuse ``cls`` (PluginError, one line) unless it has ``name``, ``Options`` and every
    method of ``kind``'s Protocol with the parameters vcpp passes."""
    label = (BY_KEY.get(kind) or BY_LABEL[kind]).label
    qualname = getattr(cls, "__qualname__", repr(cls))
    name = getattr(cls, "name", None)
    if not isinstance(name, str) or not name:
        raise PluginError(f"{plugin}: {label} class {qualname} has no 'name'")
    if not hasattr(cls, "Options"):
        raise PluginError(f"{plugin}: {label} '{name}' has no nested Options class")
    problems = mismatches(cls, kind)
    if problems:
        raise PluginError(f"plugin '{plugin}': {label} '{name}' ({cls.__module__}.{qualname}) does not "
                          f"fit the {label} contract: {'; '.join(problems)} (see vcpp's {CONTRACT_DOC})")


def capability(stage: Any, kind: str, name: str) -> Callable | None:
    """The stage's bound optional method ``name`` (declared ``@optional`` in ``kind``'s
    Protocol), or None when the stage leaves it out."""
    spec = members(protocol_of(kind))[1].get(name)
    if spec is None or not is_optional(spec):
        raise KeyError(f"{name!r} is not an optional capability of {kind}")
    return getattr(stage, name, None)
