"""Writing a plan's outputs all-or-nothing, and running the mission's checks on them."""

from __future__ import annotations

import json
import os
import shutil
import tempfile
from pathlib import Path

import numpy as np

from vcpp.atomic import atomic_open
from vcpp.model.plan import Plan
from vcpp.pipeline import build_results, make_stage
from vcpp.plugins import Plugins
from vcpp.stages import CheckReport, StageContext, export_plan, run_check


def write_outputs(plan: Plan, out_dir: Path, plugins: Plugins, ctx: StageContext | None = None) -> list[Path]:
    """Run every exporter into a staging folder; move the files into ``out_dir`` only when all
    succeeded, so a failure leaves no partial output (ctx None: the plan's mission context)."""
    exporters = build_results(plan.mission, plugins)[0]
    out_dir = Path(out_dir)
    out_dir.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{out_dir.name}.", dir=out_dir.parent))
    try:
        for exporter in exporters:
            export_plan(exporter, plan, staging, ctx)
        return _move_tree(staging, out_dir)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def _move_tree(staging: Path, out_dir: Path) -> list[Path]:
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for src in sorted(p for p in staging.rglob("*") if p.is_file()):
        dst = out_dir / src.relative_to(staging)
        dst.parent.mkdir(parents=True, exist_ok=True)
        os.replace(src, dst)
        written.append(dst)
    return written


def run_checks(plan: Plan, plan_dir: Path, plugins: Plugins, ctx: StageContext) -> list[CheckReport]:
    """The mission's [[checks]], each judged against the written plan folder."""
    reports = []
    for spec in plan.mission.checks:
        checker = make_stage(plugins.checkers, spec)
        out = Path(plan_dir) / "checks" / spec.name
        out.mkdir(parents=True, exist_ok=True)
        report = run_check(checker, Path(plan_dir), None, out, ctx)
        write_report(report, out)
        reports.append(report)
    return reports


def write_report(report: CheckReport, out_dir: Path) -> Path:
    path = Path(out_dir) / "report.json"
    body = {"checker": report.checker, "passed": report.passed, "metrics": report.metrics,
            "lines": list(report.lines), "files": [str(f) for f in report.files]}
    write_json_atomic(path, body)
    return path


def write_json_atomic(path: Path, body) -> None:
    """JSON with numpy values made plain, written to a temporary name then renamed."""
    with atomic_open(path) as fh:
        json.dump(body, fh, indent=1, default=_plain)


def _plain(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"cannot write {type(value).__name__} as JSON")
