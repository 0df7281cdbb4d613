"""The vectorised prefix decoder (Alg. 5 lines 5-12) against a plain loop."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from vcpp.errors import StageError
from vcpp.model.requirement import Requirement
from vcpp_sequencing.coverage import PackedCover


def naive_prefix(dense, order, gamma, needed):
    counts = np.zeros(dense.shape[1], int)
    for i, c in enumerate(order):
        counts += dense[c]
        if np.count_nonzero(counts >= gamma) >= needed:
            return i + 1
    return len(order)


@pytest.mark.parametrize("gamma,ratio", [(1, 1.0), (1, 0.9), (2, 0.95), (3, 0.8)])
def test_prefix_lengths_match_a_loop(gamma, ratio):
    rng = np.random.default_rng(gamma)
    dense = rng.random((70, 130)) < 0.12
    dense[:gamma, :] = True  # every patch coverable
    cov = PackedCover(sp.csr_matrix(dense), Requirement(multiplicity=gamma, ratio=ratio))
    orders = np.array([rng.permutation(70) for _ in range(40)])
    got = cov.prefix_lengths(orders)
    want = [naive_prefix(dense.astype(int), o, gamma, cov.needed) for o in orders]
    assert got.tolist() == want
    for o, k in zip(orders, got):
        assert cov.is_met(o[:k]) and (k == 1 or not cov.is_met(o[: k - 1]))


def test_more_than_64_patches_per_word_boundary():
    dense = np.eye(130, dtype=bool)  # patch j seen only by candidate j
    cov = PackedCover(sp.csr_matrix(dense), Requirement())
    order = np.arange(130)[None, ::-1]
    assert cov.prefix_lengths(order).tolist() == [130]


def test_redundancy_counts_patches_that_would_be_lost():
    dense = np.array([[1, 1, 0], [0, 1, 1], [0, 0, 1]], bool)
    cov = PackedCover(sp.csr_matrix(dense), Requirement())
    assert cov.redundancy(np.array([0, 1, 2])).tolist() == [1, 0, 0]


def test_uncoverable_requirement_lowers_to_best_effort():
    dense = np.zeros((3, 10), bool)
    dense[0, :4] = True
    dense[1, 3:6] = True
    cov = PackedCover(sp.csr_matrix(dense), Requirement(ratio=0.9))
    assert not cov.feasible and cov.required == 9 and cov.needed == 6
    assert cov.prefix_lengths(np.array([[2, 0, 1], [0, 1, 2]])).tolist() == [3, 2]
    with pytest.raises(StageError, match="no patch is seen"):
        PackedCover(sp.csr_matrix(np.zeros((3, 10), bool)), Requirement())
