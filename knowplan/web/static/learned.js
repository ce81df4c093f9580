// The learned tasks (seed 003): GET /learned, one vis-network graph of roles, features and
// rules per task, the rules in words, and each demonstration's scene graphs before and after. Loaded after app.js (it uses its api and element).
(function () {
  const panel = document.querySelector("#learned");
  if (!panel) return;
  window.knowplanLearned = null;   // what the browser test checks: the tasks as drawn
  const colours = { object: "#f4a460", moved: "#e05050", feature: "#ddd" };
  function draw(container, graph) {
    new vis.Network(container, {
      nodes: new vis.DataSet(graph.nodes.map((n) => ({ id: n.id, label: n.label, color: colours[n.kind] }))),
      edges: new vis.DataSet(graph.edges.map((e) => ({ id: e.id, from: e.from, to: e.to, label: e.label }))),
    }, { edges: { arrows: "to", font: { size: 10, align: "middle" } }, physics: { stabilization: { iterations: 60 } } });
  }
  async function load() {
    const response = await api("/learned");
    const view = await response.json();
    panel.replaceChildren();
    for (const task of view.tasks) {
      const box = element("div", "", { class: "learned-task", "data-task": task.name });
      box.append(element("h3", task.name));
      if (task.error) { box.append(element("p", task.error, { class: "failure" })); panel.append(box); continue; }
      const graph = element("div", "", { class: "learned-graph" });
      box.append(graph);
      box.append(element("ul", "", { class: "learned-rules" }));
      box.querySelector("ul").replaceChildren(...task.explain.map((line) => element("li", line)));
      panel.append(box);
      draw(graph, task.graph);
      for (const scene of task.scenes || []) {   // the demonstrations' scene graphs, before and after
        const demo = element("details", "", { class: "learned-scene", open: "" });
        demo.append(element("summary", scene.demonstration));
        for (const side of ["before", "after"]) {
          const view = element("div", "", { class: "learned-scene-graph", "data-side": side });
          demo.append(element("h4", side), view);
          draw(view, scene[side]);
        }
        box.append(demo);
      }
    }
    window.knowplanLearned = view.tasks;
  }
  load();
})();
