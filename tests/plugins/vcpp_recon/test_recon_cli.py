"""`vcpp check colmap MODEL --plan PLAN` from the command line: verdict, report, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
from scipy.spatial.transform import Rotation

from vcpp_recon.align import Similarity
from vcpp_recon.plan_input import load_plan


def vcpp(*args):
    return subprocess.run([sys.executable, "-m", "vcpp.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=120)


def test_check_colmap_scores_a_binary_model_and_lists_missing_views(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    sim = Similarity(scale=2.0, rotation=Rotation.from_euler("z", 80, degrees=True).as_matrix(),
                     translation_m=np.array([1.0, 2.0, 3.0]))
    rec = synthetic_model(plan, np.arange(1, 36), sim)  # vp0000 was never photographed
    (tmp_path / "model").mkdir()
    rec.write_binary(tmp_path / "model")
    done = vcpp("check", "colmap", tmp_path / "model", "--plan", ring_plan, "-o", tmp_path / "out",
                "--set", "min_registered_ratio=0.95")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "check colmap: passed" in done.stdout
    assert "35/36 registered, 35 placed" in done.stdout
    assert "missing (1): vp0000" in done.stdout
    report = json.loads((tmp_path / "out" / "report.json").read_text())
    assert report["metrics"]["missing"] == ["vp0000"] and report["passed"] is True


def test_check_colmap_on_a_folder_without_a_model_is_one_line_and_exit_2(ring_plan, tmp_path):
    (tmp_path / "model").mkdir()
    (tmp_path / "model" / "cameras.txt").write_text("")
    done = vcpp("check", "colmap", tmp_path / "model", "--plan", ring_plan, "-o", tmp_path / "out")
    assert done.returncode == 2
    assert "not a COLMAP model (missing images.txt|.bin, points3D.txt|.bin" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out" / "colmap_report.json").exists()


def test_check_colmap_writes_its_report_beside_the_plan_never_into_the_model(ring_plan, tmp_path, synthetic_model):
    plan = load_plan(ring_plan)
    rec = synthetic_model(plan, np.arange(36), Similarity(scale=1.0, rotation=np.eye(3), translation_m=np.zeros(3)))
    (tmp_path / "model").mkdir()
    rec.write_binary(tmp_path / "model")
    before = sorted(p.name for p in (tmp_path / "model").iterdir())
    done = vcpp("check", "colmap", tmp_path / "model", "--plan", ring_plan)
    assert done.returncode == 0, done.stdout + done.stderr
    assert sorted(p.name for p in (tmp_path / "model").iterdir()) == before
    assert (ring_plan / "checks" / "colmap" / "report.json").is_file()
