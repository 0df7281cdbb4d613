"""Example third-party vcpp plugin: registers the `spiral` sampler (lazily: its module, and
numpy with it, is imported only when a mission uses the sampler)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_samplers(register):
    register.lazy("spiral", "vcpp_spiral.helix:SpiralSampler")
