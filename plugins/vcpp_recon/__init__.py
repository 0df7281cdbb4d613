"""vcpp_recon: reconstruction checks with pycolmap (predict from a plan, score a real model)."""

import vcpp


@vcpp.hookimpl
def vcpp_register_exporters(register):
    register.lazy("colmap", "vcpp_recon.exporter:ColmapExporter")


@vcpp.hookimpl
def vcpp_register_checkers(register):
    register.lazy("recon", "vcpp_recon.checkers:ReconChecker")
    register.lazy("colmap", "vcpp_recon.checkers:ColmapChecker")
