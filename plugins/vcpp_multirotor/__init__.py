"""First-party UAV platform: `multirotor` (airspace filter, collision-free legs, battery sorties)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_platforms(register):
    register.lazy("multirotor", "vcpp_multirotor.platform:MultirotorPlatform")
