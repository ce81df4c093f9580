"""The REST API and the page (FastAPI; OpenAPI at ``/docs``).

    POST   /orders          {"item_class": "CoffeeCan"} or {"instance": "coffee_can_1"}, "priority": 10
    GET    /orders          every order, in the order they are served (priority, then arrival)
    DELETE /orders/{id}     cancel a waiting order (409 when it runs or has finished)
    GET    /state           the worker's snapshot: catalogue, order, plan, failures, graph, speech, its pid
    GET    /graph           the knowledge graph (nodes, edges)
    GET    /report          the execution reports of the run so far, JSON Lines
    GET    /speech/{action} the WAV of an announced action's sentence (its number or its text)
    GET    /snapshots/{action}/{view}  the PNG of the robot camera or the overview after an action
    GET    /events          Server-Sent Events: one per published change
    POST   /command         the command box: classify, retrieve, ground; order or ask back (command_box.py)
    POST   /command/answer  the answer to the robot's question

Handlers never wait on planning: the Engine runs in a child process (``knowplan.web.child``);
they read the store (SQLite) and the board the worker publishes. Safety: no CORS middleware (a page of another origin cannot read the API, nor
send it JSON: that needs a preflight nobody answers); on loopback the Host header must be
a loopback name (no DNS rebinding); with a token every request needs it.
"""

from __future__ import annotations

import hmac
import json
from contextlib import asynccontextmanager
from pathlib import Path
from typing import Any, Literal

from fastapi import FastAPI, HTTPException, Request
from fastapi.responses import FileResponse, HTMLResponse, JSONResponse, Response, StreamingResponse
from fastapi.staticfiles import StaticFiles
from pydantic import BaseModel, ConfigDict, Field, model_validator
from starlette.middleware.trustedhost import TrustedHostMiddleware

from knowplan.web.config import ServeConfig, is_loopback
from knowplan.web.events import Board, event_stream
from knowplan.web.speech import Speech, SpeechError
from knowplan.web.store import OrderStore
from knowplan.web.child import WorkerProcess
from knowplan.web.command_box import add_command_routes
from knowplan.web.learned import add_learned_routes

STATIC = Path(__file__).parent / "static"
LOOPBACK_NAMES = ["127.0.0.1", "localhost", "[::1]", "::1"]
# pre-encoded JSON answers (a snapshot is encoded once per version, not per request)
_JSON_DOC = {200: {"content": {"application/json": {}}, "description": "JSON"}}


class OrderIn(BaseModel):
    """An order: exactly one of ``item_class`` (any instance of it) or ``instance``."""

    model_config = ConfigDict(extra="forbid")
    item_class: str | None = Field(None, min_length=1, max_length=200, description="an item class of the catalogue")
    instance: str | None = Field(None, min_length=1, max_length=200, description="an item id of the catalogue")
    priority: int = Field(10, ge=0, le=1_000_000, strict=True, description="higher is served first")

    @model_validator(mode="after")
    def _one_target(self) -> "OrderIn":
        if (self.item_class is None) == (self.instance is None):
            raise ValueError("give exactly one of item_class or instance")
        return self


class Services:
    """What the handlers share: the store, the board, the speech cache and the worker."""

    def __init__(self, config: ServeConfig):
        data = Path(config.data_dir)
        data.mkdir(parents=True, exist_ok=True)
        self.config = config
        self.store = OrderStore(data / "orders.sqlite3")
        self.recovered = self.store.recover()
        self.board = Board(data / "server.log")
        self.speech = Speech(data / "speech", mute=config.mute)
        self.worker = WorkerProcess(config, self.board)
        self.shared = None  # the shared world-model store, opened on the first GET /robots
        self.stopping = False

    def close(self) -> None:
        self.stopping = True
        if self.shared is not None:
            self.shared.close()
        self.worker.stop()
        self.store.close()
        self.board.close()


def create_app(config: ServeConfig) -> FastAPI:
    """The app over one Engine; the worker starts with the app (lifespan) and stops with it."""
    services = Services(config)

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        services.worker.start()
        yield
        services.close()

    app = FastAPI(title="knowplan", description="Orders, live plan, knowledge graph and speech of one robot",
                  lifespan=lifespan)
    app.state.services = services
    _add_guards(app, config, services.board)
    _add_order_routes(app, services)
    _add_view_routes(app, services)
    add_command_routes(app, services)
    add_learned_routes(app)
    app.mount("/static", StaticFiles(directory=STATIC), name="static")
    return app


def _add_guards(app: FastAPI, config: ServeConfig, board: Board) -> None:
    """The token check and the request log (outermost), then the Host check on loopback."""
    if config.token is None and is_loopback(config.host):
        app.add_middleware(TrustedHostMiddleware, allowed_hosts=LOOPBACK_NAMES)

    @app.middleware("http")
    async def guard(request: Request, call_next):
        if config.token is not None and not _has_token(request, config.token):
            response: Response = JSONResponse({"detail": "missing or wrong token: send 'Authorization: Bearer TOKEN'"},
                                              status_code=401, headers={"WWW-Authenticate": "Bearer"})
        else:
            response = await call_next(request)
        board.note_request(request.method, request.url.path, response.status_code)
        return response


def _has_token(request: Request, token: str) -> bool:
    header = request.headers.get("authorization", "")
    given = header[7:] if header[:7].lower() == "bearer " else request.query_params.get("token", "")
    return hmac.compare_digest(given.encode(), token.encode())


def _add_order_routes(app: FastAPI, services: Services) -> None:
    store, board, worker = services.store, services.board, services.worker

    @app.post("/orders", status_code=201, summary="Order an item class or an instance")
    def post_order(order: OrderIn) -> dict[str, Any]:
        known = board.part("catalogue")
        if known is None:
            raise HTTPException(503, "the engine is still starting; retry in a few seconds", {"Retry-After": "5"})
        kind, target = ("class", order.item_class) if order.item_class is not None else ("instance", order.instance)
        names = [c["name"] for c in known["classes"]] if kind == "class" else [i["id"] for i in known["instances"]]
        if target not in names:
            field = "item_class" if kind == "class" else "instance"
            raise HTTPException(422, [{"loc": ["body", field], "type": f"unknown_{field}", "input": target,
                                       "msg": f"unknown {field.replace('_', ' ')} {target!r}; known: {', '.join(names)}",
                                       "known": names}])
        row = store.add(kind, target, order.priority)
        board.publish("order", {"id": row["id"], "status": "waiting"})
        worker.wake()
        return row

    @app.get("/orders", summary="Every order, in serving order (priority, then arrival)", response_class=Response,
             responses=_JSON_DOC)
    def get_orders() -> Response:
        return Response(store.all_json(), media_type="application/json")

    @app.delete("/orders/{order_id}", summary="Cancel a waiting order")
    def cancel_order(order_id: int) -> dict[str, Any]:
        cancelled, row = store.cancel(order_id)
        if row is None:
            raise HTTPException(404, f"no order {order_id}")
        if not cancelled:
            raise HTTPException(409, f"order {order_id} is {row['status']}: only a waiting order can be cancelled")
        board.publish("order", {"id": order_id, "status": "cancelled"})
        return row


def _store_robots(services: Services) -> list[dict[str, Any]]:
    """The robots of the shared store, read by this process over its SPARQL endpoint (an
    embedded store is open in the worker alone: 409)."""
    url = services.config.store
    if url is None:
        return []
    if not url.startswith(("http://", "https://")):
        raise HTTPException(409, f"store {url} is embedded (the worker's); serve it as a SPARQL endpoint "
                                 "(oxigraph serve) for the page to read every robot")
    from core.errors import StoreError
    from kb.store import open_store

    try:
        if services.shared is None:
            services.shared = open_store(url)
        return services.shared.robots()
    except StoreError as error:
        services.shared = None
        raise HTTPException(503, str(error)) from None


def _add_view_routes(app: FastAPI, services: Services) -> None:
    store, board, worker, speech = services.store, services.board, services.worker, services.speech

    @app.get("/", response_class=HTMLResponse, include_in_schema=False)
    def page() -> HTMLResponse:
        query = f"?token={services.config.token}" if services.config.token else ""  # URL-safe by its check
        return HTMLResponse((STATIC / "index.html").read_text(encoding="utf-8").replace("{{asset_query}}", query))

    @app.get("/state", summary="The worker's latest snapshot, with the orders", response_class=Response,
             responses=_JSON_DOC)
    def get_state() -> Response:
        extras = json.dumps({"mute": speech.mute, "recovered": services.recovered, "worker_pid": worker.pid})
        # the snapshot's object, its last brace replaced by the orders and the extras
        body = b"".join((board.state_json()[:-1], b',"orders":', store.all_json(), b",", extras[1:].encode()))
        return Response(body, media_type="application/json")

    @app.get("/graph", summary="The knowledge graph: individuals and relations", response_class=Response,
             responses=_JSON_DOC)
    def get_graph() -> Response:
        graph = board.state_json("graph")
        return Response(graph if graph != b"null" else b'{"nodes":[],"edges":[]}', media_type="application/json")

    @app.get("/robots", summary="Every robot in the shared store (--store): latest base pose, claimed items")
    def get_robots() -> dict[str, Any]:
        return {"store": services.config.store, "robots": _store_robots(services)}

    @app.get("/report", summary="The execution reports of the run so far (JSON Lines)")
    def get_report() -> Response:
        files = sorted((Path(services.config.data_dir) / "reports").glob("*.jsonl"))
        text = "".join(_whole_lines(path) for path in files)
        return Response(text, media_type="application/x-ndjson",
                        headers={"Content-Disposition": 'attachment; filename="knowplan-report.jsonl"'})

    @app.get("/speech/{action}", summary="The WAV of an announced action's sentence", response_class=FileResponse)
    def get_speech(action: str) -> FileResponse:
        if speech.mute:
            raise HTTPException(404, "speech is off (--mute)")
        sentence = worker.sentence_of(action)
        if sentence is None:
            raise HTTPException(404, f"no announced action {action[:80]!r}: give an action number of a 'speak' event "
                                     "or its action text")
        try:
            path = speech.wav(sentence)
        except SpeechError as error:
            raise HTTPException(500, str(error)) from None
        board.note_request("GET", f"/speech/{action} fetched", 200)  # before the worker may go on
        worker.note_fetched(action)
        return FileResponse(path, media_type="audio/wav")

    @app.get("/snapshots/{action}/{view}", summary="The robot camera's image or the overview after an action",
             response_class=FileResponse)
    def get_snapshot(action: int, view: Literal["robot", "overview"]) -> FileResponse:
        path = Path(services.config.data_dir) / "images" / f"{action}_{view}.png"  # built from checked values only
        if not path.is_file():
            raise HTTPException(404, f"no {view} image after action {action}")
        return FileResponse(path, media_type="image/png")

    @app.get("/events", summary="Server-Sent Events of every published change")
    async def events(request: Request) -> StreamingResponse:
        after = request.headers.get("last-event-id", "")
        start = int(after) if after.isdigit() else board.seq
        stream = event_stream(board, start, request.is_disconnected, lambda: services.stopping)
        return StreamingResponse(stream, media_type="text/event-stream", headers={"Cache-Control": "no-store"})


def _whole_lines(path: Path) -> str:
    """A report file's complete lines (a line being written has no newline yet)."""
    text = path.read_text(encoding="utf-8", errors="replace")
    return text[: text.rfind("\n") + 1]
