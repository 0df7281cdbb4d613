"""The uniform patcher: regions of the real surface, near-equal areas, counts as asked, sharp
edges kept, hidden surface left out."""

import numpy as np
import pytest
import shapely
import trimesh

from vcpp.model.scene import Scene
from vcpp.stages import PatchProblem
from vcpp.testing import context, instantiate
from vcpp_patches.uniform import UniformPatcher


def box_scene():
    box = trimesh.creation.box(extents=[20.0, 30.0, 15.0])
    box.apply_translation([0, 0, 7.5])
    return Scene(targets=(box,), ground_z_m=0.0)


def patch(scene, **options):
    return instantiate(UniformPatcher, options).patch(PatchProblem(scene=scene), context())


def on_surface_m(mesh, points):
    return trimesh.proximity.closest_point(mesh, points)[1]


def assert_on_surface(patches, mesh, tol_m=1e-9):
    assert on_surface_m(mesh, patches.centers_m).max() < tol_m
    assert on_surface_m(mesh, patches.vertex_samples_m.reshape(-1, 3)).max() < tol_m
    fid = patches.info["fidelity"]
    assert fid["sample_distance_max_m"] < tol_m and fid["sample_distance_p95_m"] <= fid["sample_distance_max_m"]


def test_box_patches_as_asked_after_the_bottom_is_left_out():
    scene = box_scene()
    patches = patch(scene, target_patches=1000)
    areas = patches.areas_m2
    assert abs(len(patches) - 1000) <= 0.1 * 1000  # asked for the surface that is kept
    assert areas.std() / areas.mean() < 0.3
    assert patches.normals[:, 2].min() > -0.5
    assert abs(areas.sum() - (2700.0 - 600.0)) < 1e-6  # sides and roof kept exactly
    assert patches.info["excluded_m2"]["downward"] == pytest.approx(600.0)
    assert_on_surface(patches, scene.target)
    assert patches.info["fidelity"]["normal_deviation_max_deg"] < 1e-3  # no patch goes round an edge


def test_surface_record_adds_up():
    scene = box_scene()
    patches = patch(scene, target_patches=300)
    s = patches.surface
    assert np.allclose(np.bincount(s.patch, weights=s.areas_m2), patches.areas_m2)
    # every piece lies on the target face it names
    on_face = trimesh.triangles.closest_point(scene.target.triangles[s.face], s.triangles_m.mean(axis=1))
    assert np.abs(on_face - s.triangles_m.mean(axis=1)).max() < 1e-9
    assert np.allclose(scene.target.face_normals[s.face], patches.normals[s.patch], atol=1e-9)


def test_downward_faces_on_request_and_edge_length():
    scene = Scene(targets=(trimesh.creation.box(extents=[4.0, 4.0, 4.0]),), ground_z_m=None)
    patches = patch(scene, edge_m=0.5, include_downward=True)
    assert abs(patches.areas_m2.sum() - 96.0) < 1e-6
    expected = 96.0 / (np.sqrt(3) / 4 * 0.5 ** 2)
    assert abs(len(patches) - expected) < 0.1 * expected


def test_bunny_spread_on_the_scan(data_dir):
    mesh = trimesh.load(data_dir / "meshes" / "bunny_3k_derived.ply")
    mesh.apply_scale(1.7 / mesh.extents[1])
    patches = patch(Scene(targets=(mesh,), ground_z_m=None), target_patches=2600, include_downward=True)
    a = patches.areas_m2
    original = mesh.area_faces
    assert abs(len(patches) - 2600) < 0.1 * 2600
    assert a.std() / a.mean() < 0.6 * original.std() / original.mean()  # more uniform than the scan
    assert abs(a.sum() - mesh.area) < 1e-9 * mesh.area  # the real surface, all of it
    assert_on_surface(patches, mesh, 1e-9)


def extruded(polygon, height_m):
    mesh = trimesh.creation.extrude_polygon(polygon, height_m)
    return mesh


def test_chamfered_45_degree_corner_is_kept():
    footprint = shapely.Polygon([(0, 0), (20, 0), (20, 14), (14, 20), (0, 20)])  # one corner cut at 45 deg
    building = extruded(footprint, 10.0)
    scene = Scene(targets=(building,), ground_z_m=0.0)
    patches = patch(scene, target_patches=400)
    assert patches.info["fidelity"]["normal_deviation_max_deg"] < 1e-3  # every patch on one face
    chamfer = np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
    on_chamfer = patches.normals @ chamfer > 0.9999
    assert abs(patches.areas_m2[on_chamfer].sum() - 6 * np.sqrt(2) * 10.0) < 1e-6
    assert_on_surface(patches, building)


def test_thin_wall_sides_stay_apart():
    wall = trimesh.creation.box(extents=[10.0, 0.1, 3.0])
    wall.apply_translation([0, 0, 1.5])
    patches = patch(Scene(targets=(wall,), ground_z_m=0.0), target_patches=200)
    assert patches.info["fidelity"]["normal_deviation_max_deg"] < 1e-3
    assert np.sum(patches.normals[:, 1] > 0.999) > 50 and np.sum(patches.normals[:, 1] < -0.999) > 50


def test_inner_shell_behind_the_outer_one_is_left_out():
    outer = trimesh.creation.box(extents=[10.0, 10.0, 10.0])
    inner = trimesh.creation.box(extents=[4.0, 4.0, 4.0])
    both = trimesh.util.concatenate([outer, inner])  # one mesh, two shells
    both.apply_translation([0, 0, 5.0])
    patches = patch(Scene(targets=(both,), ground_z_m=0.0), target_patches=500)
    centred = patches.centers_m - [0, 0, 5.0]
    assert np.abs(centred).max(axis=1).min() > 4.99  # no patch on the inner box
    assert patches.info["excluded_m2"]["enclosed"] == pytest.approx(5 * 16.0)  # its bottom points down: left out first
    kept = patch(Scene(targets=(both,), ground_z_m=0.0), target_patches=500, drop_enclosed=False)
    assert np.abs(kept.centers_m - [0, 0, 5.0]).max(axis=1).min() < 2.01


def test_party_wall_against_a_neighbour_is_dropped():
    target = trimesh.creation.box(extents=[10.0, 10.0, 10.0])
    target.apply_translation([0, 0, 5])
    neighbour = trimesh.creation.box(extents=[10.0, 10.0, 6.0])
    neighbour.apply_translation([10, 0, 3])  # shares the lower 6 m of the target's +x wall
    scene = Scene(targets=(target,), obstacles=(neighbour,), ground_z_m=0.0)
    patches = patch(scene, edge_m=1.0)
    on_wall = np.isclose(patches.centers_m[:, 0], 5.0) & (patches.normals[:, 0] > 0.99)
    assert patches.centers_m[on_wall, 2].min() > 6.0 - 1.0  # only the free strip above stays
    assert abs(patches.areas_m2[on_wall].sum() - 10.0 * 4.0) < 1.0  # to a piece (half a patch edge)
    assert abs(patches.info["excluded_m2"]["enclosed"] - 60.0) < 1.0
    kept = patch(scene, edge_m=1.0, drop_enclosed=False)
    assert len(kept) > len(patches)
