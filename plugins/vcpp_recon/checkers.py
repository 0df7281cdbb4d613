"""The `recon` (predict from a plan) and `colmap` (score a real model) checkers."""

from __future__ import annotations

import shutil
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import ClassVar

import numpy as np

from vcpp.errors import InputFileError
from vcpp.options import Annotated, Gt
from vcpp.stages import CheckProblem, CheckReport, StageBase, StageContext
from vcpp_recon.colmap_model import read_models
from vcpp_recon.colmap_text import write_model_text
from vcpp_recon.completeness_map import write_completeness_ply
from vcpp_recon.evaluate import evaluate
from vcpp_recon.names import image_name
from vcpp_recon.options import ReconOptions, ScoreOptions
from vcpp_recon.plan_input import PlanInput, load_plan
from vcpp_recon.positions import match_by_positions, read_positions
from vcpp_recon.predict import predict
from vcpp_recon.report import run_summary, summary_lines, verdict, write_json
from vcpp_recon import colmap_cli, sfm

ENGINES = {"pycolmap": sfm.run_sfm, "colmap-cli": colmap_cli.run_sfm}
"""The `engine` option: who runs SfM on the rendered images (both scored the same way)."""


class ReconChecker(StageBase):
    """Will this plan reconstruct? Renders the planned views, runs COLMAP, scores the model."""

    name: ClassVar[str] = "recon"
    Options = ReconOptions
    # conformance runs on any plan: keep it to a few thumbnails
    conformance_options: ClassVar[dict] = {"max_image_side_px": 240, "max_images": 8,
                                           "max_features": 800, "keep_images": False}

    def check(self, problem: CheckProblem, ctx: StageContext) -> CheckReport:
        subject, plan_dir, out_dir = problem.subject, problem.plan_dir, problem.out_dir
        o: ReconOptions = self.options
        plan = load_plan(plan_dir if plan_dir is not None else subject)
        seed = int(ctx.rng.integers(0, 2**31 - o.repeats))
        seeds = tuple(seed + k for k in range(o.repeats))
        engine = ENGINES[o.engine]
        out_dir.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(prefix="vcpp_recon_", dir=out_dir) as tmp:
            work = Path(tmp)
            result = predict(plan, work, o.render_settings(), o.sfm_settings, ctx.child_rng(),
                             seeds, engine)
            evaluations = [evaluate(result.plan, run.models, o.score_settings()) for run in result.runs]
            files = _keep(work, out_dir, result.runs[0].model_dir, o.keep_images)
        first = result.runs[0]
        kept, planned = result.kept_of_planned
        metrics = {**evaluations[0].metrics, "timings_s": result.timings_s, "rendering": {
            "images": kept, "planned_viewpoints": planned, "subsampled": kept < planned,
            "width_px": result.camera.width_px, "height_px": result.camera.height_px,
            "scale": result.camera.width_px / plan.camera.width_px},
            "engine": o.engine, "seed": first.seed,
            "matching": first.matching, "verified_pairs": first.verified_pairs,
            "sift_upsampled": first.upsampled}
        done = (f"recon: rendered {kept} of {planned} planned views at {result.camera.width_px}x"
                f"{result.camera.height_px} px (scale {metrics['rendering']['scale']:.2f}), {o.engine} "
                f"SIFT{' on 2x upsampled images' if first.upsampled else ''}, "
                f"{first.matching} matching ({first.verified_pairs} verified pairs), "
                + ", ".join(f"{k} {v:.1f} s" for k, v in result.timings_s.items()))
        return _finish(self.name, o, result.plan, evaluations, metrics, [done], out_dir, files,
                       seeds=[r.seed for r in result.runs])


class ColmapChecker(StageBase):
    """How complete is a real reconstruction of the planned flight? Scores a COLMAP model.
    Images are matched to viewpoints by name (``vp0012.jpg`` is viewpoint ``vp0012``), or, with
    ``positions_csv``, by where each photo was taken (GPS/EXIF, within ``gps_error_m``)."""

    name: ClassVar[str] = "colmap"

    @dataclass(frozen=True, kw_only=True)
    class Options(ScoreOptions):
        positions_csv: str = ""
        """CSV of where each photo was taken (name,lat_deg,lon_deg,alt_m or name,east_m,north_m,up_m); images are then matched to viewpoints by position (empty: by name)"""
        gps_error_m: Annotated[float, Gt(0)] = 5.0
        """how far a recorded photo position may be from its viewpoint (and the alignment's inlier radius)"""

    @staticmethod
    def conformance_subject(plan_dir: Path, tmp: Path) -> Path:
        """A COLMAP model of the planned cameras (no points) for the conformance run."""
        plan = load_plan(plan_dir)
        write_model_text(plan.camera, plan.viewpoints, [image_name(i, "jpg") for i in plan.ids],
                         tmp / "planned_model")
        return tmp / "planned_model"

    def check(self, problem: CheckProblem, ctx: StageContext) -> CheckReport:
        subject, plan_dir, out_dir = problem.subject, problem.plan_dir, problem.out_dir
        if plan_dir is None:
            raise InputFileError("colmap: give the plan the model is judged against (--plan PLAN_DIR)")
        plan = load_plan(plan_dir)
        models = read_models(subject)
        model = models[0]
        assignment = None
        head = [f"colmap: model {subject} ({len(model.names)} registered images"
                + (f"; {len(models)} sub-models, the largest scored)" if len(models) > 1 else ")")]
        if self.options.positions_csv:
            recorded = read_positions(ctx.resolve(self.options.positions_csv), plan.scene.origin)
            assignment = match_by_positions(model, recorded, plan.viewpoints.positions_m,
                                            self.options.gps_error_m)
            head.append(f"colmap: {len(assignment)} images matched to viewpoints by recorded position")
        evaluation = evaluate(plan, models, self.options.score_settings(), assignment)
        out_dir.mkdir(parents=True, exist_ok=True)
        return _finish(self.name, self.options, plan, [evaluation], dict(evaluation.metrics), head,
                       out_dir, [])


def _keep(work: Path, out_dir: Path, model_dir: Path | None, keep_images: bool) -> list[Path]:
    """Move what is worth keeping out of the work folder: the images and the largest model of
    the first run (the one the report's main numbers describe)."""
    files = []
    for keep, source, name in ((keep_images, work / "images", "recon_images"),
                               (model_dir is not None, model_dir, "recon_model")):
        if keep:
            target = out_dir / name
            shutil.rmtree(target, ignore_errors=True)
            shutil.move(str(source), target)
            files.append(target)
    return files


def _finish(name: str, options: ScoreOptions, plan: PlanInput, evaluations: list, metrics: dict,
            head: list[str], out_dir: Path, files: list[Path], seeds: list[int] | None = None) -> CheckReport:
    """The verdict of every run (one per seed), the report of the first, the spread of all."""
    limits = dict(min_registered_ratio=options.min_registered_ratio,
                  min_placed_ratio=options.min_placed_ratio, min_recall=options.min_recall)
    reasons = [verdict(e.metrics, **limits) for e in evaluations]
    passed = not any(reasons)
    metrics["passed"] = passed
    metrics["failures"] = reasons[0]
    if seeds is not None:
        metrics["runs"] = [run_summary(e.metrics, s, r) for e, s, r in zip(evaluations, seeds, reasons)]
    metrics["per_patch_completeness"] = np.round(evaluations[0].completeness, 4).tolist()
    ply = write_completeness_ply(plan.patches, evaluations[0].completeness, out_dir / f"{name}_completeness.ply")
    report = write_json(out_dir / f"{name}_report.json", metrics)
    lines = head + summary_lines(name, metrics, reasons[0], metrics.get("runs"))
    lines.append(f"{name}: report {report}, map {ply}")
    return CheckReport(checker=name, passed=passed, metrics=metrics, lines=tuple(lines),
                       files=tuple([report, ply, *files]))
