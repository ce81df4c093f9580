"""JSON views of the Engine for the page: catalogue, current plan, knowledge graph.

Run in the worker process only (they read the KB, which lives with PyBullet and SWI-Prolog
in that process); the results go onto the board as plain data. Nothing here names a class,
an item or a furniture of a particular store: all comes from the KB.
"""

from __future__ import annotations

from typing import Any

from kb.graph import PROPERTY_OF


def catalogue(kb) -> dict[str, Any]:
    """The orderable item classes and instances, read from the KB."""
    instances = [{"id": item, "cls": kb.class_of(item)} for item in kb.individuals(cls="Item")]
    classes: dict[str, list[str]] = {}
    for instance in instances:
        classes.setdefault(instance["cls"], []).append(instance["id"])
    return {
        "classes": [{"name": name, "instances": sorted(ids)} for name, ids in sorted(classes.items())],
        "instances": sorted(instances, key=lambda i: i["id"]),
    }


def graph_view(kb) -> dict[str, Any]:
    """The knowledge graph (Figure 15) as vis-network nodes and edges."""
    graph = kb.graph()
    nodes = [{"id": node, "label": node, "cls": data.get("cls"), "kind": data.get("kind")}
             for node, data in graph.nodes(data=True)]
    edges = [{"id": f"{a}|{key}|{b}", "from": a, "to": b, "relation": key, "label": PROPERTY_OF.get(key, key)}
             for a, b, key in graph.edges(keys=True)]
    return {"nodes": sorted(nodes, key=lambda n: n["id"]), "edges": sorted(edges, key=lambda e: e["id"])}


def action_line(action, state: str, *, cause: str | None = None, objects=(), message: str = "") -> dict[str, Any]:
    """One line of the plan: the action predicate, its spoken annotation, its state
    (done, failed, running, next) and, for a failure, the cause and the objects it blames."""
    return {"action": str(action), "name": action.name, "say": action.annotation, "state": state,
            "cause": cause, "objects": list(objects), "message": message}


def outcome_line(outcome) -> dict[str, Any]:
    return action_line(outcome.action, "done" if outcome.success else "failed",
                       cause=outcome.cause.name if outcome.cause else None, objects=outcome.objects,
                       message=outcome.message)


def record_line(record) -> dict[str, Any]:
    """The line of an executed action from its ``knowplan.ActionRecord``."""
    return {"action": record.action, "name": record.name, "say": record.annotation,
            "state": "done" if record.success else "failed", "cause": record.cause, "objects": list(record.objects),
            "message": record.message}


def plan_view(engine, *, running=None, finished=None) -> list[dict[str, Any]]:
    """The running goal's plan, one line per action: done or failed (with the cause), the
    ``running`` Action or the just ``finished`` ActionRecord (the manager files its outcome
    after the hooks ran), then the actions the plan has left. Empty when no goal runs."""
    outcomes, remaining = engine.current_plan()
    lines = [outcome_line(outcome) for outcome in outcomes]
    if finished is not None:
        lines.append(record_line(finished))
    if running is not None:
        lines.append(action_line(running, "running"))
    return lines + [action_line(action, "next") for action in remaining]
