"""`vcpp check coverage`: an independent re-count agrees with an honest plan and catches a false one."""

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from vcpp.cli import main

MISSIONS = Path(__file__).resolve().parents[3] / "missions"


@pytest.fixture(scope="module")
def plan_dir(tmp_path_factory):
    out = tmp_path_factory.mktemp("plan") / "box"
    assert main(["plan", str(MISSIONS / "01_box_inspection.toml"), "-o", str(out), "--quiet"]) == 0
    return out


def check(folder, capsys, *extra):
    code = main(["check", "coverage", str(folder), *extra])
    return code, capsys.readouterr().out


def copy(plan_dir, tmp_path):
    shutil.copytree(plan_dir, tmp_path / "plan")
    return tmp_path / "plan"


def test_honest_plan_passes(plan_dir, capsys):
    code, out = check(plan_dir, capsys)
    assert code == 0, out
    report = json.loads(next((plan_dir / "checks" / "coverage").glob("*.json")).read_text())
    metrics = report.get("metrics", report)
    assert metrics["gap_pp"] <= 0.5
    claimed = json.loads((plan_dir / "plan.json").read_text())["coverage"]["per_patch_count"]
    recomputed = np.array(metrics["recomputed_per_patch_count"])
    assert np.mean(recomputed == np.array(claimed)) > 0.99  # per patch, not only the ratio
    assert metrics["sample_distance_max_m"] < 1e-6


def test_overstated_coverage_fails_and_names_patches(plan_dir, tmp_path, capsys):
    folder = copy(plan_dir, tmp_path)
    doc = json.loads((folder / "plan.json").read_text())
    doc["viewpoints"] = doc["viewpoints"][: len(doc["viewpoints"]) // 2]  # claims kept, half the views gone
    (folder / "plan.json").write_text(json.dumps(doc))
    code, out = check(folder, capsys)
    assert code == 1
    assert "claimed 100.00%" in out and "patch " in out and "recomputed it is not" in out


def test_samples_off_the_surface_fail(plan_dir, tmp_path, capsys):
    folder = copy(plan_dir, tmp_path)
    with np.load(folder / "scene" / "patches.npz") as data:
        arrays = {k: data[k] for k in data.files}
    arrays["centres_m"] = arrays["centres_m"] + 0.5 * arrays["normals"]  # half a metre off the walls
    np.savez_compressed(folder / "scene" / "patches.npz", **arrays)
    code, out = check(folder, capsys)
    assert code == 1 and "off the target surface: max 5.00e-01 m" in out


def test_an_occluder_the_plan_ignored_is_caught(plan_dir, tmp_path, capsys):
    import trimesh

    folder = copy(plan_dir, tmp_path)
    doc = json.loads((folder / "plan.json").read_text())
    eye = np.array(doc["viewpoints"][0]["position_m"])
    screen = trimesh.creation.box(extents=[0.5, 0.5, 0.5])  # right in front of the first camera
    screen.apply_translation(eye + np.array(doc["viewpoints"][0]["rotation"])[:, 2] * 1.0)
    screen.export(folder / "scene" / "obstacles.ply")
    doc["scene"].update(obstacles_file="scene/obstacles.ply", has_obstacles=True)
    (folder / "plan.json").write_text(json.dumps(doc))
    code, out = check(folder, capsys, "--set", "tolerance_pp=0")
    assert code == 1 and "different count" in out and not out.count(" 0 patches with a different count")


def test_not_a_plan_is_one_line_exit_2(tmp_path, capsys):
    code = main(["check", "coverage", str(tmp_path)])
    err = capsys.readouterr().err
    assert code == 2 and "plan.json is missing" in err and len(err.strip().splitlines()) == 1
