"""The command box (issue 31) on a real server and Engine, and in a real headless Chromium
(Debian's, driven by Playwright) like tests/web/test_browser.py: typed commands are classified
with their reason, task path and test actions; an ambiguous one is asked back and a click on
an option orders the class; answers that fit none are asked again twice, then UNRESOLVED; bad
text is refused with the command layer's named error."""

from __future__ import annotations

import pytest
from playwright.sync_api import sync_playwright

from tab.bank import TestActionBank
from tests.web.conftest import start_server, wait_ready
from tests.web.test_browser import CHROMIUM, CHROMIUM_ARGS

LIMIT_MS = 120_000  # a safety net only


@pytest.fixture(scope="module")
def box(tmp_path_factory):
    bank = tmp_path_factory.mktemp("tab") / "tab.sqlite"
    TestActionBank(bank, init=True).close()
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("KNOWPLAN_TAB_DB", str(bank))
        running = start_server(tmp_path_factory.mktemp("box"))
        try:
            with running.client() as client:
                wait_ready(client)
                yield running, client
        finally:
            running.thread.stop()


def test_the_page_asks_back_and_a_click_orders_the_class(box, tmp_path):
    running, client = box
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch_persistent_context(str(tmp_path / "profile"), executable_path=CHROMIUM,
                                                                args=CHROMIUM_ARGS, headless=True)
        try:
            page = browser.new_page()
            page.goto(running.url + "/")
            page.fill("#command-text", "could you bring me a can")
            page.click("#command-send")
            page.wait_for_selector("#command-question:not([hidden]) button.option", timeout=LIMIT_MS)
            seen = {key: page.text_content(f"#command-{key}") for key in ("category", "reason", "path", "tests", "asked")}
            options = page.eval_on_selector_all("#command-options button", "bs => bs.map(b => b.dataset.cls)")
            page.click('#command-options button[data-cls="SodaCan"]')
            page.wait_for_function("document.querySelector('#command-outcome').textContent.startsWith('ordered')",
                                   timeout=LIMIT_MS)
            outcome = page.text_content("#command-outcome")
        finally:
            browser.close()
    assert seen["category"] == "pass" and seen["reason"].startswith("table: the verb 'bring'")
    assert seen["path"].startswith("Pass an object") and "Take up" in seen["tests"]
    assert seen["asked"].startswith("Which one: the ") and "SodaCan" in options and len(options) > 1
    assert outcome.startswith("ordered SodaCan")
    assert any(o["target"] == "SodaCan" for o in client.get("/orders").json())


def test_answers_that_fit_none_are_asked_twice_more_then_unresolved(box):
    _, client = box
    reply = client.post("/command", json={"text": "please give me a box"}).json()
    assert reply["status"] == "question"
    options = [o["cls"] for o in reply["options"]]
    for attempt in (1, 2):
        reply = client.post("/command/answer", json={"text": "the purple one", "options": options,
                                                     "attempt": attempt}).json()
        assert reply["status"] == "question" and reply["question"].startswith("Sorry, ")
    reply = client.post("/command/answer", json={"text": "yes", "options": options, "attempt": 3}).json()
    assert reply["status"] == "UNRESOLVED" and "after 3 questions" in reply["reason"]


def test_an_unknown_object_a_non_task_and_bad_text(box):
    _, client = box
    banana = client.post("/command", json={"text": "bring me a banana"}).json()
    assert banana["status"] == "UNRESOLVED" and banana["say"].startswith("There is no banana here. Of the nearest kind")
    weather = client.post("/command", json={"text": "the weather is lovely"}).json()
    assert weather["status"] == "UNRESOLVED" and weather["classification"]["category"] == "unclassified"
    bad = client.post("/command", json={"text": "'); DROP TABLE tasks; --"})
    assert bad.status_code == 422 and bad.json()["detail"]["error"] == "CommandError"
    foreign = client.post("/command/answer", json={"text": "the first", "options": ["Unicorn"]})
    assert foreign.status_code == 422
