"""Undoable edits as plain Python: each command's redo/undo call the project's mutators.

One factory per mutator (same name, the project first) builds the command; `UndoStack` runs and
records them. Nothing else writes the document: a drag is previewed as view state and pushed once on
release; consecutive pushes with the same ``merge_id`` (the same mark dragged again) merge into one
step unless the stack is clean there. `UndoStack.applying` tells a document's watcher whether a
change comes from a command. The Qt UI wraps the stack; nothing here needs Qt.
"""
from __future__ import annotations

import contextlib
from collections.abc import Callable, Hashable, Iterable, Iterator, Mapping
from typing import Any

from psygnal import Signal

from .errors import ProjectError
from .parts import ActionModelSpec, MotionClip
from .project import Project
from .values import describe



class Command:
    """An undoable edit: `redo` applies it (also the first time), `undo` restores the state before."""

    def __init__(self, text: str, merge_id: Hashable | None = None) -> None:
        self.text = text
        self.merge_id = merge_id
        """Commands with equal, non-None ids may merge (`merge_with`)."""

    def redo(self) -> None:
        raise NotImplementedError

    def undo(self) -> None:
        raise NotImplementedError

    def merge_with(self, later: Command) -> bool:
        """Absorb ``later`` (already applied) into this command; False when it cannot."""
        return False


class SetValue(Command):
    """Set one value through ``apply(value)``: redo applies ``new``, undo applies ``old``."""

    def __init__(self, text: str, apply: Callable[[Any], None], old: Any, new: Any,
                 merge_id: Hashable | None = None) -> None:
        super().__init__(text, merge_id)
        self.apply, self.old, self.new = apply, old, new

    def redo(self) -> None:
        self.apply(self.new)

    def undo(self) -> None:
        self.apply(self.old)

    def merge_with(self, later: Command) -> bool:
        if not isinstance(later, SetValue):
            return False
        self.new, self.text = later.new, later.text
        return True


class Call(Command):
    """An edit given as a pair of functions (adding and removing things)."""

    def __init__(self, text: str, do: Callable[[], Any], undo: Callable[[], Any]) -> None:
        super().__init__(text)
        self._do, self._undo = do, undo

    def redo(self) -> None:
        self._do()

    def undo(self) -> None:
        self._undo()


class Macro(Command):
    """Several commands as one step; if a child fails, the children already run are undone."""

    def __init__(self, text: str, children: Iterable[Command]) -> None:
        super().__init__(text)
        self.children = list(children)

    def redo(self) -> None:
        _run_all(self.children, lambda c: c.redo(), lambda c: c.undo())

    def undo(self) -> None:
        _run_all(self.children[::-1], lambda c: c.undo(), lambda c: c.redo())


def _run_all(commands: list[Command], forward: Callable[[Command], None], back: Callable[[Command], None]) -> None:
    for done, command in enumerate(commands):
        try:
            forward(command)
        except BaseException:
            for earlier in reversed(commands[:done]):
                back(earlier)
            raise


class UndoStack:
    """A linear history of commands with an index (commands done) and a clean index (last save)."""

    index_changed = Signal(int)
    clean_changed = Signal(bool)

    def __init__(self) -> None:
        self._commands: list[Command] = []
        self._index = 0
        self._clean_index: int | None = 0
        self._macros: list[list[Command]] = []
        self._applying = 0

    @property
    def applying(self) -> bool:
        """True while this stack runs a command (push, undo, redo, a failed macro's undo)."""
        return self._applying > 0

    @contextlib.contextmanager
    def _running(self) -> Iterator[None]:
        self._applying += 1
        try:
            yield
        finally:
            self._applying -= 1

    @property
    def index(self) -> int:
        """How many commands are done; undo goes to index - 1."""
        return self._index

    @property
    def clean_index(self) -> int | None:
        """The index that matches the saved file; None once that state left the history."""
        return self._clean_index

    def __len__(self) -> int:
        return len(self._commands)

    def command(self, index: int) -> Command:
        return self._commands[index]

    def is_clean(self) -> bool:
        return self._index == self._clean_index

    def set_clean(self) -> None:
        """Mark the current state as saved."""
        self._update(lambda: setattr(self, "_clean_index", self._index))

    def can_undo(self) -> bool:
        return not self._macros and self._index > 0

    def can_redo(self) -> bool:
        return not self._macros and self._index < len(self._commands)

    def undo_text(self) -> str:
        return self._commands[self._index - 1].text if self.can_undo() else ""

    def redo_text(self) -> str:
        return self._commands[self._index].text if self.can_redo() else ""

    def push(self, command: Command) -> None:
        """Run ``command`` and record it (inside `macro`, as part of the macro). If it raises, nothing
        is recorded. Drops the redo history; merges into the last command when their ids match."""
        with self._running():
            command.redo()
        if self._macros:
            self._macros[-1].append(command)
        else:
            self._record(command)

    @contextlib.contextmanager
    def macro(self, text: str) -> Iterator[None]:
        """Commands pushed inside the block become one step; an exception undoes them and propagates."""
        children: list[Command] = []
        self._macros.append(children)
        try:
            yield
        except BaseException:
            self._macros.pop()
            with self._running():
                Macro(text, children).undo()
            raise
        self._macros.pop()
        if children:
            self.push_done(Macro(text, children))

    def push_done(self, command: Command) -> None:
        """Record a command whose effect is already applied."""
        if self._macros:
            self._macros[-1].append(command)
        else:
            self._record(command)

    def undo(self) -> None:
        if self.can_undo():
            with self._running():
                self._commands[self._index - 1].undo()
            self._update(lambda: setattr(self, "_index", self._index - 1))

    def redo(self) -> None:
        if self.can_redo():
            with self._running():
                self._commands[self._index].redo()
            self._update(lambda: setattr(self, "_index", self._index + 1))

    def clear(self) -> None:
        """Forget the history; the current state counts as clean."""
        def reset() -> None:
            self._commands, self._index, self._clean_index = [], 0, 0

        self._update(reset)

    def _record(self, command: Command) -> None:
        def record() -> None:
            del self._commands[self._index:]
            if self._clean_index is not None and self._clean_index > self._index:
                self._clean_index = None
            top = self._commands[-1] if self._commands else None
            mergeable = (top is not None and command.merge_id is not None and top.merge_id == command.merge_id
                         and self._clean_index != self._index)
            if not (mergeable and top.merge_with(command)):
                self._commands.append(command)
                self._index += 1

        self._update(record)

    def _update(self, change: Callable[[], None]) -> None:
        index, clean = self._index, self.is_clean()
        change()
        if self._index != index:
            self.index_changed(self._index)
        if self.is_clean() != clean:
            self.clean_changed(self.is_clean())


# --- one factory per mutator ------------------------------------------------------------------


def _set(text: str, apply: Callable[[Any], None], current: Any, new: Any,
         merge_id: Hashable | None = None) -> SetValue:
    return SetValue(text, apply, current, new, merge_id)


def set_skeleton(project: Project, path: str | None) -> Command:
    return _set("Set skeleton", project.set_skeleton, project.character.skeleton, path)


def set_scale(project: Project, scale: str | float) -> Command:
    return _set("Set scale", project.set_scale, project.character.scale, scale)


def set_joint_role(project: Project, role: str, joint: str | None) -> Command:
    return _set(f"Set joint for {role}", lambda j: project.set_joint_role(role, j),
                project.character.joint_roles.get(role), joint)


def add_motion(project: Project, clip: MotionClip, index: int | None = None) -> Command:
    return Call(f"Add motion {clip.id}", lambda: project.add_motion(clip, index), lambda: project.remove_motion(clip.id))


def remove_motion(project: Project, motion_id: str) -> Command:
    clip = project.motion(motion_id)
    index = project.motions.index(clip)
    return Call(f"Remove motion {motion_id}", lambda: project.remove_motion(motion_id),
                lambda: project.add_motion(clip, index))


def delete_motion(project: Project, motion_id: str) -> Command:
    """Remove a motion with its pose examples and its place in action models, as one step; refused
    (`ProjectError`) where an action model would keep fewer than 2 examples."""
    steps: list[Command] = [remove_pose_example(project, i) for i in reversed(range(len(project.pose_model.examples)))
                            if project.pose_model.examples[i].motion == motion_id]
    for model in project.action_models:
        if motion_id in model.examples:
            rest = [m for m in model.examples if m != motion_id]
            if len(rest) < 2:
                raise ProjectError(f"action model {describe(model.name)} would keep {len(rest)} example(s), "
                                   "fewer than 2", field=f"motions[{project.motions.index(project.motion(motion_id))}]")
            steps.append(set_action_examples(project, model.name, rest))
    steps.append(remove_motion(project, motion_id))
    return Macro(f"Delete motion {motion_id}", steps)


def rename_motion(project: Project, old: str, new: str) -> Command:
    return Call(f"Rename motion {old} to {new}", lambda: project.rename_motion(old, new),
                lambda: project.rename_motion(new, old))


def set_motion_path(project: Project, motion_id: str, path: str) -> Command:
    return _set(f"Set file of {motion_id}", lambda p: project.set_motion_path(motion_id, p),
                project.motion(motion_id).path, path)


def set_trim(project: Project, motion_id: str, start: int, stop: int) -> Command:
    return _set(f"Trim {motion_id}", lambda t: project.set_trim(motion_id, *t), project.motion(motion_id).trim,
                (start, stop), ("trim", motion_id))


def set_key_frame(project: Project, motion_id: str, frame: int | None) -> Command:
    return _set(f"Set key frame of {motion_id}", lambda f: project.set_key_frame(motion_id, f),
                project.motion(motion_id).key_frame, frame, ("key_frame", motion_id))


def set_motion_joint_role(project: Project, motion_id: str, role: str, joint: str | None) -> Command:
    return _set(f"Set joint for {role} in {motion_id}", lambda j: project.set_motion_joint_role(motion_id, role, j),
                project.motion(motion_id).joint_roles.get(role), joint)


def set_base_foot(project: Project, motion_id: str, foot: str) -> Command:
    return _set(f"Set base foot of {motion_id}", lambda f: project.set_base_foot(motion_id, f),
                project.motion(motion_id).base_foot, foot)


def set_orientation(project: Project, motion_id: str, orientation: str | float) -> Command:
    return _set(f"Set orientation of {motion_id}", lambda o: project.set_orientation(motion_id, o),
                project.motion(motion_id).orientation, orientation, ("orientation", motion_id))


def set_label(project: Project, motion_id: str, label: str) -> Command:
    return _set(f"Label {motion_id}", lambda t: project.set_label(motion_id, t),
                project.motion(motion_id).label, label)


def set_notes(project: Project, motion_id: str, notes: str) -> Command:
    return _set(f"Edit notes of {motion_id}", lambda t: project.set_notes(motion_id, t),
                project.motion(motion_id).notes, notes)


def add_pose_example(project: Project, motion_id: str, frame: int, index: int | None = None) -> Command:
    slot = len(project.pose_model.examples) if index is None else index
    return Call(f"Add pose {motion_id}@{frame}", lambda: project.add_pose_example(motion_id, frame, slot),
                lambda: project.remove_pose_example(slot))


def remove_pose_example(project: Project, index: int) -> Command:
    example = project.pose_model.examples[index]
    index %= len(project.pose_model.examples)
    return Call(f"Remove pose {example.motion}@{example.frame}", lambda: project.remove_pose_example(index),
                lambda: project.add_pose_example(example.motion, example.frame, index))


def set_pose_k(project: Project, k: int) -> Command:
    return _set("Set pose components", project.set_pose_k, project.pose_model.k, k)


def set_assignment(project: Project, model: str | None, dof: str, component: int | None) -> Command:
    spec = project.pose_model if model is None else project.action_model(model)
    return _set(f"Assign {dof}", lambda c: project.set_assignment(model, dof, c), spec.assignment.get(dof),
                component)


def add_action_model(project: Project, spec: ActionModelSpec, index: int | None = None) -> Command:
    return Call(f"Add action model {spec.name}", lambda: project.add_action_model(spec, index),
                lambda: project.remove_action_model(spec.name))


def remove_action_model(project: Project, name: str) -> Command:
    spec = project.action_model(name)
    index = project.action_models.index(spec)
    return Call(f"Remove action model {name}", lambda: project.remove_action_model(name),
                lambda: project.add_action_model(spec, index))


def rename_action_model(project: Project, old: str, new: str) -> Command:
    return Call(f"Rename action model {old} to {new}", lambda: project.rename_action_model(old, new),
                lambda: project.rename_action_model(new, old))


def set_action_examples(project: Project, name: str, motion_ids: Iterable[str]) -> Command:
    return _set(f"Set examples of {name}", lambda ids: project.set_action_examples(name, ids),
                project.action_model(name).examples, tuple(motion_ids))


def set_no_return(project: Project, name: str, time: float) -> Command:
    return _set(f"Set time of no return of {name}", lambda t: project.set_no_return(name, t),
                project.action_model(name).no_return, time, ("no_return", name))


def set_moves_body(project: Project, name: str, moves: bool) -> Command:
    return _set(f"Set moves body of {name}", lambda m: project.set_moves_body(name, m),
                project.action_model(name).moves_body, moves)


def set_selection_position(project: Project, name: str, x: float, y: float) -> Command:
    return _set(f"Move {name}", lambda p: project.set_selection_position(name, *p),
                project.action_model(name).position, (x, y), ("selection", name))


def set_selection_radius(project: Project, name: str, radius: str | float) -> Command:
    return _set(f"Set radius of {name}", lambda r: project.set_selection_radius(name, r),
                project.action_model(name).radius, radius, ("radius", name))


def set_components(project: Project, name: str, count: int) -> Command:
    return _set(f"Set components of {name}", lambda n: project.set_components(name, n),
                project.action_model(name).components, count)


def set_setting(project: Project, key: str, value: Any) -> Command:
    return _set(f"Set {key.replace('_', ' ')}", lambda v: project.set_setting(key, v),
                getattr(project.performance, key, None), value, ("setting", key))


def add_take(project: Project, record: Mapping[str, Any]) -> Command:
    """Record a take at the end; its ``created`` time, when filled in, stays the same on redo."""
    index, record = len(project.performance.takes), dict(record)
    return Call(f"Add take {record.get('file')}", lambda: record.update(project.add_take(record, index)),
                lambda: project.remove_take(index))


def remove_take(project: Project, index: int) -> Command:
    index %= len(project.performance.takes)
    record = dict(project.performance.takes[index])
    return Call(f"Remove take {record['file']}", lambda: project.remove_take(index),
                lambda: project.add_take(record, index))


def _spec(project: Project, model: str | None):
    return project.pose_model if model is None else project.action_model(model)


def assignment_command(project: Project, model: str | None, component: int, dof: str | None) -> Command | None:
    """Pin `dof` to `component` (None: give the component back to Eq. 4), first unpinning any other
    DOF pinned to it; None when nothing would change."""
    pinned = _spec(project, model).assignment
    steps = [set_assignment(project, model, d, None) for d, c in pinned.items() if c == component and d != dof]
    if dof is not None and pinned.get(dof) != component:
        steps.append(set_assignment(project, model, dof, component))
    if len(steps) <= 1:
        return steps[0] if steps else None
    return Macro(f"Assign {dof or 'auto'} to PC{component + 1}", steps)


def component_count_command(project: Project, model: str | None, count: int) -> Command:
    """Set k (pose model, `model` None) or n' (action model), first unpinning DOFs pinned to the
    components that go away."""
    pinned = _spec(project, model).assignment
    change = set_pose_k(project, count) if model is None else set_components(project, model, count)
    steps = [set_assignment(project, model, d, None) for d, c in pinned.items() if c >= count]
    return Macro(change.text, steps + [change]) if steps else change
