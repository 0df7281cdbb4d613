"""vcpp_district: plan a whole district: independent sub-problems per building cluster, on Dask."""

import vcpp


@vcpp.hookimpl
def vcpp_register_commands(register):
    from vcpp_district.command import DistrictCommand

    register.add(DistrictCommand)
