"""The pose model tab on the small real project: previews show the model, edits are single undoable steps."""
import numpy as np
import pytest
from gui_helpers import drawn_pixels, open_context
from PySide6.QtCore import Qt

from studio.project import commands
from studio.ui.pose_tab import PoseModelTab


@pytest.fixture
def context(small_project):
    return open_context(small_project)


def _unslotted(row, i):
    """Figure i of a FigureRow without its slot offset (the pose relative to the row's anchor)."""
    return row.figures[i].positions - [row.slots[i], 0.0, 0.0]


def test_preview_shows_each_component_at_min_average_max(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    pose = context.built.pose
    assert pose.k == 6 and [cell.isHidden() for cell, _, _ in tab.preview.cells] == [False] * 6
    spans = []
    for j, (_, title, row) in enumerate(tab.preview.cells[:pose.k]):
        unit = np.eye(pose.k)[j]
        minimum, maximum = (pose.synthesize(s * unit).global_positions for s in (-1, 1))
        # the figures keep the model's difference between min and max (one common anchor per row)
        np.testing.assert_allclose(_unslotted(row, 2) - _unslotted(row, 0), maximum - minimum, atol=1e-9)
        spans.append(np.linalg.norm(_unslotted(row, 2) - _unslotted(row, 0), axis=-1).max())
        assert title.text().startswith(f"PC{j + 1} · ")
    assert max(spans) >= 0.10  # metres: some joint moves at least 10 cm between θ_j = −1 and +1
    assert sum(s >= 0.10 for s in spans) >= 4


def test_sweep_slider_moves_the_selected_component(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    pose = context.built.pose
    tab.table.selectRow(1)  # the table row selects the component that is swept
    assert tab.preview.selected == 1
    sweep = tab.preview.sweep_view.figures[0]
    shown = {}
    for value in (-100, 0, 60, 100):
        tab.preview.slider.setValue(value)
        shown[value] = sweep.positions.copy()
    anchor = pose.synthesize(np.zeros(pose.k)).global_positions[context.built.features.pelvis] * [1, 0, 1]
    expected = pose.synthesize(np.array([0, 0.6, 0, 0, 0, 0])).global_positions - anchor
    np.testing.assert_allclose(shown[60], expected, atol=1e-9)
    assert np.linalg.norm(shown[100] - shown[-100], axis=-1).max() > 0.10
    assert tab.preview.sweep_label.text() == "θ2 = +1.00"


def test_assignment_combo_pushes_one_command_and_undo_restores(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    project, stack = context.project, context.undo.stack
    automatic = context.built.pose.assignment.component
    component = automatic["right_x"]
    combo = tab.table.combos[component]
    assert combo.currentText() == "auto: right_x"
    index = combo.findData("right_y")
    combo.setCurrentIndex(index)
    combo.activated.emit(index)  # what the combo sends when the user picks an entry
    assert len(stack) == 1 and stack.command(0).text == "Assign right_y"
    assert project.pose_model.assignment == {"right_y": component}
    with qtbot.waitSignal(context.built_changed, timeout=5000):
        pass
    assert context.built.pose.assignment.component["right_y"] == component
    assert tab.table.combos[component].currentText() == "right_y"
    with qtbot.waitSignal(context.built_changed, timeout=5000):
        context.undo.undo()
    assert project.pose_model.assignment == {}
    assert context.built.pose.assignment.component == automatic
    assert tab.table.combos[component].currentText() == "auto: right_x"


def test_pinning_a_dof_to_a_pinned_component_replaces_the_pin_in_one_step(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    project, stack = context.project, context.undo.stack
    context.push(commands.set_assignment(project, None, "right_x", 2))
    tab.table.assignment_chosen.emit(2, "right_y")
    assert project.pose_model.assignment == {"right_y": 2} and len(stack) == 2
    tab.table.assignment_chosen.emit(2, None)  # "auto": the component goes back to Eq. 4
    assert project.pose_model.assignment == {} and len(stack) == 3
    context.undo.undo()
    context.undo.undo()
    assert project.pose_model.assignment == {"right_x": 2}


def test_fewer_components_unpin_the_dofs_of_the_dropped_ones_in_one_step(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    project, stack = context.project, context.undo.stack
    context.push(commands.set_assignment(project, None, "right_ring", 5))
    tab.k_spin.setValue(4)
    assert project.pose_model.k == 4 and project.pose_model.assignment == {}
    assert len(stack) == 2
    context.undo.undo()
    assert project.pose_model.k == 6 and project.pose_model.assignment == {"right_ring": 5}


def test_remove_pose_and_undo(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    project = context.project
    examples = list(project.pose_model.examples)
    assert tab.examples.rowCount() == 12
    tab.examples.selectRow(3)
    qtbot.mouseClick(tab.remove_button, Qt.MouseButton.LeftButton)
    assert project.pose_model.examples == examples[:3] + examples[4:]
    assert tab.examples.rowCount() == 11  # follows the document at once, before the rebuild
    context.undo.undo()
    assert project.pose_model.examples == examples and tab.examples.rowCount() == 12


def test_gl_previews_are_drawn(qtbot, context):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    tab.resize(1280, 800)
    tab.show()
    qtbot.waitExposed(tab)
    views = [row for _, _, row in tab.preview.cells[:6]] + [tab.preview.sweep_view]
    counts = [drawn_pixels(view) for view in views]
    assert min(counts) > 150, counts
    assert "Built: 12 poses → 6 components" in tab.status.text()


def test_a_project_that_does_not_build_is_said_and_its_models_greyed(qtbot, context, tmp_path):
    tab = PoseModelTab(context)
    qtbot.addWidget(tab)
    context.new(tmp_path / "empty")
    assert tab.status.text() == "Build failed: the project has no skeleton and no motions"
    assert tab.examples.rowCount() == 0 and not tab.table.isEnabled() and not tab.preview.isEnabled()
