"""Exporters: write a plan in a format some other tool reads."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar, Protocol

from vcpp.model.plan import Plan
from vcpp.options import Options
from vcpp.stages.base import StageContext
from vcpp.stages.protocol import was


@dataclass(frozen=True, kw_only=True, eq=False)
class ExportProblem:
    """The plan to write and the folder to write it into (a staging folder the pipeline renames
    into place when every exporter succeeded)."""

    plan: Plan
    out_dir: Path


class Exporter(Protocol):
    """Writes a plan as files (``[[outputs]]``) into a staging folder that is kept only when
    every exporter succeeds."""

    name: ClassVar[str]
    Options: ClassVar[type[Options]]

    @was("plan", "out_dir")
    def export(self, problem: ExportProblem, ctx: StageContext) -> list[Path]:
        """Write files into ``problem.out_dir``; return the paths written. Raise
        vcpp.errors.UnsafePlanError to refuse a plan."""
        ...


def export_plan(exporter: Exporter, plan: Plan, out_dir: Path, ctx: StageContext | None = None) -> list[Path]:
    """``exporter``'s files for ``plan`` in ``out_dir`` (ctx None: the plan's own mission context)."""
    if ctx is None:
        from vcpp.pipeline import context

        ctx = context(plan.mission)
    return exporter.export(ExportProblem(plan=plan, out_dir=Path(out_dir)), ctx)
