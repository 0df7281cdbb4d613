"""Option tables of the reconstruction checkers (the mission's [[checks]] keys)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from vcpp.options import Options
from vcpp_recon.evaluate import ScoreSettings
from vcpp_recon.predict import RenderSettings
from vcpp_recon.sfm import MapperSettings, Matching, SfmSettings

Engine = Literal["pycolmap", "colmap-cli"]


@dataclass(frozen=True, kw_only=True)
class ScoreOptions(Options):
    """position_tolerance_ratio: a camera is placed correctly within this fraction of the target
    size (and angle_tolerance_deg); tau_ratios: surface distance thresholds as fractions of the
    target size; the min_* keys decide pass/fail."""

    position_tolerance_ratio: float = 0.02
    angle_tolerance_deg: float = 3.0
    tau_ratios: tuple[float, ...] = (0.01, 0.02)
    surface_samples: int = 20000
    crop_margin_ratio: float = 0.05
    min_registered_ratio: float = 0.9
    min_placed_ratio: float = 0.9
    min_recall: float = 0.5

    def __post_init__(self) -> None:
        _positive(self, "position_tolerance_ratio", "angle_tolerance_deg", "surface_samples")
        if not self.tau_ratios or any(not 0 < t < 1 for t in self.tau_ratios):
            raise ValueError(f"tau_ratios: need fractions in (0, 1), got {list(self.tau_ratios)}")
        if self.crop_margin_ratio < 0:
            raise ValueError(f"crop_margin_ratio: must be >= 0, got {self.crop_margin_ratio}")
        for key in ("min_registered_ratio", "min_placed_ratio", "min_recall"):
            if not 0 <= getattr(self, key) <= 1:
                raise ValueError(f"{key}: must be in [0, 1], got {getattr(self, key)}")

    def score_settings(self) -> ScoreSettings:
        return ScoreSettings(
            position_tolerance_ratio=self.position_tolerance_ratio,
            angle_tolerance_deg=self.angle_tolerance_deg, tau_ratios=tuple(sorted(self.tau_ratios)),
            surface_samples=self.surface_samples, crop_margin_ratio=self.crop_margin_ratio)


@dataclass(frozen=True, kw_only=True)
class ReconOptions(ScoreOptions):
    """Rendering keys (image_scale, max_image_side_px, max_images, texture_finest_px), SfM keys
    (max_features, sift_upsample_below_px, matching, exhaustive_max_images, neighbours,
    position_priors, threads), the mapper's thresholds (COLMAP's defaults, sfm.MapperSettings),
    ``repeats``: SfM runs with seeds seed, seed + 1, ... (the verdict says in how many the plan
    passed; it passes only if it passes in all); each reruns the mapper, and with ``rematch``
    the matching (its geometric verification) too; ``engine``: "pycolmap" or "colmap-cli" (the
    Debian ``colmap`` program, a second opinion scored the same way); keep_images keeps the
    synthetic images in the output folder."""

    image_scale: float = 1.0
    max_image_side_px: int = 1024
    max_images: int = 400
    texture_finest_px: float = 3.0
    max_features: int = 2000
    sift_upsample_below_px: int = 700
    matching: Matching = "auto"
    exhaustive_max_images: int = 60
    neighbours: int = 20
    position_priors: bool = False
    threads: int = 2
    init_min_inliers: int = MapperSettings.init_min_inliers
    init_min_tri_angle_deg: float = MapperSettings.init_min_tri_angle_deg
    register_min_inliers: int = MapperSettings.register_min_inliers
    register_min_inlier_ratio: float = MapperSettings.register_min_inlier_ratio
    min_model_size: int = MapperSettings.min_model_size
    repeats: int = 1
    rematch: bool = False
    engine: Engine = "pycolmap"
    keep_images: bool = True

    def __post_init__(self) -> None:
        super().__post_init__()
        if not 0 < self.image_scale <= 1:
            raise ValueError(f"image_scale: must be in (0, 1], got {self.image_scale}")
        _positive(self, "max_image_side_px", "texture_finest_px", "max_features", "neighbours",
                  "threads", "exhaustive_max_images", "init_min_inliers", "init_min_tri_angle_deg",
                  "register_min_inliers", "repeats")
        if not 0 <= self.register_min_inlier_ratio <= 1:
            raise ValueError(f"register_min_inlier_ratio: must be in [0, 1], got {self.register_min_inlier_ratio}")
        if self.min_model_size < 3:
            raise ValueError(f"min_model_size: need at least 3 images, got {self.min_model_size}")
        if self.max_images < 3:
            raise ValueError(f"max_images: need at least 3 images, got {self.max_images}")

    def render_settings(self) -> RenderSettings:
        return RenderSettings(image_scale=self.image_scale, max_image_side_px=self.max_image_side_px,
                              max_images=self.max_images, texture_finest_px=self.texture_finest_px)

    def sfm_settings(self, image_side_px: int) -> SfmSettings:
        """SIFT runs on 2x upsampled images (COLMAP's default) only for renders smaller than
        ``sift_upsample_below_px``: it halves extraction and matching time at 800 x 600 for a
        slightly sparser model (BENCHMARKS.md)."""
        return SfmSettings(max_features=self.max_features,
                           upsample=image_side_px < self.sift_upsample_below_px,
                           matching=self.matching,
                           exhaustive_max_images=self.exhaustive_max_images,
                           neighbours=self.neighbours, position_priors=self.position_priors,
                           threads=self.threads, rematch=self.rematch, mapper=MapperSettings(
                               init_min_inliers=self.init_min_inliers,
                               init_min_tri_angle_deg=self.init_min_tri_angle_deg,
                               register_min_inliers=self.register_min_inliers,
                               register_min_inlier_ratio=self.register_min_inlier_ratio,
                               min_model_size=self.min_model_size))


def _positive(options: Options, *keys: str) -> None:
    for key in keys:
        if not getattr(options, key) > 0:
            raise ValueError(f"{key}: must be positive, got {getattr(options, key)}")
