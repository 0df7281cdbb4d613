"""vcpp_arm: industrial-arm inspection cell (IK clusters, collision-free motions, ruckig timing)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_targets(register):
    register.lazy("arm-cell", "vcpp_arm.target:ArmCellTarget")


@vcpp.hookimpl
def vcpp_register_platforms(register):
    register.lazy("arm", "vcpp_arm.platform:ArmPlatform")


@vcpp.hookimpl
def vcpp_register_exporters(register):
    register.lazy("arm-trajectory", "vcpp_arm.export:ArmTrajectoryExporter")


@vcpp.hookimpl
def vcpp_register_checkers(register):
    register.lazy("arm-trajectory", "vcpp_arm.check:ArmTrajectoryChecker")
