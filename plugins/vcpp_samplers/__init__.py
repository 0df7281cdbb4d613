"""First-party baseline samplers: `offset` (optimal scan zone) and `sphere` (view sphere)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_samplers(register):
    register.lazy("offset", "vcpp_samplers.offset:OffsetSampler")
    register.lazy("sphere", "vcpp_samplers.sphere:SphereSampler")
