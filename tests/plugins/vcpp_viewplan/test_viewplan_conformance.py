"""Every stage of this plugin passes the lead's conformance checkers (vcpp.testing)."""

import pytest

from vcpp import testing

from vcpp_viewplan.connected_greedy import ConnectedGreedySolver
from vcpp_viewplan.connected_ilp import ConnectedIlpSolver
from vcpp_viewplan.dilation import DilationSampler
from vcpp_viewplan.ilp_solver import IlpSolver
from vcpp_viewplan.medial import MedialSampler
from vcpp_viewplan.rkga_solver import RkgaSolver


@pytest.mark.parametrize("cls", [DilationSampler, MedialSampler], ids=lambda c: c.name)
def test_sampler_conformance(small, cls):
    vps = testing.check_sampler(cls, small)
    assert len(vps) == cls.conformance_options["count"]


@pytest.mark.parametrize("cls", [RkgaSolver, IlpSolver, ConnectedGreedySolver, ConnectedIlpSolver], ids=lambda c: c.name)
def test_solver_conformance(small, cls, plugins):
    sel = testing.check_solver(cls, small, registries=plugins.registries)
    assert len(sel.chosen) > 0


def test_stages_are_registered_under_their_names(plugins):
    assert {"dilation", "medial"} <= set(plugins.samplers.names())
    assert {"rkga", "ilp", "connected-greedy", "connected-ilp"} <= set(plugins.solvers.names())
    for name in ("dilation", "medial"):
        assert plugins.samplers.entry(name).plugin == "viewplan"
