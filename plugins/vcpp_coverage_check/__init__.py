"""First-party checker `coverage`: re-counts a plan folder's coverage with its own ray casting."""

import vcpp


@vcpp.hookimpl
def vcpp_register_checkers(register):
    register.lazy("coverage", "vcpp_coverage_check.checker:CoverageChecker")
