"""First-party set-cover solver: the thesis's greedy (Alg. 3) with multiplicity and ratio."""

import vcpp


@vcpp.hookimpl
def vcpp_register_solvers(register):
    register.lazy("greedy", "vcpp_cover.greedy:GreedySolver")
