"""Option tables of the reconstruction checkers (the mission's [[checks]] keys)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from vcpp.options import Annotated, Ge, Gt, Interval, MinLen, Options
from vcpp_recon.evaluate import ScoreSettings
from vcpp_recon.predict import RenderSettings
from vcpp_recon.sfm import MapperSettings, Matching, SfmSettings

Engine = Literal["pycolmap", "colmap-cli"]


@dataclass(frozen=True, kw_only=True)
class ScoreOptions(Options):
    """position_tolerance_ratio: a camera is placed correctly within this fraction of the target
    size (and angle_tolerance_deg); tau_ratios: surface distance thresholds as fractions of the
    target size; the min_* keys decide pass/fail."""

    position_tolerance_ratio: Annotated[float, Gt(0)] = 0.02
    """a reconstructed camera counts as placed within this share of the target size (its bounding box's largest extent) of its viewpoint"""
    angle_tolerance_deg: Annotated[float, Gt(0)] = 3.0
    """a placed camera must also be within this angle of its viewpoint's orientation"""
    tau_ratios: Annotated[tuple[Annotated[float, Interval(gt=0, lt=1)], ...], MinLen(1)] = (0.01, 0.02)
    """surface distance thresholds tau for precision and recall, as shares of the target size (the largest decides min_recall)"""
    surface_samples: Annotated[int, Gt(0)] = 20000
    """area-uniform sample points on the patches for the recall"""
    crop_margin_ratio: Annotated[float, Ge(0)] = 0.05
    """sparse points outside the target's box grown by this share of the target size are left out of the precision"""
    min_registered_ratio: Annotated[float, Interval(ge=0, le=1)] = 0.9
    """pass only if at least this share of the images is registered in the model"""
    min_placed_ratio: Annotated[float, Interval(ge=0, le=1)] = 0.9
    """pass only if at least this share of the viewpoints has a placed camera"""
    min_recall: Annotated[float, Interval(ge=0, le=1)] = 0.5
    """pass only if the recall at the largest tau is at least this"""

    def score_settings(self) -> ScoreSettings:
        return ScoreSettings(
            position_tolerance_ratio=self.position_tolerance_ratio,
            angle_tolerance_deg=self.angle_tolerance_deg, tau_ratios=tuple(sorted(self.tau_ratios)),
            surface_samples=self.surface_samples, crop_margin_ratio=self.crop_margin_ratio)


@dataclass(frozen=True, kw_only=True)
class ReconOptions(ScoreOptions):
    """Rendering keys (image_scale, max_image_side_px, max_images, texture_finest_px), SfM keys
    (max_features, sift_upsample_below_px, matching, exhaustive_max_images, neighbours,
    position_priors, threads, map_threads), the mapper's thresholds (COLMAP's defaults, sfm.MapperSettings),
    ``repeats``: SfM runs with seeds seed, seed + 1, ... (the verdict says in how many the plan
    passed; it passes only if it passes in all); each reruns the mapper, and with ``rematch``
    the matching (its geometric verification) too; ``engine``: "pycolmap" or "colmap-cli" (the
    Debian ``colmap`` program, a second opinion scored the same way); keep_images keeps the
    synthetic images in the output folder."""

    image_scale: Annotated[float, Interval(gt=0, le=1)] = 1.0
    """images are rendered at this share of the plan camera's size"""
    max_image_side_px: Annotated[int, Gt(0)] = 1024
    """rendered images are shrunk further so that the longer side is at most this"""
    max_images: Annotated[int, Ge(3)] = 400
    """plans with more views are subsampled evenly along the visiting order"""
    texture_finest_px: Annotated[float, Gt(0)] = 3.0
    """finest detail of the synthetic surface texture, in pixels at the median viewing distance"""
    max_features: Annotated[int, Gt(0)] = 2000
    """SIFT features extracted per image, at most"""
    sift_upsample_below_px: int = 700
    """SIFT starts on a 2x upsampled image only for renders whose longer side is below this"""
    matching: Matching = "auto"
    """image pairs matched: "exhaustive", "sequential" (neighbours along the visiting order), "spatial" (neighbours nearest planned position), "auto" (exhaustive up to exhaustive_max_images, else spatial)"""
    exhaustive_max_images: Annotated[int, Gt(0)] = 60
    """matching "auto": exhaustive matching up to this many images"""
    neighbours: Annotated[int, Gt(0)] = 20
    """images each image is matched with in sequential or spatial matching"""
    position_priors: bool = False
    """the mapper also uses the planned positions (and spatial matching), so the model comes out metric"""
    threads: Annotated[int, Gt(0)] = 2
    """CPU threads for feature extraction and matching (1 with map_threads = 1: a seed's model is bit-reproducible; 2: faster, runs of a seed can differ slightly)"""
    map_threads: Annotated[int, Gt(0)] = SfmSettings.map_threads
    """CPU threads of the incremental mapper (1: its result is reproducible; more: faster on large plans, not reproducible; a bit-identical model also needs threads = 1)"""
    init_min_inliers: Annotated[int, Gt(0)] = MapperSettings.init_min_inliers
    """inlier matches needed to start a model (COLMAP's init_min_num_inliers)"""
    init_min_tri_angle_deg: Annotated[float, Gt(0)] = MapperSettings.init_min_tri_angle_deg
    """least triangulation angle of the initial image pair (COLMAP's init_min_tri_angle)"""
    register_min_inliers: Annotated[int, Gt(0)] = MapperSettings.register_min_inliers
    """inlier matches needed to register an image (COLMAP's abs_pose_min_num_inliers)"""
    register_min_inlier_ratio: Annotated[float, Interval(ge=0, le=1)] = MapperSettings.register_min_inlier_ratio
    """least share of an image's matches that must be inliers to register it (COLMAP's abs_pose_min_inlier_ratio)"""
    min_model_size: Annotated[int, Ge(3)] = MapperSettings.min_model_size
    """images a partial model needs to be kept and counted (COLMAP: 10; 3 is the least a similarity fits to)"""
    repeats: Annotated[int, Gt(0)] = 1
    """SfM runs with seeds seed, seed + 1, ...; the plan passes only if it passes in all"""
    rematch: bool = False
    """each repeat also reruns the matching (its geometric verification), not only the mapper"""
    engine: Engine = "pycolmap"
    """who runs SfM: pycolmap, or Debian's colmap program ("colmap-cli", a second opinion scored the same way)"""
    keep_images: bool = True
    """keep the rendered images in the output folder"""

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
                           threads=self.threads, map_threads=self.map_threads,
                           rematch=self.rematch, mapper=MapperSettings(
                               init_min_inliers=self.init_min_inliers,
                               init_min_tri_angle_deg=self.init_min_tri_angle_deg,
                               register_min_inliers=self.register_min_inliers,
                               register_min_inlier_ratio=self.register_min_inlier_ratio,
                               min_model_size=self.min_model_size))

