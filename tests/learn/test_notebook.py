"""notebooks/learning_tasks.ipynb runs top to bottom: watch twice -> rules -> do it on other objects."""

from tests.notebooks import executed_text


def test_the_learning_notebook_executes_top_to_bottom():
    outputs = executed_text("learning_tasks.ipynb", timeout_s=600)
    assert "after demonstration 2: 2 rule(s)" in outputs
    assert "object_1's base must touch object_0's surface" in outputs
    assert "goal: (on_item can_1 box_1)" in outputs and "success: True" in outputs
