"""Every pluggable part, chosen by name (DESIGN.md "Backends").

Each kind has one registry; an unknown name raises ``BackendError`` listing the known
ones. Task planners are unified-planning's own engine factory (any installed one-shot
planner); motion planners, ontology loaders and simulators are ``core.registry.Registry``s.
"""

from __future__ import annotations

from kb.ontology import ONTOLOGY_LOADERS
from core.registry import Registry

SIMULATORS = Registry("simulator", {"pybullet": "sim.world:SimWorld"}, ["pybullet"])


def available() -> dict[str, list[str]]:
    """Kind -> the names that can be passed for it (``planner=``, ``motion=``, ...)."""
    from motion import PLANNERS
    from planners.task import installed_engines

    return {
        "task planners": installed_engines(),
        "motion planners": PLANNERS.names(),
        "ontology loaders": ONTOLOGY_LOADERS.names(),
        "simulators": SIMULATORS.names(),
    }
