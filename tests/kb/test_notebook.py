"""notebooks/ontology_queries.ipynb runs top to bottom (from the repo root and from notebooks/)."""

import nbformat
from nbclient import NotebookClient

from core.paths import REPO_ROOT

NOTEBOOK = REPO_ROOT / "notebooks" / "ontology_queries.ipynb"


def test_notebook_executes_top_to_bottom():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(notebook, kernel_name="python3", timeout=120,
                   resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()
    outputs = "".join(o.get("text", "") for c in notebook.cells if c.cell_type == "code" for o in c.outputs)
    assert "grasped:   [('coffee_can_3', 'grasped_by', 'hand_1')]" in outputs
    assert "released:  [('coffee_can_3', 'on_physical', 'counter_1')]" in outputs
    assert "interactive graph written to" in outputs
