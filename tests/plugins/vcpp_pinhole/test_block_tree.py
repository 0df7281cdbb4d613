"""The culling-block tree against plain references: bounds hold their points, the curve is Morton's."""

import numpy as np

from vcpp_pinhole.block_tree import BLOCK, FAN, MORTON_BITS, BlockTree, _spread_bits, morton


def _points(rng, n):
    points = rng.normal(size=(n, 3)) * [400.0, 15.0, 8.0]  # an elongated scene, like a row of buildings
    normals = rng.normal(size=(n, 3))
    normals[: n // 3] = [1.0, 0.0, 0.0]  # a flat face: a cone of zero width
    normals[n // 3: n // 3 + 8] = [[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]] * 4  # normals that cancel out
    return points, normals / np.linalg.norm(normals, axis=1, keepdims=True)


def test_every_node_bounds_all_its_points_and_normals():
    rng = np.random.default_rng(1)
    tree = BlockTree(*_points(rng, 5003))
    assert len(tree.levels[-1]) <= FAN and len(tree.levels) >= 3
    for level, bounds in enumerate(tree.levels):
        size = BLOCK * FAN**level
        assert len(bounds) == -(-len(tree.points) // size)
        for b, row in enumerate(bounds):
            p, n = tree.points[b * size:(b + 1) * size], tree.normals[b * size:(b + 1) * size]
            assert np.linalg.norm(p - row[:3], axis=1).max() <= row[3]
            assert np.isclose(np.linalg.norm(row[4:7]), 1.0)
            angles = np.arccos(np.clip(n @ row[4:7], -1.0, 1.0))
            assert angles.max() <= row[7] + 1e-12
            assert np.isclose((p @ row[4:7]).min(), row[8])


def test_the_order_is_a_permutation_and_points_follow_it():
    rng = np.random.default_rng(2)
    points, normals = _points(rng, 999)
    tree = BlockTree(points, normals)
    assert np.array_equal(np.sort(tree.order), np.arange(999))
    assert np.array_equal(tree.points, points[tree.order]) and np.array_equal(tree.normals, normals[tree.order])


def test_morton_interleaves_the_bits_of_a_cubic_grid():
    rng = np.random.default_rng(3)
    points = rng.uniform([0, 0, 0], [1000.0, 10.0, 5.0], (500, 3))
    cells = ((points - points.min(axis=0)) / np.ptp(points, axis=0).max() * (2**MORTON_BITS - 1)).astype(np.uint64)
    ref = np.zeros(len(points), np.uint64)
    for bit in range(MORTON_BITS):
        for axis in range(3):
            ref |= ((cells[:, axis] >> np.uint64(bit)) & np.uint64(1)) << np.uint64(3 * bit + axis)
    assert np.array_equal(morton(points), ref)
    assert int(_spread_bits(np.array([2**MORTON_BITS - 1], np.uint64))[0]).bit_length() == 3 * MORTON_BITS - 2
