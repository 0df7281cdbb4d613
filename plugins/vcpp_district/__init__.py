"""vcpp_district: plan a whole district: independent sub-problems per building cluster, on Dask."""

import vcpp


@vcpp.hookimpl
def vcpp_register_commands(register):
    register.lazy("district", "vcpp_district.command:DistrictCommand",
                  help="plan a district (many buildings) as parallel sub-problems on Dask")
