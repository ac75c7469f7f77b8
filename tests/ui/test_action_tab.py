"""The action model tab on the small real project: key-pose preview, idle fingers, the no-return mark."""
import numpy as np
import pytest
from gui_helpers import drag, drawn_pixels, open_context

from studio.project import commands
from studio.ui.action_models_tab import ActionModelsTab
from studio.ui.action_tab import ActionModelTab, fastest_joint_speed


@pytest.fixture
def context(small_project):
    return open_context(small_project)


def test_key_pose_preview_at_min_and_max(qtbot, context):
    tab = ActionModelTab(context, "walk")
    qtbot.addWidget(tab)
    walk = context.built.action("walk")
    assert walk.n_phi == 2
    spans = []
    for j, (_, _, row) in enumerate(tab.preview.cells[:2]):
        unit = np.eye(2)[j]
        minimum, maximum = (walk.key_pose(s * unit).global_positions for s in (-1, 1))
        low, high = (row.figures[i].positions - [row.slots[i], 0, 0] for i in (0, 2))
        np.testing.assert_allclose(high - low, maximum - minimum, atol=1e-9)
        spans.append(np.linalg.norm(high - low, axis=-1).max())
    assert spans[0] >= 0.10  # metres: φ1 = −1 and +1 differ by at least 10 cm somewhere
    # the examples' own key poses, one figure each
    assert len(tab.key_poses.figures) == 3 and tab.examples.rowCount() == 3


def test_dropped_component_is_stated(qtbot, context):
    tab = ActionModelTab(context, "jab")
    qtbot.addWidget(tab)
    jab = context.built.action("jab")
    middle = jab.joint_shifts()[jab.assignment.component["left_middle"]]
    assert 0.01 < middle < 0.05  # a faint finger is named with its largest joint shift
    assert tab.statement.text() == ("3 examples span 2 components (of the 3 asked for): "
                                    f"the left ring finger does nothing; the middle moves it {100 * middle:.1f} cm at most")
    assert [combo.currentText() for combo in tab.table.combos] == ["auto: left_index", "auto: left_middle"]


def test_timeline_aligns_examples_at_the_key_time(qtbot, context):
    tab = ActionModelTab(context, "turn")
    qtbot.addWidget(tab)
    turn = context.built.action("turn")
    strip = tab.timeline
    assert len(strip.curves) == 3
    x, _ = strip.marks.getData()
    np.testing.assert_allclose(x, [turn.t_key] * 3)
    assert strip.line.value() == pytest.approx(0.3) and strip.region.getRegion() == pytest.approx((0.3, 1.0))
    label = strip.labels[1].toPlainText()
    peak = float(label.split("fastest joint: ")[1].split(" m/s")[0])
    assert label == f"turn1 · frames 0–135 · key 75 · fastest joint: {peak:.1f} m/s at most"
    assert peak == pytest.approx(float(fastest_joint_speed(turn, turn.examples[1], np.linspace(0, 1, 241)).max()),
                                 abs=0.05)


def test_dragging_no_return_is_one_command_and_undo_restores(qtbot, context):
    tab = ActionModelTab(context, "jab")
    qtbot.addWidget(tab)
    tab.resize(1280, 800)
    tab.show()
    qtbot.waitExposed(tab)
    project, stack = context.project, context.undo.stack
    strip = tab.timeline
    values, shown = [], []
    project.no_return_changed.connect(lambda name, value: values.append(value))
    drag(qtbot, strip, (0.6, 1.5), (0.8, 1.5), during=lambda: shown.append(strip.region.getRegion()[0]))
    assert len(set(shown)) > 2 and shown == sorted(shown)  # the shaded region follows the line live ...
    assert len(values) == 1  # ... and the document changes once, on release
    assert project.action_model("jab").no_return == pytest.approx(0.8, abs=0.01)
    assert len(stack) == 1 and stack.command(0).text == "Set time of no return of jab"
    assert strip.region.getRegion()[0] == pytest.approx(project.action_model("jab").no_return)
    context.undo.undo()
    assert project.action_model("jab").no_return == 0.6
    with qtbot.waitSignal(context.built_changed, timeout=5000):
        pass
    assert context.built.action("jab").no_return == 0.6 and strip.line.value() == pytest.approx(0.6)


def test_gl_views_are_drawn_and_the_list_switches_models(qtbot, context):
    tabs = ActionModelsTab(context)
    qtbot.addWidget(tabs)
    tabs.resize(1280, 800)
    tabs.show()
    qtbot.waitExposed(tabs)
    assert [tabs.models.item(i).text() for i in range(tabs.models.count())] == ["jab", "walk", "turn"]
    assert tabs.view.model_name == "jab"
    tabs.models.setCurrentRow(2)
    assert tabs.view.model_name == "turn" and tabs.view.title.text().startswith("<b>turn</b>")
    view = tabs.view
    counts = [drawn_pixels(v) for v in [view.key_poses, view.preview.sweep_view]
              + [row for _, _, row in view.preview.cells[:2]]]
    assert min(counts) > 150, counts
    context.push(commands.rename_action_model(context.project, "turn", "pivot"))
    assert tabs.models.currentItem().text() == "pivot" and tabs.view.model_name == "pivot"
    context.undo.undo()
    assert tabs.models.item(2).text() == "turn" and tabs.view.model_name == "turn"


def test_a_project_without_action_models_empties_the_list(qtbot, context, tmp_path):
    tabs = ActionModelsTab(context)
    qtbot.addWidget(tabs)
    context.new(tmp_path / "empty")
    assert tabs.models.count() == 0 and not tabs.view.isEnabled()
    assert tabs.view.title.text() == "No action model named 'jab'"


def test_the_examples_table_shows_every_column_whole(qtbot, context):
    """In the tab's narrow examples column, a long motion id elides (its tooltip has it) and the trim,
    key and duration stay whole."""
    tab = ActionModelTab(context, "walk")
    qtbot.addWidget(tab)
    tab.resize(1280, 800)
    tab.show()
    qtbot.waitExposed(tab)
    table = tab.examples
    header = table.horizontalHeader()
    assert [table.horizontalHeaderItem(c).text() for c in range(4)] == ["Motion", "Trim", "Key", "Duration"]
    assert header.sectionViewportPosition(3) + header.sectionSize(3) <= table.viewport().width()
    for row in range(table.rowCount()):
        for column in (1, 2, 3):
            item = table.item(row, column)
            assert header.sectionSize(column) >= table.fontMetrics().horizontalAdvance(item.text())
        assert table.item(row, 0).toolTip() == table.item(row, 0).text()
