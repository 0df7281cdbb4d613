"""cover_reduce: dropping dominated candidates and patches keeps the optimum and maps covers back."""

import numpy as np
import pytest
import scipy.sparse as sp

from vcpp.model.requirement import Requirement

from vcpp_algorithms.multicover import CoverTarget, as_csr
from vcpp_viewplan.cover_reduce import reduce_cover


@pytest.mark.parametrize("gamma,ratio", [(1, 1.0), (2, 1.0), (1, 0.85), (2, 0.8), (3, 1.0)])
def test_reduced_optimum_equals_the_original_and_its_covers_map_back(kit, gamma, ratio):
    rng = np.random.default_rng(gamma * 10 + int(ratio * 10))
    shrunk = 0
    for _ in range(8):
        dense = rng.random((12, 16)) < 0.35
        dense[3] = dense[2] | dense[5]  # a superset, so that there is something to drop
        dense[7] = dense[3]             # and an identical candidate
        vis = as_csr(sp.csr_matrix(dense))
        target = CoverTarget.of(vis, Requirement(multiplicity=gamma, ratio=ratio))
        red = reduce_cover(vis, target)
        shrunk += len(red.cols) < vis.shape[0] or len(red.rows) < int(target.seeable.sum())
        sub = red.vis.toarray()
        assert kit.brute_force_min(sub, gamma, red.target.needed) == kit.brute_force_min(dense, gamma, target.needed)
        # every cover of the reduced model is a cover of the original one
        for k in range(len(red.cols) + 1):
            for trial in range(20):
                pick = rng.choice(len(red.cols), size=k, replace=False)
                if red.target.met(red.vis, pick):
                    assert target.met(vis, red.cols[pick])
    assert shrunk > 0


def test_identical_candidates_keep_gamma_copies(kit):
    """A patch seen only by gamma identical candidates must keep all of them."""
    dense = np.zeros((4, 3), bool)
    dense[:3, 0] = True  # three identical views of patch 0
    dense[3, 1:] = True
    dense[:2, 1] = True
    vis = as_csr(sp.csr_matrix(dense))
    for gamma in (1, 2):
        target = CoverTarget.of(vis, Requirement(multiplicity=gamma, ratio=1.0))
        red = reduce_cover(vis, target)
        assert kit.brute_force_min(red.vis.toarray(), gamma, red.target.needed) == \
            kit.brute_force_min(dense, gamma, target.needed)
