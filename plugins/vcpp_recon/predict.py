"""Predicting a plan's reconstruction: render every planned view, then run SfM on the images."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable

import numpy as np
from PIL import Image

from vcpp.model.camera import Camera
from vcpp_recon.names import image_name
from vcpp_recon.plan_input import PlanInput
from vcpp_recon.render import World, render
from vcpp_recon.sfm import SfmResult, SfmSettings, run_sfm


@dataclass(frozen=True, kw_only=True)
class RenderSettings:
    """Images are rendered at ``image_scale`` times the plan's size, and further shrunk so the
    longer side is at most ``max_image_side_px``; plans above ``max_images`` views are
    subsampled evenly along the visiting order. ``texture_finest_px``: finest texture detail,
    in pixels at the median viewing distance."""

    image_scale: float = 1.0
    max_image_side_px: int = 1024
    max_images: int = 400
    texture_finest_px: float = 3.0


@dataclass(frozen=True, kw_only=True, eq=False)
class Prediction:
    plan: PlanInput
    runs: list[SfmResult]
    camera: Camera
    kept_of_planned: tuple[int, int]
    timings_s: dict[str, float]


def scaled_camera(camera: Camera, settings: RenderSettings) -> Camera:
    """The plan's camera resampled to the rendering size (pinhole model scales exactly)."""
    side = max(camera.width_px, camera.height_px)
    scale = settings.image_scale * min(1.0, settings.max_image_side_px / side)
    w, h = max(8, round(camera.width_px * scale)), max(8, round(camera.height_px * scale))
    sx, sy = w / camera.width_px, h / camera.height_px
    return replace(camera, width_px=w, height_px=h, fx_px=camera.fx_px * sx, fy_px=camera.fy_px * sy,
                   cx_px=camera.cx_px * sx, cy_px=camera.cy_px * sy)


def subsample(plan: PlanInput, max_images: int) -> PlanInput:
    """Every k-th viewpoint (evenly along the visiting order) when there are too many."""
    n = len(plan.ids)
    if n <= max_images:
        return plan
    keep = np.unique(np.round(np.linspace(0, n - 1, max_images)).astype(int))
    return replace(plan, viewpoints=plan.viewpoints.subset(keep), ids=tuple(plan.ids[i] for i in keep))


def render_images(plan: PlanInput, camera: Camera, image_dir: Path, settings: RenderSettings,
                  rng: np.random.Generator) -> list[str]:
    """Write one PNG per viewpoint into ``image_dir``; returns the file names in plan order."""
    image_dir.mkdir(parents=True, exist_ok=True)
    centre = plan.scene.target.bounds.mean(axis=0)
    distance_m = float(np.median(np.linalg.norm(plan.viewpoints.positions_m - centre, axis=1)))
    finest_m = settings.texture_finest_px * max(distance_m, 1e-3) / camera.fx_px
    world = World.of(plan.scene, rng, finest_m)
    names = []
    for vid, position, rotation in zip(plan.ids, plan.viewpoints.positions_m, plan.viewpoints.rotations):
        name = image_name(vid)
        Image.fromarray(render(world, camera, position, rotation)).save(image_dir / name)
        names.append(name)
    return names


def predict(plan: PlanInput, work_dir: Path, render_settings: RenderSettings,
            sfm_settings: Callable[[int], SfmSettings], rng: np.random.Generator,
            seeds: tuple[int, ...] = (0,), engine: Callable = run_sfm) -> Prediction:
    """Render the (possibly subsampled) plan into ``work_dir/images`` and reconstruct it once
    per seed with ``engine`` (run_sfm's signature); ``sfm_settings`` gets the rendered image's
    longer side."""
    planned = len(plan.ids)
    plan = subsample(plan, render_settings.max_images)
    camera = scaled_camera(plan.camera, render_settings)
    sfm_settings = sfm_settings(max(camera.width_px, camera.height_px))
    start = time.perf_counter()
    names = render_images(plan, camera, work_dir / "images", render_settings, rng)
    render_s = time.perf_counter() - start
    runs = engine(work_dir / "images", names, camera, plan.viewpoints.positions_m, work_dir,
                  sfm_settings, seeds)
    return Prediction(plan=plan, runs=runs, camera=camera, kept_of_planned=(len(names), planned),
                      timings_s={"render": render_s, **runs[0].timings_s})
