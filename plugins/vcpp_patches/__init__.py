"""First-party patcher: isotropic remeshing into near-uniform triangular patches."""

import vcpp


@vcpp.hookimpl
def vcpp_register_patchers(register):
    register.lazy("uniform", "vcpp_patches.uniform:UniformPatcher")
