"""The project document (Qt-free): parts, schema and migrations, atomic save/load, undoable edits, the model build.

    project = load_project("projects/demo")        # folder or its project.json
    project.key_frame_changed.connect(view.on_key_frame_changed)
    stack = UndoStack()
    stack.push(commands.set_key_frame(project, "jab1", 31))
    save_project(project)
"""
from .errors import ProjectError
from .migrations import CURRENT_VERSION
from .parts import ActionModelSpec, Character, MotionClip, PerformanceSettings, PoseExample, PoseModelSpec
from .project import Project
from .store import load_project, project_from_dict, project_to_dict, save_project
from .commands import Command, UndoStack

__all__ = [
    "ActionModelSpec", "CURRENT_VERSION", "Character", "Command", "MotionClip", "PerformanceSettings",
    "PoseExample", "PoseModelSpec", "Project", "ProjectError", "UndoStack", "load_project",
    "project_from_dict", "project_to_dict", "save_project",
]
