"""Object symbols at the planner boundary: every KB/scene id gets one fixed prefix.

Why: scene ids are snake_case, like PDDL names, so an item called ``item``, ``on`` or
``movebase`` clashes with a type, predicate or action of the domain (unified-planning
raises ``UPProblemDefinitionError``) and one called ``and`` or ``not`` with a PDDL keyword.
A fixed prefix on *every* object symbol, rather than an escape for the names that clash
today, keeps the mapping a bijection that depends neither on the domain nor on a keyword
list: ``to_symbol(id) == OBJECT_PREFIX + id`` and ``from_symbol`` strips the prefix again.
No symbol can equal a domain name because ``check_domain_names`` rejects (at load time)
a domain that names anything with the prefix, and no PDDL keyword starts with it.

Only the unified-planning problem sees symbols: the ``SymbolicState``, goals as posted,
``Plan.actions`` and everything above the planner keep the scene ids.

>>> to_symbol("item"), from_symbol("obj_item")
('obj_item', 'item')
"""

from __future__ import annotations

from typing import Any

from core.errors import DomainError

OBJECT_PREFIX = "obj_"


def to_symbol(name: str) -> str:
    """The PDDL object symbol of KB/scene id ``name`` (already checked by ``check_name``)."""
    return OBJECT_PREFIX + name


def from_symbol(symbol: str) -> str:
    """The KB/scene id of object symbol ``symbol``; inverse of ``to_symbol``.

    Raises DomainError for a symbol ``to_symbol`` cannot have made (a planner that
    invented an object): silently passing it on would hand the executive a wrong name.
    """
    if not symbol.startswith(OBJECT_PREFIX) or len(symbol) == len(OBJECT_PREFIX):
        raise DomainError(f"Planner object {symbol!r}: expected a symbol '{OBJECT_PREFIX}<id>' made by to_symbol")
    return symbol[len(OBJECT_PREFIX):]


def domain_names(problem: Any) -> list[str]:
    """Every name a domain (a UP problem without objects) defines: types, predicates, actions, objects."""
    names = [t.name for t in problem.user_types] + [f.name for f in problem.fluents]
    names += [a.name for a in problem.actions] + [o.name for o in problem.all_objects]
    return names


def check_domain_names(problem: Any, where: str) -> None:
    """Raise DomainError if the domain names anything with the object prefix.

    Why: that is the one condition under which an object symbol could equal a domain
    name (``obj_on`` for the item ``on``); it is checked once per domain, not per plan.
    """
    reserved = sorted(n for n in domain_names(problem) if n.lower().startswith(OBJECT_PREFIX))
    if reserved:
        raise DomainError(f"PDDL domain {where}: names {reserved} start with {OBJECT_PREFIX!r}, "
                          f"which is reserved for object symbols; rename them")
