"""Whole prediction (render -> SfM -> scores) on a box building, and degraded plans scoring lower.

Each run renders 18-36 views at 400 x 300 and runs pycolmap; COLMAP varies slightly from seed to
seed (RANSAC), so the assertions have margins."""

from __future__ import annotations

import fcntl
import json
from pathlib import Path

import numpy as np
import pytest

from vcpp.stages import CheckReport, StageContext, run_check
from vcpp_recon.checkers import ColmapChecker, ReconChecker
from vcpp_recon.options import ReconOptions

pytestmark = pytest.mark.slow
# 400 x 300 renders (a sixth of the pixels of the missions' 1024 x 768, fewer SIFT features):
# COLMAP's mapper thresholds (100 / 30 inliers, which the missions use) halved for them, an
# allowance these tests make, not a measured optimum; two seeds, the spread
OPTIONS = ReconOptions(init_min_inliers=50, register_min_inliers=15, repeats=2)
WALLS = ("north", "east", "south", "west")


def predict(write_plan, folder: Path, positions, rotations):
    plan = write_plan(folder / "plan", positions, rotations)
    ctx = StageContext(mission_dir=folder, rng=np.random.default_rng(11))
    return run_check(ReconChecker(OPTIONS), plan, None, folder / "out", ctx)


@pytest.fixture(scope="session")
def full(tmp_path_factory, write_plan, ring_views, worker_id):
    """The 36-view plan checked once per test session, not once per xdist worker (the
    pytest-xdist recipe: the first worker to get here runs it under a file lock, the others
    read its report from the folder all workers share)."""
    if worker_id == "master":
        return predict(write_plan, tmp_path_factory.mktemp("full"), *ring_views)
    shared = tmp_path_factory.getbasetemp().parent / "recon_full"
    shared.mkdir(exist_ok=True)
    with open(shared / "lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if not (shared / "report.json").is_file():
            r = predict(write_plan, shared, *ring_views)
            (shared / "report.json").write_text(json.dumps(
                {"checker": r.checker, "passed": r.passed, "metrics": r.metrics,
                 "lines": list(r.lines), "files": [str(f) for f in r.files]}))
    done = json.loads((shared / "report.json").read_text())
    return CheckReport(**{**done, "lines": tuple(done["lines"]), "files": tuple(Path(f) for f in done["files"])})


def tau2(report):
    return report.metrics["surface"][-1]


def test_good_plan_registers_into_one_model_and_covers_the_walls(full):
    m = full.metrics
    assert m["planned"] == 36 and m["rendering"]["images"] == 36 and m["matching"] == "exhaustive"
    assert m["registered_ratio"] >= 0.85 and m["placed_ratio"] >= 0.85
    assert m["model_sizes"][0] >= 30 and m["models"] <= 2
    assert m["mean_reprojection_error_px"] < 1.0 and m["mean_track_length"] > 3.0
    assert m["position_error_m"]["median"] < 0.3 and m["rotation_error_deg"]["median"] < 1.0
    assert tau2(full)["precision"] > 0.9 and tau2(full)["recall"] > 0.4
    assert min(tau2(full)["recall_by_side"][w] for w in WALLS) > 0.5
    # the roof is seen only at grazing angles from 6 m above it: the score says so
    assert tau2(full)["recall_by_side"]["roof"] < tau2(full)["recall_by_side"]["north"]


def test_report_files_are_written(full):
    names = {Path(f).name for f in full.files}
    assert {"recon_report.json", "recon_completeness.ply", "recon_images", "recon_model"} <= names
    folder = Path(full.files[0]).parent
    assert len(list((folder / "recon_images").glob("vp*.png"))) == 36
    assert json.loads((folder / "recon_report.json").read_text())["registered"] == full.metrics["registered"]
    assert not [p for p in folder.iterdir() if p.name.startswith("vcpp_recon_")]  # work folder gone


def test_two_seeds_are_reported_with_their_spread_and_the_verdict_counts_them(full):
    runs = full.metrics["runs"]
    assert len(runs) == 2 and runs[1]["seed"] == runs[0]["seed"] + 1
    assert full.passed == all(r["passed"] for r in runs)
    assert any(line.startswith("recon: 2 SfM runs (seeds") for line in full.lines)
    ok = sum(r["passed"] for r in runs)
    assert f"in {ok}/2" in full.lines[-2]


def test_check_colmap_scores_the_kept_model_exactly_as_recon_did(full, tmp_path):
    folder = Path(full.files[0]).parent
    again = run_check(ColmapChecker(), folder / "recon_model", folder.parent / "plan", tmp_path,
                                  StageContext(mission_dir=tmp_path, rng=np.random.default_rng(99)))
    a, b = full.metrics, again.metrics
    assert again.passed == (not a["runs"][0]["failures"])
    assert [v["status"] for v in a["viewpoints"]] == [v["status"] for v in b["viewpoints"]]
    errors = [[v["position_error_m"] or -1.0 for v in m["viewpoints"]] for m in (a, b)]
    assert np.allclose(errors[0], errors[1], rtol=1e-9, atol=1e-12)
    assert a["position_error_m"]["median"] == pytest.approx(b["position_error_m"]["median"], rel=1e-9)
    assert a["surface"][-1]["recall"] == pytest.approx(b["surface"][-1]["recall"], abs=1e-9)


def test_dropping_every_other_viewpoint_breaks_registration(tmp_path_factory, write_plan, ring_views, full):
    positions, rotations = ring_views
    half = predict(write_plan, tmp_path_factory.mktemp("half"), positions[::2], rotations[::2])
    assert half.metrics["planned"] == 18
    assert half.metrics["placed_ratio"] < full.metrics["placed_ratio"] - 0.2 or half.metrics["models"] > 1
    assert tau2(half)["recall"] < tau2(full)["recall"] - 0.15
    assert not half.passed


def test_dropping_the_views_of_one_facade_leaves_it_unreconstructed(tmp_path_factory, write_plan, ring_views, full):
    positions, rotations = ring_views
    keep = positions[:, 1] < 6.0  # behind the north wall's plane: no camera left can see it
    north = predict(write_plan, tmp_path_factory.mktemp("no_north"), positions[keep], rotations[keep])
    sides = tau2(north)["recall_by_side"]
    assert sides["north"] < 0.05 < 0.5 < tau2(full)["recall_by_side"]["north"]
    assert sides["south"] > 0.5
    assert tau2(north)["recall"] < tau2(full)["recall"] - 0.1


def test_spatial_matching_with_position_priors_gives_a_metric_model(tmp_path, write_plan, ring_views):
    plan = write_plan(tmp_path / "plan", *ring_views)
    options = ReconOptions(matching="spatial", position_priors=True, keep_images=False,
                           init_min_inliers=50, register_min_inliers=15)
    report = run_check(ReconChecker(options), plan, None, tmp_path / "out",
                                         StageContext(mission_dir=tmp_path, rng=np.random.default_rng(3)))
    m = report.metrics
    assert m["matching"] == "spatial" and m["verified_pairs"] < 36 * 35 / 2
    assert m["registered_ratio"] >= 0.7
    # the mapper used the planned positions: the model is already in metres, in the plan frame
    assert m["alignment"]["scale"] == pytest.approx(1.0, abs=0.01)
    assert np.allclose(m["alignment"]["translation_m"], 0.0, atol=0.5)
    assert not (tmp_path / "out" / "recon_images").exists()


def test_the_colmap_program_gives_a_second_opinion_scored_the_same_way(tmp_path, write_plan, ring_views, full):
    """engine = "colmap-cli": Debian's COLMAP 3.8 instead of pycolmap, same images, same scoring."""
    import shutil

    if shutil.which("colmap") is None:
        pytest.skip("the colmap program is not installed")
    plan = write_plan(tmp_path / "plan", *ring_views)
    options = ReconOptions(engine="colmap-cli", init_min_inliers=50, register_min_inliers=15,
                           keep_images=False)
    report = run_check(ReconChecker(options), plan, None, tmp_path / "out",
                                         StageContext(mission_dir=tmp_path, rng=np.random.default_rng(11)))
    m = report.metrics
    assert m["engine"] == "colmap-cli" and m["matching"] == "exhaustive"
    assert m["registered_ratio"] >= 0.85 and m["models"] == 1 and m["placed_ratio"] >= 0.85
    assert m["alignment"]["inliers"] >= 25 and tau2(report)["recall"] > 0.4
    assert report.passed == full.passed  # the reference implementation agrees with pycolmap
    assert (tmp_path / "out" / "recon_model" / "images.bin").is_file()


def test_one_seed_gives_the_same_model_twice(full, tmp_path):
    """SfM is reproducible for a seed with every step on one thread (threads = 1 and the mapper's
    map_threads = 1, its default): with the mapper on two, one of mission 50's seeds registered
    four views 25-95 deg off in one run and correctly in the next (BENCHMARKS.md); with SIFT and
    matching on two (threads = 2, the default, for speed), two runs of seed 7 here differed by up
    to ~2e-3 model units."""
    import dataclasses

    from vcpp_recon import sfm
    from vcpp_recon.plan_input import load_plan
    from vcpp_recon.predict import scaled_camera

    folder = Path(full.files[0]).parent
    names = sorted(p.name for p in (folder / "recon_images").glob("vp*.png"))
    plan = load_plan(folder.parent / "plan")
    camera = scaled_camera(plan.camera, OPTIONS.render_settings())
    settings = dataclasses.replace(OPTIONS, threads=1).sfm_settings(max(camera.width_px, camera.height_px))
    assert settings.map_threads == 1 and settings.threads == 1 and len(names) == 36
    runs = [sfm.run_sfm(folder / "recon_images", names, camera, plan.viewpoints.positions_m,
                        tmp_path / f"run{k}", settings, seeds=(7,))[0] for k in range(2)]
    a, b = (r.models[0] for r in runs)
    assert len(a.names) >= 30 and a.names == b.names
    assert np.array_equal(a.centres_m, b.centres_m) and np.array_equal(a.points_m, b.points_m)
