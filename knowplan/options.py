"""Checks of the Engine's and the CLI's options, run before anything is built.

Building a world takes seconds; a wrong option must fail at once, naming the option, the
value (``core.errors.shown``) and what was expected. Bad values raise ``OptionError`` (a
``ValueError``); an unknown backend name raises ``BackendError`` listing the known ones.

Rules:
    seed      an integer (not bool) in 0..2**32-1 (numpy's and PyBullet's seed range);
              1.7 is refused, not truncated.
    priority  a non-negative integer (not bool, not float); higher is served first
              (``planners.goals.check_priority``).
    scene     a scene name, a path to a scene file (str or ``Path``) or a ``sim.Scene``.
    mode      "offline" or "online".
"""

from __future__ import annotations

import numbers
from pathlib import Path
from typing import Any, Iterable

from core.errors import BackendError, OptionError, shown
from planners.goals import check_priority  # noqa: F401 (re-exported: one rule for Engine and manager)

SEED_MAX = 2**32 - 1
MODES = ("offline", "online")


def check_seed(value: Any, option: str = "seed") -> int:
    """``value`` as an int if it is an integer in 0..2**32-1, else OptionError naming ``option``."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not 0 <= value <= SEED_MAX:
        raise OptionError(f"{option}: expected an integer in 0..2**32-1, got {shown(value)}")
    return int(value)


def check_choice(value: Any, option: str, choices: Iterable[str], *, unknown: type[Exception] = OptionError) -> str:
    """``value`` if it is one of ``choices``; a non-string is an OptionError, an unknown
    name raises ``unknown`` (BackendError for registries); both list the choices."""
    choices = list(choices)
    if not isinstance(value, str):
        raise OptionError(f"{option}: expected one of {', '.join(choices)}, got {type(value).__name__} {shown(value)}")
    if value not in choices:
        raise unknown(f"{option}: unknown {shown(value)}; expected one of {', '.join(choices)}")
    return value


def check_scene(value: Any) -> Any:
    """A scene name or path (non-empty str / Path) or a ``sim.Scene``, else OptionError."""
    from sim import Scene

    if isinstance(value, Scene) or isinstance(value, Path) or (isinstance(value, str) and value.strip()):
        return value
    raise OptionError(f"scene: expected a scene name, a scene file path or a sim.Scene, "
                      f"got {type(value).__name__} {shown(value)}")


def check_flag(value: Any, option: str) -> bool:
    if not isinstance(value, bool):
        raise OptionError(f"{option}: expected True or False, got {shown(value)}")
    return value


def check_callable(value: Any, option: str) -> Any:
    if value is not None and not callable(value):
        raise OptionError(f"{option}: expected a function of one ActionRecord or None, got {shown(value)}")
    return value


def check_path(value: Any, option: str) -> Path | None:
    """None, or ``value`` as a Path when it is a non-empty str or a Path."""
    if value is None:
        return None
    if isinstance(value, Path) or (isinstance(value, str) and value.strip()):
        return Path(value)
    raise OptionError(f"{option}: expected a file path (str or Path) or None, got {type(value).__name__} {shown(value)}")


def check_detector(value: Any) -> str:
    """The perception detector: "oracle" (ground truth) or "svm" (the shape classifier)."""
    from sim.perception import DETECTORS

    return check_choice(value, "detector", DETECTORS)


def check_engine_options(*, scene: Any, planner: Any, motion: Any, mode: Any, seed: Any, gui: Any,
                         on_action: Any) -> int:
    """Every Engine option that needs no world; returns the seed as an int."""
    from motion import PLANNERS as MOTION_PLANNERS
    from planners.task import installed_engines

    check_scene(scene)
    check_choice(planner, "planner", installed_engines(), unknown=BackendError)
    check_choice(motion, "motion", MOTION_PLANNERS.names(), unknown=BackendError)
    MOTION_PLANNERS.load(motion)  # a registered planner that does not load fails here too
    check_choice(mode, "mode", MODES)
    check_flag(gui, "gui")
    check_callable(on_action, "on_action")
    return check_seed(seed)
