// The knowplan page: uses only the REST API (GET /state, POST/DELETE /orders) and the
// event stream (GET /events). Every change re-reads GET /state, so a reload shows the same.
// Text from the server goes into the page with textContent only (never as HTML).
"use strict";

const token = new URLSearchParams(location.search).get("token");
const withToken = (url) => token ? `${url}${url.includes("?") ? "&" : "?"}token=${encodeURIComponent(token)}` : url;
const api = (path, options = {}) => fetch(path, {
  ...options,
  headers: { ...(options.headers || {}), ...(token ? { Authorization: `Bearer ${token}` } : {}) },
});
const $ = (selector) => document.querySelector(selector);

function element(tag, text, attributes = {}) {
  const node = document.createElement(tag);
  if (text !== undefined && text !== null) node.textContent = String(text);
  for (const [name, value] of Object.entries(attributes)) node.setAttribute(name, value);
  return node;
}

// -- catalogue and orders ---------------------------------------------------------------
let catalogueShown = "";

function renderCatalogue(catalogue) {
  const key = JSON.stringify(catalogue || null);
  if (!catalogue || key === catalogueShown) return;
  catalogueShown = key;
  const list = $("#catalogue");
  list.replaceChildren();
  for (const cls of catalogue.classes) {
    const row = element("li", null, { class: "class" });
    row.append(element("span", `${cls.name} (${cls.instances.length})`));
    const button = element("button", "order", { "data-order-class": cls.name });
    button.addEventListener("click", () => placeOrder({ item_class: cls.name }));
    row.append(button);
    list.append(row);
    for (const id of cls.instances) {
      const item = element("li", null, { class: "instance" });
      item.append(element("span", id));
      const one = element("button", "this one", { "data-order-instance": id });
      one.addEventListener("click", () => placeOrder({ instance: id }));
      item.append(one);
      list.append(item);
    }
  }
}

async function placeOrder(target) {
  const priority = Number.parseInt($("#priority").value, 10);
  const response = await api("/orders", {
    method: "POST",
    headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ ...target, priority: Number.isNaN(priority) ? 10 : priority }),
  });
  const body = await response.json();
  $("#order-error").textContent = response.ok ? "" : describeError(body);
  refresh();
}

function describeError(body) {
  const detail = body && body.detail;
  if (Array.isArray(detail)) return detail.map((d) => `${(d.loc || []).join(".")}: ${d.msg}`).join("; ");
  return String(detail || "request failed");
}

function renderOrders(orders) {
  const body = $("#orders tbody");
  body.replaceChildren();
  for (const order of orders) {
    const row = element("tr", null, { class: order.status, "data-order-id": order.id });
    const what = order.kind === "class" ? order.target + (order.item ? ` -> ${order.item}` : "") : order.target;
    for (const text of [order.id, what, order.priority, order.status, order.cause]) row.append(element("td", text));
    const cell = element("td");
    if (order.status === "waiting" || order.status === "interrupted") {
      const cancel = element("button", "cancel", { "data-cancel": order.id });
      cancel.addEventListener("click", async () => { await api(`/orders/${order.id}`, { method: "DELETE" }); refresh(); });
      cell.append(cancel);
    }
    row.append(cell);
    body.append(row);
  }
}

// -- plan and failures ------------------------------------------------------------------
function renderPlan(state) {
  const list = $("#plan");
  list.replaceChildren();
  for (const line of state.plan || []) {
    const item = element("li", null, { class: line.state, "data-action": line.action });
    item.append(element("span", line.action, { class: "action" }));
    if (line.cause) item.append(element("span", `  <- ${line.cause} ${(line.objects || []).join(" ")}`, { class: "cause" }));
    item.append(element("span", line.say, { class: "say" }));
    list.append(item);
  }
  $("#plan-order").textContent = state.order ? `order #${state.order.id}: ${state.order.target}` : "";
  const failures = $("#failures");
  failures.replaceChildren();
  for (const failure of state.failures || []) {
    const text = `order #${failure.order}: ${failure.action} <- ${failure.cause} ${(failure.objects || []).join(" ")}`
      + ` ${failure.message || ""} -> replan ${failure.replan}`;
    failures.append(element("li", text, { class: "failure" }));
  }
}

// -- knowledge graph (vis-network, served from /static/vendor) --------------------------
const COLOURS = { Furniture: "#8fbc8f", Item: "#f4a460", Robot: "#87ceeb", Hand: "#87ceeb" };
const nodes = new vis.DataSet();
const edges = new vis.DataSet();
window.knowplanGraphHistory = []; // the edge ids after each change: what the browser test checks
let network = null;

function renderGraph(graph) {
  if (!graph) return;
  if (!network) {
    network = new vis.Network($("#graph"), { nodes, edges }, {
      edges: { arrows: "to", font: { size: 10, align: "middle" } },
      physics: { stabilization: { iterations: 80 } },
    });
    network.on("stabilized", () => network.fit());
  }
  const nodeIds = new Set(graph.nodes.map((n) => n.id));
  nodes.remove(nodes.getIds().filter((id) => !nodeIds.has(id)));
  nodes.update(graph.nodes.map((n) => ({ id: n.id, label: n.label, title: `${n.id}: ${n.cls || n.kind}`,
                                          color: COLOURS[n.kind] || "#ddd" })));
  const edgeIds = graph.edges.map((e) => e.id);
  const kept = new Set(edgeIds);
  edges.remove(edges.getIds().filter((id) => !kept.has(id)));
  edges.update(graph.edges.map((e) => ({ id: e.id, from: e.from, to: e.to, label: e.label })));
  if (nodes.length !== nodeIds.size || !network.fitted) { network.fit(); network.fitted = true; }
  const history = window.knowplanGraphHistory;
  const last = history.length ? history[history.length - 1].join("\n") : null;
  if (last !== edgeIds.join("\n")) history.push(edgeIds);
  const list = $("#edges");
  list.replaceChildren(...graph.edges.map((e) => element("li", `${e.from} ${e.label} ${e.to}`, { "data-edge": e.id })));
}

// -- images: the robot camera and the overview after the last action -------------------
function renderImages(action) {
  const images = (action && action.images) || {};
  for (const view of ["robot", "overview"]) {
    const image = $(`#image-${view}`);
    if (images[view] && image.dataset.src !== images[view]) {
      image.dataset.src = images[view];
      image.src = withToken(images[view]);
    }
  }
  $("#images-action").textContent = action ? `after ${action.action}` : "";
}

// -- speech -----------------------------------------------------------------------------
async function speak(event) {
  $("#speaking").textContent = event.say || "";
  const voice = $("#voice").value;
  if (voice === "browser" && window.speechSynthesis && event.say) {
    window.speechSynthesis.speak(new SpeechSynthesisUtterance(event.say.replaceAll("_", " ")));
  } else if (voice === "server" && event.audio) {
    const response = await api(event.audio);  // fetched at once: the robot waits for this
    if (!response.ok) return;
    const audio = new Audio(URL.createObjectURL(await response.blob()));
    audio.play().catch(() => {});  // a browser may refuse to play before a click: the text stays shown
  }
}

// -- the robots sharing the store (knowplan serve --store URL) --------------------------
async function renderRobots() {
  const response = await api("/robots");
  if (!response.ok) return;
  const shared = await response.json();
  $("#robots-panel").hidden = !shared.store;
  $("#robots-store").textContent = shared.store || "";
  $("#robots").replaceChildren(...shared.robots.map((robot) => element("li",
    `${robot.source}: ` + (robot.x === undefined ? "no base pose yet" :
      `at (${robot.x.toFixed(2)}, ${robot.y.toFixed(2)}) yaw ${robot.yaw.toFixed(2)}, t ${robot.time.toFixed(1)} s`) +
    (robot.claims.length ? `; claimed ${robot.claims.join(", ")}` : ""))));
}

// -- state ------------------------------------------------------------------------------
let refreshing = null;
let again = false;

// restocking the displays when idle, and the last preemption of a running goal (worker.py)
function renderUpkeep(state) {
  const restocking = state.restocking || [];
  $("#restocking").textContent = restocking.length ? `restocking: ${restocking.join(", ")}` : "";
  const done = state.restocked || [];
  $("#restocked").replaceChildren(...done.map((r) => element("li", `${r.goal}: ${r.status}`)));
  const p = state.preempted;
  $("#preempted").textContent = p ? `${p.running} was preempted by order #${p.by}` : "";
}

async function refresh() {
  if (refreshing) { again = true; return refreshing; }
  refreshing = (async () => {
    do {
      again = false;
      const response = await api("/state");
      if (!response.ok) break;
      const state = await response.json();
      $("#status").textContent = state.error ? `error: ${state.error}` : state.status;
      $("#scene").textContent = state.scene ? `${state.scene} (home ${state.home})` : "";
      if (state.speaking && !$("#speaking").textContent) $("#speaking").textContent = state.speaking.say;
      renderCatalogue(state.catalogue);
      renderOrders(state.orders || []);
      renderPlan(state);
      renderGraph(state.graph);
      renderImages(state.last_action);
      renderUpkeep(state);
      renderRobots();
      document.body.dataset.version = state.version;
    } while (again);
  })().finally(() => { refreshing = null; });
  return refreshing;
}

function follow() {
  const source = new EventSource(withToken("/events"));
  for (const kind of ["ready", "order", "action", "error", "stopped", "speech_error"]) {
    source.addEventListener(kind, () => refresh());
  }
  source.addEventListener("speak", (message) => { speak(JSON.parse(message.data)); refresh(); });
  source.onopen = () => refresh();  // after a reconnect, catch up
}

refresh();
follow();
