"""The learned tasks as a view of the page (seed 003): each task's rules as a graph of roles
and their features (vis-network nodes and edges, like the knowledge graph) and in words, and
the scene graphs of the demonstrations it was learned from, before and after (objects, their
features, the relations recognised between them; the objects that moved marked).

``GET /learned`` reads the tasks ``knowplan learn`` saved (``knowplan.learning.learned_dir()``);
a file that is not a learned task is listed with the reason instead of a graph.
"""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI

from core.errors import RuleFileError
from learn import load

__all__ = ["add_learned_routes", "learned_view", "scene_graph", "task_graph"]


def task_graph(task) -> dict[str, Any]:
    """The roles (objects), their features (``has``) and the rules between features."""
    nodes: dict[str, dict] = {}
    edges: list[dict] = []
    for rule in task.rules:
        for role, feature in ((rule.subject_role, rule.subject_feature), (rule.object_role, rule.object_feature)):
            nodes.setdefault(role, {"id": role, "label": role, "kind": "object"})
            key = f"{role}.{feature}"
            if key not in nodes:
                nodes[key] = {"id": key, "label": feature, "kind": "feature"}
                edges.append({"id": f"{role}|has|{key}", "from": role, "to": key, "label": "has"})
        a, b = f"{rule.subject_role}.{rule.subject_feature}", f"{rule.object_role}.{rule.object_feature}"
        edges.append({"id": f"{a}|{rule.relation}|{b}", "from": a, "to": b, "label": rule.relation})
    return {"nodes": sorted(nodes.values(), key=lambda n: n["id"]), "edges": edges}


def scene_graph(node_link: dict, moved=()) -> dict[str, Any]:
    """A demonstration's scene graph (node-link JSON) as vis-network nodes and edges: objects
    (``moved`` ones marked) and their features (``has``), and the relations between features."""
    nodes = []
    for node in node_link["nodes"]:
        feature = bool(node.get("parent"))
        kind = "feature" if feature else ("moved" if node["id"] in moved else "object")
        nodes.append({"id": node["id"], "label": node.get("type", node["id"]) if feature else node["id"],
                      "kind": kind})
    edges = [{"id": f"{link['source']}|{link.get('relation', '')}|{link['target']}|{n}", "from": link["source"],
              "to": link["target"], "label": link.get("relation", "")} for n, link in enumerate(node_link["links"])]
    return {"nodes": nodes, "edges": edges}


def learned_view() -> dict[str, Any]:
    from knowplan.learning import learned_dir
    tasks = []
    folder = learned_dir()
    for path in sorted(folder.glob("*.json")) if folder.is_dir() else []:
        try:
            task = load(path)
        except RuleFileError as error:       # a corrupt file is shown as such, never drawn
            tasks.append({"name": path.stem, "error": str(error)})
            continue
        tasks.append({"name": task.name, "demonstrations": task.demonstrations,
                      "rules": [rule.as_row() for rule in task.rules], "explain": task.explain(),
                      "history": [len(rules) for rules in task.history], "graph": task_graph(task),
                      "scenes": [{"demonstration": scene.get("demonstration", ""),
                                  "before": scene_graph(scene["before"], scene.get("moved", ())),
                                  "after": scene_graph(scene["after"], scene.get("moved", ()))}
                                 for scene in task.scenes]})
    return {"folder": str(folder), "tasks": tasks}


def add_learned_routes(app: FastAPI) -> None:
    @app.get("/learned", summary="The learned tasks: rules as a graph of roles and features, and in words")
    def get_learned() -> dict[str, Any]:
        return learned_view()
