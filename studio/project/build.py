"""Build a project's models: character, feature space, pose model, action models, selection space."""
from __future__ import annotations

import hashlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import lru_cache
from typing import Any

import numpy as np

from studio.model.action_model import ActionExample, ActionModel, build_action_model
from studio.model.character import Character, facing_yaw, local_frame
from studio.model.contacts import detect_contacts
from studio.model.continuity import Anchor
from studio.model.features import FeatureSpace
from studio.model.pca import ModelError
from studio.model.pose_model import PoseModel, build_pose_model
from studio.model.selection import SelectionSpace
from studio.motion import bvh
from studio.motion.motion import Motion
from studio.motion.roles import RoleError, detect_roles
from studio.motion.units import estimate_scale
from studio.runtime.calibration import Calibration
from studio.runtime.controller import Controller, ControllerSettings
from studio.runtime.hand_driver import HandDriver
from studio.runtime.pipeline import InputSettings

from .controls_file import read_anchors
from .fitting import on_character
from .references import check_trim, is_file, missing_motions

POSE_ANCHOR = "pose model"
"""The pose model's key among the anchors (the action models go by their names)."""


@dataclass(frozen=True, eq=False)
class BuiltProject:
    """Everything a performance needs, built from one project."""

    character: Character
    features: FeatureSpace
    pose: PoseModel
    actions: tuple[ActionModel, ...]
    selection: SelectionSpace
    settings: ControllerSettings
    input_settings: InputSettings
    calibration: Calibration
    pose_examples: np.ndarray  # (N, D) feature vectors of the example poses
    round_trip_mm: dict[str, float]
    capture_fps: float  # the frame rate of the project's motions (their median), a take's default
    keys: dict[str, str]  # per model (POSE_ANCHOR, action names): what it was built from (input_key)
    skipped: dict[str, str] = field(default_factory=dict)  # model (POSE_ANCHOR, action names) -> what was left out

    def action(self, name: str) -> ActionModel:
        return next(a for a in self.actions if a.name == name)

    @property
    def carried(self) -> bool:
        """Whether some model keeps components, DOFs or signs a build from scratch would not give."""
        return self.pose.carried or any(a.carried for a in self.actions)

    def anchors(self) -> dict[str, Anchor]:
        """Every model's components, DOFs and signs, to keep them in the next build (continuity.py)."""
        models = [(POSE_ANCHOR, self.pose)] + [(a.name, a) for a in self.actions]
        return {name: Anchor.of(model.pca, model.assignment, self.keys[name]) for name, model in models}

    def controller(self) -> Controller:
        return Controller(self.pose, list(self.actions), self.selection, self.settings)

    def hand_driver(self, controller: Controller) -> HandDriver:
        """Device samples -> controls for `controller`, with the project's calibration and filter."""
        return HandDriver(controller, self.calibration, self.input_settings)

    def report(self) -> dict[str, Any]:
        """Per model and component: explained variance, hand DOF, w_min, w_max, ΔC (m), the largest
        joint shift between its -1 and +1 poses (m); round trip (mm); the action models' idle fingers;
        what was left out (`skipped`)."""
        def components(model):
            joint_shifts = model.joint_shifts()
            return [{
                "component": j,
                "explained_variance": float(model.pca.explained[j]),
                "hand_dof": model.assignment.dof_of(j),
                "w_min": float(model.pca.w_min[j]),
                "w_max": float(model.pca.w_max[j]),
                "com_shift_m": float(np.linalg.norm(model.shifts[j])),
                "max_joint_shift_m": float(joint_shifts[j]),
            } for j in range(model.pca.k)]

        return {
            "character": {"joints": self.character.skeleton.num_joints,
                          "metres_per_unit": self.character.metres_per_unit, "features": self.features.size},
            "pose_model": {"examples": len(self.pose_examples),
                           "components": components(self.pose), "dropped": self.pose.pca.dropped,
                           "round_trip_max_mm": self.round_trip_mm["pose model"]},
            "action_models": [{
                "name": a.name, "examples": len(a.examples), "t_key": a.t_key, "no_return": a.no_return,
                "moves_body": a.moves_body, "components": components(a), "dropped": a.pca.dropped,
                "idle_dofs": list(a.idle_dofs), "fingers": a.fingers_statement(),
                "round_trip_max_mm": self.round_trip_mm[a.name],
            } for a in self.actions],
            "skipped": dict(self.skipped),
        }


@lru_cache(maxsize=256)
def _load_motion(path: str, mtime_ns: int, size: int) -> Motion:
    """A BVH file read once per version (rebuilds after every edit reuse it)."""
    return bvh.load(path)


def _load_file(path) -> Motion:
    try:
        stat = path.stat()
    except OSError as error:
        raise bvh.BVHError(path, None, f"cannot open: {error.strerror or error}") from None
    return _load_motion(str(path), stat.st_mtime_ns, stat.st_size)


class _Motions:
    """The project's motion clips, by clip id: their files as read (`file`), and on the character."""

    def __init__(self, project, character: Character | None = None):
        self.project, self.character = project, character

    def file(self, clip_id: str) -> Motion:
        return _load_file(self.project.motion_path(clip_id))

    def __call__(self, clip_id: str) -> Motion:
        """The clip's motion on the character's skeleton (fitting.py); ModelError naming the clip
        when it does not fit."""
        try:
            return on_character(self.character, self.file(clip_id), self.project.motion(clip_id).joint_roles)
        except ValueError as error:
            if isinstance(error, bvh.BVHError):
                raise
            raise ModelError(f"motion {clip_id!r}: {error}") from None


def clip_motion(project, clip_id: str, character: Character) -> Motion:
    """Clip `clip_id`'s motion on `character`'s skeleton: its file's, mapped by roles where it is
    another skeleton. Raises BVHError for a bad file, ModelError for one that does not fit."""
    return _Motions(project, character)(clip_id)


def make_character(project, motion: Motion) -> Character:
    """The character the skeleton of `motion` makes with the project's joint-role overrides and scale
    ("auto": estimated from its proportions), its frames the reference of its rig. Raises RoleError
    when its roles are not found."""
    spec = project.character
    return _character(motion, tuple(sorted(spec.joint_roles.items())), spec.scale)


@lru_cache(maxsize=16)
def _character(motion: Motion, joint_roles: tuple[tuple[str, str], ...], scale: str | float) -> Character:
    """One Character per file version, overrides and scale (the motions mapped onto it are kept with it)."""
    roles = detect_roles(motion.skeleton, dict(joint_roles) or None)
    units = estimate_scale(motion.skeleton, roles, None if scale == "auto" else scale)
    return Character(motion.skeleton, roles, units.metres_per_unit, motion)


def project_character(project) -> Character | None:
    """The project's character: its skeleton file's, else its first motion's; None with neither.
    Raises ModelError when its roles cannot be found, BVHError for a bad file."""
    spec = project.character
    if spec.skeleton is not None:
        motion = _load_file(project.path(spec.skeleton))
    elif project.motions:
        present = [clip.id for clip in project.motions if is_file(project.motion_path(clip.id))]
        motion = _Motions(project).file((present or [project.motions[0].id])[0])
    else:
        return None
    try:
        return make_character(project, motion)
    except RoleError as error:
        raise ModelError(f"character: {error}") from None


def _local(character: Character, motion: Motion, clip, frames: np.ndarray, start: int):
    """The clip's frames in the local frame that starts at `start`: positions, world, local."""
    orientation = None if clip.orientation == "auto" else float(clip.orientation)
    frame = local_frame(character, motion, start, clip.base_foot, orientation)
    positions, world, local = character.transforms(motion, frames)
    return (*frame.to_local(positions, world), local)


def motion_of(project, character: Character, clip_id: str) -> Motion:
    """The clip's whole file on the character's skeleton, as the build reads it."""
    return _Motions(project, character)(clip_id)


def example_frames(project, character: Character, clip_id: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """An action example's trimmed frames as the build reads them, in its local frame: positions
    (T, J, 3) metres, world and local rotations (T, J, 3, 3); and its frame time (s)."""
    clip, motion = project.motion(clip_id), motion_of(project, character, clip_id)
    return (*_local(character, motion, clip, np.arange(*clip.trim), clip.trim[0]), motion.frame_time)


def input_key(examples: list[np.ndarray], count: int, overrides: Mapping[str, int]) -> str:
    """A digest of what a model is built from: its examples' feature vectors, its component count
    and its manual DOFs."""
    digest = hashlib.sha1(repr((count, sorted(overrides.items()))).encode())
    for f in examples:
        digest.update(np.ascontiguousarray(f).tobytes())
    return digest.hexdigest()


def build_project(project, progress: Callable[[float, str], None] | None = None,
                  anchors: Mapping[str, Anchor] | None = None,
                  earlier: Mapping[str, Anchor] | None = None) -> BuiltProject:
    """Build every model of `project`; a model that cannot be built raises ModelError naming it.
    An action model with a motion file not found is left out, and the pose model built without its
    poses from such files; `BuiltProject.skipped` says which and why.

    The reference rotations of the feature space are fitted to the pose model's examples alone, so
    an edit of an action model or a trim never moves the pose model, nor one action model another.
    `anchors` (`BuiltProject.anchors` of the previous build; else the project's saved controls
    file, controls_file.py) keep each continuing component's orientation, hand DOF and sign.
    `earlier` (Anchor.key -> Anchor, of this session's builds) wins where a model's inputs are
    those of an earlier build: undoing an edit gives back the very model it had."""
    report = progress or (lambda fraction, message: None)
    if anchors is None:
        anchors = read_anchors(project.folder) if project.folder is not None else {}
    earlier = earlier or {}

    def anchor(name: str, key: str) -> Anchor | None:
        return earlier.get(key) or anchors.get(name)

    report(0.0, "loading the character")
    character = project_character(project)
    if character is None:
        raise ModelError("the project has no skeleton and no motions")
    motions = _Motions(project, character)
    missing = set(missing_motions(project))
    skipped = _skipped(project, missing)
    frame_times = []
    for i, clip in enumerate(project.motions):
        if clip.id in missing:
            continue
        report(0.2 * i / len(project.motions), f"reading motion {clip.id!r}")
        motion = motions(clip.id)  # on the character's skeleton, or ModelError naming the clip
        check_trim(clip, motion.num_frames, f"motions[{i}].trim")  # the file may have changed since loading
        frame_times.append(motion.frame_time)

    pose_samples = []
    for example in project.pose_model.examples:
        if example.motion in missing:
            continue
        clip = project.motion(example.motion)
        pose_samples.append(_local(character, motions(clip.id), clip, np.array([example.frame]), example.frame))
    action_samples = {}
    specs = [spec for spec in project.action_models if spec.name not in skipped]
    for spec in specs:
        clips = [project.motion(i) for i in spec.examples]
        action_samples[spec.name] = [(clip, example_frames(project, character, clip.id)) for clip in clips]
    if len(pose_samples) < 2:
        raise ModelError(f"pose model: needs at least 2 example poses, has {len(pose_samples)}")

    report(0.2, "fitting the feature space")
    pose_positions, pose_world, pose_local = (np.concatenate(x) for x in zip(*pose_samples))
    features = FeatureSpace(character, pose_positions, pose_world, pose_local)

    report(0.3, "building the pose model")
    pose_features = features.encode(pose_positions, pose_world, pose_local)
    spec = project.pose_model
    keys = {POSE_ANCHOR: input_key([pose_features], spec.k, spec.assignment)}
    pose = build_pose_model(features, pose_features, spec.k, spec.assignment, anchor(POSE_ANCHOR, keys[POSE_ANCHOR]))
    round_trip = {"pose model": _round_trip_mm(features, pose_features, pose_positions)}

    actions = []
    for i, spec in enumerate(specs):
        report(0.4 + 0.6 * i / max(1, len(specs)), f"building action model {spec.name!r}")
        examples, errors = [], []
        for clip, (p, w, lrot, frame_time) in action_samples[spec.name]:
            if clip.key_frame is None:
                raise ModelError(f"action model {spec.name!r}: motion {clip.id!r} has no key-pose frame")
            f = features.unwrap(features.encode(p, w, lrot))
            errors.append(_round_trip_mm(features, f, p))
            examples.append(ActionExample(
                f, clip.key_frame - clip.trim[0], frame_time,
                _ground(p[0, features.pelvis]), _ground(p[-1, features.pelvis]),
                _turn(facing_yaw(character, p[0]), facing_yaw(character, p[-1])),
                detect_contacts(p[:, features.contact_joints], frame_time, features.floor),
            ))
        key = input_key([e.features for e in examples] + [np.array([e.key for e in examples])], spec.components,
                        spec.assignment)
        keys[spec.name] = key
        actions.append(build_action_model(
            spec.name, features, examples, spec.components, spec.no_return, spec.moves_body, spec.assignment,
            anchor(spec.name, key)))
        round_trip[spec.name] = max(errors)

    radii = [None if spec.radius == "auto" else float(spec.radius) for spec in specs]
    selection = SelectionSpace(np.array([spec.position for spec in specs], dtype=float).reshape(-1, 2),
                               radii, project.performance.selection_basis)
    perf = project.performance
    settings = ControllerSettings(perf.execution_speed, perf.transition_in, perf.transition_out)
    input_settings = InputSettings(filter_window_ms=perf.filter_window_ms, finger_dead_zone=perf.dead_zone)
    calibration = Calibration.from_dict(perf.calibration)
    report(1.0, "built")
    return BuiltProject(character, features, pose, tuple(actions), selection, settings, input_settings,
                        calibration, pose_features, round_trip, capture_fps(frame_times), keys, skipped)


def _skipped(project, missing: set[str]) -> dict[str, str]:
    """What a build leaves out for the motions in ``missing``: model (or "pose model") -> why."""
    def files(ids) -> str:
        """'file not found: a.bvh (m1, m2); b.bvh (m3)', by file."""
        by_path: dict[str, list[str]] = {}
        for i in dict.fromkeys(ids):
            by_path.setdefault(project.motion(i).path, []).append(i)
        return "file not found: " + "; ".join(f"{path} ({', '.join(ids)})" for path, ids in by_path.items())

    skipped = {spec.name: f"not built: {files(m for m in spec.examples if m in missing)}"
               for spec in project.action_models if missing & set(spec.examples)}
    poses = [e.motion for e in project.pose_model.examples if e.motion in missing]
    if poses:
        skipped[POSE_ANCHOR] = (f"built without {len(poses)} of its {len(project.pose_model.examples)} example "
                                f"poses: {files(poses)}")
    return skipped


def capture_fps(frame_times: list[float]) -> float:
    """The frames per second of the median frame time, to 0.01 (a BVH's 0.0333333 is 30), 30 without any."""
    return round(1.0 / float(np.median(frame_times)), 2) if frame_times else 30.0


def _ground(p: np.ndarray) -> np.ndarray:
    return np.array([p[0], 0.0, p[2]])


def _turn(start: float, end: float) -> float:
    return float(np.angle(np.exp(1j * (end - start))))


def _round_trip_mm(features: FeatureSpace, f: np.ndarray, positions: np.ndarray) -> float:
    """Max joint error in mm of decode(encode(frame)) over the frames, on the joints the features carry:
    the pelvis, legs and upper body and the joints hanging from them (a finger's base on the hand).
    Not above the pelvis, nor below a joint they leave at rest (a finger's further joints: CMU 01_01's
    fingers turn by 31° on average, 22 mm at their tips that no model plays)."""
    parents = features.character.skeleton.parents
    carried = set(features.joints) | {j for leg in features.legs.values() for j in leg} | {features.pelvis}
    body = [j for j in range(positions.shape[1]) if j not in features.ancestors
            and (j == features.pelvis or parents[j] in carried)]
    decoded = features.decode(f).global_positions
    return float(1000 * np.linalg.norm(decoded[:, body] - positions[:, body], axis=-1).max())
