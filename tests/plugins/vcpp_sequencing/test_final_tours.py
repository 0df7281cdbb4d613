"""Every sequencing solver ends with a tour within 1 % of LKH-3's on the same viewpoints and exact legs."""

from __future__ import annotations

import elkai
import numpy as np
import pytest

import synthetic
from test_sequencing_solvers import NAMES, solve
from vcpp.stages import HOME


def lkh_reference_s(travel, nodes) -> float:
    """Exact travel time of LKH-3's tour (elkai's public API, 10 runs) home -> nodes -> home on
    the exact legs of these nodes: a second, independent tour of the same viewpoints."""
    ids = np.r_[np.asarray(nodes, int), HOME]
    a, b = np.meshgrid(ids, ids, indexing="ij")
    exact = np.asarray(travel.travel_s(a.ravel(), b.ravel()), float).reshape(a.shape)
    np.fill_diagonal(exact, 0.0)
    if len(nodes) < 3:
        return float(exact[-1, :-1].sum() + exact[:-1, -1].sum()) if len(nodes) else 0.0
    cycle = elkai.DistanceMatrix(np.rint(exact * 1000).astype(int).tolist()).solve_tsp(runs=10)
    return float(exact[cycle[:-1], cycle[1:]].sum())


@pytest.fixture(scope="module")
def detoured():
    """80 candidates, one node each, a third of the exact legs up to twice their lower bound."""
    return synthetic.instance(n=80, m=250, seed=5, detour_share=0.3, ratio=0.98)


@pytest.mark.parametrize("name", NAMES)
def test_final_tour_within_one_percent_of_lkh(name, detoured):
    sel = solve(name, detoured)
    reference = lkh_reference_s(detoured.travel, sel.nodes)
    assert sel.info["travel_s"] <= 1.01 * reference + 1e-9, (name, sel.info["travel_s"], reference)
