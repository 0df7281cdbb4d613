"""Structure from motion on CPU with pycolmap: SIFT, matching, incremental mapping, fixed intrinsics."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
import pycolmap

from vcpp import progress
from vcpp.errors import StageError
from vcpp.model.camera import Camera

MIN_INLIERS = 15
"""COLMAP's default minimum of inlier matches for a verified pair."""
Matching = Literal["auto", "exhaustive", "sequential", "spatial"]


@dataclass(frozen=True, kw_only=True)
class SfmSettings:
    """``matching='auto'``: exhaustive up to ``exhaustive_max_images``, then spatial pairing with
    the planned positions (``neighbours`` nearest each). ``position_priors`` also makes the
    mapper use the planned positions (sigma ``prior_sigma_m``), so the model comes out metric.
    ``init_min_inliers`` / ``register_min_inliers``: inlier matches to start a model / register
    an image. ``upsample``: SIFT starts on a 2x upsampled image (COLMAP's default; finds the
    small features of small images, costs about 2x extraction time)."""

    max_features: int = 2000
    peak_threshold: float = 0.004
    upsample: bool = True
    matching: Matching = "auto"
    exhaustive_max_images: int = 60
    neighbours: int = 20
    position_priors: bool = False
    prior_sigma_m: float = 0.5
    init_min_inliers: int = 50
    register_min_inliers: int = 15
    threads: int = 2
    seed: int = 0


@dataclass(frozen=True, kw_only=True, eq=False)
class SfmResult:
    """``models`` largest first; ``matching`` says which pairing was run."""

    models: list[pycolmap.Reconstruction]
    matching: str
    verified_pairs: int
    upsampled: bool
    timings_s: dict[str, float] = field(default_factory=dict)


def run_sfm(image_dir: Path, names: list[str], camera: Camera, positions_m: np.ndarray,
            work_dir: Path, settings: SfmSettings) -> SfmResult:
    """Reconstruct the images ``names`` in ``image_dir`` (all taken with ``camera``)."""
    pycolmap.logging.minloglevel = 2  # COLMAP logs every step at INFO; keep warnings and errors
    pycolmap.set_random_seed(settings.seed)
    database = work_dir / "database.db"
    database.unlink(missing_ok=True)
    timings: dict[str, float] = {}
    with progress.current().bar(len(names), f"sfm: extracting features of {len(names)} images",
                                unit=" images") as bar:
        start = time.perf_counter()
        _extract(database, image_dir, names, camera, settings)
        timings["extract"] = time.perf_counter() - start
        matching = _pairing(len(names), settings)
        if matching == "spatial" or settings.position_priors:
            _write_priors(database, dict(zip(names, positions_m)), settings.prior_sigma_m)
        bar.describe(f"sfm: matching ({matching})")
        start = time.perf_counter()
        _match(database, matching, settings)
        timings["match"] = time.perf_counter() - start
        pairs = _verified_pairs(database)
        bar.describe("sfm: registering images")
        start = time.perf_counter()
        models = _map(database, image_dir, work_dir / "sparse", names, settings, on_image=bar.update)
        timings["map"] = time.perf_counter() - start
    return SfmResult(models=models, matching=matching, verified_pairs=pairs,
                     upsampled=settings.upsample, timings_s=timings)


def _extract(database: Path, image_dir: Path, names: list[str], camera: Camera,
             settings: SfmSettings) -> None:
    reader = pycolmap.ImageReaderOptions()
    reader.camera_model = "PINHOLE"
    reader.camera_params = f"{camera.fx_px},{camera.fy_px},{camera.cx_px},{camera.cy_px}"
    extraction = pycolmap.FeatureExtractionOptions()
    extraction.num_threads = settings.threads
    extraction.sift.max_num_features = settings.max_features
    extraction.sift.peak_threshold = settings.peak_threshold
    extraction.sift.first_octave = -1 if settings.upsample else 0  # -1: SIFT on a 2x image
    pycolmap.extract_features(database, image_dir, names, camera_mode=pycolmap.CameraMode.SINGLE,
                              reader_options=reader, extraction_options=extraction,
                              device=pycolmap.Device.cpu)


def _pairing(n_images: int, settings: SfmSettings) -> str:
    if settings.matching != "auto":
        return settings.matching
    return "exhaustive" if n_images <= settings.exhaustive_max_images else "spatial"


def _write_priors(database: Path, positions: dict[str, np.ndarray], sigma_m: float) -> None:
    with pycolmap.Database.open(database) as db:
        for image in db.read_all_images():
            db.write_pose_prior(pycolmap.PosePrior(
                corr_data_id=image.data_id, position=np.asarray(positions[image.name], float),
                position_covariance=np.eye(3) * sigma_m**2,
                coordinate_system=pycolmap.PosePriorCoordinateSystem.CARTESIAN))


def _match(database: Path, matching: str, settings: SfmSettings) -> None:
    options = pycolmap.FeatureMatchingOptions()
    options.num_threads = settings.threads
    verification = pycolmap.TwoViewGeometryOptions()
    verification.ransac.random_seed = settings.seed
    common = dict(matching_options=options, verification_options=verification,
                  device=pycolmap.Device.cpu)
    if matching == "exhaustive":
        pycolmap.match_exhaustive(database, **common)
    elif matching == "sequential":
        pairing = pycolmap.SequentialPairingOptions()
        pairing.overlap = settings.neighbours
        pycolmap.match_sequential(database, pairing_options=pairing, **common)
    else:
        pairing = pycolmap.SpatialPairingOptions()
        pairing.ignore_z = False
        pairing.max_num_neighbors = settings.neighbours
        pairing.max_distance = 1e9  # neighbour count alone decides; plans have no GPS noise
        pycolmap.match_spatial(database, pairing_options=pairing, **common)


def _verified_pairs(database: Path) -> int:
    """Image pairs whose matches survived geometric verification (COLMAP stores failed pairs too)."""
    with pycolmap.Database.open(database) as db:
        _, geometries = db.read_two_view_geometries()
    return sum(1 for g in geometries if len(g.inlier_matches) >= MIN_INLIERS)


def _map(database: Path, image_dir: Path, out_dir: Path, names: list[str],
         settings: SfmSettings, on_image=None) -> list[pycolmap.Reconstruction]:
    options = pycolmap.IncrementalPipelineOptions()
    options.num_threads = settings.threads
    options.random_seed = settings.seed
    options.min_model_size = 3
    # The plan's intrinsics are exact: hold them fixed in every bundle adjustment and pose fit.
    options.ba_refine_focal_length = False
    options.ba_refine_principal_point = False
    options.ba_refine_extra_params = False
    options.mapper.abs_pose_refine_focal_length = False
    options.mapper.abs_pose_refine_extra_params = False
    options.use_prior_position = settings.position_priors
    # COLMAP's defaults (100 / 30) suit 12-megapixel photos; small synthetic views have fewer
    # features, so the thresholds scale down with them (options of the recon checker).
    options.mapper.init_min_num_inliers = settings.init_min_inliers
    options.mapper.abs_pose_min_num_inliers = settings.register_min_inliers
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        found = pycolmap.incremental_mapping(database, image_dir, out_dir, options,
                                             next_image_callback=on_image)
    except Exception as exc:  # pycolmap raises plain RuntimeError/ValueError from C++
        raise StageError(f"recon: COLMAP incremental mapping failed ({exc})") from None
    return sorted(found.values(), key=lambda r: r.num_reg_images(), reverse=True)
