"""First-party UAV platforms: `multirotor` (airspace filter, collision-free legs, battery sorties)
and `multirotor-fleet` (several vehicles: min-max split, deconflicted start times)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_platforms(register):
    register.lazy("multirotor", "vcpp_multirotor.platform:MultirotorPlatform")
    register.lazy("multirotor-fleet", "vcpp_multirotor.fleet:FleetPlatform")
