"""`vcpp view`: plan.html opened in real headless Chromium renders the scene with its coverage
colours and no console errors (UAV and arm plans); plan.glb holds the same layers."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import pytest
import trimesh
from PIL import Image

from vcpp.cli import main
from vcpp.view.browser import console_lines, run_page
from vcpp.view.layers import CLASSES, coverage_class, fleet_paths, join_legs, split_at_home

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
needs_chromium = pytest.mark.skipif(not (shutil.which("chromium") or shutil.which("chromium-browser")),
                                    reason="headless Chromium is not installed (.ci/run installs it)")


def test_coverage_classes():
    assert coverage_class(np.array([0, 1, 2, 3, 5]), 2).tolist() == [0, 1, 2, 3, 3]
    assert coverage_class(np.array([0, 1, 2]), 1).tolist() == [0, 2, 3]


def test_path_is_split_into_sorties_at_home():
    home = np.zeros(3)
    legs = [{"points_m": [[0, 0, 0], [0, 0, 5], [1, 0, 5]]}, {"points_m": [[1, 0, 5], [0, 0, 0], [2, 0, 5]]},
            {"points_m": [[2, 0, 5], [0, 0, 0]]}]
    path = join_legs(legs)
    assert len(path) == 6  # the shared leg ends counted once
    sorties = split_at_home(path, home)
    assert [len(s) for s in sorties] == [4, 3]
    assert all(np.allclose(s[0], home) and np.allclose(s[-1], home) for s in sorties)


def test_fleet_sorties_are_drawn_per_vehicle():
    fleet = {"sorties": [{"vehicle": 1, "legs": [[[[0, 0, 0], [0, 0, 5]], 1.0], [[[0, 0, 5], [0, 0, 0]], 1.0]]},
                         {"vehicle": 2, "legs": [[[[9, 0, 0], [9, 0, 5], [9, 0, 0]], 2.0]]},
                         {"vehicle": 1, "legs": [[[[0, 0, 0], [1, 0, 5], [0, 0, 0]], 2.0]]}],
             "vehicles": [{"vehicle": 1, "home_m": [0, 0, 0]}, {"vehicle": 2, "home_m": [9, 0, 0]}]}
    paths, names, homes = fleet_paths(fleet)
    assert names == ["vehicle 1 sortie 1", "vehicle 2 sortie 1", "vehicle 1 sortie 2"]
    assert [len(p) for p in paths] == [3, 3, 3] and homes.tolist() == [[0, 0, 0], [9, 0, 0]]


def plan(tmp_path: Path, mission: str, edit=None) -> Path:
    path = MISSIONS / mission
    if edit is not None:  # only for missions that name no other file
        path = tmp_path / mission
        path.write_text(edit((MISSIONS / mission).read_text()))
    out = tmp_path / "plan"
    assert main(["plan", str(path), "-o", str(out), "--quiet"]) in (0, 1)
    return out


def rendered(page: Path, tmp_path: Path) -> tuple[np.ndarray, str, list[str]]:
    """Screenshot (RGB array), DOM and console lines of ``page`` in headless Chromium."""
    png = tmp_path / "shot.png"
    done = run_page(page, "--window-size=1400,900", f"--screenshot={png}", "--dump-dom")
    assert done.returncode == 0 and png.is_file(), done.stderr[-2000:]
    return np.asarray(Image.open(png).convert("RGB")).astype(int), done.stdout, console_lines(done.stderr)


def colour_share(rgb: np.ndarray, hex_colour: str, tol: int = 60) -> float:
    """Share of pixels whose hue direction matches ``hex_colour`` (flat shading darkens faces,
    so the colour is compared after scaling each pixel to the colour's brightness)."""
    target = np.array([int(hex_colour[i:i + 2], 16) for i in (1, 3, 5)], float)
    bright = rgb.max(axis=-1, keepdims=True).clip(1)
    scaled = rgb * (target.max() / bright)
    close = np.abs(scaled - target).max(axis=-1) < tol
    return float((close & (bright[..., 0] > 60)).mean())


def check_page(plan_dir: Path, tmp_path: Path, expect: list[int]):
    rgb, dom, console = rendered(plan_dir / "plan.html", tmp_path)
    body = re.search(r"<body[^>]*>", dom).group(0)
    assert int(re.search(r'data-vcpp-rendered="(\d+)"', body).group(1)) >= 5, body  # WebGL drew the traces
    assert "data-vcpp-errors" not in dom, re.search(r'data-vcpp-errors="[^"]*"', dom).group(0)
    assert not [line for line in console if re.search(r"Uncaught|Error|WARN", line)], console
    scene = rgb[:, 450:]  # right of the legend, whose swatches carry the same colours
    assert len(np.unique(scene.reshape(-1, 3), axis=0)) > 200  # not blank
    assert scene.std() > 10
    for k in expect:
        assert colour_share(scene, CLASSES[k][1]) > 2e-4, (CLASSES[k][0], colour_share(scene, CLASSES[k][1]))


def check_glb(plan_dir: Path):
    glb = trimesh.load(plan_dir / "plan.glb")
    doc = json.loads((plan_dir / "plan.json").read_text())
    faces = sum(len(g.faces) for name, g in glb.geometry.items() if name.startswith("patches_"))
    with np.load(plan_dir / "scene" / "patches.npz") as arrays:  # the pieces of the real surface
        pieces = len(arrays["surface_patch"]) if "surface_patch" in arrays else doc["coverage"]["patches"]
    assert faces == pieces
    assert {"target", "frustums", "home", "path_1"} <= set(glb.geometry)
    assert len(glb.geometry["frustums"].vertices) == 16 * len(doc["viewpoints"])  # 8 edges each


@needs_chromium
@pytest.mark.slow
def test_uav_plan_renders_with_uncovered_patches_in_red(tmp_path, capsys):
    out = plan(tmp_path, "01_box_inspection.toml",
               lambda t: t.replace("distance_m = 12.0", "distance_m = 12.0\nmax_candidates = 4"))
    assert main(["view", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    doc = json.loads((out / "plan.json").read_text())
    counts = np.array(doc["coverage"]["per_patch_count"])
    assert (counts == 0).any() and (counts == 1).any()  # the view must show both
    check_glb(out)
    check_page(out, tmp_path, expect=[0, 2])
    html = (out / "plan.html").read_text()
    assert not re.search(r"<(script|link)[^>]+(src|href)=", html)  # all inline; Chromium runs offline


@needs_chromium
@pytest.mark.slow
def test_arm_plan_renders(tmp_path, capsys):
    out = plan(tmp_path, "40_arm_fixed_table.toml")
    assert main(["view", str(out), "-o", str(tmp_path / "view"), "--png", "--size", "900x600"]) == 0
    assert (tmp_path / "view" / "plan.png").is_file()
    assert Image.open(tmp_path / "view" / "plan.png").size == (900, 600)
    for name in ("plan.html", "plan.glb"):
        shutil.copy(tmp_path / "view" / name, out / name)
    check_glb(out)
    check_page(out, tmp_path, expect=[2, 3])
    assert "tool path" in (out / "plan.html").read_text()


def test_view_of_a_folder_without_plan_is_one_line_exit_2(tmp_path, capsys):
    assert main(["view", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("vcpp: error: not a plan folder") and len(err.splitlines()) == 1
    assert not (tmp_path / "plan.html").exists()


def test_bad_png_size_is_rejected_before_work(tmp_path, capsys):
    assert main(["view", str(tmp_path), "--size", "big"]) == 2
    assert "--size: expected WIDTHxHEIGHT" in capsys.readouterr().err
