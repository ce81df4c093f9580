"""Arm motion on the grocery display shelf, judged apart from the planners.

- ``world``: the scene in PyBullet, the base parked at the display, front and back rows.
- ``queries``: the front, deep and cross query sets (seeded IK goals, solved once).
- ``peer``: pybullet-planning's ``plan_joint_motion``, driven on the same bodies.
- ``judge``: ``PathJudge``, which re-checks every returned path finely; it shares no code
  with the ``motion`` package it judges.
- ``outcomes``: one judged query (``Outcome``) and the figures over many.
"""
