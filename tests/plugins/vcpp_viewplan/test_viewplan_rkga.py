"""The `rkga` solver and its vectorised decoder: exact prefixes, never an infeasible decode."""

import numpy as np
import pytest
import scipy.sparse as sp

from vcpp.model.plan import Coverage
from vcpp.model.requirement import Requirement

from vcpp_algorithms.multicover import CoverTarget, as_csr
from vcpp_viewplan.decoder import decode_order, prefix_lengths, sorted_prefix
from vcpp_viewplan.rkga_solver import RkgaSolver

SMALL = RkgaSolver.Options(population=60, generations=15, stall_generations=None)


def slow_prefix(keys, vis: np.ndarray, gamma, needed):
    count = np.zeros(vis.shape[1], int)
    for step, c in enumerate(np.argsort(keys, kind="stable")):
        count += vis[c]
        if (count >= gamma).sum() >= needed:
            return step + 1
    return -1


@pytest.mark.parametrize("gamma", [1, 2, 3])
def test_decoder_matches_one_at_a_time_decoding(kit, gamma):
    rng = np.random.default_rng(gamma)
    dense = rng.random((40, 60)) < 0.15
    vis = as_csr(sp.csr_matrix(dense))
    target = CoverTarget.of(vis, Requirement(multiplicity=gamma, ratio=0.9))
    keys = rng.random((25, 40))
    lengths, covered, before = prefix_lengths(keys, vis, gamma, target.needed, cap=40)
    expect = [slow_prefix(k, dense, gamma, target.needed) for k in keys]
    assert list(lengths) == expect
    assert np.all(before[lengths > 0] < target.needed) and np.all(covered[lengths > 0] >= target.needed)
    # a cap below the answer reports "not within the cap", never a wrong length
    short, _, _ = prefix_lengths(keys, vis, gamma, target.needed, cap=3)
    assert np.all((short == -1) | (short == np.array(expect)))


def test_sorted_prefix_is_the_argsort_prefix():
    keys = np.random.default_rng(1).random((7, 50))
    assert np.array_equal(sorted_prefix(keys, 9), np.argsort(keys, axis=1)[:, :9])


def test_rkga_never_returns_an_infeasible_decode(kit):
    rng = np.random.default_rng(7)
    for trial in range(4):
        vis = kit.banded(120, 90, rng, lo=5, hi=25)
        req = Requirement(multiplicity=1 + trial % 2, ratio=[1.0, 0.97][trial % 2])
        sel = RkgaSolver(SMALL).solve(kit.problem(vis, req), kit.ctx(trial))
        assert Coverage.of(vis, sel.chosen, req).met, sel.info
        assert sel.status == "heuristic" and sel.objective == len(sel.chosen)
        assert len(sel.chosen) <= sel.info["warm_start_n"]
        assert np.all(np.diff(sel.info["best_per_generation"]) <= 0)


def test_every_decoded_chromosome_meets_the_requirement(kit):
    rng = np.random.default_rng(2)
    vis = as_csr(kit.banded(80, 60, rng, lo=5, hi=20))
    target = CoverTarget.of(vis, Requirement(multiplicity=2, ratio=0.95))
    for keys in rng.random((30, 80)):
        chosen = decode_order(keys, vis, target.gamma, target.needed)
        assert target.met(vis, chosen)
        assert not target.met(vis, chosen[:-1])  # the shortest covering prefix


def test_rkga_improves_on_greedy_where_greedy_is_poor(kit, plugins):
    # greedy takes the big set first and then needs both halves anyway: optimum 2, greedy 3
    vis = np.zeros((3, 10), bool)
    vis[0, 1:9] = True
    vis[1, :5] = True
    vis[2, 5:] = True
    prob = kit.problem(vis, Requirement(multiplicity=1, ratio=1.0))
    assert len(plugins.solvers.get("greedy")().solve(prob, kit.ctx()).chosen) >= 2
    sel = RkgaSolver(SMALL).solve(prob, kit.ctx())
    assert sorted(sel.chosen) == [1, 2]


def test_same_seed_same_selection(kit):
    vis = kit.banded(150, 100, np.random.default_rng(4), lo=5, hi=20)
    prob = kit.problem(vis, Requirement(multiplicity=1, ratio=1.0))
    a = RkgaSolver(SMALL).solve(prob, kit.ctx(3))
    b = RkgaSolver(SMALL).solve(prob, kit.ctx(3))
    assert np.array_equal(a.chosen, b.chosen)


def test_options_are_validated():
    with pytest.raises(ValueError, match="mutant_fraction"):
        RkgaSolver.Options(elite_fraction=0.5, mutant_fraction=0.6)
    with pytest.raises(ValueError, match="cap_slack"):
        RkgaSolver.Options(cap_slack=0.5)
