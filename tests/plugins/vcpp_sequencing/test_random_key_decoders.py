"""Random-key decoding: the thesis's worked examples (ch. 7.3.3, ch. 8.3.3) and cost sums."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from vcpp.model.requirement import Requirement
from vcpp_sequencing import decoders
from vcpp_sequencing.coverage import PackedCover


def everything_needed(n):
    return PackedCover(sp.csr_matrix(np.eye(n, dtype=bool)), Requirement())


def test_sctsp_example_from_chapter_7():
    keys = np.array([[0.31, 0.25, 0.84, 0.64, 0.93]])
    matrix = np.zeros((6, 6))
    dec = decoders.decode_sctsp(keys, everything_needed(5), np.arange(5), matrix, 1.0)
    assert (dec.order[0] + 1).tolist() == [2, 1, 4, 3, 5]
    assert dec.k[0] == 5 and dec.costs[0] == 5.0


def test_scgtsp_example_from_chapter_8():
    keys = np.array([[2.28, 1.17, 4.74, 4.56, 3.97]])  # decodes as 2(1) 1(2) 4(4) 3(4) 5(3)
    members = np.arange(20).reshape(5, 4)
    dec = decoders.decode_scgtsp(keys, everything_needed(5), members, np.full(5, 4), np.zeros((21, 21)), 1.0)
    cands, nodes = dec.visit(0)
    assert (cands + 1).tolist() == [2, 1, 4, 3, 5]
    assert (nodes - members[cands, 0] + 1).tolist() == [1, 2, 4, 4, 3]


def test_keys_with_members_round_trip_for_uneven_clusters():
    sizes = np.array([1, 2, 3, 5, 5])
    members = np.zeros((5, 5), int)
    for c, s in enumerate(sizes):
        members[c, :s] = 10 * c + np.arange(s)
        members[c, s:] = 10 * c
    rng = np.random.default_rng(0)
    for _ in range(20):
        member = np.array([rng.integers(0, s) for s in sizes])
        frac = rng.random(5)
        keys = decoders.keys_with_members(frac, member, sizes, 5)[None]
        assert np.all((keys >= 1) & (keys < 6))
        dec = decoders.decode_scgtsp(keys, everything_needed(5), members, sizes, np.zeros((60, 60)), 0.0)
        cands, nodes = dec.visit(0)
        assert cands.tolist() == np.argsort(frac).tolist()
        assert (nodes - 10 * cands).tolist() == member[cands].tolist()


def test_prefix_costs_sum_home_legs_and_inspection():
    xs = np.array([0.0, 3.0, 7.0, 10.0])  # nodes 0..2, home (index 3) at x = 10
    matrix = np.abs(xs[:, None] - xs[None])
    nodes = np.array([[2, 1, 0], [0, 1, 2]])
    costs = decoders.prefix_costs(matrix, nodes, np.array([2, 1]), 2.0)
    assert costs.tolist() == [2 * 2.0 + 3 + 4 + 7, 2.0 + 10 + 10]
