"""The compiled pieces of the pinhole model against plain references: culling, emission, CSR."""

import math

import numpy as np
import pytest
import trimesh

from vcpp.model.camera import Camera
from vcpp.model.patches import Patches
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.stages import visibility_matrix
from vcpp.testing import context, instantiate
from vcpp_pinhole.csr_jit import clear_csr
from vcpp_pinhole.frustum import frustum_pairs
from vcpp_pinhole.frustum_jit import ALL_PAIRS, PointBlocks, RayBuffer
from vcpp_pinhole.pinhole import PinholeVisibility


def _sphere_points(rng, n):
    """Points on a bumpy sphere with outward normals: blocks with wide normal cones."""
    mesh = trimesh.creation.icosphere(subdivisions=4, radius=10.0)
    mesh.vertices += rng.normal(0.0, 0.3, mesh.vertices.shape)
    idx = rng.choice(len(mesh.faces), n, replace=False)
    return mesh.triangles_center[idx], mesh.face_normals[idx]


@pytest.mark.parametrize("incidence_deg", [45.0, 80.0, 90.0])
def test_culled_scan_finds_exactly_the_brute_force_pairs(incidence_deg):
    rng = np.random.default_rng(7)
    points, normals = _sphere_points(rng, 3000)
    camera = Camera.from_fov(width_px=640, height_px=480, hfov_deg=70.0, depth_min_m=2.0, depth_max_m=25.0,
                             max_incidence_rad=math.radians(incidence_deg))
    eyes = rng.normal(size=(300, 3))
    eyes *= rng.uniform(11.0, 40.0, (300, 1)) / np.linalg.norm(eyes, axis=1, keepdims=True)
    vps = Viewpoints.looking(eyes, rng.normal(0.0, 4.0, (300, 3)) - eyes)
    blocks = PointBlocks(points, normals)
    offsets, found, _ = blocks.pairs(camera, vps.positions_m, vps.rotations)
    vi, pj = frustum_pairs(camera, vps.positions_m, vps.rotations, points, normals, np.arange(len(points)))
    assert len(vi) > 1000  # the cameras do see a good part of the sphere
    got = {(i, int(p)) for i in range(len(vps)) for p in found[offsets[i]:offsets[i + 1]]}
    assert got == set(zip(vi.tolist(), pj.tolist()))


def test_emitted_rays_run_from_the_lifted_point_to_short_of_the_camera():
    rng = np.random.default_rng(3)
    points, normals = _sphere_points(rng, 500)
    camera = Camera.from_fov(width_px=640, height_px=480, hfov_deg=90.0, depth_min_m=0.5, depth_max_m=60.0,
                             max_incidence_rad=math.radians(89.0))
    vps = Viewpoints.looking(np.array([[30.0, 0.0, 0.0], [0.0, 25.0, 5.0]]), -np.array([[30.0, 0.0, 0.0], [0.0, 25.0, 5.0]]))
    blocks, shift, lift = PointBlocks(points, normals), np.array([-10.0, -10.0, -10.0]), 0.01
    scan = blocks.scan(camera, vps.positions_m, vps.rotations)
    rays, pj = RayBuffer(scan.total), np.empty(scan.total, np.int32)
    assert blocks.emit(scan, 0, len(vps), rays, pj, lift, shift) == scan.total > 0
    cam_of = np.repeat(np.arange(len(vps)), np.diff(scan.offsets))
    start = points[pj] + lift * normals[pj] - shift
    assert np.allclose(rays.origins, start, atol=1e-4)
    end = rays.origins + rays.directions * (rays.lengths + lift)[:, None]
    assert np.allclose(end, vps.positions_m[cam_of] - shift, atol=1e-3)
    assert np.allclose(np.linalg.norm(rays.directions, axis=1), 1.0, atol=1e-6)


def test_clear_csr_sorts_rows_and_keeps_whole_patches():
    owner = np.array([0, 0, 0, 1, 1, 1, 2, 2, 2], np.int32)  # three test points per patch
    # viewpoint 0 sees all of patch 2 and two points of patch 0; viewpoint 1 nothing;
    # viewpoint 2 all of patches 1 and 0, listed out of order
    points = np.array([8, 0, 6, 7, 1, 4, 0, 5, 1, 3, 2], np.int32)
    offsets = np.array([0, 5, 5, 11])
    hits = np.full(len(points), -1, np.int32)
    indptr, indices = clear_csr(offsets, points, hits, owner, 3, 3)
    assert indptr.tolist() == [0, 1, 1, 3] and indices.tolist() == [2, 0, 1]
    hits[5] = 0  # point 4 of patch 1 is occluded from viewpoint 2 -> patch 1 no longer whole
    indptr, indices = clear_csr(offsets, points, hits, owner, 3, 3)
    assert indptr.tolist() == [0, 1, 1, 2] and indices.tolist() == [2, 0]


def test_clear_csr_one_point_per_patch_matches_scipy():
    import scipy.sparse as sp

    rng = np.random.default_rng(0)
    counts = rng.integers(0, 40, 50)
    offsets = np.concatenate([[0], np.cumsum(counts)])
    points = np.concatenate([rng.choice(200, c, replace=False) for c in counts]).astype(np.int32)
    hits = np.where(rng.random(len(points)) < 0.3, 0, -1).astype(np.int32)
    indptr, indices = clear_csr(offsets, points, hits, np.arange(200, dtype=np.int32), 200, 1)
    rows = np.repeat(np.arange(50), counts)
    keep = hits == -1
    ref = sp.csr_matrix((np.ones(keep.sum(), bool), (rows[keep], points[keep])), shape=(50, 200))
    ref.sort_indices()
    assert np.array_equal(indptr, ref.indptr) and np.array_equal(indices, ref.indices)


def test_a_model_called_again_with_other_patches_does_not_reuse_the_old_ones():
    model = instantiate(PinholeVisibility)
    camera = Camera.from_fov(width_px=800, height_px=600, hfov_deg=60.0, depth_min_m=1.0, depth_max_m=20.0,
                             max_incidence_rad=math.radians(75.0))
    vps = Viewpoints.looking(np.array([[5.0, 0.0, 0.0]]), np.array([[-1.0, 0.0, 0.0]]))

    def one(tri):
        n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        patches = Patches(triangles_m=tri, normals=n / np.linalg.norm(n, axis=1, keepdims=True),
                          part=np.zeros(len(tri), int))
        scene = Scene(targets=(trimesh.Trimesh(tri[0], [[0, 1, 2]], process=False),), obstacles=(), ground_z_m=None)
        return bool(visibility_matrix(model, scene, patches, camera, vps, context()).toarray()[0, 0])

    facing = np.array([[[0.0, -0.05, -0.05], [0.0, 0.1, 0.0], [0.0, -0.05, 0.05]]])
    assert one(facing) and not one(facing[:, ::-1]) and one(facing)  # the reversed patch faces away


def test_occluder_corners_are_shared_exactly():
    from vcpp_pinhole.occlusion import shared_vertices

    box = trimesh.creation.box(extents=[2.0, 3.0, 4.0])
    corners = box.triangles.reshape(-1, 3)
    nearly = corners.copy()
    nearly[0, 0] = np.nextafter(nearly[0, 0], 10.0)  # one ulp off: a different vertex
    for given, expected in ((corners, 8), (nearly, 9)):
        vertices, index = shared_vertices(given)
        assert len(vertices) == expected and np.array_equal(vertices[index], given)


def test_casting_on_several_threads_gives_the_one_thread_answer(small):
    import numba

    from vcpp_pinhole import pinhole

    args = (small.scene, small.patches, small.camera, small.candidates, context())
    before, threads = pinhole.RAY_BATCH, numba.get_num_threads()
    pinhole.RAY_BATCH = 64  # many small batches, so the workers interleave
    try:
        numba.set_num_threads(1)
        one = visibility_matrix(instantiate(PinholeVisibility), *args)
        numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
        several = visibility_matrix(instantiate(PinholeVisibility), *args)
    finally:
        pinhole.RAY_BATCH = before
        numba.set_num_threads(threads)
    assert one.nnz > 0 and (one != several).nnz == 0


def _row_of_boxes(buildings):
    """``buildings`` 20 x 30 x 15 m boxes 10 m apart with patches of ~2 m, and cameras 12 m off
    their faces looking at them."""
    boxes = [trimesh.creation.box(extents=[20.0, 30.0, 15.0]) for _ in range(buildings)]
    for i, box in enumerate(boxes):
        box.apply_translation([30.0 * i, 0.0, 7.5])
    mesh = trimesh.util.concatenate(boxes)
    keep = mesh.face_normals[:, 2] > -0.5  # no floors
    sub = trimesh.Trimesh(mesh.vertices, mesh.faces[keep], process=False).subdivide().subdivide().subdivide()
    tri, n = sub.triangles, sub.face_normals
    patches = Patches(triangles_m=tri, normals=n, part=np.zeros(len(tri), int))
    scene = Scene(targets=tuple(boxes), obstacles=(), ground_z_m=0.0)
    rng = np.random.default_rng(5)
    pick = rng.choice(len(tri), 60 * buildings, replace=False)
    eyes = patches.centers_m[pick] + 12.0 * n[pick] + rng.normal(0.0, 1.0, (len(pick), 3))
    return scene, patches, Viewpoints.looking(eyes, -n[pick] + rng.normal(0.0, 0.2, (len(pick), 3)))


CAMERA_01 = Camera.from_35mm(width_px=3000, height_px=2000, focal_35mm_mm=20.0, depth_min_m=1.0, depth_max_m=30.0,
                             max_incidence_rad=math.radians(80.0))


def test_small_chunks_give_the_one_chunk_and_the_numpy_matrix():
    scene, patches, vps = _row_of_boxes(6)
    whole = visibility_matrix(instantiate(PinholeVisibility), scene, patches, CAMERA_01, vps, context())
    chunked = visibility_matrix(instantiate(PinholeVisibility, {"chunk_pairs": 1000}), scene, patches, CAMERA_01, vps, context())
    plain = visibility_matrix(instantiate(PinholeVisibility, {"backend": "numpy", "chunk_pairs": 20_000}),
        scene, patches, CAMERA_01, vps, context())
    assert whole.nnz > 20 * 1000  # so 1,000-pair chunks do cut the viewpoints into many runs
    assert (whole != chunked).nnz == 0 and (whole != plain).nnz == 0


def test_a_scan_stops_at_its_pair_budget_on_a_camera_boundary():
    scene, patches, vps = _row_of_boxes(3)
    blocks = PointBlocks(patches.centers_m, patches.normals)
    whole = blocks.scan(CAMERA_01, vps.positions_m, vps.rotations)
    part = blocks.scan(CAMERA_01, vps.positions_m, vps.rotations, max_pairs=500)
    done = len(part.centres)
    assert 1 <= done < len(vps) and part.total <= 500 < whole.offsets[done + 1]
    assert np.array_equal(part.offsets, whole.offsets[:done + 1])


def test_the_tree_walk_visits_the_blocks_near_the_camera_not_all():
    scene, patches, vps = _row_of_boxes(32)
    blocks = PointBlocks(patches.centers_m, patches.normals)
    near_first = np.flatnonzero(vps.positions_m[:, 0] < 20.0)[:20]  # cameras at the row's first building
    scan = blocks.scan(CAMERA_01, vps.positions_m[near_first], vps.rotations[near_first])
    assert scan.total > 0 and scan.tested / len(near_first) < len(blocks.blocks) / 10
    offsets, found, _ = blocks.pairs(CAMERA_01, vps.positions_m[near_first], vps.rotations[near_first])
    vi, pj = frustum_pairs(CAMERA_01, vps.positions_m[near_first], vps.rotations[near_first], patches.centers_m,
                           patches.normals, np.arange(len(patches)))
    got = {(i, int(p)) for i in range(len(near_first)) for p in found[offsets[i]:offsets[i + 1]]}
    assert got == set(zip(vi.tolist(), pj.tolist()))


def test_a_scan_on_two_threads_is_a_prefix_of_the_one_thread_scan():
    scene, patches, vps = _row_of_boxes(4)
    blocks = PointBlocks(patches.centers_m, patches.normals)
    one = blocks.scan(CAMERA_01, vps.positions_m, vps.rotations)
    for budget in (ALL_PAIRS, 3000, 500):  # a fresh instance: no estimate from an earlier scan
        fresh = PointBlocks(patches.centers_m, patches.normals)
        two = fresh.scan(CAMERA_01, vps.positions_m, vps.rotations, budget, threads=2)
        done = len(two.centres)
        assert done >= 1 and (budget == ALL_PAIRS) == (done == len(vps))
        assert done == 1 or two.total <= budget
        assert np.array_equal(two.offsets, one.offsets[:done + 1])
        entries = one.entry_offsets[done]
        assert np.array_equal(two.entry_offsets, one.entry_offsets[:done + 1])
        assert np.array_equal(two.entry_block[:entries], one.entry_block[:entries])
        assert np.array_equal(two.entry_mask[:entries], one.entry_mask[:entries])
