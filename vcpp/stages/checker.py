"""Checkers: judge a written plan (or a reconstruction of it) and report scores."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar, Mapping, Protocol

from vcpp.options import Options
from vcpp.stages.base import StageContext


@dataclass(frozen=True, kw_only=True, eq=False)
class CheckProblem:
    """``subject`` is what the user named (a plan folder, or e.g. a COLMAP model); ``plan_dir``
    the plan it is judged against (None: subject is the plan folder); ``out_dir`` where the
    checker writes its files."""

    subject: Path
    plan_dir: Path | None
    out_dir: Path

    @property
    def plan_folder(self) -> Path:
        """The plan folder judged against: ``plan_dir``, else the subject itself."""
        return self.plan_dir if self.plan_dir is not None else self.subject


@dataclass(frozen=True, kw_only=True)
class CheckReport:
    """``passed`` decides the exit code; ``metrics`` is written as JSON; ``lines`` are printed."""

    checker: str
    passed: bool
    metrics: Mapping[str, Any] = field(default_factory=dict)
    lines: tuple[str, ...] = ()
    files: tuple[Path, ...] = ()


class Checker(Protocol):
    """Judges a written plan folder or a file made from it (``[[checks]]``, ``vcpp check``)."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    def check(self, problem: CheckProblem, ctx: StageContext) -> CheckReport:
        """Judge ``problem.subject``; write any files into ``problem.out_dir``."""
        ...


def run_check(checker: Checker, subject: Path, plan_dir: Path | None, out_dir: Path,
              ctx: StageContext) -> CheckReport:
    """``checker``'s report on ``subject`` (judged against ``plan_dir``), files in ``out_dir``."""
    problem = CheckProblem(subject=Path(subject), plan_dir=None if plan_dir is None else Path(plan_dir),
                           out_dir=Path(out_dir))
    return checker.check(problem, ctx)
