"""Registry: duplicate names are errors; unknown names list what is installed."""

from dataclasses import dataclass

import pytest

from vcpp.errors import PluginError, UnknownStageError
from vcpp.options import Options
from vcpp.registry import Registry


def make(name):
    """A minimal class that fits both the sampler and the solver Protocol."""
    @dataclass(frozen=True, kw_only=True)
    class O(Options):
        pass

    return type(name.title(), (), {"name": name, "Options": O, "sequencing": False,
                                   "sample": lambda self, problem, ctx: None,
                                   "solve": lambda self, problem, ctx: None})


def test_add_get_names():
    reg = Registry("sampler")
    reg.add(make("alpha"))
    reg.add(make("beta"))
    assert reg.names() == ["alpha", "beta"] and reg.get("beta").name == "beta"


def test_duplicate_is_an_error():
    reg = Registry("sampler")
    reg._as_plugin("one").add(make("alpha"))
    with pytest.raises(PluginError, match="registered twice .*'one'.*'two'"):
        reg._as_plugin("two").add(make("alpha"))


def test_unknown_lists_installed():
    reg = Registry("solver")
    reg.add(make("greedy"))
    with pytest.raises(UnknownStageError, match=r"no solver named 'gredy' is installed \(did you mean 'greedy'\?\) \(installed: greedy\)"):
        reg.get("gredy")


def test_class_without_name_or_options():
    with pytest.raises(PluginError, match="has no 'name'"):
        Registry("sampler").add(type("X", (), {}))
    with pytest.raises(PluginError, match="no nested Options"):
        Registry("sampler").add(type("X", (), {"name": "x"}))


def test_a_class_that_misses_its_kinds_method_is_refused_naming_the_plugin():
    stage = type("Lonely", (), {"name": "lonely", "Options": Options})
    with pytest.raises(PluginError, match=r"^plugin 'p1': sampler 'lonely' \(.*Lonely\) does not fit the "
                                          r"sampler contract: no sample\(problem, ctx\) method"):
        Registry("sampler")._as_plugin("p1").add(stage)


def test_a_method_of_an_older_shape_is_refused_with_what_vcpp_calls():
    stage = type("Old", (), {"name": "old", "Options": Options,
                             "sample": lambda self, scene, patches, camera, ctx: None})
    with pytest.raises(PluginError, match=r"sample\(scene, patches, camera, ctx\) where vcpp calls "
                                          r"sample\(problem, ctx\)"):
        Registry("sampler").add(stage)


def test_a_missing_classvar_is_refused():
    stage = type("NoSeq", (), {"name": "noseq", "Options": Options, "solve": lambda self, problem, ctx: None})
    with pytest.raises(PluginError, match="no 'sequencing' attribute"):
        Registry("solver").add(stage)


def test_optional_capabilities_may_be_left_out():
    from vcpp.stages.protocol import capability

    stage = make("plain")
    Registry("sampler").add(stage)
    assert capability(stage(), "samplers", "rounds") is None
    with pytest.raises(KeyError):
        capability(stage(), "samplers", "sample")  # required, not a capability


def test_lazy_entry_imports_on_first_use():
    reg = Registry("sampler")
    reg._as_plugin("json-plugin").lazy("lazy-offset", "tests_lazy_stage:Stage")
    entry = reg.entry("lazy-offset")
    assert not entry.loaded and "lazy-offset" in reg and reg.names() == ["lazy-offset"]
    with pytest.raises(PluginError, match=r"sampler 'lazy-offset' of plugin 'json-plugin' could not be "
                                          r"imported from tests_lazy_stage:Stage: ModuleNotFoundError"):
        reg.get("lazy-offset")


def test_lazy_entry_loads_the_named_class(monkeypatch):
    import sys
    import types

    module = types.ModuleType("tests_lazy_stage")
    module.Stage = make("alpha")
    monkeypatch.setitem(sys.modules, "tests_lazy_stage", module)
    reg = Registry("sampler")
    reg.lazy("alpha", "tests_lazy_stage:Stage")
    assert reg.get("alpha") is module.Stage and reg.entry("alpha").loaded
    reg.lazy("beta", "tests_lazy_stage:Stage")  # the class says it is 'alpha'
    with pytest.raises(PluginError, match="registered sampler 'beta' but tests_lazy_stage:Stage is named 'alpha'"):
        reg.get("beta")


def test_lazy_and_eager_names_share_one_namespace():
    reg = Registry("solver")
    reg._as_plugin("one").add(make("greedy"))
    with pytest.raises(PluginError, match="registered twice"):
        reg._as_plugin("two").lazy("greedy", "somewhere:Greedy")
    with pytest.raises(PluginError, match="not of the form 'package.module:Class'"):
        reg.lazy("other", "somewhere.Greedy")


def test_a_command_of_the_old_shape_is_refused_with_what_vcpp_calls():
    old = type("Up", (), {"name": "up", "help": "send it", "Options": Options,
                          "add_arguments": lambda self, parser: None, "run": lambda self, args: 0})
    with pytest.raises(PluginError, match=r"^plugin 'p1': command 'up' .* run\(args\) where vcpp calls run\(problem, ctx\)"):
        Registry("commands")._as_plugin("p1").add(old)


def test_a_command_may_leave_out_plan_mission():
    new = type("Up", (), {"name": "up", "help": "send it", "Options": Options,
                          "add_arguments": lambda self, parser: None, "run": lambda self, problem, ctx: 0})
    Registry("commands").add(new)


def test_a_patcher_of_the_old_shape_is_refused_with_what_vcpp_passes():
    """patch(scene, ctx) has as many parameters as patch(problem, ctx): the former names are refused."""
    old = type("Old", (), {"name": "old", "Options": Options, "patch": lambda self, scene, ctx: None})
    with pytest.raises(PluginError, match=r"^plugin 'p1': patcher 'old' .* patch\(scene, ctx\) where vcpp calls "
                                          r"patch\(problem, ctx\)"):
        Registry("patchers")._as_plugin("p1").add(old)
    Registry("patchers").add(type("New", (), {"name": "new", "Options": Options,
                                              "patch": lambda self, problem, ctx: None}))
