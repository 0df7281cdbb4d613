"""Every registered stage of every kind passes its kind's conformance checker."""

from pathlib import Path

import pytest

from vcpp import testing
from vcpp.model.mission import load_mission
from vcpp.pipeline import run
from vcpp.plugins import load_plugins
from vcpp.stages import KINDS

MISSIONS = Path(__file__).resolve().parents[1] / "missions"
PLUGINS = load_plugins()

# kind -> the conformance check applied to each of its stages (the meta-test below holds this
# table to the hook list, so a new stage kind cannot go untested)
KIND_CHECKS = {
    "targets": "check_target", "patchers": "check_patcher", "samplers": "check_sampler",
    "visibility_models": "check_visibility", "solvers": "check_solver", "platforms": "check_platform",
    "exporters": "check_exporter", "checkers": "check_checker", "commands": "check_command",
}


def stages(kind):
    return [pytest.param(e.cls, id=e.name) for e in PLUGINS.registries[kind]]


_PLANS: dict = {}


def plan_for(cls):
    """The plan a stage's exporter/checker conformance runs on (its own mission, or the box)."""
    path = Path(getattr(cls, "conformance_mission", MISSIONS / "01_box_inspection.toml"))
    if path not in _PLANS:
        _PLANS[path] = run(load_mission(path), PLUGINS)
    return _PLANS[path]


def plan_dir_for(cls, tmp_path_factory):
    from vcpp.outputs import write_outputs

    out = tmp_path_factory.mktemp("plan")
    write_outputs(plan_for(cls), out, PLUGINS)
    return out


@pytest.mark.parametrize("cls", [pytest.param(e.cls, id=f"{kind}/{e.name}")
                                 for kind in KINDS for e in PLUGINS.registries[kind]])
def test_every_option_has_a_meaning(cls):
    """`vcpp stages KIND NAME` shows one line of meaning for each option of every stage (and
    says what none means where none is allowed): a new option without one fails here."""
    testing.check_options(cls)


def test_meta_every_hook_has_a_conformance_test():
    assert set(KIND_CHECKS) == set(KINDS)
    for kind, check in KIND_CHECKS.items():
        assert hasattr(testing, check), check


@pytest.mark.parametrize("cls", stages("targets"))
def test_target(cls, tmp_path):
    testing.check_target(cls, testing.context(mission_dir=tmp_path))


@pytest.mark.parametrize("cls", stages("patchers"))
def test_patcher(cls, small):
    testing.check_patcher(cls, small.scene)


@pytest.mark.parametrize("cls", stages("samplers"))
def test_sampler(cls, small):
    testing.check_sampler(cls, testing.problem_for(cls, PLUGINS.registries, small))


@pytest.mark.parametrize("cls", stages("visibility_models"))
def test_visibility(cls, small):
    testing.check_visibility(cls, testing.problem_for(cls, PLUGINS.registries, small))


@pytest.mark.parametrize("cls", stages("solvers"))
def test_solver(cls, small):
    testing.check_solver(cls, testing.problem_for(cls, PLUGINS.registries, small), registries=PLUGINS.registries)


@pytest.mark.parametrize("cls", stages("platforms"))
def test_platform(cls, small):
    testing.check_platform(cls, testing.problem_for(cls, PLUGINS.registries, small))


@pytest.mark.parametrize("cls", stages("exporters"))
def test_exporter(cls, tmp_path):
    testing.check_exporter(cls, plan_for(cls), tmp_path)


@pytest.mark.parametrize("cls", stages("checkers"))
def test_checker(cls, tmp_path, tmp_path_factory):
    plan_dir = plan_dir_for(cls, tmp_path_factory)
    subject = getattr(cls, "conformance_subject", None)  # staticmethod (plan_dir, tmp) -> Path
    subject = subject(plan_dir, tmp_path) if subject else plan_dir
    testing.check_checker(cls, subject, None if subject == plan_dir else plan_dir, tmp_path / "report")


@pytest.mark.parametrize("cls", stages("commands"))
def test_command(cls):
    testing.check_options(cls)
    testing.check_command(cls)
