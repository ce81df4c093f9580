"""notebooks/ontology_queries.ipynb runs top to bottom (from the repo root and from notebooks/)."""

from tests.notebooks import executed_text


def test_notebook_executes_top_to_bottom():
    outputs = executed_text("ontology_queries.ipynb", timeout_s=120)
    assert "grasped:   [('coffee_can_3', 'grasped_by', 'hand_1')]" in outputs
    assert "released:  [('coffee_can_3', 'on_physical', 'counter_1')]" in outputs
    assert "interactive graph written to" in outputs
