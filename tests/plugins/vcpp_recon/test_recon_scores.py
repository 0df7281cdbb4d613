"""Surface scores: side grouping of patches, precision/recall against the surface, options."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcpp.errors import MissionError
from vcpp.model.patches import Patches
from vcpp.options import parse_options
from vcpp_recon.completeness_map import completeness_colours
from vcpp_recon.options import ReconOptions, ScoreOptions
from vcpp_recon.sides import side_groups
from vcpp_recon.surface import (distances_to_mesh, f_score, in_crop, nearest_point_distances,
                                sample_patches)


def box_patches(yaw_deg: float = 0.0) -> Patches:
    box = trimesh.creation.box(extents=(20.0, 12.0, 10.0))
    box.apply_transform(trimesh.transformations.rotation_matrix(np.radians(yaw_deg), [0, 0, 1]))
    v, f = trimesh.remesh.subdivide_to_size(box.vertices, box.faces, max_edge=2.0)
    tri = v[f]
    return Patches(triangles_m=tri, normals=trimesh.triangles.normals(tri)[0], part=np.zeros(len(tri), int))


@pytest.mark.parametrize("yaw_deg", [0.0, 30.0, -44.0])
def test_box_patches_fall_into_roof_underside_and_four_walls(yaw_deg):
    patches = box_patches(yaw_deg)
    groups = side_groups(patches)
    assert sorted(groups) == ["east", "north", "roof", "south", "underside", "west"]
    stacked = np.stack(list(groups.values()))
    assert np.all(stacked.sum(axis=0) == 1)  # every patch in exactly one group
    areas = {k: patches.areas_m2[m].sum() for k, m in groups.items()}
    assert areas["roof"] == pytest.approx(240.0) and areas["underside"] == pytest.approx(240.0)
    long_walls = sorted(areas[k] for k in ("north", "east", "south", "west"))
    assert long_walls == pytest.approx([120.0, 120.0, 200.0, 200.0])


def test_unrotated_box_walls_are_named_by_the_direction_they_face():
    patches = box_patches(0.0)
    groups = side_groups(patches)
    assert np.allclose(patches.normals[groups["north"]], [0, 1, 0])
    assert np.allclose(patches.normals[groups["east"]], [1, 0, 0])


def test_several_parts_get_per_part_groups_with_their_own_orientation():
    a, b = box_patches(0.0), box_patches(30.0)
    both = Patches(triangles_m=np.concatenate([a.triangles_m, b.triangles_m + [50, 0, 0]]),
                   normals=np.concatenate([a.normals, b.normals]),
                   part=np.repeat([0, 1], len(a)))
    groups = side_groups(both)
    assert groups["part1/roof"].sum() == groups["roof"].sum() // 2
    assert not np.any(groups["part1/roof"][: len(a)])
    # the turned box still has four walls of 200, 200, 120, 120 m^2
    walls = sorted(both.areas_m2[groups[f"part1/{w}"]].sum() for w in ("north", "east", "south", "west"))
    assert walls == pytest.approx([120.0, 120.0, 200.0, 200.0])


def test_samples_cover_every_patch_uniformly_by_area():
    patches = box_patches()
    s = sample_patches(patches, np.random.default_rng(0), 5000)
    assert set(np.unique(s.patch)) == set(range(len(patches)))
    # samples lie on their triangle's plane
    d = np.einsum("ij,ij->i", s.points_m - patches.triangles_m[s.patch, 0], patches.normals[s.patch])
    assert np.abs(d).max() < 1e-9


def test_precision_and_recall_of_points_near_and_off_the_surface():
    box = trimesh.creation.box(extents=(2.0, 2.0, 2.0))
    on = np.array([[1.0, 0.2, 0.3], [0.1, -1.0, 0.0]])
    off = np.array([[1.5, 0.0, 0.0]])
    d = distances_to_mesh(np.concatenate([on, off]), box)
    assert np.allclose(d, [0.0, 0.0, 0.5])
    samples = np.array([[1.0, 0.25, 0.3], [0.0, 0.0, 1.0]])
    assert np.allclose(nearest_point_distances(samples, on), [0.05, np.linalg.norm([1.0, 0.2, -0.7])])
    assert np.all(np.isinf(nearest_point_distances(samples, np.zeros((0, 3)))))
    assert f_score(1.0, 0.5) == pytest.approx(2 / 3) and f_score(0.0, 0.0) == 0.0


def test_crop_drops_ground_and_far_points():
    bounds = np.array([[0.0, 0.0, 0.0], [10.0, 10.0, 10.0]])
    pts = np.array([[5.0, 5.0, 5.0], [5.0, 5.0, 0.05], [30.0, 5.0, 5.0], [10.4, 5.0, 5.0]])
    assert in_crop(pts, bounds, 0.5, 0.0, 0.2).tolist() == [True, False, False, True]
    assert in_crop(pts, bounds, 0.5, None, 0.2).tolist() == [True, True, False, True]


def test_completeness_colours_run_red_to_green():
    c = completeness_colours(np.array([0.0, 0.5, 1.0]))
    assert c[:, :3].tolist() == [[255, 0, 0], [255, 255, 0], [0, 255, 0]]


@pytest.mark.parametrize("table, message", [
    ({"image_scale": 0.0}, "image_scale: must be in"),
    ({"tau_ratios": [0.01, 1.5]}, r"tau_ratios\[1\]: must be in \(0, 1\), got 1.5"),
    ({"matching": "vocab"}, "is not one of"),
    ({"max_images": 2}, "max_images: must be >= 3, got 2"),
    ({"min_recall": 2.0}, "min_recall: must be in"),
    ({"threads": 0}, "threads: must be > 0, got 0"),
    ({"colour": 1}, "unknown key 'colour'"),
    ({"engine": "meshroom"}, "is not one of"),
    ({"repeats": 0}, "repeats: must be > 0, got 0"),
    ({"min_model_size": 2}, "min_model_size: must be >= 3, got 2"),
    ({"register_min_inlier_ratio": 1.5}, "register_min_inlier_ratio: must be in"),
])
def test_impossible_options_are_refused_with_the_key(table, message):
    with pytest.raises(MissionError, match=message):
        parse_options(ReconOptions, table, "checks.recon")


def test_score_options_are_a_subset_of_recon_options():
    assert parse_options(ScoreOptions, {"tau_ratios": [0.02, 0.01]}, "c").score_settings().tau_ratios == (0.01, 0.02)
    with pytest.raises(MissionError, match="unknown key 'image_scale'"):
        parse_options(ScoreOptions, {"image_scale": 0.5}, "checks.colmap")


def test_mapper_thresholds_are_options_with_colmaps_defaults():
    import pycolmap

    colmap = pycolmap.IncrementalPipelineOptions()
    mapper = ReconOptions().sfm_settings(800).mapper
    assert mapper.init_min_inliers == colmap.mapper.init_min_num_inliers == 100
    assert mapper.register_min_inliers == colmap.mapper.abs_pose_min_num_inliers == 30
    assert mapper.register_min_inlier_ratio == colmap.mapper.abs_pose_min_inlier_ratio
    assert mapper.init_min_tri_angle_deg == colmap.mapper.init_min_tri_angle
    assert mapper.min_num_matches == colmap.min_num_matches
    assert mapper.min_model_size == 3 != colmap.min_model_size  # the one change, said why in sfm.py
    changed = parse_options(ReconOptions, {"init_min_inliers": 50, "register_min_inliers": 15}, "c")
    assert changed.sfm_settings(800).mapper.init_min_inliers == 50
    assert changed.sfm_settings(800).mapper.register_min_inliers == 15


def test_check_recon_accepts_mapper_settings_on_the_command_line(tmp_path):
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "vcpp.cli", "check", "recon", str(tmp_path),
                           "--set", "init_min_inliers=100", "--set", "register_min_inliers=30"],
                          capture_output=True, text=True, timeout=120)
    # the options are taken; the (empty) folder is what is refused
    assert done.returncode == 2 and "not a plan folder" in done.stderr, done.stderr
    assert not (tmp_path / "checks").exists()
