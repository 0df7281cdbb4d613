"""vcpp_algorithms.multicover: the greedy multi-cover and both pruning orders on hand-checked matrices."""

import numpy as np
import pytest
import scipy.sparse as sp

from vcpp.model.requirement import Requirement
from vcpp_algorithms.multicover import CoverTarget, as_csr, counts, greedy, prune

# candidate 0 sees patches 0, 1, 2; candidate 1 sees 0; candidate 2 sees 1 and 2
VIS = as_csr(sp.csr_matrix(np.array([[1, 1, 1], [1, 0, 0], [0, 1, 1]], bool)))


@pytest.mark.parametrize("order, kept", [("last-added", [0]), ("least-critical", [1, 2])])
def test_prune_orders_keep_the_requirement(order, kept):
    target = CoverTarget.of(VIS, Requirement())
    rest = prune(VIS, [0, 1, 2], target, order=order)
    assert rest.tolist() == kept
    assert target.met(VIS, rest)


def test_prune_veto_keeps_a_viewpoint():
    target = CoverTarget.of(VIS, Requirement())
    rest = prune(VIS, [0, 1, 2], target, keep=lambda r: 1 in r)
    assert rest.tolist() == [0, 1]


def test_greedy_takes_the_largest_gain_and_stops_when_stuck():
    target = CoverTarget.of(VIS, Requirement(multiplicity=2))
    assert target.needed == 3 and not target.capped
    chosen = greedy(VIS, target)
    assert chosen.tolist() == [0, 2, 1]  # after 0, candidate 2 still adds two patches, 1 one
    assert counts(VIS, chosen).tolist() == [2, 2, 2]
    unreachable = CoverTarget.of(VIS, Requirement(multiplicity=3))
    assert unreachable.needed == 0 and unreachable.capped
    assert greedy(VIS, unreachable, stop_when_stuck=True).tolist() == []


def test_prune_by_a_key_tries_the_lowest_first():
    target = CoverTarget.of(VIS, Requirement())
    weight = {0: 0.9, 1: 0.1, 2: 0.5}
    assert prune(VIS, [0, 1, 2], target, order=weight.get).tolist() == [0]  # 1 and 2 go, 0 stays
    assert prune(VIS, [0, 1, 2], target, order=lambda c: -weight[c]).tolist() == [1, 2]
