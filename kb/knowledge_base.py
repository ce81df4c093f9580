"""The Knowledge Manager: ontology + world model + Prolog rules + query processor.

>>> from kb import KnowledgeBase
>>> from core.geometry import Pose
>>> kb = KnowledgeBase(loader="rdflib")
>>> kb.add_furniture("display_1", "Shelf", pose=Pose.from_xyz_yaw(2, 0, 0, 0), size=(0.4, 1.0, 1.4), levels=[0.45, 0.85])
>>> kb.add_item("coffee_can_1", "CoffeeCan", size=(0.07, 0.07, 0.12), believed_at="display_1")
>>> kb.perceive("coffee_can_1", "CoffeeCan", Pose.from_xyz_yaw(2.0, 0.1, 0.51), (0.07, 0.07, 0.12), time=1.0)
>>> kb.ask("on_physical", "Top", "display_1")
[{'Top': 'coffee_can_1'}]

Python keeps the world model (individuals, a-priori facts, events) and mirrors each change into
the KB's Prolog module, whose rules (``kb/rules/*.pl``) compute the relations at query time.
Arguments: ``kb.query_args``; look-ups: ``kb.lookups``; graph/SPARQL/snapshot: ``kb.export``.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path
from typing import Any, Callable, Sequence

from core.errors import QueryError, SceneError, shown
from core.geometry import Pose
from kb.ontology import FURNITURE_ROLES, Ontology, OntologyExtension, load_ontology
from kb.export import KnowledgeExport
from kb.lookups import KnowledgeLookups
from kb.prolog import Compound, PrologEngine, Var
from kb.query_args import fact_arg, query_arg
from kb.raw_query import RawQueries, check_limits
from kb.world import (
    Belief,
    Event,
    HandState,
    Individual,
    WorldState,
    check_id,
    check_levels,
    check_pose,
    check_size,
    check_time,
)

#: Predicates computed by the rules (name -> arity); each also holds when told.
COMPUTED_PREDICATES: dict[str, int] = {
    "instance_of": 2, "on_physical": 2, "on_level": 3, "in_front_of": 2, "behind": 2, "left_of": 2,
    "right_of": 2, "near": 2, "inside": 2, "heaped_over": 2, "occludes": 2, "empty_slot": 3, "empty_hand": 1,
    "open_hand": 1, "close_hand": 1, "grasped_by": 2, "robot_at": 2, "located": 1, "believed_at": 2, "may_hide": 2,
}
#: Predicates that hold only when told (other packages may declare more).
TOLD_PREDICATES: dict[str, int] = {"not_found": 2, "unreachable_from": 2, "has_role": 2}

_NAME = re.compile(r"^[a-z][A-Za-z0-9_]*$")


def _delegate(part: str, method: Callable) -> Callable:
    """A KnowledgeBase method calling ``method`` on its part ``self.<part>`` (same name, signature, docstring)."""
    @functools.wraps(method)
    def delegated(self, *args, **kwargs):
        return method(getattr(self, part), *args, **kwargs)
    delegated.__qualname__ = f"KnowledgeBase.{method.__name__}"
    return delegated


class KnowledgeBase:
    """One knowledge base: its ontology, world model and Prolog module.

    It composes parts that share its ``kb.world.WorldState``: ``kb.lookups.KnowledgeLookups``
    (direct look-ups), ``kb.export.KnowledgeExport`` (graph, SPARQL, snapshot) and
    ``kb.raw_query.RawQueries`` (query budgets, ``ask_raw``); their methods are its methods.

    Parameters
    ----------
    ontology:
        Turtle file of the ontology (default ``ontology/knowplan.ttl``).
    loader:
        Ontology loader name from ``kb.ontology.ONTOLOGY_LOADERS`` (``owlready2`` or ``rdflib``).
    reasoner:
        Run HermiT's consistency check on load (owlready2 only; needs Java).
    inference_limit, time_limit_s:
        Default budget of every query (``kb.raw_query.QUERY_INFERENCE_LIMIT``, ``QUERY_TIME_LIMIT_S``).
    """

    def __init__(self, ontology: str | Path | None = None, *, loader: str = "owlready2", reasoner: bool = False,
                 extension: OntologyExtension | None = None, inference_limit: int | None = None,
                 time_limit_s: float | None = None):
        limits = check_limits(inference_limit, time_limit_s, "KnowledgeBase")
        self.ontology: Ontology = load_ontology(ontology, loader=loader, reasoner=reasoner, extension=extension)
        self._engine = PrologEngine.get()
        self.module = self._engine.new_module()
        self._state = WorldState(self._engine.lock, TOLD_PREDICATES)
        self._lookups = KnowledgeLookups(self._state, self.ontology)
        self._export = KnowledgeExport(self._state, self.ontology, self.ask)
        self._queries = RawQueries(self._engine, self.module, limits, self.known_predicates)
        self.store = None  # the shared store mirroring this KB (kb.store.WorldStore.attach)
        pairs = [Compound("-", pair) for pair in self.ontology.closure_pairs()]
        self._engine.run(self.module, Compound("isa", (pairs,)))

    # ------------------------------------------------------------ plumbing
    def _op(self, name: str, *args: Any) -> None:
        self._state.version += 1
        self._engine.run(self.module, Compound(name, args))

    def _ops(self, ops: Sequence[Compound]) -> None:
        self._state.version += 1
        self._engine.run_many(self.module, ops)

    def _tick(self, time: float | None, what: str) -> float:
        value = self._state.clock if time is None else check_time(time, what)
        self._state.clock = max(self._state.clock, value)
        return value

    def _check_class(self, cls: str, base: str, what: str) -> str:
        if not isinstance(cls, str) or cls not in self.ontology.parents:
            raise SceneError(f"{what}: unknown class {cls!r}; known {base} classes: {', '.join(self.ontology.subclasses(base))}")
        if not self.ontology.is_subclass(cls, base):
            raise SceneError(f"{what}: class {cls!r} is not a {base}; expected one of {', '.join(self.ontology.subclasses(base))}")
        return cls

    def _register(self, individual: Individual) -> None:
        self._state.check_new_ids(individual.cls, individual.id)
        self._op("individual", individual.id, individual.cls)  # first: an id Prolog refuses is not kept
        self._state.individuals[individual.id] = individual

    def close(self) -> None:
        """Drop this KB's facts from Prolog (the module itself stays, empty)."""
        with self._state.lock:
            self._op("clear")

    def __enter__(self) -> "KnowledgeBase":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    # ------------------------------------------------------ a-priori facts
    def add_furniture(self, id: str, cls: str, *, pose: Pose, size: Sequence[float], levels: Sequence[float] = (),
                      roles: Sequence[str] = ()) -> None:
        """A static support: pose = footprint centre on the floor + yaw, size = (depth, width, height) along
        its local axes, levels = world z of each support surface (lowest first; default: its top);
        roles = what it is for (``home``, ``display``, ``storage``), told as ``has_role(F, Role)``."""
        what = f"furniture {id!r}"
        check_id(id, "furniture id")
        self._check_class(cls, "Furniture", what)
        for role in roles:
            if role not in FURNITURE_ROLES:
                raise SceneError(f"{what}: unknown role {role!r}; expected one of {', '.join(FURNITURE_ROLES)}")
        check_pose(pose, what)
        size = check_size(size, f"{what}: size")
        level_list = check_levels(levels, size[2], what) if levels else (size[2],)
        with self._state.lock:
            self._register(Individual(id, cls, size=size, pose=pose, levels=level_list))
            x, y, _ = pose.position
            self._op("furniture", id, x, y, pose.yaw, size[0], size[1], size[2], list(level_list))
        for role in roles:
            self.tell("has_role", id, role)

    def with_role(self, role: str) -> list[str]:
        """The furniture that has ``role`` (``home``, ``display``, ``storage``), sorted."""
        if role not in FURNITURE_ROLES:
            raise QueryError(f"Unknown role {role!r}; expected one of {', '.join(FURNITURE_ROLES)}")
        return sorted(answer["F"] for answer in self.ask("has_role", "F", role))

    def add_item(self, id: str, cls: str, *, size: Sequence[float] | None = None, mass: float | None = None,
                 believed_at: str | None = None) -> None:
        """A-priori knowledge of an item: class, dimensions, mass, where it is stocked. No pose:
        the rules see an item only once it is perceived."""
        what = f"item {id!r}"
        check_id(id, "item id")
        self._check_class(cls, "Item", what)
        size_tuple = check_size(size, f"{what}: size") if size is not None else None
        with self._state.lock:
            if believed_at is not None:
                self._state.individual(believed_at, "furniture")
            self._register(Individual(id, cls, size=size_tuple, mass=None if mass is None else float(mass),
                                      stocked_at=believed_at))
            if believed_at is not None:
                self._op("stock", id, believed_at)
            if size_tuple is not None:  # a-priori size: where it could stand unseen (may_hide/2)
                self._op("item_size", id, *size_tuple)

    def add_robot(self, id: str = "robot_1", *, hand: str = "hand_1", base_pose: Pose | None = None,
                  time: float = 0.0) -> None:
        """A robot with one hand; the hand starts open and empty."""
        check_id(id, "robot id")
        check_id(hand, "hand id")
        with self._state.lock:
            self._state.check_new_ids("Robot", id, hand)
            self._register(Individual(id, "Robot", hand=hand))
            self._register(Individual(hand, "Hand", robot=id))
            self._state.hands[hand] = HandState(time=float(time))
            self._ops([Compound("hand", (hand, id)), Compound("hand_state", (hand, "open", 0.0))])
            if base_pose is not None:
                self.set_robot_base(base_pose, time, robot=id)

    # -------------------------------------------------------------- events
    def set_robot_base(self, pose: Pose, time: float | None = None, *, robot: str | None = None) -> None:
        """Odometry: the robot base is at ``pose`` (a BaseMotion event)."""
        check_pose(pose, "robot base")
        with self._state.lock:
            robot = self._state.only_robot(robot)
            stamp = self._tick(time, "set_robot_base: time")
            self._state.robot_base[robot] = (pose, stamp)
            self._state.record(self._state.individuals[robot], Event("BaseMotion", robot, stamp, pose=pose))
            self._op("robot_base", robot, pose.position[0], pose.position[1], pose.yaw)

    def set_hand(self, closed: bool, opening: float = 0.0, time: float | None = None, *, hand: str | None = None) -> None:
        """Gripper joint state: closed or open, and the finger opening (m)."""
        with self._state.lock:
            hand = self._state.only_hand(hand)
            state = self._state.hands[hand]
            state.closed, state.opening = bool(closed), float(opening)
            state.time = self._tick(time, "set_hand: time")
            self._op("hand_state", hand, "closed" if closed else "open", float(opening))

    def perceive(self, id: str, cls: str | None, pose: Pose, size: Sequence[float] | None = None,
                 confidence: float = 1.0, time: float | None = None) -> None:
        """A VisualObjectPerception event: ``id`` of class ``cls`` seen at ``pose`` with ``size``.

        The latest perception (by time, ties by call order) is the belief the rules see;
        older ones stay in ``events(id)``. Unknown ids become new items of ``cls``."""
        what = f"perception of {id!r}"
        check_id(id, "perceived id")
        check_pose(pose, what)
        with self._state.lock:
            individual = self._state.individuals.get(id)
            if individual is None:
                if cls is None:
                    raise SceneError(f"{what}: unknown object, so its class is needed")
                self._check_class(cls, "Item", what)
                individual = Individual(id, cls, size=None)
                self._register(individual)
            elif not self.ontology.is_subclass(individual.cls, "Item"):
                raise SceneError(f"{what}: {id!r} is a {individual.cls}, not an item; only items are perceived")
            elif cls is not None and cls != individual.cls:
                self._check_class(cls, "Item", what)
                individual.cls = cls
                self._op("individual", id, cls)
            if size is None:
                if individual.size is None:
                    raise SceneError(f"{what}: no size given and none known a priori")
                size_tuple = individual.size
            else:
                size_tuple = check_size(size, f"{what}: size")
            stamp = self._tick(time, f"{what}: time")
            event = Event("VisualObjectPerception", id, stamp, pose=pose, size=size_tuple, confidence=float(confidence))
            self._state.record(individual, event)
            current = self._state.beliefs.get(id)
            if current is None or stamp >= current.time:
                self._set_belief(id, Belief(pose, size_tuple, float(confidence), stamp))

    def _set_belief(self, id: str, belief: Belief) -> None:
        self._state.beliefs[id] = belief
        x, y, z = belief.pose.position
        self._op("pose", id, x, y, z, belief.pose.yaw, *belief.size)

    def forget_pose(self, id: str, time: float | None = None) -> None:
        """The pose belief of ``id`` is stale (e.g. a pick failed): ``located(id)`` stops holding."""
        with self._state.lock:
            individual = self._state.individual(id, "object")
            stamp = self._tick(time, f"forget_pose({id!r}): time")
            self._state.record(individual, Event("BeliefRetraction", id, stamp))
            self._state.beliefs.pop(id, None)
            self._op("forget", id)

    def grasped(self, obj: str, hand: str | None = None, time: float | None = None) -> None:
        """A Grasping event: ``obj`` is now held by ``hand`` (and rests on nothing)."""
        with self._state.lock:
            individual = self._state.individual(obj, "object")
            hand = self._state.only_hand(hand)
            stamp = self._tick(time, f"grasped({obj!r}): time")
            self._state.hands[hand].holding = obj
            self._state.record(individual, Event("Grasping", obj, stamp, hand=hand))
            self._op("grasp", obj, hand)

    def released(self, obj: str, hand: str | None = None, time: float | None = None, *, pose: Pose | None = None) -> None:
        """A Releasing event. With ``pose`` the object is believed there (e.g. the release pose);
        without it the old pose belief is dropped until the object is perceived again."""
        with self._state.lock:
            individual = self._state.individual(obj, "object")
            hand = self._state.only_hand(hand)
            stamp = self._tick(time, f"released({obj!r}): time")
            if self._state.hands[hand].holding == obj:
                self._state.hands[hand].holding = None
            self._state.record(individual, Event("Releasing", obj, stamp, pose=pose, hand=hand))
            self._op("release", obj, hand)
            if pose is not None:
                check_pose(pose, f"released({obj!r})")
                size = self._state.beliefs[obj].size if obj in self._state.beliefs else individual.size
                if size is None:
                    raise SceneError(f"released({obj!r}): pose given but the object's size is unknown")
                self._set_belief(obj, Belief(pose, size, 1.0, stamp))
            else:
                self._state.beliefs.pop(obj, None)
                self._op("forget", obj)

    def remove_item(self, id: str) -> None:
        """``id`` left the world (a customer took it): every fact naming it goes. Not a held item."""
        with self._state.lock:
            individual = self._state.individual(id, "item")
            held = any(state.holding == id for state in self._state.hands.values())
            if held or not self.ontology.is_subclass(individual.cls, "Item"):
                raise SceneError(f"remove_item({id!r}): " + ("the robot holds it" if held else
                                                            f"a {individual.cls} is not an item"))
            self._op("remove", id, [Compound("/", (name, arity)) for name, arity in self._state.told.items()])
            self._state.record(individual, Event("HandOver", id, self._state.clock))  # the shared store hears it
            del self._state.individuals[id]
            self._state.beliefs.pop(id, None)

    # ------------------------------------------------------------- queries
    def known_predicates(self) -> dict[str, int]:
        """Every predicate ask() accepts, name -> arity."""
        return {**COMPUTED_PREDICATES, **self._state.told}

    def _check_predicate(self, predicate: str, arity: int) -> None:
        known = self.known_predicates()
        if not isinstance(predicate, str):
            raise QueryError(f"The predicate must be a name (str), got {shown(predicate)} ({type(predicate).__name__})")
        if predicate not in known:
            listing = ", ".join(f"{name}/{n}" for name, n in sorted(known.items()))
            raise QueryError(f"Unknown predicate {shown(predicate)}; known: {listing}")
        if known[predicate] != arity:
            raise QueryError(f"Predicate {predicate} takes {known[predicate]} arguments, got {arity}")

    def ask(self, predicate: str, *args: Any, inference_limit: int | None = None,
            time_limit_s: float | None = None) -> list[dict[str, Any]]:
        """Solve ``predicate(args...)``: capitalised strings and ``Var`` are variables.

        In the class position of ``instance_of`` an ontology class name (``"Item"``) is the class;
        use ``Var("Item")`` for a variable there. Returns one dict per solution mapping each named
        variable to its value (``[{"Top": "coffee_can_1"}]`` for ``on_physical(Top, display_1)``);
        a ground query answers ``[{}]`` (true) or ``[]`` (false). The query runs within
        ``inference_limit`` / ``time_limit_s`` (default: the KB's; exceeding them is a QueryError)."""
        self._check_predicate(predicate, len(args))
        converted = [query_arg(arg) for arg in args]
        if predicate == "instance_of" and isinstance(args[1], str) and not isinstance(args[1], Var) \
                and args[1] in self.ontology.parents:
            converted[1] = str(args[1])  # a class name in the class position is the class, not a variable
        limits = self._queries.query_limits(inference_limit, time_limit_s, f"ask({predicate})")
        return self._engine.ask(self.module, predicate, converted, limits)

    def holds(self, predicate: str, *args: Any) -> bool:
        """True when ``ask`` has at least one solution."""
        return bool(self.ask(predicate, *args))

    def tell(self, predicate: str, *args: Any) -> None:
        """Assert ``predicate(args...)`` (all constants). For a computed predicate the told fact holds
        in addition to what the rules compute."""
        self._check_predicate(predicate, len(args))
        goal = Compound(predicate, tuple(fact_arg(arg, predicate) for arg in args))
        with self._state.lock:
            self._op("tell_fact" if predicate in self._state.told else "tell_computed", goal)

    def retract(self, predicate: str, *args: Any) -> None:
        """Remove told facts matching ``predicate(args...)`` (``Var`` / capitalised strings match anything).
        Computed relations cannot be retracted: change the world model instead."""
        self._check_predicate(predicate, len(args))
        goal = Compound(predicate, tuple(query_arg(arg) for arg in args))
        with self._state.lock:
            self._op("retract_fact" if predicate in self._state.told else "retract_computed", goal)

    def declare_told(self, predicate: str, arity: int) -> None:
        """Let other packages tell and ask a new predicate, e.g. ``declare_told("unreachable_from", 2)``."""
        if not isinstance(predicate, str) or not _NAME.fullmatch(predicate):
            raise QueryError(f"declare_told: {predicate!r} is not a predicate name (expected lower_snake_case)")
        if not isinstance(arity, int) or not 0 <= arity <= 8:
            raise QueryError(f"declare_told({predicate!r}): arity must be an int in 0..8, got {arity!r}")
        if predicate in COMPUTED_PREDICATES and COMPUTED_PREDICATES[predicate] != arity or predicate in {"told", "pose"}:
            raise QueryError(f"declare_told: {predicate}/{arity} clashes with a computed predicate")
        if predicate in COMPUTED_PREDICATES or self._state.told.get(predicate) == arity:
            return
        with self._state.lock:  # Prolog refuses built-in, library and project names: then nothing is registered
            self._op("declare", predicate, arity)
            self._state.told[predicate] = arity

    # --------------------------------------------------- methods of the parts
    pose_of = _delegate("_lookups", KnowledgeLookups.pose_of)
    size_of = _delegate("_lookups", KnowledgeLookups.size_of)
    a_priori_size_of = _delegate("_lookups", KnowledgeLookups.a_priori_size_of)
    mass_of = _delegate("_lookups", KnowledgeLookups.mass_of)
    class_of = _delegate("_lookups", KnowledgeLookups.class_of)
    furniture_info = _delegate("_lookups", KnowledgeLookups.furniture_info)
    individuals = _delegate("_lookups", KnowledgeLookups.individuals)
    events = _delegate("_lookups", KnowledgeLookups.events)
    belief = _delegate("_lookups", KnowledgeLookups.belief)
    hand_state = _delegate("_lookups", KnowledgeLookups.hand_state)
    relations = _delegate("_export", KnowledgeExport.relations)
    graph = _delegate("_export", KnowledgeExport.graph)
    graph_html = _delegate("_export", KnowledgeExport.graph_html)

    def sparql(self, query: str, *, allow_service: bool = False, on_store: bool = False) -> list[dict[str, Any]]:
        """``KnowledgeExport.sparql`` on this KB's graph; ``on_store``: on the shared store
        attached to it (``kb.store.WorldStore``: every robot's events)."""
        if on_store and self.store is None:
            raise QueryError("sparql(on_store=True): no store is attached to this KB (Engine(store=URL))")
        return (self.store if on_store else self._export).sparql(query, allow_service=allow_service)

    snapshot = _delegate("_export", KnowledgeExport.snapshot)
    ask_raw = _delegate("_queries", RawQueries.ask_raw)
