"""Pinhole visibility against hand-computed cases: each of the four conditions alone."""

import math

import numpy as np
import pytest
import trimesh

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.stages import PatchProblem, visibility_matrix
from vcpp.testing import context, instantiate
from vcpp_pinhole.pinhole import PinholeVisibility

CAM = Camera.from_fov(width_px=800, height_px=600, hfov_deg=60.0, depth_min_m=1.0, depth_max_m=20.0,
                      max_incidence_rad=math.radians(75.0))
# one small patch in the plane x = 0, facing +x, centred on the origin
TRI = np.array([[[0.0, -0.05, -0.05], [0.0, 0.1, 0.0], [0.0, -0.05, 0.05]]])


def patches(tri=TRI):
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    return Patches(triangles_m=tri, normals=n / np.linalg.norm(n, axis=1, keepdims=True), part=np.zeros(len(tri), int))


def scene(obstacles=()):
    target = trimesh.Trimesh(TRI[0], [[0, 1, 2]], process=False)
    return Scene(targets=(target,), obstacles=tuple(obstacles), ground_z_m=None)


def visible(position, look_at=(0.0, 0.0, 0.0), test="centre", obstacles=(), tri=TRI):
    position = np.asarray(position, float)
    vps = Viewpoints.looking(position[None], (np.asarray(look_at) - position)[None])
    model = instantiate(PinholeVisibility, {"test": test})
    return bool(visibility_matrix(model, scene(obstacles), patches(tri), CAM, vps, context()).toarray()[0, 0])


def test_seen_head_on():
    assert visible([5.0, 0.0, 0.0])


def test_behind_the_camera():
    assert not visible([5.0, 0.0, 0.0], look_at=[10.0, 0.0, 0.0])


def test_outside_the_image():
    # 63 degrees off the optical axis, the horizontal half-FOV is 30
    assert not visible([5.0, 0.0, 0.0], look_at=[5.0 - 5.0, 10.0, 0.0])
    assert visible([5.0, 0.0, 0.0], look_at=[0.0, 2.0, 0.0])  # 22 degrees off: inside


def test_depth_range():
    assert not visible([25.0, 0.0, 0.0])   # beyond d_max = 20
    assert not visible([0.5, 0.0, 0.0])    # nearer than d_min = 1
    assert visible([19.5, 0.0, 0.0])


@pytest.mark.parametrize("angle_deg, seen", [(60.0, True), (74.0, True), (76.0, False), (85.0, False)])
def test_incidence(angle_deg, seen):
    a = math.radians(angle_deg)
    assert visible([5.0 * math.cos(a), 5.0 * math.sin(a), 0.0]) is seen


def test_facing_away():
    assert not visible([-5.0, 0.0, 0.0])


def test_hidden_behind_a_wall():
    wall = trimesh.creation.box(extents=[0.1, 2.0, 2.0])
    wall.apply_translation([2.5, 0.0, 0.0])
    assert not visible([5.0, 0.0, 0.0], obstacles=[wall])
    wall.apply_translation([0.0, 5.0, 0.0])  # moved aside: seen again
    assert visible([5.0, 0.0, 0.0], obstacles=[wall])


def test_vertices_mode_needs_the_whole_patch():
    big = np.array([[[0.0, -0.5, -0.5], [0.0, 3.0, 0.0], [0.0, -0.5, 0.5]]])  # tip far to the side
    # aim so the centre is inside the image but the tip at y = 3 is outside (half-FOV 30 deg at 5 m = 2.9 m)
    assert visible([5.0, 0.0, 0.0], look_at=[0.0, -0.5, 0.0], tri=big, test="centre")
    assert not visible([5.0, 0.0, 0.0], look_at=[0.0, -0.5, 0.0], tri=big, test="vertices")


def test_matrix_shape_and_many_viewpoints(small):
    vis = visibility_matrix(instantiate(PinholeVisibility), small.scene, small.patches, small.camera, small.candidates, context())
    assert vis.shape == (len(small.candidates), len(small.patches)) and vis.dtype == bool
    # chunking must not change the answer
    fine = visibility_matrix(instantiate(PinholeVisibility, {"chunk_pairs": 1000}),
        small.scene, small.patches, small.camera, small.candidates, context())
    assert (vis != fine).nnz == 0
    reference = visibility_matrix(instantiate(PinholeVisibility, {"backend": "numpy"}),
        small.scene, small.patches, small.camera, small.candidates, context())
    assert (vis != reference).nnz == 0  # the compiled kernel agrees with the plain numpy tests
    rows_sorted = all(np.all(np.diff(vis.indices[a:b]) > 0) for a, b in zip(vis.indptr[:-1], vis.indptr[1:]))
    assert rows_sorted and vis.has_canonical_format


def test_kernel_matches_numpy_in_vertices_mode(small):
    args = (small.scene, small.patches, small.camera, small.candidates, context())
    jit = visibility_matrix(instantiate(PinholeVisibility, {"test": "vertices"}), *args)
    ref = visibility_matrix(instantiate(PinholeVisibility, {"test": "vertices", "backend": "numpy"}), *args)
    assert jit.nnz > 0 and (jit != ref).nnz == 0
    centre = visibility_matrix(instantiate(PinholeVisibility), *args)
    assert jit.nnz < centre.nnz  # whole patches are a stricter test than their centres


# -- occlusion by the real target (issue 13) -----------------------------------------------------

def _surface_case(target, ground_z_m=0.0, **patch_options):
    from vcpp_patches.uniform import UniformPatcher

    scene = Scene(targets=(target,), ground_z_m=ground_z_m)
    return scene, instantiate(UniformPatcher, patch_options).patch(PatchProblem(scene=scene), context())


def _seen(scene, surface_patches, eyes, test="centre"):
    eyes = np.asarray(eyes, float)
    vps = Viewpoints.looking(eyes, scene.target.centroid[None] - eyes)
    model = instantiate(PinholeVisibility, {"test": test})
    return visibility_matrix(model, scene, surface_patches, CAM, vps, context()).toarray()


@pytest.mark.parametrize("test", ["centre", "vertices"])
def test_thin_wall_hides_its_far_side(test):
    wall = trimesh.creation.box(extents=[4.0, 0.1, 3.0])
    wall.apply_translation([0, 0, 1.5])
    scene, p = _surface_case(wall, target_patches=120)
    seen = _seen(scene, p, [[0.0, -8.0, 1.5]], test)[0]
    near, far = p.normals[:, 1] < -0.999, p.normals[:, 1] > 0.999
    assert seen[near].mean() > 0.9 and not seen[far].any()


def test_inner_shell_is_hidden_by_the_outer_one():
    outer = trimesh.creation.box(extents=[4.0, 4.0, 4.0])
    inner = trimesh.creation.box(extents=[2.0, 2.0, 2.0])
    both = trimesh.util.concatenate([outer, inner])
    both.apply_translation([0, 0, 2.0])
    scene, p = _surface_case(both, target_patches=300, drop_enclosed=False)
    eyes = [[9.0, 0.0, 2.0], [-9.0, 0.0, 2.0], [0.0, 9.0, 2.0], [0.0, -9.0, 2.0], [0.5, 0.5, 12.0]]
    seen = _seen(scene, p, eyes).any(axis=0)
    on_inner = np.abs(p.centers_m - [0, 0, 2.0]).max(axis=1) < 1.01
    assert on_inner.sum() > 10 and not seen[on_inner].any()
    assert seen[~on_inner & (p.normals[:, 2] > -0.5)].mean() > 0.9
