"""First-party exporters: plan.json (+ scene files), viewpoints CSV, coverage PLY."""

import vcpp


@vcpp.hookimpl
def vcpp_register_exporters(register):
    register.lazy("plan-json", "vcpp_exporters.plan_json:PlanJsonExporter")
    register.lazy("viewpoints-csv", "vcpp_exporters.viewpoints_csv:ViewpointsCsvExporter")
    register.lazy("coverage-ply", "vcpp_exporters.coverage_ply:CoveragePlyExporter")
