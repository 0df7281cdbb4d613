"""The one vocabulary of stage kinds: registry key, label, mission table and Protocol of each.

Kept free of heavy imports (``vcpp --help`` reads it): each kind's Protocol is named by import
path and imported only when a stage class is checked against it.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Kind:
    """One stage kind.

    key      : the registry and hook name (``vcpp_register_<key>``), e.g. "visibility_models"
    label    : how messages name one stage of it, e.g. "visibility model"
    table    : the mission table that selects it ("visibility"; "outputs" and "checks" are
               arrays of tables), or None for kinds a mission does not select (commands)
    protocol : "module:Class" of the Protocol its stage classes implement
    """

    key: str
    label: str
    table: str | None
    protocol: str


KIND_LIST = (
    Kind("targets", "target", "target", "vcpp.stages.target:Target"),
    Kind("patchers", "patcher", "patches", "vcpp.stages.patcher:Patcher"),
    Kind("samplers", "sampler", "sampler", "vcpp.stages.sampler:Sampler"),
    Kind("visibility_models", "visibility model", "visibility", "vcpp.stages.visibility:VisibilityModel"),
    Kind("solvers", "solver", "solver", "vcpp.stages.solver:Solver"),
    Kind("platforms", "platform", "platform", "vcpp.stages.platform:Platform"),
    Kind("exporters", "exporter", "outputs", "vcpp.stages.exporter:Exporter"),
    Kind("checkers", "checker", "checks", "vcpp.stages.checker:Checker"),
    Kind("commands", "command", None, "vcpp.stages.command:Command"),
)

KINDS = tuple(k.key for k in KIND_LIST)
"""The registry keys, one ``vcpp_register_KIND`` hook each."""

BY_KEY = {k.key: k for k in KIND_LIST}
BY_LABEL = {k.label: k for k in KIND_LIST}
BY_TABLE = {k.table: k for k in KIND_LIST if k.table is not None}


def words() -> dict[str, str]:
    """Every word a user may name a kind by (key, label, mission table, label with '_') -> key."""
    out: dict[str, str] = {}
    for k in KIND_LIST:
        for word in (k.key, k.label, k.label.replace(" ", "_"), k.table):
            if word:
                out[word] = k.key
    return out
