"""The advice page in a real headless Chromium: when the robot asks, a person clicks a
shaking policy on the 3-D grid and the robot gets it; a question nobody answers expires and
the robot stays autonomous; a bad answer is refused with a named reason."""

import socket
import threading

import httpx
import pytest
from playwright.sync_api import sync_playwright

from knowplan.web.advice import AdviceServer, WebAdvisor
from skills.shake_params import STATE_NAMES, action_of, describe_action

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run", "--disable-background-networking"]
NAMES = [describe_action(a) for a in range(2 * len(STATE_NAMES))]


def free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


@pytest.fixture()
def served():
    advisor = WebAdvisor(STATE_NAMES, NAMES, limit_s=300.0)
    advisor.show_policy([action_of(0, "slow")] * len(STATE_NAMES))
    server = AdviceServer(advisor, port=free_port())
    server.start()
    server.wait_started()
    yield advisor, server
    server.stop()


def ask_in_background(advisor, state):
    answers = {}
    thread = threading.Thread(target=lambda: answers.setdefault("answer", advisor.suggest(state)), daemon=True)
    thread.start()
    return thread, answers


def test_a_person_clicks_a_shaking_policy_when_the_robot_asks(served):
    advisor, server = served
    thread, answers = ask_in_background(advisor, STATE_NAMES.index("X1+"))
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, headless=True)
        try:
            page = browser.new_page()
            page.goto(server.url)
            page.wait_for_selector("#question.asking", timeout=60_000)
            assert "state X1+" in page.text_content("#question")
            assert page.get_attribute('#grid button.robot', "data-state") == str(STATE_NAMES.index("X1+"))
            assert page.text_content('#grid button[data-state="5"] .policy') == "center/slow"   # the current policy
            page.check('input[name="speed"][value="fast"]')
            page.click('#grid button[data-state="0"] >> nth=0')                                 # centre
            page.click(f'#grid button[data-state="{STATE_NAMES.index("X1+")}"]')
            page.click("#send")
            page.wait_for_selector('#status[data-answered="1"]', timeout=60_000)
        finally:
            browser.close()
    thread.join(60)
    assert answers["answer"] == [action_of(0, "fast"), action_of(STATE_NAMES.index("X1+"), "fast")]


def test_unanswered_question_expires_and_bad_answers_are_refused(served):
    advisor, server = served
    advisor.limit_s = 0.3
    assert advisor.suggest(0) is None and advisor.expired == 1        # nobody answered: autonomous
    advisor.limit_s = 300.0
    thread, answers = ask_in_background(advisor, 0)
    with httpx.Client(base_url=server.url, timeout=30) as client:
        for _ in range(200):
            if client.get("/advice/question").json()["id"] == 2:
                break
            threading.Event().wait(0.05)
        refused = client.post("/advice/answer", json={"id": 2, "actions": [38]})
        assert refused.status_code == 422 and "0..37, got [38]" in refused.json()["detail"]
        stale = client.post("/advice/answer", json={"id": 1, "actions": [3]})
        assert stale.status_code == 409 and "not pending" in stale.json()["detail"]
        assert client.post("/advice/answer", json={"id": 2, "actions": [22]}).json() == {"ok": True}
    thread.join(30)
    assert answers["answer"] == [22]
