"""The selection space editor on the small real project (jab (-0.5, 0), walk (0.5, 0), turn (0.5, 0.8))."""
import numpy as np
import pytest
from gui_helpers import click, drag, open_context

from studio.model.selection import SelectionSpace
from studio.project import commands
from studio.ui.selection_editor import SelectionEditor, field_image, palette


@pytest.fixture
def context(small_project):
    return open_context(small_project)


@pytest.fixture
def editor(qtbot, context):
    editor = SelectionEditor(context)
    qtbot.addWidget(editor)
    editor.resize(640, 680)
    editor.show()
    qtbot.waitExposed(editor)
    return editor


def _marker(editor, name):
    return next(item for item in editor.items if item.name == name)


def test_field_is_eq9_of_the_built_selection_space(editor, context):
    built = context.built.selection
    np.testing.assert_array_equal(editor.space.positions, built.positions)
    np.testing.assert_array_equal(editor.space.radii, built.radii)
    image = editor.image.image
    np.testing.assert_array_equal(image, field_image(built))
    # at each model's own point its colour at full brightness (d_k = 1 there)
    for k, (x, y) in enumerate(built.positions):
        row, column = (np.array([y, x]) + 1) / 2 * len(image)
        np.testing.assert_allclose(image[int(row), int(column)], palette(3)[k], atol=3)


def test_dragging_a_model_moves_it_once_and_undo_restores(qtbot, editor, context):
    project, stack = context.project, context.undo.stack
    before = editor.image.image.copy()
    moves, fields = [], []
    project.selection_moved.connect(lambda name, position: moves.append(position))
    drag(qtbot, editor.plot, (-0.5, 0.0), (-0.2, -0.6), during=lambda: fields.append(editor.image.image.copy()))
    x, y = project.action_model("jab").position
    assert (x, y) == pytest.approx((-0.2, -0.6), abs=0.02)
    assert len(moves) == 1 and len(stack) == 1 and stack.command(0).text == "Move jab"  # written once, on release
    assert sum(not np.array_equal(a, b) for a, b in zip(fields, fields[1:])) > 2  # the field followed the drag
    after = editor.image.image
    changed = np.abs(after.astype(int) - before).sum(-1) > 30
    assert changed.mean() > 0.05  # the field follows the model (a fifth of the space changed winner/brightness)
    expected = SelectionSpace([(x, y), (0.5, 0.0), (0.5, 0.8)], basis="gaussian")
    np.testing.assert_array_equal(after, field_image(expected))
    assert _marker(editor, "jab").centre.pos().x() == pytest.approx(x)
    context.undo.undo()
    assert project.action_model("jab").position == (-0.5, 0.0)
    np.testing.assert_array_equal(editor.image.image, before)


def test_dragging_the_handle_sets_the_radius_and_auto_gives_it_back(qtbot, editor, context):
    project, stack = context.project, context.undo.stack
    handle = _marker(editor, "walk").handle
    assert not handle.isVisible()  # only the selected model (jab, the first) shows its radius handle
    click(editor.plot, 0.5, 0.0)
    assert editor.selected == "walk" and handle.isVisible() and len(stack) == 0
    start = (handle.pos().x(), handle.pos().y())
    assert np.hypot(start[0] - 0.5, start[1]) == pytest.approx(0.8)  # the automatic radius, to turn
    end = (0.5 + 0.3 * np.cos(np.radians(135)), 0.3 * np.sin(np.radians(135)))
    drag(qtbot, editor.plot, start, end)
    radius = project.action_model("walk").radius
    assert radius == pytest.approx(0.3, abs=0.02)
    assert len(stack) == 1
    assert editor.space.radii[1] == radius
    assert editor.selected == "walk" and editor.auto_button.isEnabled()
    editor.auto_button.click()
    assert project.action_model("walk").radius == "auto" and len(stack) == 2
    assert not editor.auto_button.isEnabled()
    context.undo.undo()
    context.undo.undo()
    assert project.action_model("walk").radius == "auto"
    context.undo.redo()
    assert project.action_model("walk").radius == radius


def test_clicks_report_points_and_the_current_point_is_shown(qtbot, editor, context):
    with qtbot.waitSignal(editor.clicked, timeout=1000) as single:
        click(editor.plot, 0.3, -0.4)
    assert single.args == pytest.approx([0.3, -0.4], abs=0.01)
    with qtbot.waitSignal(editor.double_clicked, timeout=1000) as double:
        click(editor.plot, -0.7, 0.6, double=True)
    assert double.args == pytest.approx([-0.7, 0.6], abs=0.01)
    assert not editor.point.isVisible()
    editor.set_point((0.25, 0.5))
    assert editor.point.isVisible() and list(editor.point.getData()[0]) == [0.25] and len(context.undo.stack) == 0
    editor.set_point(None)
    assert not editor.point.isVisible()


def test_read_only_view_follows_edits(qtbot, context):
    viewer = SelectionEditor(context, editable=False)
    qtbot.addWidget(viewer)
    assert not _marker(viewer, "jab").centre.movable and not viewer.auto_button.isVisibleTo(viewer)
    context.push(commands.set_selection_position(context.project, "turn", -0.5, 0.7))
    assert viewer.space.positions[2] == pytest.approx((-0.5, 0.7))


def test_a_project_without_action_models_shows_an_empty_space(qtbot, editor, context, tmp_path):
    context.new(tmp_path / "empty")
    assert editor.items == [] and editor.space is None and not editor.image.isVisible()
    assert editor.info.text() == "No action models"
