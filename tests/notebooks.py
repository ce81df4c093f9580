"""Running a notebook of ``notebooks/`` top to bottom, as a user would from Jupyter."""

from __future__ import annotations

import nbformat
from nbclient import NotebookClient

from core.paths import REPO_ROOT


def executed_text(name: str, *, timeout_s: int) -> str:
    """Run ``notebooks/<name>`` in a fresh python3 kernel (its own folder the working
    directory) and return the text its code cells printed, in order."""
    path = REPO_ROOT / "notebooks" / name
    notebook = nbformat.read(path, as_version=4)
    NotebookClient(notebook, kernel_name="python3", timeout=timeout_s,
                   resources={"metadata": {"path": str(path.parent)}}).execute()
    return "".join(o.get("text", "") for c in notebook.cells if c.cell_type == "code" for o in c.outputs)
