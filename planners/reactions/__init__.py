"""What the Task Manager does after an action succeeds or fails (task-level reactions):
``table`` reads ``recovery.yaml`` (the reaction per action kind and cause), ``reactor``
carries the reactions out on the KB, ``attempts`` remembers what failed under which
conditions, ``giving_up`` ends a goal whose options ran out. The TMI's own recovery of the
arm and hand is ``tmi.make_safe``."""
