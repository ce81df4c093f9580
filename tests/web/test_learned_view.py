"""The learned tasks on the page (seed 003), in a real headless Chromium: the hang task saved in
the learned folder is drawn as a graph of roles, features and rules, its rules listed in words,
the scene graphs of its demonstration before and after drawn beside it (the moved object
marked), and a corrupt file beside it is listed with the reason, not drawn."""

from __future__ import annotations

from playwright.sync_api import sync_playwright

from learn import LearnedTask, Rule

from tests.web.conftest import start_server
from tests.web.test_browser import CHROMIUM, CHROMIUM_ARGS

#: one demonstration's scene graphs as ``learn`` saves them (node-link JSON): a ring hung on a peg
SCENE = {"demonstration": "demonstration 1", "moved": ["object_1"],
         "before": {"nodes": [{"id": "object_0", "type": "object", "parent": None},
                              {"id": "object_0.peg_0", "type": "peg", "parent": "object_0"},
                              {"id": "object_1", "type": "object", "parent": None},
                              {"id": "object_1.hole_0", "type": "hole", "parent": "object_1"}],
                    "links": [{"source": "object_0", "target": "object_0.peg_0", "relation": "has"},
                              {"source": "object_1", "target": "object_1.hole_0", "relation": "has"}]},
         "after": {"nodes": [{"id": "object_0", "type": "object", "parent": None},
                             {"id": "object_0.peg_0", "type": "peg", "parent": "object_0"},
                             {"id": "object_1", "type": "object", "parent": None},
                             {"id": "object_1.hole_0", "type": "hole", "parent": "object_1"}],
                   "links": [{"source": "object_0", "target": "object_0.peg_0", "relation": "has"},
                             {"source": "object_1", "target": "object_1.hole_0", "relation": "has"},
                             {"source": "object_0.peg_0", "target": "object_1.hole_0", "relation": "inside"}]}}

TABLE_3 = sorted([Rule("object_0", "peg", "inside", "object_1", "hole"),
                  Rule("object_1", "hole", "below", "object_0", "peg"),
                  Rule("object_1", "mass_center", "below", "object_0", "peg")])


def test_the_page_draws_the_learned_tasks(tmp_path, monkeypatch):
    learned = tmp_path / "learned"
    learned.mkdir()
    LearnedTask("hang", TABLE_3, demonstrations=1, scenes=[SCENE]).save(learned / "hang.json")
    (learned / "pour.json").write_text("{broken")
    monkeypatch.setenv("KNOWPLAN_LEARNED_DIR", str(learned))
    running = start_server(tmp_path / "data")
    try:
        with running.client() as client:
            view = client.get("/learned").json()
        assert [t["name"] for t in view["tasks"]] == ["hang", "pour"]
        edges = {(e["from"], e["label"], e["to"]) for e in view["tasks"][0]["graph"]["edges"]}
        assert ("object_0.peg", "inside", "object_1.hole") in edges and ("object_1", "has", "object_1.hole") in edges
        scene = view["tasks"][0]["scenes"][0]
        created = {(e["from"], e["label"], e["to"]) for e in scene["after"]["edges"]} - \
            {(e["from"], e["label"], e["to"]) for e in scene["before"]["edges"]}
        assert created == {("object_0.peg_0", "inside", "object_1.hole_0")}
        assert {n["id"]: n["kind"] for n in scene["after"]["nodes"]}["object_1"] == "moved"
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
            try:
                page = browser.new_page()
                page.goto(running.url + "/")
                page.wait_for_function("window.knowplanLearned !== null && window.knowplanLearned !== undefined")
                rules = page.eval_on_selector_all('[data-task="hang"] .learned-rules li', "li => li.map(e => e.textContent)")
                canvases = page.eval_on_selector_all('[data-task="hang"] .learned-graph canvas', "c => c.length")
                scenes = page.eval_on_selector_all('[data-task="hang"] .learned-scene-graph canvas', "c => c.length")
                corrupt = page.text_content('[data-task="pour"] .failure')
            finally:
                browser.close()
    finally:
        running.thread.stop()
    assert rules == LearnedTask("hang", TABLE_3).explain()
    assert "object_0's peg must be inside object_1's hole" in rules and canvases == 1 and scenes == 2
    assert "not a learned-task file" in corrupt
