"""First-party checker `coverage`: re-counts a plan folder's coverage with its own ray casting."""

import vcpp

from vcpp_coverage_check.checker import CoverageChecker


@vcpp.hookimpl
def vcpp_register_checkers(register):
    register.add(CoverageChecker)
