"""Sequencing solvers: LKH-3 tours, the thesis's random-key GAs (SCTSP, SC-GTSP) and baselines."""

import vcpp


@vcpp.hookimpl
def vcpp_register_solvers(register):
    register.lazy("lkh", "vcpp_sequencing.lkh_solvers:LkhSolver")
    register.lazy("cover-lkh-ls", "vcpp_sequencing.lkh_solvers:CoverLkhLs")
    register.lazy("rkga-sctsp", "vcpp_sequencing.ga_solvers:RkgaSctsp")
    register.lazy("rkga-scgtsp", "vcpp_sequencing.ga_solvers:RkgaScgtsp")
    register.lazy("rkga-tsp", "vcpp_sequencing.ga_solvers:RkgaTsp")
    register.lazy("greedy-scp+ga-tsp", "vcpp_sequencing.ga_solvers:GreedyScpGaTsp")
    register.lazy("ga-scp+ga-tsp", "vcpp_sequencing.ga_solvers:GaScpGaTsp")
    register.lazy("greedy-scp+gtsp", "vcpp_sequencing.ga_solvers:GreedyScpGtsp")
    register.lazy("tsp", "vcpp_sequencing.ga_solvers:Tsp")
