// The advice page: polls the robot's question, lets a person click a shaking policy on the
// 3-D grid of Table I (axis rows X, Y, Z; steps 3- .. 3+; the centre in the middle of each
// row), and posts it as action indices ("STATE/SPEED" names from /advice/meta).
"use strict";
const state = { meta: null, question: null, suggestion: [] };

function cellsOf(names) {
  // state name -> [axis row, column]: "center" is column 3 of every row, "X2-" row X column 1
  const layout = {};
  names.forEach((name, index) => {
    if (name === "center") { layout[index] = "XYZ".split("").map(axis => [axis, 3]); return; }
    const axis = name[0], steps = Number(name[1]), sign = name[2] === "+" ? 1 : -1;
    layout[index] = [[axis, 3 + sign * steps]];
  });
  return layout;
}

function buildGrid() {
  const table = document.getElementById("grid");
  const layout = cellsOf(state.meta.states);
  const rows = {};
  for (const axis of "XYZ") {
    const row = table.insertRow();
    row.insertCell().outerHTML = `<th>${axis}</th>`;
    rows[axis] = [];
    for (let column = 0; column < 7; column++) rows[axis].push(row.insertCell());
  }
  Object.entries(layout).forEach(([index, places]) => {
    for (const [axis, column] of places) {
      const button = document.createElement("button");
      button.dataset.state = index;
      button.innerHTML = `${state.meta.states[index]}<span class="policy"></span>`;
      button.addEventListener("click", () => pick(Number(index)));
      rows[axis][column].appendChild(button);
    }
  });
}

function speed() { return document.querySelector('input[name="speed"]:checked').value; }

function pick(index) {
  const name = `${state.meta.states[index]}/${speed()}`;
  const action = state.meta.actions.indexOf(name);
  if (action < 0) return;
  state.suggestion.push(action);
  const item = document.createElement("li");
  item.textContent = name;
  document.getElementById("suggestion").appendChild(item);
  document.getElementById("send").disabled = !state.question;
}

function clearSuggestion() {
  state.suggestion = [];
  document.getElementById("suggestion").innerHTML = "";
  document.getElementById("send").disabled = true;
}

async function send() {
  if (!state.question || !state.suggestion.length) return;
  const response = await fetch("/advice/answer", {
    method: "POST", headers: { "Content-Type": "application/json" },
    body: JSON.stringify({ id: state.question.id, actions: state.suggestion }),
  });
  const body = await response.json();
  document.getElementById("status").textContent = response.ok
    ? `sent ${state.suggestion.length} actions for question ${state.question.id}` : `refused: ${body.detail}`;
  document.getElementById("status").dataset.answered = response.ok ? String(state.question.id) : "";
  clearSuggestion();
}

async function poll() {
  try {
    const question = await (await fetch("/advice/question")).json();
    state.question = question.id === null ? null : question;
    const text = document.getElementById("question");
    text.className = state.question ? "asking" : "idle";
    text.dataset.id = state.question ? String(question.id) : "";
    text.textContent = state.question
      ? `The robot asks (question ${question.id}): it is in state ${question.state_name}. Suggest a policy.`
      : `Waiting for the robot to ask... (${question.asked} asked, ${question.expired} expired unanswered)`;
    document.querySelectorAll("#grid button").forEach(button => {
      const index = Number(button.dataset.state);
      button.classList.toggle("robot", !!state.question && index === question.state);
      button.querySelector(".policy").textContent = question.policy[index] || "";
    });
    document.getElementById("send").disabled = !state.question || !state.suggestion.length;
  } finally {
    setTimeout(poll, 300);
  }
}

async function start() {
  state.meta = await (await fetch("/advice/meta")).json();
  buildGrid();
  document.getElementById("send").addEventListener("click", send);
  document.getElementById("clear").addEventListener("click", clearSuggestion);
  poll();
}

start();
