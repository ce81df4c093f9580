"""How an execution call on the robot ended: shared by the simulator (``sim``), which
reports it, and the TMI (``tmi``), which turns it into a failure cause. It lives in ``kb``
because ``tmi`` may not import ``sim`` (DESIGN.md): a real robot driver reports the same.
"""

from __future__ import annotations

import enum

__all__ = ["ExecutionStatus"]


class ExecutionStatus(enum.Enum):
    SUCCEEDED = "SUCCEEDED"
    COLLISION = "COLLISION"          # stopped: contact with a body that was not allowed
    DROPPED = "DROPPED"              # the held object slipped out of the hand
    NOTHING_GRASPED = "NOTHING_GRASPED"
    STOPPED_SHORT = "STOPPED_SHORT"  # the base slipped and stopped before its goal
    INVALID = "INVALID"              # malformed request (e.g. wrong path shape)
