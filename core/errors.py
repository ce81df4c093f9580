"""The one exception root of knowplan.

Every error knowplan raises on purpose is defined here, under ``KnowplanError``. Bad input
(``SceneError``, ``QueryError``, ``DomainError``, ``CommandError``, ...) is kept apart from
"no solution" (``Unsolvable``: ``PlanNotFound``, ``MotionInfeasible``) and from "not found"
(``TaskNotFound``), as networkx keeps ``NetworkXError`` apart from ``NetworkXUnfeasible``.
It lives in ``core``, the bottom layer, so every package may import it.
"""

from __future__ import annotations


class KnowplanError(Exception):
    """Root of every error knowplan raises on purpose."""


class SceneError(KnowplanError, ValueError):
    """A scene file or scene description is malformed (names file, field and expectation)."""


class BatteryConfigError(SceneError):
    """A scene's ``robot.battery`` block is malformed: a negative drain, a threshold above the
    capacity, ... (names the file, the field, the value and what was expected)."""


class DockConfigError(SceneError):
    """A dock in a scene is malformed: no fiducial marker, a marker off its front face, ..."""


class FaultConfigError(KnowplanError, ValueError):
    """A fault-injection configuration (``sim.FaultConfig``) is malformed (names the field)."""


class QueryError(KnowplanError, ValueError):
    """A knowledge-base query is malformed, names an unknown predicate, or Prolog raised."""


class DomainError(KnowplanError, ValueError):
    """A PDDL domain, problem or goal is malformed or names unknown symbols."""


class ReportError(KnowplanError, ValueError):
    """An execution report file cannot be read or written (names the file, line or path)."""


class OptionError(KnowplanError, ValueError):
    """An Engine, CLI or goal option (seed, priority, limit, ...) has a bad value (names it)."""


class BackendError(KnowplanError, LookupError):
    """A backend (planner, motion planner, loader, simulator) name is unknown or unusable."""


class Unsolvable(KnowplanError):
    """Root of the "no solution exists (within the limits)" errors."""


class PlanNotFound(Unsolvable):
    """The task planner found no plan; ``status`` carries the planner's own verdict."""

    def __init__(self, message: str, *, status: str = "UNSOLVABLE", why: str = ""):
        super().__init__(message)
        self.status = status
        self.why = why  # what makes it unsolvable, when known before planning (a contradiction)


class MotionInfeasible(Unsolvable):
    """No collision-free motion was found within the limits."""


class OntologyError(KnowplanError, ValueError):
    """The ontology file is missing, unreadable or inconsistent."""


class GeneratorError(KnowplanError, ValueError):
    """Generator options that no world satisfies (names the option and what was expected)."""


class TmiParamsError(OptionError, DomainError):
    """A TMI parameter is unknown or has a bad value (names it); an ``OptionError`` of the
    Engine's ``tmi_params`` and, as before, a ``DomainError``."""


class SpeechError(KnowplanError, RuntimeError):
    """espeak-ng is missing or failed on a sentence (names the sentence and the reason)."""


# The spoken-command layer (Test Action Bank). A malformed command (not text, empty, longer
# than the cap, characters a spoken sentence does not hold) raises ``CommandError``; a
# well-formed sentence the classifier cannot use is not an error but an ``unclassified`` result.

class CommandError(KnowplanError, ValueError):
    """A command text is malformed (names the value and what was expected)."""


class CommandModelError(KnowplanError, ValueError):
    """The command classifier's learned model file is missing, malformed or made for other features."""


class LanguageToolMissing(KnowplanError, RuntimeError):
    """The Link Grammar parser or the WordNet files are not installed (names the Debian package)."""


class LanguageDataError(KnowplanError, ValueError):
    """A data file of ``tab/data/`` is malformed (names the file, field and expectation)."""


class GroundingError(KnowplanError, ValueError):
    """A grounding cannot give a goal: ambiguous, an unknown noun, or a category without an object."""


class TabDatabaseError(KnowplanError, ValueError):
    """The TAB database cannot be used as it is (names the file or URL; ``--init`` recreates it)."""


class TabDatabaseMissing(TabDatabaseError):
    """The TAB database file does not exist."""


class TabDatabaseCorrupt(TabDatabaseError):
    """The file is not an SQLite database, or holds other tables than a TAB's."""


class TabInputError(KnowplanError, ValueError):
    """A task name, clue, category or tree operation is malformed (names the field and value)."""


class TaskNotFound(KnowplanError, LookupError):
    """No task (or test action) of that name or index; lists near candidates when it can."""


class AmbiguousTask(TaskNotFound):
    """A task name found in several trees: give its category or its index."""


# -- scale-out: the episode runner (knowplan/episodes.py) and the shared store (kb/store.py)
class RunnerError(KnowplanError, ValueError):
    """An episode run is misconfigured: a ``--resume`` file that does not match the run, a bad option."""


class RayUnavailable(KnowplanError, ConnectionError):
    """The Ray cluster address does not answer (names the address)."""


class StoreError(KnowplanError):
    """Root of the shared world-model store's errors (names the store's URL or path)."""


class StoreUnavailable(StoreError, ConnectionError):
    """The store's URL or path cannot be reached or opened."""


class StoreMismatch(StoreError, ValueError):
    """The store was written by another format version or ontology than this KB's."""


class ClaimStuck(StoreError, RuntimeError):
    """A claim waited its limit for another robot that is still choosing its ticket (names item, robot)."""


class ItemClaimed(DomainError):
    """A goal names an item another robot sharing the store has claimed (names item and robot)."""


MESSAGE_VALUE_CHARS = 80  # a value quoted in an error message is cut to this many characters


def shown(value: object, limit: int = MESSAGE_VALUE_CHARS) -> str:
    """``repr(value)`` cut to ``limit`` characters, for error messages: a 40-million-character
    value (a YAML anchor bomb, a 10,000-character command) must not become the message."""
    try:
        text = repr(value)
    except Exception:  # a broken __repr__ must not hide the real error
        text = f"<{type(value).__name__}>"
    text = text.encode("utf-8", "backslashreplace").decode("utf-8")  # lone surrogates print
    return text if len(text) <= limit else f"{text[:limit - 15]}... ({len(text)} chars)"


# ---- point-cloud perception and learning from demonstrations (perception/, learn/)
class PerceptionError(KnowplanError, ValueError):
    """A point cloud the pipeline cannot use: empty, all support plane, no object in it."""


class DemonstrationError(KnowplanError, ValueError):
    """A demonstration that shows no single change: nothing moved, or unrelated things did."""


class RuleFileError(KnowplanError, ValueError):
    """A learned-task file that cannot be read: missing, not JSON, or a field of the wrong kind."""


class TaskGroundingError(Unsolvable):
    """A learned task whose roles no objects of the scene can fill; names the missing feature."""


# ---- the shape classifier (perception/classify, seed 001)
class ClassifierModelError(KnowplanError, ValueError):
    """A classifier model file that cannot be used: missing, unreadable, or not a knowplan
    shape-classifier model; names the file and says how to make one (``knowplan train-classifier``)."""


class UnknownClassesError(KnowplanError, ValueError):
    """A scene with item classes the classifier model was not trained on; lists them."""


class ClassifierTrainingError(KnowplanError, ValueError):
    """Training images that cannot train the shape classifier: a class with too few samples."""
# Learned skills (``skills/``, seed 001): bad learner parameters, a policy file that cannot be
# used, an advisor that cannot be built. An advisor's bad answer is not an error: it is logged
# and the robot stays autonomous for that step.

class SkillError(KnowplanError, ValueError):
    """A learned-skill input is malformed (names the field or file, the value, what was expected)."""


class LearnerParamsError(SkillError, OptionError):
    """A ``skills.LearnerParams`` value is out of its range or of the wrong kind (names it)."""


class PolicyFileError(SkillError):
    """A policy file is missing, corrupt, or learned for another scene or task (names the file)."""
