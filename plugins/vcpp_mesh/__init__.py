"""First-party targets: a mesh file, and primitives (box, cylinder, union of boxes)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_targets(register):
    register.lazy("box", "vcpp_mesh.primitives:BoxTarget")
    register.lazy("boxes", "vcpp_mesh.primitives:BoxesTarget")
    register.lazy("cylinder", "vcpp_mesh.primitives:CylinderTarget")
    register.lazy("mesh", "vcpp_mesh.mesh_file:MeshTarget")
