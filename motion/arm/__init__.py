"""Arm motion: OMPL joint-space planning with certified edges (``planner``), IK and goal
choice (``ik``), the TMI-facing ``ArmPlanning`` (``planning``), batched validity checks
(``batch_motion``) and path shortcutting (``simplify``)."""
