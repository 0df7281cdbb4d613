"""First-party visibility model: pinhole FOV, depth range, incidence angle, Embree occlusion."""

import vcpp


@vcpp.hookimpl
def vcpp_register_visibility_models(register):
    register.lazy("pinhole", "vcpp_pinhole.pinhole:PinholeVisibility")
