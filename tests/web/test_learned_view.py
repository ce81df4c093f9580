"""The learned tasks on the page (seed 003), in a real headless Chromium: the hang task saved in
the learned folder is drawn as a graph of roles, features and rules, its rules listed in words,
and a corrupt file beside it is listed with the reason, not drawn."""

from __future__ import annotations

from playwright.sync_api import sync_playwright

from learn import LearnedTask, Rule

from tests.web.conftest import start_server
from tests.web.test_browser import CHROMIUM, CHROMIUM_ARGS

TABLE_3 = sorted([Rule("object_0", "peg", "inside", "object_1", "hole"),
                  Rule("object_1", "hole", "below", "object_0", "peg"),
                  Rule("object_1", "mass_center", "below", "object_0", "peg")])


def test_the_page_draws_the_learned_tasks(tmp_path, monkeypatch):
    learned = tmp_path / "learned"
    learned.mkdir()
    LearnedTask("hang", TABLE_3, demonstrations=2).save(learned / "hang.json")
    (learned / "pour.json").write_text("{broken")
    monkeypatch.setenv("KNOWPLAN_LEARNED_DIR", str(learned))
    running = start_server(tmp_path / "data")
    try:
        with running.client() as client:
            view = client.get("/learned").json()
        assert [t["name"] for t in view["tasks"]] == ["hang", "pour"]
        edges = {(e["from"], e["label"], e["to"]) for e in view["tasks"][0]["graph"]["edges"]}
        assert ("object_0.peg", "inside", "object_1.hole") in edges and ("object_1", "has", "object_1.hole") in edges
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
            try:
                page = browser.new_page()
                page.goto(running.url + "/")
                page.wait_for_function("window.knowplanLearned !== null && window.knowplanLearned !== undefined")
                rules = page.eval_on_selector_all('[data-task="hang"] .learned-rules li', "li => li.map(e => e.textContent)")
                canvases = page.eval_on_selector_all('[data-task="hang"] .learned-graph canvas', "c => c.length")
                corrupt = page.text_content('[data-task="pour"] .failure')
            finally:
                browser.close()
    finally:
        running.thread.stop()
    assert rules == LearnedTask("hang", TABLE_3).explain()
    assert "object_0's peg must be inside object_1's hole" in rules and canvases == 1
    assert "not a learned-task file" in corrupt
