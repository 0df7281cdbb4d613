"""A second opinion: the same SfM steps run by the `colmap` program (Debian's COLMAP 3.8) instead
of pycolmap, read back and scored the same way (the check's `engine = "colmap-cli"`)."""

from __future__ import annotations

import shutil
import sqlite3
import subprocess
import time
from pathlib import Path

import numpy as np

from vcpp.errors import StageError
from vcpp.model.camera import Camera
from vcpp_recon.colmap_model import read_models
from vcpp_recon.sfm import MIN_INLIERS, SfmResult, SfmSettings, pairing

STEP_TIMEOUT_S = 3600


def run_sfm(image_dir: Path, names: list[str], camera: Camera, positions_m: np.ndarray,
            work_dir: Path, settings: SfmSettings, seeds: tuple[int, ...] = (0,)) -> list[SfmResult]:
    """sfm.run_sfm with ``colmap feature_extractor``, ``exhaustive_matcher`` /
    ``sequential_matcher`` and ``mapper`` (CPU, the intrinsics held fixed, the same mapper
    thresholds); the models are read back through the guarded reader."""
    program = shutil.which("colmap")
    if program is None:
        raise StageError("recon: engine colmap-cli needs the colmap program (apt-get install colmap)")
    matching = pairing(len(names), settings)
    if matching == "spatial" or settings.position_priors:
        raise StageError("recon: engine colmap-cli runs exhaustive or sequential matching only "
                         "(COLMAP 3.8 keeps position priors in another database layout); set "
                         "matching = \"exhaustive\" or \"sequential\"")
    work_dir.mkdir(parents=True, exist_ok=True)
    features = work_dir / "features.db"
    features.unlink(missing_ok=True)
    (work_dir / "images.txt").write_text("".join(f"{n}\n" for n in names))
    start = time.perf_counter()
    _run(program, "feature_extractor", database_path=features, image_path=image_dir,
         image_list_path=work_dir / "images.txt", **{
             "ImageReader.camera_model": "PINHOLE", "ImageReader.single_camera": 1,
             "ImageReader.camera_params": f"{camera.fx_px},{camera.fy_px},{camera.cx_px},{camera.cy_px}",
             "SiftExtraction.use_gpu": 0, "SiftExtraction.num_threads": settings.threads,
             "SiftExtraction.max_num_features": settings.max_features,
             "SiftExtraction.peak_threshold": settings.peak_threshold,
             "SiftExtraction.first_octave": -1 if settings.upsample else 0})
    extract_s = time.perf_counter() - start
    results, match_s = [], 0.0
    for k, seed in enumerate(seeds):  # matching once, or per seed (rematch), as sfm.run_sfm
        database = work_dir / f"database_{seed}.db"
        shutil.copyfile(features if k == 0 or settings.rematch else matched, database)
        if k == 0 or settings.rematch:
            start = time.perf_counter()
            _match(program, database, matching, settings, seed)
            match_s, matched = time.perf_counter() - start, database
        results.append(_map(program, database, image_dir, work_dir / f"sparse_{seed}",
                            settings, matching, seed, {"extract": extract_s, "match": match_s}))
    return results


def _match(program: str, database: Path, matching: str, settings: SfmSettings, seed: int) -> None:
    overlap = {"SequentialMatching.overlap": settings.neighbours} if matching == "sequential" else {}
    _run(program, f"{matching}_matcher", database_path=database, random_seed=seed, **{
        "SiftMatching.use_gpu": 0, "SiftMatching.num_threads": settings.threads,
        "SiftMatching.min_num_inliers": MIN_INLIERS, **overlap})


def _map(program: str, database: Path, image_dir: Path, out_dir: Path, settings: SfmSettings,
         matching: str, seed: int, timings_s: dict[str, float]) -> SfmResult:
    start = time.perf_counter()
    m = settings.mapper
    out_dir.mkdir(parents=True, exist_ok=True)
    _run(program, "mapper", database_path=database, image_path=image_dir, output_path=out_dir,
         random_seed=seed, **{
             "Mapper.num_threads": settings.map_threads, "Mapper.ba_refine_focal_length": 0,
             "Mapper.ba_refine_principal_point": 0, "Mapper.ba_refine_extra_params": 0,
             "Mapper.min_model_size": m.min_model_size, "Mapper.min_num_matches": m.min_num_matches,
             "Mapper.init_min_num_inliers": m.init_min_inliers,
             "Mapper.init_min_tri_angle": m.init_min_tri_angle_deg,
             "Mapper.abs_pose_min_num_inliers": m.register_min_inliers,
             "Mapper.abs_pose_min_inlier_ratio": m.register_min_inlier_ratio})
    map_s = time.perf_counter() - start
    written = sorted((p for p in out_dir.iterdir() if p.is_dir() and p.name.isdigit()),
                     key=lambda p: int(p.name))
    models = read_models(out_dir) if written else []
    largest = max(written, key=_registered, default=None)
    return SfmResult(models=models, model_dir=largest, matching=matching,
                     verified_pairs=_verified_pairs(database), upsampled=settings.upsample, seed=seed,
                     timings_s={**timings_s, "map": map_s})


def _registered(folder: Path) -> int:
    """Registered images of the model in ``folder`` (images.bin's leading count)."""
    with open(folder / "images.bin", "rb") as f:
        return int.from_bytes(f.read(8), "little")


def _run(program: str, command: str, **options) -> None:
    """One COLMAP command, its log captured (shown only, last line, when it fails)."""
    args = [program, command] + [f"--{k}={v}" for k, v in options.items()]
    try:
        done = subprocess.run(args, capture_output=True, text=True, timeout=STEP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        raise StageError(f"recon: colmap {command} ran past {STEP_TIMEOUT_S} s") from None
    if done.returncode != 0:
        last = (done.stderr.strip() or done.stdout.strip() or "no output").splitlines()[-1]
        raise StageError(f"recon: colmap {command} failed (exit {done.returncode}): {last}")


def _verified_pairs(database: Path) -> int:
    """Image pairs with at least MIN_INLIERS verified matches (COLMAP 3.8's database layout)."""
    with sqlite3.connect(database) as db:
        (count,) = db.execute("SELECT COUNT(*) FROM two_view_geometries WHERE rows >= ?",
                              (MIN_INLIERS,)).fetchone()
    return int(count)
