"""First-party patcher `uniform`: the target's own faces grouped into near-equal-area patches."""

import vcpp


@vcpp.hookimpl
def vcpp_register_patchers(register):
    register.lazy("uniform", "vcpp_patches.uniform:UniformPatcher")
