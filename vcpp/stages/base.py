"""What every stage shares: a name, an Options dataclass, and the run context it is given."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Mapping, Protocol

import numpy as np

from vcpp.options import Options
from vcpp.progress import Progress


@dataclass(frozen=True, kw_only=True)
class StageContext:
    """Handed to every stage call: where relative paths start, randomness, progress reporting."""

    mission_dir: Path
    rng: np.random.Generator
    progress: Progress = field(default_factory=Progress.quiet)

    def resolve(self, path: str | Path) -> Path:
        """A path from the mission file, relative to the mission file's folder."""
        p = Path(path).expanduser()
        return p if p.is_absolute() else (self.mission_dir / p)

    def child_rng(self) -> np.random.Generator:
        """An independent generator derived from this one (stable for a given seed)."""
        return np.random.default_rng(self.rng.integers(0, 2**63 - 1))


class Stage(Protocol):
    """A pipeline stage class: ``name`` is what missions use, ``Options`` its options table."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    def __init__(self, options: Any) -> None: ...

    def describe(self) -> Mapping[str, Any]:
        """What plan.json's ``stages`` records for this stage; ``StageBase`` derives it from the
        options (name + every option's value), so a stage writes it only to add more."""
        ...


class StageBase:
    """Convenience base: stores the parsed options."""

    name: ClassVar[str] = ""
    Options: ClassVar[type[Options]] = Options

    def __init__(self, options: Options | None = None) -> None:
        self.options = options if options is not None else self.Options()

    def describe(self) -> Mapping[str, Any]:
        """Name and options, as written into plan.json's ``stages``."""
        return {"name": self.name, **self.options.to_dict()}
