"""Registry[T]: the named stages of one kind that the installed plugins provide.

A stage is registered either eagerly (``register.add(StageClass)``) or lazily by name and import
path (``register.lazy("name", "package.module:StageClass")``); a lazy stage's module is imported
only when the stage is first looked up (``get``/``entry(...).cls``), so listing plugins and stages
costs no heavy imports."""

from __future__ import annotations

import difflib
import importlib
from typing import Generic, Iterable, Iterator, TypeVar

from vcpp.errors import PluginError, UnknownStageError

T = TypeVar("T")


class Entry(Generic[T]):
    """One registered stage: its name, the plugin that provided it, and its class (imported on
    first use when it was registered by import path)."""

    def __init__(self, name: str, plugin: str, kind: str, *, cls: type[T] | None = None,
                 target: str | None = None, help: str | None = None) -> None:
        self.name, self.plugin, self.kind = name, plugin, kind
        self.target = target or f"{cls.__module__}:{cls.__qualname__}"
        self.help = help
        self._cls = cls

    @property
    def loaded(self) -> bool:
        return self._cls is not None

    @property
    def cls(self) -> type[T]:
        """The stage class; imports its module the first time for a lazy entry."""
        if self._cls is None:
            self._cls = self._load()
        return self._cls

    def _load(self) -> type[T]:
        module_name, _, attr = self.target.partition(":")
        try:
            obj = importlib.import_module(module_name)
            for part in attr.split("."):
                obj = getattr(obj, part)
        except Exception as exc:
            raise PluginError(f"{self.kind} '{self.name}' of plugin '{self.plugin}' could not be "
                              f"imported from {self.target}: {type(exc).__name__}: {exc}") from exc
        _check_class(obj, self.kind, self.plugin)
        if obj.name != self.name:
            raise PluginError(f"plugin '{self.plugin}' registered {self.kind} '{self.name}' but "
                              f"{self.target} is named '{obj.name}'")
        return obj

    def __repr__(self) -> str:
        return f"Entry({self.kind} {self.name!r} from {self.plugin}: {self.target})"


def _check_class(cls: object, kind: str, plugin: str) -> None:
    from vcpp.stages.protocol import check_stage_class  # imports the kind's Protocol, on use only

    check_stage_class(cls, kind, plugin)


def did_you_mean(word: str, choices: Iterable[str]) -> str:
    """' (did you mean 'x'?)' for the closest of ``choices``, or '' when none is close."""
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


class Registry(Generic[T]):
    """Stages of one kind by name; duplicates are errors, unknown names list what exists."""

    def __init__(self, kind: str):
        self.kind = kind
        self._entries: dict[str, Entry[T]] = {}
        self._refused: dict[str, str] = {}  # name -> why its class was refused
        self._plugin = "<direct>"

    def add(self, cls: type[T]) -> type[T]:
        """Register a stage class; its ``name`` ClassVar is the name missions use. Refused
        (PluginError) unless it fits its kind's Protocol (vcpp.stages.protocol)."""
        try:
            _check_class(cls, self.kind, self._plugin)
        except PluginError as exc:  # looking the name up later says why it is missing
            name = getattr(cls, "name", None)
            if isinstance(name, str) and name and name not in self._entries:
                self._refused[name] = str(exc)
            raise
        self._put(Entry(cls.name, self._plugin, self.kind, cls=cls, help=getattr(cls, "help", None)))
        return cls

    def lazy(self, name: str, target: str, *, help: str | None = None) -> None:
        """Register the stage ``name`` by import path ``"package.module:Class"``, imported only
        when a mission (or ``vcpp plugins --check``) uses it. ``help`` is the one-line summary
        commands show in ``vcpp --help`` without importing their module."""
        if not isinstance(name, str) or not name:
            raise PluginError(f"{self._plugin}: lazy {self.kind} needs a non-empty name")
        module, sep, attr = target.partition(":")
        if not module or not sep or not attr:
            raise PluginError(f"{self._plugin}: {self.kind} '{name}': import path {target!r} is "
                              "not of the form 'package.module:Class'")
        self._put(Entry(name, self._plugin, self.kind, target=target, help=help))

    def _put(self, entry: Entry[T]) -> None:
        if entry.name in self._entries:
            other = self._entries[entry.name].plugin
            raise PluginError(f"{self.kind} '{entry.name}' is registered twice "
                              f"(by plugin '{other}' and by '{self._plugin}')")
        self._entries[entry.name] = entry

    def get(self, name: str) -> type[T]:
        """The class registered as ``name``, or an error listing the installed names."""
        return self.entry(name).cls

    def entry(self, name: str) -> Entry[T]:
        """The entry for ``name`` (its class not imported yet), or an error naming the closest."""
        try:
            return self._entries[name]
        except KeyError:
            if name in self._refused:
                raise PluginError(self._refused[name]) from None
            known = ", ".join(sorted(self._entries)) or "none"
            raise UnknownStageError(f"no {self.kind} named '{name}' is installed"
                                    f"{did_you_mean(name, self._entries)} (installed: {known})") from None

    def names(self) -> list[str]:
        return sorted(self._entries)

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[Entry[T]]:
        return iter(sorted(self._entries.values(), key=lambda e: e.name))

    def __len__(self) -> int:
        return len(self._entries)

    def _remove(self, name: str) -> None:
        """Internal: the manager withdraws the stages of a plugin whose hook failed."""
        self._entries.pop(name, None)

    def _as_plugin(self, plugin: str) -> "Registry[T]":
        """Internal: the manager sets which plugin is registering before calling its hook."""
        self._plugin = plugin
        return self
