"""core: what every layer of knowplan shares, and nothing else.

- ``core.errors``: the one exception root ``KnowplanError`` and every error class;
- ``core.registry``: backends chosen by name (``Registry``);
- ``core.geometry``: ``Pose`` and the rotation helpers;
- ``core.paths``: where the checkout's data folders are;
- ``core.status``: ``ExecutionStatus``, how an execution call on the robot ended.

It imports nothing of knowplan's other packages.
"""
