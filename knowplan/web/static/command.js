// The command box (issue 31): POST /command, show how it was read, answer a question back.
// Uses `api` and `$`-free DOM calls only; app.js defines `api` (token aware).
(() => {
  const el = (id) => document.getElementById(id);
  let pending = null;  // the question being answered: {options, attempt}

  const speak = (text) => {
    const voice = el("voice");
    if (voice && voice.value !== "off" && window.speechSynthesis) {
      window.speechSynthesis.speak(new SpeechSynthesisUtterance(text));
    }
  };

  const show = (reply) => {
    const read = reply.classification;
    if (read) {
      el("command-category").textContent = read.category;
      el("command-reason").textContent = read.reason;
    }
    if (reply.retrieval) {
      el("command-path").textContent = reply.retrieval.path.join(" > ");
      el("command-tests").textContent = reply.retrieval.test_actions.join(", ") || "none";
    }
    const box = el("command-question");
    if (reply.status === "question") {
      pending = { options: reply.options.map((o) => o.cls), attempt: reply.attempt };
      el("command-asked").textContent = reply.question;
      const buttons = el("command-options");
      buttons.replaceChildren(...reply.options.map((o) => {
        const button = document.createElement("button");
        button.type = "button";
        button.className = "option";
        button.dataset.cls = o.cls;
        button.textContent = `the ${o.words}`;
        button.addEventListener("click", () => answer(`the ${o.words}`));
        return button;
      }));
      box.hidden = false;
      el("command-outcome").textContent = "";
      speak(reply.question);
      return;
    }
    pending = null;
    box.hidden = true;
    if (reply.status === "ordered") {
      el("command-outcome").textContent = `ordered ${reply.order.target} (order #${reply.order.id})`;
    } else {
      el("command-outcome").textContent = `UNRESOLVED: ${reply.reason}`;
      if (reply.say) speak(reply.say);
    }
  };

  const post = async (path, body) => {
    const response = await api(path, { method: "POST", headers: { "Content-Type": "application/json" },
                                       body: JSON.stringify(body) });
    const reply = await response.json();
    if (!response.ok) {
      const detail = reply.detail || {};
      el("command-outcome").textContent = `refused: ${detail.error || ""} ${detail.msg || JSON.stringify(detail)}`;
      return;
    }
    show(reply);
  };

  const priority = () => Number(el("priority") ? el("priority").value : 10) || 0;
  const answer = (text) => pending && post("/command/answer",
    { text, options: pending.options, attempt: pending.attempt, priority: priority() });

  el("command-form").addEventListener("submit", (event) => {
    event.preventDefault();
    post("/command", { text: el("command-text").value, priority: priority() });
  });
  el("answer-form").addEventListener("submit", (event) => {
    event.preventDefault();
    answer(el("answer-text").value);
    el("answer-text").value = "";
  });
})();
