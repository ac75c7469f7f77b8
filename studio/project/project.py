"""The project document: parts plus snake_case mutators that emit past-tense psygnal signals.

Every mutator checks its value with the same checker that reads the file, applies it, checks the
cross-field rules (references.py) and puts the old value back if they break, so the document is
always one that `save_project` can write and `load_project` can read. Each emits its own signal with
the new value, then `changed()`. Setting a value equal to the current one emits nothing.
"""
from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field, replace
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

from psygnal import Signal

from . import values
from .errors import ProjectError
from .parts import (
    ActionModelSpec,
    Character,
    MotionClip,
    PerformanceSettings,
    PoseExample,
    PoseModelSpec,
    check_field,
    checked,
    parse,
    part,
    to_dict,
)
from .references import check_consistency, resolve, uses_of

SETTINGS = ("filter_window_ms", "dead_zone", "execution_speed", "transition_in", "transition_out",
            "selection_basis", "calibration")
"""The performance fields `Project.set_setting` edits (takes have their own mutators)."""


@dataclass
class Project:
    """A studio project. Equality compares the content, not the folder."""

    character: Character = checked(part(Character), default_factory=Character)
    motions: list[MotionClip] = checked(values.list_of(part(MotionClip)), default_factory=list)
    pose_model: PoseModelSpec = checked(part(PoseModelSpec), default_factory=PoseModelSpec)
    action_models: list[ActionModelSpec] = checked(values.list_of(part(ActionModelSpec)), default_factory=list)
    performance: PerformanceSettings = checked(part(PerformanceSettings), default_factory=PerformanceSettings)
    folder: Path | None = field(default=None, compare=False, repr=False)
    """Where project.json lives; relative paths resolve against it. None until first saved."""

    changed = Signal()
    skeleton_changed = Signal(object)
    scale_changed = Signal(object)
    joint_role_changed = Signal(str, object)
    motion_added = Signal(str, int)
    motion_removed = Signal(str, int)
    motion_renamed = Signal(str, str)
    motion_path_changed = Signal(str, str)
    trim_changed = Signal(str, tuple)
    key_frame_changed = Signal(str, object)
    base_foot_changed = Signal(str, str)
    orientation_changed = Signal(str, object)
    label_changed = Signal(str, str)
    notes_changed = Signal(str, str)
    motion_joint_role_changed = Signal(str, str, object)
    pose_example_added = Signal(int, PoseExample)
    pose_example_removed = Signal(int, PoseExample)
    pose_k_changed = Signal(int)
    assignment_changed = Signal(object, str, object)
    action_model_added = Signal(str, int)
    action_model_removed = Signal(str, int)
    action_model_renamed = Signal(str, str)
    action_examples_changed = Signal(str, tuple)
    no_return_changed = Signal(str, float)
    moves_body_changed = Signal(str, bool)
    selection_moved = Signal(str, tuple)
    selection_radius_changed = Signal(str, object)
    components_changed = Signal(str, int)
    setting_changed = Signal(str, object)
    take_added = Signal(int, dict)
    take_removed = Signal(int, dict)

    # --- queries -------------------------------------------------------------------------------

    @property
    def name(self) -> str:
        return self._folder().name

    def path(self, relative: str) -> Path:
        """A path stored in the project, resolved against the project folder."""
        return resolve(self._folder(), relative)

    def motion_path(self, motion_id: str) -> Path:
        return self.path(self.motion(motion_id).path)

    def motion(self, motion_id: str) -> MotionClip:
        return self._motion(motion_id)[1]

    def action_model(self, name: str) -> ActionModelSpec:
        return self._action(name)[1]

    def uses_of(self, motion_id: str) -> list[str]:
        """Field paths of the pose examples and action examples that use the motion."""
        self._motion(motion_id)
        return uses_of(self, motion_id)

    def to_dict(self) -> dict[str, Any]:
        """The document as JSON-ready data (without ``schema_version``)."""
        return to_dict(self)

    def build(self):
        """The built models (build.py); raises where a model cannot be built."""
        from .build import build_project

        return build_project(self)

    # --- character -----------------------------------------------------------------------------

    def set_skeleton(self, path: str | None) -> None:
        self._set(self.character, "skeleton", path, "character.skeleton", self.skeleton_changed)

    def set_scale(self, scale: str | float) -> None:
        self._set(self.character, "scale", scale, "character.scale", self.scale_changed)

    def set_joint_role(self, role: str, joint: str | None) -> None:
        """Override the joint that plays ``role``; None removes the override."""
        self._set_item(self.character, "joint_roles", role, joint, "character.joint_roles",
                       lambda v: self.joint_role_changed(role, v))

    # --- motions -------------------------------------------------------------------------------

    def add_motion(self, clip: MotionClip, index: int | None = None) -> None:
        """Insert a copy of ``clip`` (at the end by default)."""
        index = self._slot(self.motions, index, "motions")
        clip = parse(MotionClip, to_dict(clip), f"motions[{index}]")
        self._insert(self.motions, index, clip)
        self._emit(self.motion_added, clip.id, index)

    def remove_motion(self, motion_id: str) -> MotionClip:
        """Remove a motion no example uses; returns it."""
        index, clip = self._motion(motion_id)
        uses = uses_of(self, motion_id)
        if uses:
            raise ProjectError(f"motion {values.describe(motion_id)} is still used by {', '.join(uses)}",
                               field=f"motions[{index}]")
        del self.motions[index]
        self._emit(self.motion_removed, motion_id, index)
        return clip

    def rename_motion(self, old: str, new: str) -> None:
        """Change a motion's id, and every reference to it."""
        index, clip = self._motion(old)
        new = check_field(MotionClip, "id", new, f"motions[{index}].id")
        if new == old:
            return
        pose_examples, action_examples = self.pose_model.examples, [m.examples for m in self.action_models]

        def rename() -> None:
            clip.id = new
            self.pose_model.examples = [replace(e, motion=new) if e.motion == old else e for e in pose_examples]
            for model in self.action_models:
                model.examples = tuple(new if m == old else m for m in model.examples)

        def revert() -> None:
            clip.id, self.pose_model.examples = old, pose_examples
            for model, examples in zip(self.action_models, action_examples):
                model.examples = examples

        self._checked(rename, revert)
        self._emit(self.motion_renamed, old, new)

    def set_motion_path(self, motion_id: str, path: str) -> None:
        self._set_motion(motion_id, "path", path, self.motion_path_changed)

    def set_trim(self, motion_id: str, start: int, stop: int) -> None:
        self._set_motion(motion_id, "trim", (start, stop), self.trim_changed)

    def set_key_frame(self, motion_id: str, frame: int | None) -> None:
        self._set_motion(motion_id, "key_frame", frame, self.key_frame_changed)

    def set_base_foot(self, motion_id: str, foot: str) -> None:
        self._set_motion(motion_id, "base_foot", foot, self.base_foot_changed)

    def set_orientation(self, motion_id: str, orientation: str | float) -> None:
        self._set_motion(motion_id, "orientation", orientation, self.orientation_changed)

    def set_label(self, motion_id: str, label: str) -> None:
        self._set_motion(motion_id, "label", label, self.label_changed)

    def set_notes(self, motion_id: str, notes: str) -> None:
        self._set_motion(motion_id, "notes", notes, self.notes_changed)

    def set_motion_joint_role(self, motion_id: str, role: str, joint: str | None) -> None:
        """Name the joint of the motion's file that plays ``role``; None gives the role back to the finder."""
        index, clip = self._motion(motion_id)
        self._set_item(clip, "joint_roles", role, joint, f"motions[{index}].joint_roles",
                       lambda v: self.motion_joint_role_changed(motion_id, role, v))

    # --- pose model ----------------------------------------------------------------------------

    def add_pose_example(self, motion_id: str, frame: int, index: int | None = None) -> None:
        index = self._slot(self.pose_model.examples, index, "pose_model.examples")
        example = parse(PoseExample, {"motion": motion_id, "frame": frame}, f"pose_model.examples[{index}]")
        self._insert(self.pose_model.examples, index, example)
        self._emit(self.pose_example_added, index, example)

    def remove_pose_example(self, index: int) -> PoseExample:
        index = self._index(self.pose_model.examples, index, "pose_model.examples")
        example = self.pose_model.examples.pop(index)
        self._emit(self.pose_example_removed, index, example)
        return example

    def set_pose_k(self, k: int) -> None:
        self._set(self.pose_model, "k", k, "pose_model.k", self.pose_k_changed)

    def set_assignment(self, model: str | None, dof: str, component: int | None) -> None:
        """Drive ``dof`` by ``component`` of the pose model (``model`` None) or of action model ``model``;
        component None gives the DOF back to the automatic assignment."""
        if model is None:
            spec, at = self.pose_model, "pose_model.assignment"
        else:
            index, spec = self._action(model)
            at = f"action_models[{index}].assignment"
        self._set_item(spec, "assignment", dof, component, at, lambda v: self.assignment_changed(model, dof, v))

    # --- action models -------------------------------------------------------------------------

    def add_action_model(self, spec: ActionModelSpec, index: int | None = None) -> None:
        """Insert a copy of ``spec`` (at the end by default)."""
        index = self._slot(self.action_models, index, "action_models")
        spec = parse(ActionModelSpec, to_dict(spec), f"action_models[{index}]")
        self._insert(self.action_models, index, spec)
        self._emit(self.action_model_added, spec.name, index)

    def remove_action_model(self, name: str) -> ActionModelSpec:
        index, spec = self._action(name)
        del self.action_models[index]
        self._emit(self.action_model_removed, name, index)
        return spec

    def rename_action_model(self, old: str, new: str) -> None:
        index, spec = self._action(old)
        self._set(spec, "name", new, f"action_models[{index}].name", lambda v: self.action_model_renamed(old, v))

    def set_action_examples(self, name: str, motion_ids: Iterable[str]) -> None:
        self._set_action(name, "examples", tuple(motion_ids), self.action_examples_changed)

    def set_no_return(self, name: str, time: float) -> None:
        self._set_action(name, "no_return", time, self.no_return_changed)

    def set_moves_body(self, name: str, moves: bool) -> None:
        self._set_action(name, "moves_body", moves, self.moves_body_changed)

    def set_selection_position(self, name: str, x: float, y: float) -> None:
        self._set_action(name, "position", (x, y), self.selection_moved)

    def set_selection_radius(self, name: str, radius: str | float) -> None:
        self._set_action(name, "radius", radius, self.selection_radius_changed)

    def set_components(self, name: str, count: int) -> None:
        self._set_action(name, "components", count, self.components_changed)

    # --- performance ---------------------------------------------------------------------------

    def set_setting(self, key: str, value: Any) -> None:
        """Set one of `SETTINGS`."""
        if key not in SETTINGS:
            raise ProjectError(f"unknown setting, expected one of {', '.join(SETTINGS)}", field=f"performance.{key}")
        self._set(self.performance, key, value, f"performance.{key}", lambda v: self.setting_changed(key, v))

    def add_take(self, record: Mapping[str, Any], index: int | None = None) -> dict[str, Any]:
        """Add a take record {"file", "notes", "created" (default: now, UTC), ...}; returns the stored copy."""
        takes = self.performance.takes
        index = self._slot(takes, index, "performance.takes")
        now = datetime.now(timezone.utc).isoformat(timespec="seconds")
        record = values.take({"created": now, **record}, f"performance.takes[{index}]")
        takes.insert(index, record)
        self._emit(self.take_added, index, record)
        return record

    def remove_take(self, index: int) -> dict[str, Any]:
        takes = self.performance.takes
        index = self._index(takes, index, "performance.takes")
        record = takes.pop(index)
        self._emit(self.take_removed, index, record)
        return record

    # --- machinery -----------------------------------------------------------------------------

    def _folder(self) -> Path:
        if self.folder is None:
            raise ProjectError("the project has no folder yet: save it first")
        return self.folder

    def _motion(self, motion_id: str) -> tuple[int, MotionClip]:
        return self._find(self.motions, "id", motion_id, "motions")

    def _action(self, name: str) -> tuple[int, ActionModelSpec]:
        return self._find(self.action_models, "name", name, "action_models")

    @staticmethod
    def _find(items: list, key: str, value: str, at: str) -> tuple[int, Any]:
        for index, item in enumerate(items):
            if getattr(item, key) == value:
                return index, item
        raise ProjectError(f"no entry with {key} {values.describe(value)}", field=at)

    @staticmethod
    def _index(items: list, index: int, at: str) -> int:
        """``index`` of an existing item, made non-negative."""
        if not -len(items) <= index < len(items):
            raise ProjectError(f"no entry {index} (there are {len(items)})", field=at)
        return index % len(items)

    @staticmethod
    def _slot(items: list, index: int | None, at: str) -> int:
        """Where to insert: ``index`` in [0, len], the end when None."""
        if index is None:
            return len(items)
        if not 0 <= index <= len(items):
            raise ProjectError(f"cannot insert at {index} (there are {len(items)})", field=at)
        return index

    def _insert(self, items: list, index: int, item: Any) -> None:
        self._checked(lambda: items.insert(index, item), lambda: items.pop(index))

    def _emit(self, signal, *args: Any) -> None:
        signal.emit(*args)
        self.changed.emit()

    def _checked(self, apply: Callable[[], None], revert: Callable[[], None]) -> None:
        apply()
        try:
            check_consistency(self)
        except ProjectError:
            revert()
            raise

    def _set(self, obj: Any, name: str, value: Any, at: str, notify: Callable[[Any], Any]) -> None:
        """Set a checked field, then ``notify(new value)`` (a signal instance or a function) and `changed`."""
        value = check_field(type(obj), name, value, at)
        old = getattr(obj, name)
        if value == old:
            return
        self._checked(lambda: setattr(obj, name, value), lambda: setattr(obj, name, old))
        notify(value)
        self.changed.emit()

    def _set_item(self, obj: Any, name: str, key: str, value: Any, at: str, notify: Callable[[Any], Any]) -> None:
        """Set (or, with None, delete) ``key`` of the dict field ``name``; ``notify(new value or None)``."""
        items = dict(getattr(obj, name))
        if value is None:
            items.pop(key, None)
        else:
            items[key] = value
        self._set(obj, name, items, at, lambda new: notify(new.get(key)))

    def _set_motion(self, motion_id: str, name: str, value: Any, signal) -> None:
        index, clip = self._motion(motion_id)
        self._set(clip, name, value, f"motions[{index}].{name}", lambda v: signal(motion_id, v))

    def _set_action(self, model: str, name: str, value: Any, signal) -> None:
        index, spec = self._action(model)
        self._set(spec, name, value, f"action_models[{index}].{name}", lambda v: signal(model, v))
