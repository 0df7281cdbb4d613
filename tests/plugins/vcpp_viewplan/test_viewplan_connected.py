"""Adjacency (distance + shared patches) and the `connected-greedy` solver (thesis Alg. 4)."""

import numpy as np
import scipy.sparse as sp

from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement

from vcpp_viewplan.adjacency import adjacency, is_connected
from vcpp_viewplan.connected_greedy import ConnectedGreedySolver


def test_adjacency_matches_its_definition(kit):
    rng = np.random.default_rng(0)
    pos = rng.random((40, 3)) * 30
    vis = sp.csr_matrix(rng.random((40, 50)) < 0.3)
    adj = adjacency(pos, vis, 10.0, 4).toarray()
    dense = vis.toarray().astype(int)
    for i in range(40):
        for j in range(40):
            expect = i != j and np.linalg.norm(pos[i] - pos[j]) < 10.0 and dense[i] @ dense[j] >= 4
            assert adj[i, j] == expect


def chain_instance():
    """10 viewpoints on a line 5 m apart, each seeing 10 patches overlapping its neighbours by 6."""
    n, p = 10, 4 * 10 + 6
    vis = np.zeros((n, p), bool)
    for i in range(n):
        vis[i, 4 * i:4 * i + 10] = True
    pos = np.column_stack([np.arange(n) * 5.0, np.zeros(n), np.full(n, 20.0)])
    return vis, pos


def test_connected_greedy_output_is_connected_and_covers(kit):
    vis, pos = chain_instance()
    req = Requirement(multiplicity=1, ratio=1.0)
    sel = ConnectedGreedySolver().solve(kit.problem(vis, req, pos), kit.ctx())
    adj = adjacency(pos, sp.csr_matrix(vis), 10.0, 5)
    assert Coverage.of(sp.csr_matrix(vis), sel.chosen, req).met
    assert is_connected(adj, sel.chosen) and sel.info["components"] == 1 and sel.info["connected"]
    assert not is_connected(adj, np.array([0, 1, 3, 5, 7, 9]))  # an optimal plain cover


def test_connectivity_costs_viewpoints_compared_with_plain_cover(kit, plugins):
    vis, pos = chain_instance()
    req = Requirement(multiplicity=1, ratio=1.0)
    prob = kit.problem(vis, req, pos)
    plain = plugins.solvers.get("ilp")().solve(prob, kit.ctx())
    conn = ConnectedGreedySolver().solve(prob, kit.ctx())
    assert len(plain.chosen) == kit.brute_force_min(vis, 1, vis.shape[1]) == 6
    # only neighbours are adjacent (next-but-one are 10 m apart, not < D_th), and the two ends
    # are each the only view of their end patches: a connected cover is the whole chain
    assert sorted(conn.chosen) == list(range(10))


def test_two_far_clusters_cannot_be_covered_connected(kit):
    vis = np.zeros((4, 20), bool)
    vis[0, :10] = vis[1, :10] = True
    vis[2, 10:] = vis[3, 10:] = True
    pos = np.array([[0, 0, 10], [3, 0, 10], [100, 0, 10], [103, 0, 10]], float)
    sel = ConnectedGreedySolver().solve(kit.problem(vis, Requirement(), pos), kit.ctx())
    assert sel.status == "infeasible" and sel.info["components"] == 1
    assert sel.info["covered_patches"] == 10 and sel.info["needed_patches"] == 20


def stuck_instance():
    """A sees patches 0-14, B 8-14 (nothing A lacks), C 10-19; A-B and B-C adjacent, A-C 10 m apart."""
    vis = np.zeros((3, 20), bool)
    vis[0, :15] = vis[1, 8:15] = vis[2, 10:] = True
    pos = np.array([[0, 0, 10], [5, 0, 10], [10, 0, 10]], float)
    return vis, pos


def test_when_stuck_bridge_crosses_a_gainless_neighbour_and_stop_ends_as_alg4(kit):
    vis, pos = stuck_instance()
    prob = kit.problem(vis, Requirement(), pos)
    options = dict(distance_m=10.0, min_shared=5, starts=1, prune=False)
    bridged = ConnectedGreedySolver(ConnectedGreedySolver.Options(**options)).solve(prob, kit.ctx())
    assert sorted(bridged.chosen) == [0, 1, 2] and bridged.status == "heuristic"
    stopped = ConnectedGreedySolver(ConnectedGreedySolver.Options(**options, when_stuck="stop")).solve(prob, kit.ctx())
    assert list(stopped.chosen) == [0] and stopped.status == "infeasible"
    assert stopped.info["covered_patches"] == 15 and stopped.info["needed_patches"] == 20


def test_random_start_is_reproducible(kit):
    vis, pos = chain_instance()
    o = ConnectedGreedySolver.Options(start="random", starts=2)
    prob = kit.problem(vis, Requirement(), pos)
    a = ConnectedGreedySolver(o).solve(prob, kit.ctx(5))
    b = ConnectedGreedySolver(o).solve(prob, kit.ctx(5))
    assert np.array_equal(a.chosen, b.chosen)


def brute_force_connected(vis, pos, gamma, needed, d_th, lam):
    import itertools

    adj = adjacency(pos, sp.csr_matrix(vis), d_th, lam)
    for k in range(1, vis.shape[0] + 1):
        for rows in itertools.combinations(range(vis.shape[0]), k):
            rows = np.array(rows)
            if (vis[rows].sum(axis=0) >= gamma).sum() >= needed and is_connected(adj, rows):
                return k
    return None


def test_connected_ilp_matches_brute_force(kit):
    from vcpp_viewplan.connected_ilp import ConnectedIlpSolver

    rng = np.random.default_rng(11)
    binding = 0
    for trial in range(6):  # spread along 40 m with D_th 10 m: trial 2 needs a connecting extra
        pos = np.column_stack([rng.random(11) * 40, rng.random(11) * 6, np.full(11, 15.0)])
        vis = rng.random((11, 16)) < 0.4
        vis[np.arange(11), rng.integers(0, 16, 11)] = True
        gamma = 1 + trial % 2
        req = Requirement(multiplicity=gamma, ratio=0.9)
        needed = min(req.patches_needed(16), int((vis.sum(axis=0) >= gamma).sum()))
        expect = brute_force_connected(vis, pos, gamma, needed, 10.0, 2)
        o = ConnectedIlpSolver.Options(distance_m=10.0, min_shared=2, time_limit_s=20.0)
        sel = ConnectedIlpSolver(o).solve(kit.problem(vis, req, pos), kit.ctx())
        if expect is None:
            assert sel.status == "infeasible"
            continue
        assert sel.info["connected"] and len(sel.chosen) == expect, (trial, sel.info)
        assert sel.lower_bound == expect and sel.status == "optimal"
        binding += expect > kit.brute_force_min(vis, gamma, needed)
    assert binding >= 1  # connectivity really cost viewpoints somewhere


def test_connected_ilp_on_the_chain_needs_the_whole_chain(kit):
    from vcpp_viewplan.connected_ilp import ConnectedIlpSolver

    vis, pos = chain_instance()
    sel = ConnectedIlpSolver().solve(kit.problem(vis, Requirement(), pos), kit.ctx())
    assert sorted(sel.chosen) == list(range(10)) and sel.status == "optimal"
