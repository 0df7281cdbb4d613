"""What every stage shares: a name, an Options dataclass, the stages it uses, and the run context."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Mapping, Protocol

import numpy as np

from vcpp.options import Options
from vcpp.progress import Progress


@dataclass(frozen=True)
class Uses:
    """Another stage a stage calls, declared in its ``uses`` ClassVar so the pipeline resolves it
    when the mission loads (a misspelt name fails before any stage runs) and hands the instance
    over through ``StageContext.stage``.

    kind     : registry key of the stage used ("solvers")
    option   : the option naming it (a name, a tuple of names, or None for none), or
    name     : a fixed name, when no option names it
    optional : a fixed name that is not installed is left out (``ctx.has_stage`` is False)
               instead of refusing the mission
    """

    kind: str
    option: str | None = None
    name: str | None = None
    optional: bool = False

    def names(self, options: Any) -> tuple[str, ...]:
        """The stage names this declaration selects under ``options``."""
        if self.option is None:
            return (self.name,) if self.name else ()
        value = getattr(options, self.option)
        if value is None:
            return ()
        return (value,) if isinstance(value, str) else tuple(value)


@dataclass(frozen=True, kw_only=True)
class StageContext:
    """Handed to every stage call: where relative paths start, randomness, progress reporting,
    and the instances of the stages the run's stages declared in ``uses`` (by kind and name)."""

    mission_dir: Path
    rng: np.random.Generator
    progress: Progress = field(default_factory=Progress.quiet)
    stages: Mapping[tuple[str, str], Any] = field(default_factory=dict)

    def stage(self, kind: str, name: str) -> Any:
        """The instance of the ``kind`` stage ``name`` the pipeline resolved for this run."""
        try:
            return self.stages[(kind, name)]
        except KeyError:
            from vcpp.errors import StageError

            raise StageError(f"{kind} '{name}' was not resolved for this run: a stage must declare "
                             f"the stages it calls in its 'uses' (vcpp.stages.Uses)") from None

    def has_stage(self, kind: str, name: str) -> bool:
        """Whether the stage ``name`` of ``kind`` was resolved for this run (an optional use)."""
        return (kind, name) in self.stages

    def resolve(self, path: str | Path) -> Path:
        """A path from the mission file, relative to the mission file's folder."""
        p = Path(path).expanduser()
        return p if p.is_absolute() else (self.mission_dir / p)

    def child_rng(self) -> np.random.Generator:
        """An independent generator derived from this one (stable for a given seed)."""
        return np.random.default_rng(self.rng.integers(0, 2**63 - 1))


class Stage(Protocol):
    """A pipeline stage class: ``name`` is what missions use, ``Options`` its options table; a
    stage that calls other stages declares them in ``uses: ClassVar[tuple[Uses, ...]]``."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    def __init__(self, options: Any) -> None: ...

    def describe(self) -> Mapping[str, Any]:
        """What plan.json's ``stages`` records for this stage; ``StageBase`` derives it from the
        options (name + every option's value), so a stage writes it only to add more."""
        ...


def uses_of(stage: Any) -> tuple[Uses, ...]:
    """The stages ``stage`` declares it calls (none when it declares no ``uses``)."""
    return tuple(getattr(type(stage), "uses", ()))


class StageBase:
    """Convenience base: stores the parsed options."""

    name: ClassVar[str] = ""
    Options: ClassVar[type[Options]] = Options
    uses: ClassVar[tuple[Uses, ...]] = ()

    def __init__(self, options: Options | None = None) -> None:
        self.options = options if options is not None else self.Options()

    def describe(self) -> Mapping[str, Any]:
        """Name and options, as written into plan.json's ``stages``."""
        return {"name": self.name, **self.options.to_dict()}
