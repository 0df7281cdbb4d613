"""`vcpp plan`: exit codes, one-line errors, and no partial output on failure."""

import subprocess
import sys
from pathlib import Path

from vcpp.cli import main

MISSIONS = Path(__file__).resolve().parents[1] / "missions"

BOX = (MISSIONS / "01_box_inspection.toml").read_text()


def plan(tmp_path: Path, text: str, capsys):
    path = tmp_path / "m.toml"
    path.write_text(text)
    out = tmp_path / "out"
    code = main(["plan", str(path), "-o", str(out), "--quiet"])
    return code, capsys.readouterr(), out


def test_plan_box_succeeds(tmp_path, capsys):
    code, io, out = plan(tmp_path, BOX, capsys)
    assert code == 0, io.err
    assert "coverage at gamma=1: 100.00%" in io.out and "geodetic origin: lat 60.1699000" in io.out
    assert {"plan.json", "viewpoints.csv", "coverage.ply"} <= {p.name for p in out.iterdir()}
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".out.")]  # staging removed


def test_requirement_not_met_exits_1_with_shortfall(tmp_path, capsys):
    text = BOX.replace("distance_m = 12.0", "distance_m = 12.0\nmax_candidates = 3")
    code, io, out = plan(tmp_path, text, capsys)
    assert code == 1 and "requirement not met" in io.err and "needed" in io.err
    assert (out / "plan.json").is_file()  # the best effort is still written, and said to fall short


def test_bad_mission_is_one_line_exit_2_no_output(tmp_path, capsys):
    code, io, out = plan(tmp_path, BOX.replace("ratio = 1.0", "ratio = 2.0"), capsys)
    assert code == 2 and io.err.strip() == "vcpp: error: requirement.ratio: must be in (0, 1], got 2.0"
    assert not out.exists()


def test_declared_option_range_is_one_line_exit_2_no_output(tmp_path, capsys):
    code, io, out = plan(tmp_path, BOX.replace("distance_m = 12.0", "distance_m = -12.0"), capsys)
    assert code == 2 and io.err.strip() == "vcpp: error: sampler.distance_m: must be > 0 m, got -12.0"
    assert not out.exists()


def test_unknown_stage_lists_installed(tmp_path, capsys):
    code, io, out = plan(tmp_path, BOX.replace('name = "offset"', 'name = "ofset"'), capsys)
    assert code == 2 and "sampler.name: no sampler named 'ofset' is installed (did you mean 'offset'?) (installed:" in io.err
    assert not out.exists()


def test_unknown_option_is_named(tmp_path, capsys):
    code, io, _ = plan(tmp_path, BOX.replace("clearance_m = 3.0", "clearence_m = 3.0"), capsys)
    assert code == 2 and "platform: unknown key 'clearence_m' (did you mean 'clearance_m'?)" in io.err


def test_missing_and_unreadable_meshes(tmp_path, capsys):
    mesh_mission = BOX.replace('name = "box"\nsize_m = [20.0, 30.0, 15.0]', 'name = "mesh"\nfile = "part.obj"')
    code, io, out = plan(tmp_path, mesh_mission, capsys)
    assert code == 2 and "mesh file not found" in io.err and not out.exists()
    (tmp_path / "part.obj").write_text("this is not a mesh\n")
    code, io, out = plan(tmp_path, mesh_mission, capsys)
    assert code == 2 and "part.obj" in io.err and len(io.err.strip().splitlines()) == 1
    assert not out.exists()


def test_console_script_runs():
    done = subprocess.run([sys.executable, "-m", "vcpp.cli", "--version"], capture_output=True, text=True)
    assert done.returncode == 0 and done.stdout.startswith("vcpp ")


def test_scene_command_writes_meshes(tmp_path, capsys):
    path = tmp_path / "m.toml"
    path.write_text(BOX.replace('size_m = [20.0, 30.0, 15.0]', 'size_m = [20.0, 30.0, 15.0]\nobstacles = [{size_m = [5.0, 5.0, 5.0], center_xy_m = [30.0, 0.0]}]'))
    assert main(["scene", str(path), "-o", str(tmp_path / "scene")]) == 0
    names = {p.name for p in (tmp_path / "scene").iterdir()}
    assert {"targets.ply", "obstacles.ply", "scene.glb"} <= names
    import trimesh

    glb = trimesh.load(tmp_path / "scene" / "scene.glb")
    assert set(glb.geometry) == {"box", "obstacle0"}
