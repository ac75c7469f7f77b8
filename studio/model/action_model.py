"""The action control model: PCA over primary key poses, example blending (METHOD §6, Eq. 5–8)."""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from .assignment import ACTION_DOFS, VISIBLE_M, Assignment, assign, com_shifts, largest_joint_shifts
from .continuity import Anchor, continue_from
from .features import FeatureSpace, Pose
from .pca import PCA, ModelError, fit_pca
from .pose_model import com_of_features


@dataclass(frozen=True, eq=False)
class ActionExample:
    """One example motion of an action, encoded in its own local frame.

    features: (T, D) feature vectors of the trimmed frames; key: index of the primary key pose
    in them; frame_time: seconds per frame; start/end: (3,) the body's ground position (the
    pelvis projected) at the first and last frame, and turn: the heading change over it (rad);
    contacts: (T, 4) which heels and toes are planted (model.contacts.CONTACT_POINTS).
    """

    features: np.ndarray
    key: int
    frame_time: float
    start: np.ndarray
    end: np.ndarray
    turn: float
    contacts: np.ndarray

    @property
    def duration(self) -> float:
        return (len(self.features) - 1) * self.frame_time


def warp(t: np.ndarray | float, t_key: float, key, frames) -> np.ndarray:
    """Piecewise-linear time normalisation: normalised t in [0, 1] -> fractional frame index,
    with 0 -> 0, t_key -> key, 1 -> frames − 1 (METHOD §6 [ours]); key and frames are ints, or
    arrays (m,) of m examples' against times (..., 1)."""
    t = np.minimum(np.maximum(np.asarray(t, dtype=float), 0.0), 1.0)
    before = t / t_key * key if t_key > 0 else np.zeros_like(t)
    after = key + (t - t_key) / (1.0 - t_key) * (frames - 1 - key) if t_key < 1 else np.full_like(t, key)
    return np.where(t <= t_key, before, after)


def _sample(rows: np.ndarray, starts: np.ndarray, lengths: np.ndarray, index: np.ndarray) -> np.ndarray:
    """Linear interpolation of m sequences laid end to end in rows (ΣT, C), sequence i from
    starts[i] for lengths[i] rows, at fractional indices (..., m) into each -> (..., m, C)."""
    last = lengths - 1
    lo = np.minimum(np.maximum(np.floor(index).astype(int), 0), last)
    hi = np.minimum(lo + 1, last)
    a = (index - lo)[..., None]
    return (1 - a) * rows[starts + lo] + a * rows[starts + hi]


def _frames_at(t: float, t_key: float, x: list, spans: list) -> tuple[list[int], list[float]]:
    """One time t of `warp` and `_sample` on floats: the rows (2m) of each example's two frames
    about its warped index and their weights x_i (1 − a), x_i a, so that Σ_i x_i f_i(t) is one
    weighted sum of gathered rows. spans: per example (first row, length, key frame)."""
    t = min(max(t, 0.0), 1.0)
    rows, weights = [], []
    for x_i, (start, length, key) in zip(x, spans):
        if t <= t_key:
            index = t / t_key * key if t_key > 0 else 0.0
        else:
            index = key + (t - t_key) / (1.0 - t_key) * (length - 1 - key) if t_key < 1 else float(key)
        lo = min(max(math.floor(index), 0), length - 1)
        a = index - lo
        rows += [start + lo, start + min(lo + 1, length - 1)]
        weights += [x_i * (1.0 - a), x_i * a]
    return rows, weights


@dataclass(frozen=True, eq=False)
class ActionModel:
    """φ (n',) in [-1, 1] shapes the key pose; t in [0, 1] is the action's normalised time.

    `blend_matrix` is the pseudo-inverse of [W; 1ᵀ] ((n'+1) × m), computed once, so that
    x = A⁺ [w; 1] are affine example weights (they sum to 1; METHOD §6 [ours]). `top_speed`: the
    fastest any joint of its examples moves (m/s), the measure of how fast a blend into or out of
    it may move one."""

    name: str
    features: FeatureSpace
    examples: tuple[ActionExample, ...]
    t_key: float
    pca: PCA
    blend_matrix: np.ndarray
    shifts: np.ndarray
    assignment: Assignment
    no_return: float
    moves_body: bool
    top_speed: float
    continuity: np.ndarray | None = None  # (n',) |cos| with the previous build's components (continuity.py)
    carried: bool = False  # it differs from a build without that anchor
    durations: dict[tuple[int, ...], float] = field(default_factory=dict, init=False, repr=False)
    """`duration`'s values worked out so far, by φ cell."""

    @property
    def n_phi(self) -> int:
        return self.pca.k

    @cached_property
    def phi_reach(self) -> np.ndarray:
        """(n',) how far the farthest joint of the action pose moves per unit of each φ component,
        from φ = 0 to ±1 at PHI_REACH_SAMPLES times (metres): what a small change of φ moves at
        most, so that the controller checks the poses of a larger one only."""
        times = np.linspace(0.0, 1.0, PHI_REACH_SAMPLES)
        corners = np.vstack([np.zeros(self.n_phi), np.eye(self.n_phi), -np.eye(self.n_phi)])
        poses = np.concatenate([self.feature_at(phi, times) for phi in corners])
        positions = self.features.decode(poses).global_positions.reshape(len(corners), len(times), -1, 3)
        body = [j for j in range(positions.shape[2]) if j not in self.features.ancestors]
        moved = np.linalg.norm(positions[1:, :, body] - positions[:1, :, body], axis=-1).max(axis=(1, 2))
        return np.maximum(moved[: self.n_phi], moved[self.n_phi:])

    @property
    def idle_dofs(self) -> tuple[str, ...]:
        """The left fingers that drive no component: they do nothing (METHOD §6)."""
        return tuple(d for d in ACTION_DOFS if d not in self.assignment.component)

    def fingers_statement(self) -> str:
        """'3 examples span 2 components (of the 3 asked for): ' and the fingers_effect()."""
        k = self.n_phi
        text = f"{len(self.examples)} examples span {k} component{'s' if k != 1 else ''}"
        if self.pca.dropped:
            text += f" (of the {k + self.pca.dropped} asked for)"
        return f"{text}: {self.fingers_effect()}"

    def fingers_effect(self) -> str:
        """Which left fingers do nothing ('the left ring finger does nothing', else 'each finger
        shapes the key pose'), then those that move no joint of the key pose VISIBLE_M or more
        ('; the ring moves it 4.3 cm at most')."""
        idle = self.idle_dofs
        if not idle:
            text = "each finger shapes the key pose"
        else:
            text = f"the left {_listed(tuple(d.split('_')[1] for d in idle))} finger" \
                   f"{'s do' if len(idle) > 1 else ' does'} nothing"
        shifts = dict(zip(map(self.assignment.dof_of, range(self.n_phi)), self.joint_shifts()))
        faint = [(d.split("_")[1], f"{100 * shifts[d]:.1f}") for d in ACTION_DOFS if shifts.get(d, VISIBLE_M) < VISIBLE_M]
        if not faint:
            return text
        fingers, cms = zip(*faint)
        return text + f"; the {_listed(fingers)} move{'s' if len(faint) == 1 else ''} it {_listed(cms)} cm at most"

    def joint_shifts(self) -> np.ndarray:
        """(n',) how far the key pose's farthest-moving joint goes between φ_j = -1 and +1 (m)."""
        return largest_joint_shifts(self.n_phi, lambda phi: self.key_pose(phi).global_positions)

    @property
    def example_weights(self) -> np.ndarray:
        """(m, n') each example's key-pose PC weights w_i."""
        keys = np.stack([e.features[e.key] for e in self.examples])
        return self.pca.project(keys)

    def phi_of_weights(self, w: np.ndarray) -> np.ndarray:
        """The φ that Eq. 3 maps to weights w (its inverse)."""
        w = np.asarray(w, dtype=float)
        return np.where(w >= 0, w / np.where(self.pca.w_max > 0, self.pca.w_max, 1.0),
                        -w / np.where(self.pca.w_min < 0, self.pca.w_min, -1.0))

    def blend(self, phi: np.ndarray) -> np.ndarray:
        """Eq. 6–8 (affine): φ (n',) -> example weights x (m,), x = A⁺ [w; 1]."""
        w = self.pca.weights(np.asarray(phi, dtype=float)[: self.n_phi])
        return self.blend_matrix[:, :-1] @ w + self.blend_matrix[:, -1]

    @cached_property
    def _timeline(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The examples' frames end to end, (ΣT, D + 4) features then contacts, with each one's
        first row, length and key frame (m,): every example sampled in one gather."""
        lengths = np.array([len(e.features) for e in self.examples])
        rows = np.concatenate([np.hstack([e.features, e.contacts.astype(float)]) for e in self.examples])
        return rows, np.cumsum(lengths) - lengths, lengths, np.array([e.key for e in self.examples])

    @cached_property
    def _spans(self) -> list[tuple[int, int, int]]:
        """Per example (first row, length, key frame) of _timeline, as ints."""
        _, starts, lengths, keys = self._timeline
        return list(zip(starts.tolist(), lengths.tolist(), keys.tolist()))

    def at(self, phi: np.ndarray, t) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 5 at normalised time t (a float or (...,)): the pose f(t) = Σ_i x_i f_i(t) (..., D)
        and the contacts Σ_i x_i c_i(t) (..., 4) (c_i in {0, 1}; a point is planted where this
        is at least 1/2), the examples' frames blended alike."""
        rows, starts, lengths, keys = self._timeline
        x = self.blend(phi)
        if np.ndim(t) == 0:  # one time (a performance step): the frames picked on floats, one gather
            picked, weights = _frames_at(float(t), self.t_key, x.tolist(), self._spans)
            blended = np.array(weights) @ rows[picked]
        else:
            index = warp(np.asarray(t, dtype=float)[..., None], self.t_key, keys, lengths)  # (..., m)
            blended = x @ _sample(rows, starts, lengths, index)
        return blended[..., :-4], blended[..., -4:]

    def feature_at(self, phi: np.ndarray, t) -> np.ndarray:
        """Eq. 5: f(t) = Σ_i x_i f_i(t), (D,) (or (..., D) for times (...,))."""
        return self.at(phi, t)[0]

    def contacts_at(self, phi: np.ndarray, t) -> np.ndarray:
        """(4,) the examples' contacts at normalised time t, blended as Eq. 5 blends their poses."""
        return self.at(phi, t)[1]

    def pose_at(self, phi: np.ndarray, t: float, position=(0.0, 0.0, 0.0), yaw: float = 0.0) -> Pose:
        return self.features.decode(self.feature_at(phi, t), position, yaw)

    def key_pose(self, phi: np.ndarray, position=(0.0, 0.0, 0.0), yaw: float = 0.0) -> Pose:
        """The shaped primary key pose (shown as the red stick figure)."""
        return self.pose_at(phi, self.t_key, position, yaw)

    def duration(self, phi: np.ndarray) -> float:
        """Seconds the blended action lasts at its recorded speed [ours]: the blend of its
        examples' durations (Σ_i x_i d_i), no shorter than the shortest of them, and long enough
        that no joint moves faster than the examples' fastest (`top_speed`: a φ that extrapolates
        swings a limb further, so in no less time). Worked out once per φ to DURATION_STEP (the
        first time a few ms: runtime.warming does it ahead of a live step)."""
        cell = self._duration_cell(phi)
        known = self.durations.get(cell)
        if known is None:
            known = self.durations[cell] = _duration(self, cell)
        return known

    def knows_duration(self, phi: np.ndarray) -> bool:
        """Whether `duration(phi)` is already worked out (and so costs nothing)."""
        return self._duration_cell(phi) in self.durations

    def _duration_cell(self, phi: np.ndarray) -> tuple[int, ...]:
        return tuple(round(v / DURATION_STEP) for v in np.asarray(phi, dtype=float)[: self.n_phi].tolist())

    def recorded_duration(self, phi: np.ndarray) -> float:
        """Σ_i x_i d_i, within the examples' shortest and longest durations."""
        durations = [e.duration for e in self.examples]
        return float(np.clip(np.dot(self.blend(phi), durations), min(durations), max(durations)))

    def displacement(self, phi: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
        """Blended (start (3,), end (3,), turn) of the body over the action, in its local frame."""
        x = self.blend(phi)
        start = sum(x_i * e.start for x_i, e in zip(x, self.examples))
        end = sum(x_i * e.end for x_i, e in zip(x, self.examples))
        return start, end, float(np.dot(x, [e.turn for e in self.examples]))


def _listed(words: tuple[str, ...]) -> str:
    """'a', 'a and b', 'a, b and c'."""
    return " and ".join([", ".join(words[:-1]), words[-1]]) if len(words) > 1 else words[0]


DURATION_STEP = 0.05
PHI_REACH_SAMPLES = 33


def _duration(model: ActionModel, cell: tuple[int, ...]) -> float:
    """ActionModel.duration at φ = cell · DURATION_STEP: its recorded duration, stretched so that
    the fastest joint (sampled at three times the examples' densest frame rate) moves at most top_speed."""
    phi = np.array(cell, dtype=float) * DURATION_STEP
    recorded = model.recorded_duration(phi)
    samples = 3 * max(len(e.features) for e in model.examples)  # finer than any example: the peak is not missed
    positions = model.features.decode(model.feature_at(phi, np.linspace(0.0, 1.0, samples))).global_positions
    body = [j for j in range(positions.shape[1]) if j not in model.features.ancestors]
    per_unit_time = np.linalg.norm(np.diff(positions[:, body], axis=0), axis=-1).max() * (samples - 1)
    return max(recorded, per_unit_time / model.top_speed)


def build_action_model(
    name: str, features: FeatureSpace, examples: list[ActionExample], n_phi: int = 3,
    no_return: float = 0.5, moves_body: bool = False, overrides: Mapping[str, int] | None = None,
    anchor: Anchor | None = None,
) -> ActionModel:
    """PCA over the examples' key poses, Eq. 4 finger assignment, the affine blend matrix; with
    the previous build's `anchor`, continuing components keep their orientation and finger."""
    if len(examples) < 2:
        raise ModelError(f"action model {name!r}: needs at least 2 examples, has {len(examples)}")
    for i, e in enumerate(examples):
        if not 0 <= e.key < len(e.features) or len(e.features) < 2:
            raise ModelError(f"action model {name!r}: example {i} has its key pose outside its frames")
    t_key = float(np.mean([e.key / (len(e.features) - 1) for e in examples]))
    t_key = min(max(t_key, 1e-3), 1 - 1e-3)
    keys = np.stack([e.features[e.key] for e in examples])
    pca, kept = continue_from(fit_pca(keys, n_phi, f"action model {name!r}"), anchor)
    weights = pca.project(keys)
    augmented = np.vstack([weights.T, np.ones(len(examples))])
    shifts = com_shifts(pca, com_of_features(features))
    assignment = assign(shifts, (), ACTION_DOFS, overrides, kept.kept)
    fresh = assign(shifts * kept.flips[:, None], (), ACTION_DOFS, overrides)
    return ActionModel(
        name, features, tuple(examples), t_key, pca, np.linalg.pinv(augmented), shifts,
        assignment, float(no_return), moves_body, top_speed(features, examples), kept.cos,
        kept.differs(assignment, fresh),
    )


def top_speed(features: FeatureSpace, examples: list[ActionExample]) -> float:
    """The fastest joint speed (m/s) of the decoded examples, the joints above the pelvis aside."""
    body = [j for j in range(features.character.skeleton.num_joints) if j not in features.ancestors]
    speeds = [np.linalg.norm(np.diff(features.decode(e.features).global_positions[:, body], axis=0), axis=-1).max()
              / e.frame_time for e in examples]
    return float(max(speeds))
