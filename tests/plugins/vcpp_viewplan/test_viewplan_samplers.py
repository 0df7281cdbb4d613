"""The `dilation` and `medial` samplers: shell membership, free space, field directions, focus."""

import math

import numpy as np
import pytest
import trimesh

from vcpp import testing
from vcpp.model.camera import Camera
from vcpp.model.requirement import Requirement
from vcpp.stages import PatchProblem, SamplingProblem

from vcpp_viewplan.dilation import DilationSampler
from vcpp_viewplan.medial import MedialSampler

D_MIN, D_MAX = 2.0, 12.0
OBSTACLE = {"size_m": [6.0, 6.0, 20.0], "center_xy_m": [18.0, 0.0]}


@pytest.fixture(scope="module")
def world(plugins):
    ctx = testing.context(0)
    scene = testing.instantiate(plugins.targets.get("box"), {"size_m": [20.0, 30.0, 15.0],
                                                          "obstacles": [OBSTACLE]}).build(ctx)
    patches = testing.instantiate(plugins.patchers.get("uniform"), {"target_patches": 400}).patch(PatchProblem(scene=scene), ctx)
    camera = Camera.from_fov(width_px=800, height_px=600, hfov_deg=70.0, depth_min_m=D_MIN,
                             depth_max_m=D_MAX, max_incidence_rad=math.radians(80.0))
    platform = testing.instantiate(plugins.platforms.get("multirotor"), {"clearance_m": 0.5, "min_altitude_m": 1.0})
    problem = SamplingProblem(scene=scene, patches=patches, camera=camera, requirement=Requirement(),
                              admissible=lambda p: platform.admissible(scene, p))
    return scene, patches, problem


def inside_box(points, size, center_xy=(0.0, 0.0)):
    half = np.array(size) / 2.0
    c = np.array([center_xy[0], center_xy[1], size[2] / 2.0])
    return np.all(np.abs(points - c) <= half, axis=1)


def surface_distance(mesh, points):
    _, d, _ = trimesh.proximity.closest_point(mesh, points)
    return d


@pytest.mark.parametrize("cls", [DilationSampler, MedialSampler], ids=["dilation", "medial"])
def test_candidates_lie_in_the_shell_and_in_free_space(world, cls):
    scene, _, problem = world
    sampler = cls(cls.Options(count=300, max_voxels=300_000))
    vps = sampler.sample(problem, testing.context(1))
    assert len(vps) == 300
    p = vps.positions_m
    d = surface_distance(scene.target, p)
    assert d.min() >= D_MIN - 0.3 and d.max() <= D_MAX + 0.3, (d.min(), d.max())
    assert not inside_box(p, (20.0, 30.0, 15.0)).any()
    assert not inside_box(p, OBSTACLE["size_m"], OBSTACLE["center_xy_m"]).any()
    assert np.all(p[:, 2] > scene.ground_z_m)
    assert np.all(problem.admissible(p))


def test_dilation_fills_the_shell_uniformly(world):
    _, _, problem = world
    vps = DilationSampler(DilationSampler.Options(count=1500, max_voxels=300_000)).sample(problem, testing.context(2))
    d = surface_distance(problem.scene.target, vps.positions_m)
    # uniform in volume: the outer half of the shell (larger) holds more than the inner half
    inner = np.mean(d < (D_MIN + D_MAX) / 2)
    assert 0.2 < inner < 0.5
    # all around the building, not just on one side
    x, y = vps.positions_m[:, 0], vps.positions_m[:, 1]
    assert (x < -10).sum() > 50 and (x > 10).sum() > 20 and (y < -15).sum() > 50 and (y > 15).sum() > 50


def test_potential_field_directions_point_at_the_surface(world):
    scene, _, problem = world
    o = DilationSampler.Options(count=300, direction_sigma=0.0, max_voxels=300_000)
    vps = DilationSampler(o).sample(problem, testing.context(3))
    closest, _, _ = trimesh.proximity.closest_point(scene.target, vps.positions_m)
    towards = np.einsum("ij,ij->i", vps.directions, closest - vps.positions_m)
    assert np.all(towards > 0)
    hits = scene.target.ray.intersects_any(vps.positions_m, vps.directions)
    assert hits.mean() > 0.95
    # no roll: the camera's x axis stays horizontal
    assert np.allclose(vps.rotations[:, 2, 0], 0.0, atol=1e-9)


def test_refinement_round_aims_at_the_focused_patches(world):
    scene, patches, problem = world
    roof = patches.normals[:, 2] > 0.9
    focused = SamplingProblem(scene=scene, patches=patches, camera=problem.camera,
                              requirement=problem.requirement, admissible=problem.admissible,
                              focus=roof.astype(float), round_index=1)
    o = DilationSampler.Options(count=400, refine_count=200, direction_sigma=0.0, max_voxels=300_000)
    vps = DilationSampler(o).sample(focused, testing.context(4))
    assert len(vps) == 200
    locs, rays, _ = scene.target.ray.intersects_location(vps.positions_m, vps.directions, multiple_hits=False)
    assert len(rays) > 180
    assert np.mean(np.isclose(locs[:, 2], 15.0, atol=1e-6)) > 0.9  # they look at the roof
    near_roof = np.linalg.norm(vps.positions_m[:, None] - patches.centers_m[roof][None], axis=2).min(axis=1)
    assert np.all(near_roof < D_MAX)


def test_medial_points_sit_about_three_quarters_of_max_depth_out(world):
    _, _, problem = world
    sampler = MedialSampler(MedialSampler.Options(count=10, max_voxels=300_000))
    sampler.sample(problem, testing.context(5))
    medial = sampler._medial[1]
    d = surface_distance(problem.scene.target, medial)
    assert len(medial) > 50
    assert 0.55 * D_MAX < np.median(d) < 0.9 * D_MAX  # dilation 1.5: the ridge is at ~0.75


def test_same_seed_same_candidates_and_cache_reuse(world):
    _, _, problem = world
    s = MedialSampler(MedialSampler.Options(count=50, max_voxels=300_000))
    a = s.sample(problem, testing.context(6))
    cached = s._medial
    b = s.sample(problem, testing.context(6))
    assert s._medial is cached
    assert np.allclose(a.positions_m, b.positions_m) and np.allclose(a.rotations, b.rotations)


@pytest.mark.parametrize("table,field", [
    ({"count": 0}, "count"), ({"depth_min_m": 5.0, "depth_max_m": 4.0}, "depth_min_m"),
    ({"direction_sigma": -1.0}, "direction_sigma"),
])
def test_dilation_options_are_validated(table, field):
    with pytest.raises(ValueError, match=field):
        DilationSampler.Options(**table)


def test_medial_dilation_factor_is_bounded():
    with pytest.raises(ValueError, match="dilation"):
        MedialSampler.Options(dilation=0.5)


@pytest.mark.slow
def test_medial_by_3d_thinning_also_gives_shell_candidates(world):
    scene, _, problem = world
    sampler = MedialSampler(MedialSampler.Options(count=100, skeleton="thin", max_voxels=150_000))
    vps = sampler.sample(problem, testing.context(7))
    assert len(vps) == 100
    d = surface_distance(scene.target, vps.positions_m)
    assert d.min() >= D_MIN - 0.5 and d.max() <= D_MAX + 0.5
    assert not inside_box(vps.positions_m, OBSTACLE["size_m"], OBSTACLE["center_xy_m"]).any()


@pytest.mark.parametrize("cls", [DilationSampler, MedialSampler], ids=["dilation", "medial"])
def test_an_instance_reused_across_seeds_samples_as_fresh_ones_do(world, cls):
    """What tools/bench_viewplan.py relies on when it keeps one sampler per cell for all seeds."""
    _, _, problem = world
    options = cls.Options(count=80, max_voxels=300_000)
    reused = cls(options)
    for seed in (1, 2, 3):
        a = reused.sample(problem, testing.context(seed))
        b = cls(options).sample(problem, testing.context(seed))
        assert len(a) == 80
        assert np.array_equal(a.positions_m, b.positions_m) and np.array_equal(a.rotations, b.rotations)
