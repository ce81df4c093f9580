"""Code the benchmarks (``benchmarks/*.py``) and the tests share, so neither imports the other.

- ``evaluation.motion``: the arm-motion world, query sets, peer planner, path judge and
  per-query outcomes of ``benchmarks/arm_motion.py`` and ``benchmarks/collision_model.py``; the
  judge is the oracle of ``tests/motion``.
- ``evaluation.robustness``: the table of bad inputs and the runner that plays each in a
  child process, for ``benchmarks/robustness.py`` and ``tests/robustness``.
- ``evaluation.docking``: seeded docking trials (entry angle, distance, heading) for
  ``benchmarks/docking.py`` and ``tests/tmi/test_dock.py``.
- ``evaluation.tab_retrieval``: the Test Action Bank's retrieval latency, for
  ``benchmarks/tab_retrieval.py`` and ``benchmarks/commands.py``.
"""
