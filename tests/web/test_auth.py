"""A server on a non-loopback host: refused without a token; with one, every request needs it."""

from __future__ import annotations

import subprocess
import sys

import httpx
import pytest

from core.errors import OptionError
from knowplan.web.config import check_serve_options

from tests.web.conftest import start_server, wait_ready

TOKEN = "s3cret-token_0123"


@pytest.mark.parametrize("host", ["0.0.0.0", "192.168.1.20", "store.example", "::"])
def test_a_non_loopback_host_without_a_token_is_refused(host):
    with pytest.raises(OptionError, match="--host .*--token"):
        check_serve_options(host=host)


@pytest.mark.parametrize("token", ["short", "has space in it", "quote'\"<>tok", 12345678])
def test_a_token_that_cannot_travel_in_a_url_is_refused(token):
    with pytest.raises(OptionError, match="--token"):
        check_serve_options(host="0.0.0.0", token=token)


def test_knowplan_serve_refuses_to_start_on_a_public_host_without_a_token(tmp_path):
    done = subprocess.run([sys.executable, "-m", "knowplan.cli", "serve", "grocery", "--host", "0.0.0.0",
                           "--data", str(tmp_path / "data")], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2
    assert done.stderr.strip().splitlines()[-1].startswith("knowplan: OptionError: --host 0.0.0.0:")
    assert not (tmp_path / "data").exists()  # refused before anything was created


@pytest.fixture(scope="module")
def public_server(tmp_path_factory):
    running = start_server(tmp_path_factory.mktemp("public"), host="0.0.0.0", token=TOKEN)
    yield running
    running.thread.stop()


@pytest.mark.parametrize("path", ["/", "/state", "/orders", "/graph", "/report", "/docs", "/openapi.json",
                                  "/static/app.js", "/speech/1", "/events"])
def test_every_request_without_the_token_gets_401(public_server, path):
    for headers in ({}, {"Authorization": "Bearer wrong-token-000"}, {"Authorization": TOKEN}):
        response = httpx.get(public_server.url + path, headers=headers, timeout=30)
        assert response.status_code == 401 and response.headers["www-authenticate"] == "Bearer"
    assert httpx.get(f"{public_server.url}{path}?token=wrong-token-000", timeout=30).status_code == 401


def test_with_the_token_the_api_and_the_page_answer(public_server):
    with public_server.client() as client:
        wait_ready(client)
        assert client.get("/orders").json() == []
        assert client.post("/orders", json={"item_class": "Nothing"}).status_code == 422
        page = client.get("/")
        assert page.status_code == 200 and f"/static/app.js?token={TOKEN}" in page.text
    assert httpx.get(f"{public_server.url}/static/app.js?token={TOKEN}", timeout=30).status_code == 200
    assert httpx.get(f"{public_server.url}/state", headers={"Host": "store.example"},
                     params={"token": TOKEN}, timeout=30).status_code == 200  # any Host, with the token
