"""Bad inputs, each played in a child process under a time-out.

- ``bad_inputs``: the table (``CASES``): code or ``knowplan`` arguments, and the error expected.
- ``isolated``: ``run_cases`` and ``problem_of``: the parent side, which spots hangs and crashes.
- ``worker``: the child (``python -m evaluation.robustness.worker GROUP FOLDER CASE_ID...``).
"""
