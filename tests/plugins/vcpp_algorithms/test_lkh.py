"""LKH-3 through elkai: optimal on small instances (vs brute force), GTSP and node choice exact."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from vcpp_algorithms import lkh


def euclid(points):
    return np.linalg.norm(points[:, None] - points[None], axis=2)


def closed_cost(matrix, order):
    home = len(matrix) - 1
    path = np.r_[home, order, home]
    return float(matrix[path[:-1], path[1:]].sum())


@pytest.mark.parametrize("seed", range(6))
def test_lkh_matches_brute_force_on_9_nodes(seed):
    rng = np.random.default_rng(seed)
    matrix = euclid(rng.random((10, 3)) * 50)  # 9 viewpoints + home (above the enumeration cut)
    assert lkh.BRUTE_FORCE_MAX < 9
    got = lkh.tsp_order(matrix)
    assert sorted(got.tolist()) == list(range(9))
    assert closed_cost(matrix, got) == pytest.approx(closed_cost(matrix, lkh.brute_force_order(matrix)), rel=1e-6)


def test_lkh_respects_asymmetric_costs():
    rng = np.random.default_rng(11)
    matrix = euclid(rng.random((10, 2)) * 50) + np.triu(rng.random((10, 10)) * 30, 1)
    got = lkh.tsp_order(matrix)
    assert closed_cost(matrix, got) == pytest.approx(closed_cost(matrix, lkh.brute_force_order(matrix)), rel=1e-6)


def test_brute_force_is_exhaustive():
    rng = np.random.default_rng(2)
    matrix = euclid(rng.random((6, 2)))
    best = min(closed_cost(matrix, p) for p in itertools.permutations(range(5)))
    assert closed_cost(matrix, lkh.brute_force_order(matrix)) == pytest.approx(best)


@pytest.mark.parametrize("seed", range(4))
def test_gtsp_matches_brute_force(seed):
    rng = np.random.default_rng(seed)
    n_clusters, size = 5, 3
    matrix = euclid(rng.random((n_clusters * size + 1, 3)) * 40)
    clusters = [np.arange(i * size, (i + 1) * size) for i in range(n_clusters)]
    order, nodes = lkh.gtsp_tour(matrix, clusters)
    assert sorted(order.tolist()) == list(range(n_clusters))
    assert all(nodes[j] in clusters[order[j]] for j in range(n_clusters))
    best = min(closed_cost(matrix, lkh.best_members(matrix, [clusters[i] for i in p]))
               for p in itertools.permutations(range(n_clusters)))
    assert closed_cost(matrix, nodes) == pytest.approx(best, rel=1e-6)


def test_best_members_is_exact_for_a_fixed_order():
    rng = np.random.default_rng(5)
    matrix = euclid(rng.random((13, 2)) * 10)
    clusters = [np.array([0, 1, 2]), np.array([3, 4]), np.array([5, 6, 7, 8]), np.array([9, 10, 11])]
    best = min(closed_cost(matrix, np.array(c)) for c in itertools.product(*clusters))
    assert closed_cost(matrix, lkh.best_members(matrix, clusters)) == pytest.approx(best)


def test_small_tours_need_no_lkh():
    matrix = euclid(np.array([[0.0, 0], [1, 0], [5, 5]]))
    assert lkh.tsp_order(matrix[:1, :1]).tolist() == []
    assert sorted(lkh.tsp_order(matrix).tolist()) == [0, 1]


GTSP_60_CLUSTERS = """
import numpy as np
from vcpp_algorithms.lkh import gtsp_tour
rng = np.random.default_rng(0)
pts = rng.random((60 * 6 + 1, 3)) * 100
m = np.linalg.norm(pts[:, None] - pts[None], axis=2)
order, nodes = gtsp_tour(m, [np.arange(i * 6, i * 6 + 6) for i in range(60)], max_trials=50)
assert sorted(order.tolist()) == list(range(60))
assert all(n // 6 == c for c, n in zip(order, nodes))
print("ok")
"""


def test_gtsp_with_many_clusters_does_not_abort_lkh():
    """60 clusters x 6 nodes: the Noon-Bean weights (4 M ~ 2.5e7) times LKH's default PRECISION
    100 overflowed its C ints and the process died on `Assertion 'Gain % Precision == 0'`
    (the arm's full-IK GTSP). Run in a child so a regression fails this test, not the worker."""
    import subprocess
    import sys

    out = subprocess.run([sys.executable, "-c", GTSP_60_CLUSTERS], capture_output=True, text=True, timeout=300)
    assert out.returncode == 0 and out.stdout.strip() == "ok", out.stderr[-500:]


def test_lkh_precision_keeps_weights_in_range():
    assert lkh.lkh_precision(np.full((3, 3), 100_000)) == 100  # TSP weights: LKH's default
    assert lkh.lkh_precision(np.full((3, 3), 25_000_000)) == lkh.WEIGHT_TIMES_PRECISION_MAX // 25_000_000
    with pytest.raises(ValueError, match="exceeds"):
        lkh.lkh_precision(np.full((3, 3), lkh.WEIGHT_TIMES_PRECISION_MAX + 1))
