"""The OMPL geometric planners by name (``PLANNERS``), and the seeding of OMPL's RNG.

Both the arm (``motion.arm.planner``) and the base (``motion.base``) choose their planner
here. Only the planners present in the installed bindings are registered, so the known
names in an unknown-name error are the usable ones. To add a planner: put its OMPL class
name in ``CANDIDATE_PLANNERS`` (in order of preference); a planner that is not in
``ompl.geometric`` registers with ``PLANNERS.register(name, "module:Class")``.

>>> "RRTConnect" in planner_names()
True
"""

from __future__ import annotations

import ompl.geometric as og
import ompl.util as ou

from core.registry import Registry

__all__ = ["CANDIDATE_PLANNERS", "PLANNERS", "planner_names", "seed_ompl"]

#: OMPL geometric planners we know how to drive, in order of preference. BiTRRT, TRRT
#: and EST are not exposed by the ompl 2.0.1 PyPI bindings; they register if a later
#: build has them. Left out on purpose: FMT and BFMT (a fixed batch of 1000 samples
#: fails even easy 7-DOF queries and overruns the budget) and AORRTC (in 2.0.1 it
#: reports "zero-length path" on a direct connection and can abort the interpreter).
CANDIDATE_PLANNERS = (
    "RRTConnect", "BiTRRT", "TRRT", "RRT", "PRM", "PRMstar", "KPIECE1", "BKPIECE1", "LBKPIECE1",
    "EST", "BiEST", "RRTstar", "InformedRRTstar", "SORRTstar", "BITstar",
)

PLANNERS = Registry("motion planner", default_preference=["RRTConnect"])
for _name in CANDIDATE_PLANNERS:
    if hasattr(og, _name):
        PLANNERS.register(_name, f"ompl.geometric:{_name}")

ou.setLogLevel(ou.LOG_WARN)


def planner_names() -> list[str]:
    """Names of the OMPL planners usable in this installation."""
    return PLANNERS.names()


def seed_ompl(seed: int) -> None:
    """Seed OMPL's global RNG so the next planner/sampler draws are reproducible.

    OMPL complains (but obeys) when re-seeded after its first draw, and ignores 0, so
    the message is silenced and the seed shifted by one.
    """
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed) % (2**31 - 2) + 1)
    finally:
        ou.setLogLevel(level)
