"""View planning as in the thesis, and better: dilation and medial-object samplers; RKGA, exact
(HiGHS), LP rounding, connected-greedy and connected exact (lazy cuts) set-cover solvers."""

import vcpp


@vcpp.hookimpl
def vcpp_register_samplers(register):
    register.lazy("dilation", "vcpp_viewplan.dilation:DilationSampler")
    register.lazy("medial", "vcpp_viewplan.medial:MedialSampler")


@vcpp.hookimpl
def vcpp_register_solvers(register):
    register.lazy("rkga", "vcpp_viewplan.rkga_solver:RkgaSolver")
    register.lazy("ilp", "vcpp_viewplan.ilp_solver:IlpSolver")
    register.lazy("lp-round", "vcpp_viewplan.lp_round:LpRoundSolver")
    register.lazy("connected-greedy", "vcpp_viewplan.connected_greedy:ConnectedGreedySolver")
    register.lazy("connected-ilp", "vcpp_viewplan.connected_ilp:ConnectedIlpSolver")
