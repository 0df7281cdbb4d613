"""Mesh-file and primitive targets: placement, unions, and clear errors for bad files."""

import numpy as np
import pytest
import trimesh

from vcpp.errors import InputFileError, MissionError
from vcpp.testing import context, instantiate
from vcpp_mesh.mesh_file import MeshTarget
from vcpp_mesh.primitives import BoxesTarget, BoxTarget, CylinderTarget


def test_bunny_scaled_upright_on_the_ground(data_dir):
    scene = instantiate(MeshTarget, {"file": str(data_dir / "meshes" / "bunny_3k_derived.ply"),
                                     "height_m": 1.7, "rotate_deg": [90, 0, 0]}).build(context())
    lo, hi = scene.target.bounds
    assert hi[2] - lo[2] == pytest.approx(1.7) and lo[2] == pytest.approx(0.0)
    assert np.allclose((lo[:2] + hi[:2]) / 2, 0.0, atol=1e-9)
    assert scene.ground_z_m == 0.0 and scene.target_names == ("bunny_3k_derived",)


def test_fandisk_scale_per_axis_and_translate(data_dir):
    scene = instantiate(MeshTarget, {"file": str(data_dir / "meshes" / "fandisk.obj"), "scale": [0.1, 0.2, 0.3],
                                     "translate_m": [5, 0, 1], "ground": False}).build(context())
    raw = trimesh.load(data_dir / "meshes" / "fandisk.obj")
    assert np.allclose(scene.target.extents, raw.extents * [0.1, 0.2, 0.3])
    assert scene.ground_z_m is None and scene.target.is_watertight


def test_relative_paths_start_at_the_mission(tmp_path, data_dir):
    (tmp_path / "m").mkdir()
    trimesh.creation.box().export(tmp_path / "m" / "part.stl")
    scene = instantiate(MeshTarget, {"file": "part.stl"}).build(context(mission_dir=tmp_path / "m"))
    assert len(scene.target.faces) == 12


def test_bad_files(tmp_path):
    with pytest.raises(InputFileError, match="mesh file not found"):
        instantiate(MeshTarget, {"file": str(tmp_path / "none.ply")}).build(context())
    bad = tmp_path / "bad.ply"
    bad.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 99\n")
    with pytest.raises(InputFileError, match="bad.ply"):
        instantiate(MeshTarget, {"file": str(bad)}).build(context())
    with pytest.raises(MissionError, match=r"mesh.scale: must be > 0, got -1.0"):
        instantiate(MeshTarget, {"file": "x.ply", "scale": -1.0})


def test_box_and_cylinder_stand_on_the_ground():
    box = instantiate(BoxTarget, {"size_m": [10, 20, 30], "obstacles": [{"size_m": [5, 5, 5], "center_xy_m": [30, 0]}]}).build(context())
    assert np.allclose(box.target.bounds, [[-5, -10, 0], [5, 10, 30]])
    assert len(box.obstacles) == 1 and box.obstacles[0].bounds[0][0] == pytest.approx(27.5)
    cyl = instantiate(CylinderTarget, {"radius_m": 3, "height_m": 12}).build(context())
    assert cyl.target.bounds[0][2] == pytest.approx(0) and cyl.target.volume == pytest.approx(np.pi * 9 * 12, rel=0.01)


def test_boxes_union_is_one_closed_solid():
    scene = instantiate(BoxesTarget, {"boxes": [{"size_m": [10, 10, 10]}, {"size_m": [10, 10, 20], "center_xy_m": [5, 5]}]}).build(context())
    solid = scene.target
    assert solid.is_watertight and len(scene.targets) == 1
    assert solid.volume == pytest.approx(1000 + 2000 - 250)  # overlap 5 x 5 x 10 counted once


def test_bad_box_tables():
    with pytest.raises(MissionError, match="obstacles\\[0\\]: missing size_m"):
        instantiate(BoxTarget, {"obstacles": [{"center_xy_m": [1, 2]}]})
    with pytest.raises(MissionError, match="box size_m must be positive"):
        instantiate(BoxesTarget, {"boxes": [{"size_m": [1, 0, 1]}]})


# -- diagnosis before planning (issue 13) --------------------------------------------------------

def mesh_scene(path, **options):
    return instantiate(MeshTarget, {"file": str(path), **options}).build(context())


def test_open_mesh_is_diagnosed_not_refused(data_dir):
    scene = mesh_scene(data_dir / "meshes" / "teapot.stl", height_m=1.0)
    d = scene.summary.diagnosis
    assert d["open_boundary_edges"] > 0 and d["closed_shells"] < d["shells"]
    line = scene.summary.lines[0]
    assert "open boundary edges" in line and "shell(s)" in line


def test_several_bodies_are_made_consistent_and_outward(data_dir):
    scene = mesh_scene(data_dir / "meshes" / "multibody.stl")
    d = scene.summary.diagnosis
    assert d["shells"] == 2 and d["closed_shells"] == 2 and d["inconsistent_edges"] > 0 and d["repairs"]
    for body in scene.target.split(only_watertight=True):
        assert body.volume > 0  # every body's normals point out after the repair


def test_flipped_normals_are_turned_outward(tmp_path):
    box = trimesh.creation.box(extents=[2.0, 3.0, 4.0])
    trimesh.Trimesh(box.vertices, box.faces[:, ::-1], process=False).export(tmp_path / "flipped.stl")
    scene = mesh_scene(tmp_path / "flipped.stl")
    assert scene.target.volume == pytest.approx(24.0)
    assert any("inside out" in r for r in scene.summary.diagnosis["repairs"])


def test_duplicate_and_degenerate_faces_are_removed(tmp_path):
    box = trimesh.creation.box()
    faces = np.vstack([box.faces, box.faces[:2], [[0, 0, 1]]])
    trimesh.Trimesh(box.vertices, faces, process=False).export(tmp_path / "dup.ply")
    scene = mesh_scene(tmp_path / "dup.ply")
    d = scene.summary.diagnosis
    assert len(scene.target.faces) == 12 and d["duplicate_faces"] == 2 and scene.target.is_watertight


def test_triangle_soup_is_refused_in_one_line(tmp_path):
    rng = np.random.default_rng(0)
    soup = trimesh.Trimesh(rng.random((90, 3)), np.arange(90).reshape(-1, 3), process=False)
    soup.export(tmp_path / "soup.stl")
    with pytest.raises(InputFileError, match="triangle soup: 30 of 30 faces share no edge"):
        mesh_scene(tmp_path / "soup.stl")


def test_read_errors_are_words(tmp_path):
    ply = tmp_path / "noy.ply"
    ply.write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float z\n"
                   "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0\n1 0\n0 1\n3 0 1 2\n")
    with pytest.raises(InputFileError, match=r"not a valid PLY file: a required field \(y\) is missing"):
        mesh_scene(ply)
    obj = tmp_path / "bad.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    with pytest.raises(InputFileError, match="a face refers to a vertex that does not exist"):
        mesh_scene(obj)


def test_soup_mission_exits_2_with_one_line_and_no_output(tmp_path, capsys):
    from vcpp.cli import main

    rng = np.random.default_rng(1)
    trimesh.Trimesh(rng.random((60, 3)), np.arange(60).reshape(-1, 3), process=False).export(tmp_path / "soup.stl")
    (tmp_path / "m.toml").write_text(
        '[target]\nname = "mesh"\nfile = "soup.stl"\n'
        '[camera]\nwidth_px = 3000\nheight_px = 2000\nfocal_35mm_mm = 20.0\ndepth_min_m = 1.0\n'
        'depth_max_m = 30.0\nmax_incidence_deg = 80.0\n'
        '[patches]\nname = "uniform"\n[sampler]\nname = "offset"\n[visibility]\nname = "pinhole"\n'
        '[solver]\nname = "greedy"\n[platform]\nname = "multirotor"\n')
    code = main(["plan", str(tmp_path / "m.toml"), "-o", str(tmp_path / "out"), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and "triangle soup" in err and len(err.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()
