"""notebooks/learning_tasks.ipynb runs top to bottom: watch twice -> rules -> do it on other objects."""

import nbformat
from nbclient import NotebookClient

from core.paths import REPO_ROOT

NOTEBOOK = REPO_ROOT / "notebooks" / "learning_tasks.ipynb"


def test_the_learning_notebook_executes_top_to_bottom():
    notebook = nbformat.read(NOTEBOOK, as_version=4)
    NotebookClient(notebook, kernel_name="python3", timeout=600,
                   resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()
    outputs = "".join(o.get("text", "") for c in notebook.cells if c.cell_type == "code" for o in c.outputs)
    assert "after demonstration 2: 2 rule(s)" in outputs
    assert "object_1's base must touch object_0's surface" in outputs
    assert "goal: (on_item can_1 box_1)" in outputs and "success: True" in outputs
