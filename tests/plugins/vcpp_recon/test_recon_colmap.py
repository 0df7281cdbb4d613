"""`colmap` checker and exporter: reading text and binary models, scoring them, bad inputs."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pycolmap
import pytest
from scipy.spatial.transform import Rotation

from vcpp.errors import InputFileError
from vcpp.stages import StageContext, run_check
from vcpp_recon.align import Similarity
from vcpp_recon.checkers import ColmapChecker
from vcpp_recon.colmap_text import write_model_text
from vcpp_recon.plan_input import load_plan

MODEL_FROM_PLAN = Similarity(scale=0.25, rotation=Rotation.from_euler("zyx", [30, 10, -50], degrees=True).as_matrix(),
                             translation_m=np.array([4.0, -2.0, 7.0]))


def ctx() -> StageContext:
    return StageContext(mission_dir=Path("."), rng=np.random.default_rng(5))


def write(rec: pycolmap.Reconstruction, folder: Path, binary: bool) -> Path:
    folder.mkdir(parents=True)
    (rec.write_binary if binary else rec.write_text)(folder)
    return folder


@pytest.mark.parametrize("binary", [False, True])
def test_full_model_scores_every_camera_placed_and_full_recall(ring_plan, tmp_path, binary, synthetic_model):
    plan = load_plan(ring_plan)
    model = write(synthetic_model(plan, np.arange(len(plan.ids)), MODEL_FROM_PLAN), tmp_path / "m", binary)
    assert {p.suffix for p in model.iterdir()} == ({".bin"} if binary else {".txt"})
    report = run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())
    m = report.metrics
    assert report.passed, report.lines
    assert m["registered"] == m["placed"] == 36 and m["models"] == 1
    assert m["alignment"]["scale"] == pytest.approx(1 / 0.25, rel=1e-6)
    assert m["position_error_m"]["max"] < 1e-6 and m["rotation_error_deg"]["max"] < 1e-4
    assert m["surface"][-1]["precision"] == pytest.approx(1.0)
    assert m["surface"][-1]["recall"] > 0.95
    assert m["missing"] == [] and m["unmatched_images"] == []
    written = json.loads((tmp_path / "out" / "colmap_report.json").read_text())
    assert written["placed"] == 36 and len(written["per_patch_completeness"]) == len(plan.patches)


def test_missing_viewpoints_and_one_unreconstructed_side_are_reported(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    keep = np.arange(0, len(plan.ids), 2)
    not_north = lambda p: p[:, 1] < 5.9  # no points on the north wall (y = +6 m)
    model = write(synthetic_model(plan, keep, MODEL_FROM_PLAN, point_mask=not_north), tmp_path / "m", False)
    report = run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())
    m = report.metrics
    assert m["registered"] == m["placed"] == 18
    assert m["missing"] == [plan.ids[k] for k in range(1, 36, 2)]
    tau2 = m["surface"][-1]
    assert tau2["recall_by_side"]["north"] < 0.05
    assert min(tau2["recall_by_side"][s] for s in ("east", "south", "west")) > 0.9
    assert not report.passed and any("registered 50%" in line for line in report.lines)
    assert any(line.startswith("colmap: missing (18): vp0001, vp0003") for line in report.lines)


def test_completeness_map_is_a_coloured_mesh_of_the_patches(ring_plan, tmp_path, synthetic_model):
    import trimesh

    plan = load_plan(ring_plan)
    not_north = lambda p: p[:, 1] < 5.9
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN, point_mask=not_north), tmp_path / "m", True)
    run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())
    mesh = trimesh.load(tmp_path / "out" / "colmap_completeness.ply", process=False)
    assert len(mesh.faces) == len(plan.patches)
    colours = mesh.visual.face_colors
    north = plan.patches.normals[:, 1] > 0.9
    # red, except along the edges, where points of the next wall lie within tau
    assert np.mean(colours[north, 0] == 255) > 0.8 and np.mean(colours[north, 1] == 0) > 0.8
    assert np.mean(colours[~north & (plan.patches.normals[:, 2] < 0.5), 1] == 255) > 0.9  # green


def test_model_folder_with_missing_files_is_reported(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN), tmp_path / "m", False)
    (model / "points3D.txt").unlink()
    with pytest.raises(InputFileError, match=r"not a COLMAP model \(missing points3D.txt\|.bin"):
        run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())
    with pytest.raises(InputFileError, match="COLMAP model folder not found"):
        run_check(ColmapChecker(), tmp_path / "nowhere", ring_plan, tmp_path / "out", ctx())


def test_empty_reconstruction_is_reported(ring_plan, tmp_path):
    empty = pycolmap.Reconstruction()
    model = write(empty, tmp_path / "m", True)
    with pytest.raises(InputFileError, match="has no registered images"):
        run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())


def test_image_names_matching_no_viewpoint_are_reported(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    names = [f"DJI_{k:04d}.JPG" for k in range(36)]
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN, names=names), tmp_path / "m", False)
    with pytest.raises(InputFileError, match="no image name in the model matches a planned viewpoint id"):
        run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())


def test_colmap_checker_needs_the_plan(tmp_path):
    with pytest.raises(InputFileError, match="--plan"):
        run_check(ColmapChecker(), tmp_path, None, tmp_path / "out", ctx())


def test_model_in_sparse_0_subfolder_is_found(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN), tmp_path / "proj" / "sparse" / "0", True)
    report = run_check(ColmapChecker(), tmp_path / "proj", ring_plan, tmp_path / "out", ctx())
    assert report.metrics["placed"] == 36


def test_exported_planned_model_reads_back_with_the_planned_poses(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    names = [f"{i}.jpg" for i in plan.ids]
    paths = write_model_text(plan.camera, plan.viewpoints, names, tmp_path / "colmap")
    assert sorted(p.name for p in paths) == ["cameras.txt", "images.txt", "points3D.txt"]
    rec = pycolmap.Reconstruction()
    rec.read_text(tmp_path / "colmap")
    assert rec.num_reg_images() == 36 and rec.num_points3D() == 0
    cam = rec.cameras[1]
    assert cam.model_name == "PINHOLE" and (cam.width, cam.height) == (400, 300)
    target = np.array([3.0, -2.0, 6.0])
    for image in rec.images.values():
        k = plan.ids.index(image.name[:-4])
        assert np.allclose(image.projection_center(), plan.viewpoints.positions_m[k], atol=1e-9)
        assert np.allclose(image.viewing_direction(), plan.viewpoints.directions[k], atol=1e-9)
        x = plan.viewpoints.rotations[k].T @ (target - plan.viewpoints.positions_m[k])
        uv = plan.camera.K @ (x / x[2])
        assert np.allclose(image.project_point(target), uv[:2], atol=1e-6)
    quaternion = (tmp_path / "colmap" / "images.txt").read_text().splitlines()[4].split()[1:5]
    assert float(quaternion[0]) >= 0.0  # w first, non-negative


def test_exported_planned_model_scores_as_placed_but_without_points(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    write_model_text(plan.camera, plan.viewpoints, [f"{i}.jpg" for i in plan.ids], tmp_path / "colmap")
    report = run_check(ColmapChecker(), tmp_path / "colmap", ring_plan, tmp_path / "out", ctx())
    assert report.metrics["placed"] == 36 and report.metrics["points"] == 0
    assert report.metrics["surface"][0]["recall"] == 0.0
    assert not report.passed and "recall 0.00 < 0.50" in report.lines[-2]


def test_images_named_by_the_camera_are_matched_by_their_gps_positions(ring_plan, tmp_path, synthetic_model):
    from vcpp.geo import LocalFrame

    plan = load_plan(ring_plan)
    names = [f"DJI_{k + 100:04d}.JPG" for k in range(36)]
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN, names=names), tmp_path / "m", True)
    noisy = plan.viewpoints.positions_m + np.random.default_rng(2).normal(scale=1.0, size=(36, 3))
    lat, lon, alt = LocalFrame(plan.scene.origin).to_geodetic(noisy).T
    rows = ["name,lat_deg,lon_deg,alt_m"] + [f"{n},{a:.10f},{b:.10f},{c:.4f}" for n, a, b, c in zip(names, lat, lon, alt)]
    (tmp_path / "gps.csv").write_text("\n".join(rows[:30]) + "\n")  # six photos lost their GPS tag
    checker = ColmapChecker(ColmapChecker.Options(positions_csv=str(tmp_path / "gps.csv")))
    report = run_check(checker, model, ring_plan, tmp_path / "out", ctx())
    assert report.metrics["registered"] == report.metrics["placed"] == 36
    assert report.metrics["position_error_m"]["max"] < 1e-6  # scored against the plan, not the GPS
    assert any("36 images matched to viewpoints by recorded position" in line for line in report.lines)


def test_positions_file_without_a_known_header_is_reported(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN), tmp_path / "m", True)
    (tmp_path / "gps.csv").write_text("file,x,y,z\na,1,2,3\n")
    checker = ColmapChecker(ColmapChecker.Options(positions_csv=str(tmp_path / "gps.csv")))
    with pytest.raises(InputFileError, match="need a header name,lat_deg,lon_deg,alt_m or name,east_m"):
        run_check(checker, model, ring_plan, tmp_path / "out", ctx())


def test_a_project_split_into_sub_models_counts_as_several_models(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    write(synthetic_model(plan, np.arange(0, 24), MODEL_FROM_PLAN), tmp_path / "proj" / "sparse" / "0", True)
    other = Similarity(scale=3.0, rotation=np.eye(3), translation_m=np.zeros(3))  # its own frame
    write(synthetic_model(plan, np.arange(22, 36), other), tmp_path / "proj" / "sparse" / "1", True)
    report = run_check(ColmapChecker(), tmp_path / "proj", ring_plan, tmp_path / "out", ctx())
    m = report.metrics
    assert m["model_sizes"] == [24, 14] and m["models"] == 2
    assert m["registered"] == m["placed"] == 24  # the largest model is the one scored
    assert "2 models (one is needed)" in report.lines[-2]
    assert "2 sub-models, the largest scored" in report.lines[0]


def test_an_overlapping_partial_model_does_not_count_as_a_split(ring_plan, tmp_path, synthetic_model):
    # COLMAP's mapper can keep a partial model whose images all made it into the big one
    plan = load_plan(ring_plan)
    write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN), tmp_path / "proj" / "0", True)
    write(synthetic_model(plan, np.arange(5, 16), MODEL_FROM_PLAN), tmp_path / "proj" / "1", True)
    report = run_check(ColmapChecker(), tmp_path / "proj", ring_plan, tmp_path / "out", ctx())
    assert report.metrics["model_sizes"] == [36, 11] and report.metrics["models"] == 1
    assert report.passed


def test_recon_on_a_folder_without_a_plan_is_reported(tmp_path):
    from vcpp_recon.checkers import ReconChecker

    with pytest.raises(InputFileError, match="not a plan folder"):
        run_check(ReconChecker(), tmp_path, None, tmp_path / "out", ctx())
    assert not (tmp_path / "out").exists()


def test_recon_on_a_plan_without_viewpoints_is_reported(tmp_path, write_plan):
    from vcpp_recon.checkers import ReconChecker

    plan = write_plan(tmp_path / "plan", np.zeros((0, 3)), np.zeros((0, 3, 3)))
    with pytest.raises(InputFileError, match="the plan has no viewpoints to check"):
        run_check(ReconChecker(), plan, None, tmp_path / "out", ctx())


def test_three_cameras_0_7_m_off_in_a_noisy_model_are_reported_misplaced(ring_plan, tmp_path, synthetic_model):
    """Issue 18: the fit must be the consistent majority's, so the three keep their 0.7 m error
    (a fit with the 0.4 m tolerance as inlier radius spread it over every camera)."""
    plan = load_plan(ring_plan)
    offsets = np.random.default_rng(4).normal(scale=0.03, size=(36, 3))
    off = [5, 6, 7]
    offsets[off] += [0.0, 0.0, 0.7]
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN, centre_offsets_m=offsets),
                  tmp_path / "m", True)
    report = run_check(ColmapChecker(), model, ring_plan, tmp_path / "out", ctx())
    m = report.metrics
    assert m["misplaced"] == [plan.ids[k] for k in off] and m["placed"] == 33
    errors = np.array([v["position_error_m"] for v in m["viewpoints"]])
    assert np.all(np.abs(errors[off] - 0.7) < 0.15) and np.all(np.delete(errors, off) < 0.2)
    fit = m["alignment"]
    assert set(fit["outliers"]) >= {plan.ids[k] for k in off} and fit["inliers"] >= 30
    assert 0.02 < fit["inlier_sigma_m"] < 0.05 and fit["inlier_threshold_m"] < 0.2
    assert [v["fit_inlier"] for v in m["viewpoints"]][5:8] == [False] * 3
    assert any("misplaced (3): vp0005, vp0006, vp0007" in line for line in report.lines)
    assert any("fit on" in line and "inlier radius" in line for line in report.lines)


def test_the_same_noisy_model_scores_the_same_whatever_the_seed(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    offsets = np.random.default_rng(8).normal(scale=0.1, size=(36, 3))
    model = write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN, centre_offsets_m=offsets),
                  tmp_path / "m", True)
    reports = [run_check(ColmapChecker(), model, ring_plan, tmp_path / f"out{s}",
                                     StageContext(mission_dir=Path("."), rng=np.random.default_rng(s)))
               for s in (1, 2)]
    a, b = (r.metrics for r in reports)
    assert a["viewpoints"] == b["viewpoints"] and a["surface"] == b["surface"]
    assert a["position_error_m"] == b["position_error_m"]


def test_a_model_in_kaptures_reconstruction_folder_is_found(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    write(synthetic_model(plan, np.arange(36), MODEL_FROM_PLAN), tmp_path / "kapture" / "reconstruction", False)
    report = run_check(ColmapChecker(), tmp_path / "kapture", ring_plan, tmp_path / "out", ctx())
    assert report.metrics["placed"] == 36
