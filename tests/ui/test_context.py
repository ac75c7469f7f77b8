"""The shared context rebuilds the models only when an edit changes what they are built from."""
import shutil

from studio.project import commands

from gui_helpers import open_context


def test_a_take_does_not_rebuild_but_a_model_edit_does(qtbot, small_project, tmp_path):
    shutil.copy(small_project / "project.json", tmp_path)  # same depth: the motion paths still resolve
    context = open_context(tmp_path)
    first = context.built
    context.push(commands.add_take(context.project, {"file": "takes/take-001.bvh"}))
    qtbot.wait(context.REBUILD_DELAY_MS + 200)
    assert context.built is first
    with qtbot.waitSignal(context.built_changed, timeout=5000):
        context.push(commands.set_no_return(context.project, "jab", 0.7))
    assert context.built is not first and context.built.action("jab").no_return == 0.7


def test_edits_made_while_the_models_build_are_built_after(qtbot, small_project, tmp_path):
    shutil.copy(small_project / "project.json", tmp_path)
    context = open_context(tmp_path)
    context.push(commands.set_no_return(context.project, "jab", 0.7))
    qtbot.waitUntil(lambda: context.builder.running, timeout=2000)  # the first build runs on the worker
    context.push(commands.set_no_return(context.project, "walk", 0.9))
    qtbot.waitUntil(lambda: context.built.action("walk").no_return == 0.9, timeout=8000)
    assert context.built.action("jab").no_return == 0.7
    qtbot.wait(context.REBUILD_DELAY_MS + 500)
    assert not context.builder.building and context.built.action("walk").no_return == 0.9
