"""The page in a real headless Chromium (Debian's, driven by Playwright), with speech on.

It orders the coffee can from the catalogue and follows the run: the plan lines with their
spoken annotations, the knowledge graph (Figure 15: ``on_physical(can, display)`` replaced
by ``grasped_by(can, hand)``, then ``on_physical(can, counter)``), and the speech the page
fetched before each action's result was published. The screenshot goes to
``tests/artifacts/web.png``.
"""

from __future__ import annotations

import json
import re
import wave
from pathlib import Path

import httpx
import pytest
from playwright.sync_api import sync_playwright

from sim.scene import load_scene

from tests.web.conftest import start_server, wait_ready

CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
ARTIFACTS = Path(__file__).resolve().parents[1] / "artifacts"
ORDER_LIMIT_MS = 600_000  # a safety net: a loaded machine serves the can in ~15-60 s


@pytest.fixture(scope="module")
def served(tmp_path_factory):
    """The server (speech on), a browser page that ordered the coffee can and saw it served."""
    data = tmp_path_factory.mktemp("browser")
    running = start_server(data, mute=False, speech_wait_s=20.0)
    with running.client() as client:
        state = wait_ready(client)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    try:
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch_persistent_context(
                str(tmp_path_factory.mktemp("chromium-profile")), executable_path=CHROMIUM, args=CHROMIUM_ARGS,
                headless=True, viewport={"width": 1400, "height": 950})
            try:
                page = browser.new_page()
                page.goto(running.url + "/")
                page.click('button[data-order-class="CoffeeCan"]')
                page.wait_for_selector('#orders tr[data-order-id="1"].served', timeout=ORDER_LIMIT_MS)
                page.wait_for_function("document.querySelectorAll('#plan li.done').length >= 6")
                seen = {
                    "plan": page.eval_on_selector_all("#plan li", "items => items.map(li => ({action: li.dataset.action,"
                                                      " state: li.className, say: li.querySelector('.say').textContent}))"),
                    "failures": page.eval_on_selector_all("#failures li", "items => items.map(li => li.textContent)"),
                    "history": page.evaluate("window.knowplanGraphHistory"),
                    "status": page.text_content('#orders tr[data-order-id="1"] td:nth-child(4)'),
                    "images": {view: page.get_attribute(f"#image-{view}", "src") for view in ("robot", "overview")},
                }
                page.screenshot(path=str(ARTIFACTS / "web.png"), full_page=True)
            finally:
                browser.close()
        with running.client() as client:
            seen["report"] = [json.loads(line) for line in client.get("/report").text.splitlines()]
            seen["graph"] = client.get("/graph").json()
        seen["home"], seen["data"], seen["url"] = state["home"], data, running.url
        yield seen
    finally:
        running.thread.stop()


def test_the_page_shows_each_planned_action_with_its_spoken_annotation(served):
    actions = [r for r in served["report"] if r["type"] == "action"]
    assert served["status"] == "served"
    assert [(line["action"], line["say"]) for line in served["plan"]] == [(a["action"], a["annotation"]) for a in actions]
    assert ("PickObject(robot_1, coffee_can_1, display_1)", "I am picking up coffee_can_1 from display_1") in [
        (line["action"], line["say"]) for line in served["plan"]]
    assert served["failures"] == [f"{r['action']}" for r in served["report"] if r["type"] == "failure"]


def test_the_graph_shows_the_can_on_the_display_then_in_the_hand_then_on_the_counter(served):
    display = next(i.placement.on for i in load_scene("grocery").items if i.id == "coffee_can_1")
    hand = next(n["id"] for n in served["graph"]["nodes"] if n["kind"] == "Hand")
    on_display, in_hand, on_home = (f"coffee_can_1|on_physical|{display}", f"coffee_can_1|grasped_by|{hand}",
                                    f"coffee_can_1|on_physical|{served['home']}")
    history = [set(edges) for edges in served["history"]]

    def first(test, after=-1):
        return next(k for k, edges in enumerate(history) if k > after and test(edges))

    shown = first(lambda e: on_display in e)
    held = first(lambda e: in_hand in e and not any(x.startswith("coffee_can_1|on_physical|") for x in e), shown)
    delivered = first(lambda e: on_home in e and in_hand not in e, held)
    assert shown < held < delivered
    assert (ARTIFACTS / "web.png").stat().st_size > 10_000


def _log(served) -> list[str]:
    return (served["data"] / "server.log").read_text().splitlines()


def test_the_page_fetched_each_sentence_before_the_action_s_result_was_published(served):
    lines = _log(served)
    speaks = [json.loads(line.split(" event speak ", 1)[1]) for line in lines if " event speak " in line]
    assert len(speaks) == len([r for r in served["report"] if r["type"] == "action"]) and speaks
    for speak in speaks:
        key = speak["index"]
        fetched = next(n for n, line in enumerate(lines) if line.endswith(f"request GET /speech/{key} fetched 200"))
        announced = next(n for n, line in enumerate(lines) if " event speak " in line and f'"index": "{key}"' in line)
        result = next(n for n, line in enumerate(lines) if " event action " in line and f'"index": "{key}"' in line)
        assert announced < fetched < result, speak


def test_a_sentence_is_a_wav_of_a_plausible_length_for_its_words(served, tmp_path):
    lines = _log(served)
    speak = next(json.loads(line.split(" event speak ", 1)[1]) for line in lines
                 if " event speak " in line and "PickObject" in line)
    response = httpx.get(served["url"] + speak["audio"], timeout=30)
    assert response.status_code == 200 and response.headers["content-type"] == "audio/wav"
    path = tmp_path / "pick.wav"
    path.write_bytes(response.content)
    with wave.open(str(path)) as audio:
        seconds = audio.getnframes() / audio.getframerate()
        assert audio.getnchannels() == 1 and audio.getsampwidth() == 2
    words = len(re.findall(r"[A-Za-z0-9]+", speak["say"]))  # coffee_can_1 is said as three words
    assert 0.15 * words <= seconds <= 1.0 * words, (seconds, words)
    by_text = httpx.get(served["url"] + "/speech/" + speak["action"], timeout=30)
    assert by_text.content == response.content                     # the action's text names it too
    assert httpx.get(served["url"] + "/speech/999999", timeout=30).status_code == 404


def test_the_page_shows_the_robot_camera_and_an_overview_after_the_last_action(served):
    last = sum(1 for r in served["report"] if r["type"] == "action")
    assert served["images"] == {view: f"/snapshots/{last}/{view}" for view in ("robot", "overview")}
    for view in ("robot", "overview"):
        for index in range(1, last + 1):  # one per action
            response = httpx.get(f"{served['url']}/snapshots/{index}/{view}", timeout=30)
            assert response.status_code == 200 and response.content[:8] == b"\x89PNG\r\n\x1a\n"
    assert httpx.get(f"{served['url']}/snapshots/{last + 1}/robot", timeout=30).status_code == 404
    assert httpx.get(f"{served['url']}/snapshots/1/depth", timeout=30).status_code == 422     # robot or overview
    assert httpx.get(f"{served['url']}/snapshots/1/..%2F..%2Forders.sqlite3", timeout=30).status_code in (404, 422)
