"""Structure from motion on CPU with pycolmap: SIFT, matching, incremental mapping, fixed intrinsics."""

from __future__ import annotations

import shutil
import time
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Literal

import numpy as np
import pycolmap

from vcpp import progress
from vcpp.errors import StageError
from vcpp.model.camera import Camera
from vcpp_recon.colmap_model import SparseModel

MIN_INLIERS = 15
"""COLMAP's default minimum of inlier matches for a verified pair."""
Matching = Literal["auto", "exhaustive", "sequential", "spatial"]


@dataclass(frozen=True, kw_only=True)
class MapperSettings:
    """The incremental mapper's thresholds, named as the `recon` check's options; COLMAP's
    defaults (pycolmap 4.2 ``IncrementalMapperOptions``, COLMAP 3.8 ``--Mapper.*``) except
    where a reason is given. init_min_inliers / register_min_inliers: inlier matches to start
    a model / register an image (init_min_num_inliers / abs_pose_min_num_inliers)."""

    init_min_inliers: int = 100
    init_min_tri_angle_deg: float = 16.0
    register_min_inliers: int = 30
    register_min_inlier_ratio: float = 0.25
    min_num_matches: int = 15
    min_model_size: int = 3
    """COLMAP: 10. The check counts every partial model (a plan that splits must say so), and
    three images is the least a similarity to the plan can be fitted to."""


@dataclass(frozen=True, kw_only=True)
class SfmSettings:
    """``matching='auto'``: exhaustive up to ``exhaustive_max_images``, then spatial pairing with
    the planned positions (``neighbours`` nearest each). ``position_priors`` also makes the
    mapper use the planned positions (sigma ``prior_sigma_m``), so the model comes out metric.
    ``upsample``: SIFT starts on a 2x upsampled image (COLMAP's default; finds the small
    features of small images, costs about 2x extraction time). ``seed`` seeds every RANSAC and
    the mapper; how much the result moves with it is what the check's ``repeats`` measure."""

    max_features: int = 2000
    peak_threshold: float = 0.004
    upsample: bool = True
    matching: Matching = "auto"
    exhaustive_max_images: int = 60
    neighbours: int = 20
    position_priors: bool = False
    prior_sigma_m: float = 0.5
    mapper: MapperSettings = MapperSettings()
    rematch: bool = False
    threads: int = 2
    map_threads: int = 1
    """The incremental mapper's threads. One, because only then is a seed's model reproducible
    (COLMAP's maintainers say the same: with more threads its optimisations sum in a varying
    order, colmap/colmap#3402). Measured on mission 50 (tools/recon_determinism.py,
    tools/results/recon/determinism_mission50.jsonl): SIFT and matching gave the same verified
    pairs on 1 and 2 threads, run after run; two 2-thread mapper runs of one seed moved the
    cameras by 2e-8 in one seed and, in another, registered four weakly linked views 25-95 deg
    off in one run and correctly in the other (the check said FAILED, then PASSED); with
    extraction, matching and mapper on one thread both runs of every seed gave the identical
    model, at the same CPU time. ``threads`` (SIFT and matching) stays 2 for speed, but then two
    runs of a seed can still differ (by ~2e-3 model units on the 36-view test plan): a
    bit-reproducible model needs threads = 1 too (test_one_seed_gives_the_same_model_twice)."""
    seed: int = 0


@dataclass(frozen=True, kw_only=True, eq=False)
class SfmResult:
    """``models`` largest first, the largest also written to ``model_dir`` (None: no model);
    ``matching`` says which pairing was run."""

    models: list[SparseModel]
    model_dir: Path | None
    matching: str
    verified_pairs: int
    upsampled: bool
    seed: int = 0
    timings_s: dict[str, float] = field(default_factory=dict)


def run_sfm(image_dir: Path, names: list[str], camera: Camera, positions_m: np.ndarray,
            work_dir: Path, settings: SfmSettings, seeds: tuple[int, ...] = (0,)) -> list[SfmResult]:
    """Reconstruct the images ``names`` in ``image_dir`` (all taken with ``camera``) once per
    seed. Features are extracted once (SIFT is deterministic); matching, whose geometric
    verification is randomised, runs once with the first seed, or for every seed with
    ``settings.rematch``; the mapper runs for every seed."""
    work_dir.mkdir(parents=True, exist_ok=True)
    features = work_dir / "features.db"
    features.unlink(missing_ok=True)
    with quiet_colmap(), progress.current().bar(
            len(names) * len(seeds), f"sfm: extracting features of {len(names)} images",
            unit=" images") as bar:
        start = time.perf_counter()
        _extract(features, image_dir, names, camera, settings)
        timings = {"extract": time.perf_counter() - start}
        matching = pairing(len(names), settings)
        if matching == "spatial" or settings.position_priors:
            _write_priors(features, dict(zip(names, positions_m)), settings.prior_sigma_m)
        results = []
        for k, seed in enumerate(seeds):
            run = replace(settings, seed=seed)
            pycolmap.set_random_seed(seed)
            database = work_dir / f"database_{seed}.db"
            if k == 0 or settings.rematch:
                bar.describe(f"sfm: matching ({matching}), seed {k + 1} of {len(seeds)}")
                shutil.copyfile(features, database)
                start = time.perf_counter()
                _match(database, matching, run)
                timings["match"] = time.perf_counter() - start
                matched = database
            else:
                shutil.copyfile(matched, database)
            bar.describe(f"sfm: registering images, seed {k + 1} of {len(seeds)}")
            start = time.perf_counter()
            found = _map(database, image_dir, work_dir / f"sparse_{seed}", names, run,
                         on_image=bar.update)
            timings["map"] = time.perf_counter() - start
            results.append(_result(found, work_dir / f"sparse_{seed}", run, matching,
                                   _verified_pairs(database), dict(timings)))
    return results


def _result(found: list[pycolmap.Reconstruction], out_dir: Path, settings: SfmSettings,
            matching: str, pairs: int, timings_s: dict[str, float]) -> SfmResult:
    model_dir = None
    if found:
        model_dir = out_dir / "largest"
        model_dir.mkdir()
        found[0].write_binary(model_dir)
    return SfmResult(models=[SparseModel.of(r) for r in found], model_dir=model_dir,
                     matching=matching, verified_pairs=pairs, upsampled=settings.upsample,
                     seed=settings.seed, timings_s=timings_s)


@contextmanager
def quiet_colmap():
    """COLMAP logs every step, and its failures ("Failed to create any sparse model") at ERROR,
    through glog on stderr; the check reports what matters itself, so only FATAL gets through."""
    before = pycolmap.logging.minloglevel
    pycolmap.logging.minloglevel = 3
    try:
        yield
    finally:
        pycolmap.logging.minloglevel = before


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


def pairing(n_images: int, settings: SfmSettings) -> str:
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
    options.num_threads = settings.map_threads
    options.mapper.num_threads = settings.map_threads
    options.random_seed = settings.seed
    options.mapper.random_seed = settings.seed
    options.triangulation.random_seed = settings.seed
    # The plan's intrinsics are exact: hold them fixed in every bundle adjustment and pose fit.
    options.ba_refine_focal_length = False
    options.ba_refine_principal_point = False
    options.ba_refine_extra_params = False
    options.mapper.abs_pose_refine_focal_length = False
    options.mapper.abs_pose_refine_extra_params = False
    options.use_prior_position = settings.position_priors
    m = settings.mapper
    options.min_model_size = m.min_model_size
    options.min_num_matches = m.min_num_matches
    options.mapper.init_min_num_inliers = m.init_min_inliers
    options.mapper.init_min_tri_angle = m.init_min_tri_angle_deg
    options.mapper.abs_pose_min_num_inliers = m.register_min_inliers
    options.mapper.abs_pose_min_inlier_ratio = m.register_min_inlier_ratio
    out_dir.mkdir(parents=True, exist_ok=True)
    try:
        found = pycolmap.incremental_mapping(database, image_dir, out_dir, options,
                                             next_image_callback=on_image)
    except Exception as exc:  # pycolmap raises plain RuntimeError/ValueError from C++
        raise StageError(f"recon: COLMAP incremental mapping failed ({exc})") from None
    return sorted(found.values(), key=lambda r: r.num_reg_images(), reverse=True)
