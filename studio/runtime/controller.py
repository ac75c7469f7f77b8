"""The performance controller: controls in, one pose out per step, deterministic (METHOD §6–7).

Idle, the pose model follows θ. An action starts when the left hand's push t passes 0 (or on an
`execute` trigger, which then plays it through); its normalised time τ moves toward the target
t at a bounded rate, forward or back, and going back to 0 before the time of no return aborts it.
Past the time of no return it plays to its end by itself. At its start the pose-control pose
blends into the action over `transition_in` seconds, and at its end the action's last pose
blends back out over `transition_out`; an action started during that blend-out blends in from
it. Each model's poses are in their own examples' frames (a jab's origin is its right foot, a
walk's its left), so an action is played shifted on the ground to start where the body stands:
its blended start pelvis onto the pose-control pelvis. When an action that moves the body ends, the
character's coordinates advance so that the pose-control pelvis lands on the action's end pelvis,
turned by the blend's turn, and the next pose starts where the last one ended. Selection is held
while an action executes, so a model change waits for its end. A project without action models
performs its pose model alone.
"""
from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

import numpy as np

from studio.model.action_model import ActionModel
from studio.model.character import yaw_matrix
from studio.model.features import Pose
from studio.model.pose_model import PoseModel
from studio.model.selection import Selector, SelectionSpace

from .blend_limit import limited_progress
from .controls import Controls
from .foot_lock import FootLock


MAX_STEP = 3600.0  # seconds: longer than any action or blend, so a longer dt plays the same


def _seconds(dt) -> float:
    """dt as a step length in [0, MAX_STEP]; NaN, negative or -inf is no time, +inf is MAX_STEP."""
    dt = float(dt)
    return min(dt, MAX_STEP) if dt > 0 else 0.0


class ActionState(str, Enum):
    IDLE = "idle"
    EXECUTING = "executing"
    PAST_NO_RETURN = "past no-return"
    TRANSITION = "transition"


@dataclass(frozen=True)
class ControllerSettings:
    """execution_speed: multiple of an action's recorded speed that bounds how fast τ moves;
    transition_in / transition_out: blend durations in seconds."""

    execution_speed: float = 1.0
    transition_in: float = 0.2
    transition_out: float = 0.2


@dataclass(frozen=True, eq=False)
class CharacterPose:
    """One step's output: the pose, the feature vector it was decoded from, and the controller's
    state; contacts (4,): the heels and toes planted (model.contacts.CONTACT_POINTS)."""

    pose: Pose
    feature: np.ndarray
    state: ActionState
    action: str | None
    selected: str | None  # None in a project without action models
    t: float
    blend: float
    position: np.ndarray
    yaw: float
    contacts: np.ndarray

    @property
    def global_positions(self) -> np.ndarray:
        return self.pose.global_positions


def _ground(p: np.ndarray) -> np.ndarray:
    return np.array([p[0], 0.0, p[2]])


def _fit(values: np.ndarray, n: int) -> np.ndarray:
    out = np.zeros(n)
    out[: min(n, len(values))] = values[:n]
    return out


SPEED_LIMIT = 1.0
"""A transition into or out of an action lasts its setting, or longer where that would move a
joint faster than this multiple of the action's top speed (blend_limit.limited_progress); a foot
released by the foot lock keeps under it too."""
IDLE_SPEED_LIMIT = 1.0
"""m/s: the speed limit of the feet (foot_lock) before any action has played."""
FREE_SHARE = 0.2
"""A change of an action's φ that moves no joint (ActionModel.phi_reach) by more than this share
of the speed limit's step is taken as asked: the takes' target allows 1.2x the examples' speed."""


class Controller:
    """`step(controls, dt) -> CharacterPose`; the same inputs always give the same poses."""

    def __init__(self, pose: PoseModel, actions: list[ActionModel], selection: SelectionSpace,
                 settings: ControllerSettings = ControllerSettings()):
        if len(actions) != len(selection):
            raise ValueError(f"{len(actions)} action models but {len(selection)} selection points")
        self.pose_model, self.actions, self.selection, self.settings = pose, actions, selection, settings
        self.feet = FootLock(pose.features)
        self.body = [j for j in range(pose.features.character.skeleton.num_joints) if j not in pose.features.ancestors]
        self.reset()

    def reset(self, position=(0.0, 0.0, 0.0), yaw: float = 0.0) -> None:
        """Back to idle at `position` (metres) facing `yaw` (radians)."""
        self.position, self.yaw = np.array(position, dtype=float), float(yaw)
        self.selector = Selector(self.selection)
        self.state, self.action, self.tau, self.autoplay = ActionState.IDLE, None, 0.0, False
        self.blend = 0.0
        self.source: np.ndarray | None = None
        self.offset = np.zeros(3)  # where the current action is played, on the ground
        self.phi = np.zeros(0)  # the φ the current action plays at (toward the asked one: _shape)
        self.snapshot: np.ndarray | None = None
        self.armed = True
        self.output: np.ndarray | None = None
        self.output_contacts = self.source_contacts = self.snapshot_contacts = np.ones(4)
        self.speed_limit = IDLE_SPEED_LIMIT
        self.shown: np.ndarray | None = None  # (J, 3) the blend's joints last step, while blending
        self.fixed: tuple[np.ndarray, np.ndarray] | None = None  # a blend's fixed end (D,) and its joints (J, 3)
        self.feet.reset()

    @property
    def max_phi(self) -> int:
        """The most φ any action model takes (0 without action models)."""
        return max((a.n_phi for a in self.actions), default=0)

    @property
    def executing(self) -> bool:
        return self.state in (ActionState.EXECUTING, ActionState.PAST_NO_RETURN)

    def select(self, s: np.ndarray) -> ActionModel | None:
        """The action model a step at control point s (2,) uses: Eq. 9, held while executing
        (None without action models)."""
        return self.actions[self.selector.update(s, self.executing)] if self.actions else None

    def step(self, controls: Controls, dt: float) -> CharacterPose:
        controls, dt = Controls.coerce(controls), _seconds(dt)
        selected = self.selector.update(controls.s, self.executing) if self.actions else None
        theta = _fit(controls.theta, self.pose_model.k)
        base, base_contacts = self.pose_model.at(theta)
        features = self.pose_model.features
        trigger = selected is not None and ((controls.t > 0 and self.armed) or controls.execute)
        self.armed = controls.t <= 0
        if trigger and self.state in (ActionState.IDLE, ActionState.TRANSITION):
            self._begin(self.actions[selected], controls, base)
        if self.executing:
            f, contacts = self._advance(controls, dt, base, base_contacts)
        elif self.state is ActionState.TRANSITION:
            self.blend = 1.0 - self._blend_step(1.0 - self.blend, self.settings.transition_out, self.snapshot, base, dt,
                                                fixed=True)
            f = (1 - self.blend) * base + self.blend * self.snapshot
            contacts = (1 - self.blend) * base_contacts + self.blend * self.snapshot_contacts
            if self.blend <= 0.0:
                self.state, self.action = ActionState.IDLE, None
        else:
            f, contacts = base, base_contacts
        self.output, self.output_contacts = f, contacts
        shown = self.feet.apply(f, contacts, self.position, self.yaw, dt, self.speed_limit,
                                may_step=self.state is not ActionState.IDLE)
        pose = features.decode(shown, self.position, self.yaw)
        return CharacterPose(pose, shown, self.state, self.action.name if self.action else None,
                             None if selected is None else self.actions[selected].name, self.tau, self.blend,
                             self.position.copy(), self.yaw, self.feet.planted)

    def next_duration(self) -> tuple[ActionModel, np.ndarray] | None:
        """The action model and φ whose `duration` the next step asks for while an action plays
        (its φ moves toward the fingers' step by step); None when none plays. Warming the φ the
        fingers ask for while idle too worked out 2.4 times as many durations, mostly never used."""
        return (self.action, self.phi) if self.executing else None

    def _begin(self, model: ActionModel, controls: Controls, base: np.ndarray) -> None:
        self.source = None if self.state is ActionState.IDLE else self.output
        self.source_contacts = self.output_contacts
        self.state, self.action, self.tau, self.autoplay = ActionState.EXECUTING, model, 0.0, controls.execute
        self.blend = 0.0
        self.phi = phi = _fit(controls.phi, model.n_phi)
        source = base if self.source is None else self.output
        self.offset = self._offset(model, phi, source)
        self.speed_limit = SPEED_LIMIT * model.top_speed
        self.shown = None

    def _advance(self, controls: Controls, dt: float, base: np.ndarray,
                 base_contacts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        model, last = self.action, self.tau
        rate = self.settings.execution_speed / max(model.duration(self.phi), 1e-3)
        past = self.state is ActionState.PAST_NO_RETURN
        target = 1.0 if (past or self.autoplay) else min(max(controls.t, 0.0), 1.0)
        self.tau = min(max(self.tau + min(max(target - self.tau, -rate * dt), rate * dt), 0.0), 1.0)
        phi = self._shape(model, _fit(controls.phi, model.n_phi), last, dt)
        if self.tau >= model.no_return:
            self.state = ActionState.PAST_NO_RETURN
        action, action_contacts = model.at(phi, self.tau)
        action = model.features.shift(action, self.offset)
        source, source_contacts = (base, base_contacts) if self.source is None else (self.source, self.source_contacts)
        if self.blend < 1.0:
            self.blend = self._blend_step(self.blend, self.settings.transition_in, source, action, dt,
                                          fixed=self.source is not None)
        if self.blend >= 1.0:  # blended in: the action's pose as it is
            f, contacts = action, action_contacts
        else:
            f = (1 - self.blend) * source + self.blend * action
            contacts = (1 - self.blend) * source_contacts + self.blend * action_contacts
        if self.tau >= 1.0 and model.moves_body:
            f = self._advance_coordinates(model, phi, f, base)
        if self.tau >= 1.0 or (self.tau <= 0.0 and target <= 0.0):
            self._end(f, contacts)
        return f, contacts

    def _shape(self, model: ActionModel, asked: np.ndarray, last: float, dt: float) -> np.ndarray:
        """The φ the action plays at after dt: `asked`, or as far toward it from the φ it played at
        as keeps every joint of the action pose (taken linear in φ) within the speed limit of where
        it stood last step (normalised time `last`), as a transition's weight is (blend_limit)."""
        if np.abs(asked - self.phi) @ model.phi_reach <= FREE_SHARE * self.speed_limit * dt:
            self.phi = asked  # it moves no joint by more than FREE_SHARE of the limit: no poses to check
            return asked
        poses = np.stack([model.feature_at(self.phi, last), model.feature_at(self.phi, self.tau),
                          model.feature_at(asked, self.tau)])
        before, now, then = self.pose_model.features.decode(poses).global_positions[:, self.body]
        progress = limited_progress(0.0, 1.0, before, now, then, self.speed_limit * dt)
        self.phi = self.phi + progress * (asked - self.phi)
        return self.phi

    def _end(self, last: np.ndarray, contacts: np.ndarray) -> None:
        """The action is over: blend from the pose it ends on (`last`, as shown) back into pose control."""
        self.state, self.snapshot, self.snapshot_contacts, self.blend = ActionState.TRANSITION, last, contacts, 1.0
        self.shown = None

    def _blend_step(self, progress: float, seconds: float, source: np.ndarray, target: np.ndarray, dt: float,
                    fixed: bool) -> float:
        """A transition's weight (0: source, 1: target poses (D,)) after dt: over `seconds` at
        the most, slower where that would move a joint faster than SPEED_LIMIT allows. fixed: the
        source is the same pose every step of the blend (the snapshot it blends out of, the pose an
        action started from), decoded once."""
        decode = self.pose_model.features.decode
        if not fixed:
            positions = decode(np.stack([source, target])).global_positions[:, self.body]
        else:
            if self.fixed is None or self.fixed[0] is not source:
                self.fixed = source, decode(source).global_positions[self.body]
            positions = np.stack([self.fixed[1], decode(target).global_positions[self.body]])
        previous = positions[0] if self.shown is None else self.shown
        limit = self.speed_limit * dt
        progress = limited_progress(progress, min(1.0, progress + dt / max(seconds, 1e-9)), previous,
                                    positions[0], positions[1], limit)
        self.shown = (1 - progress) * positions[0] + progress * positions[1]
        return progress

    def key_pose(self, model: ActionModel, phi: np.ndarray) -> Pose:
        """`model`'s key pose shaped by φ, where the action would play if it started now (the
        red figure of the performance)."""
        phi = _fit(phi, model.n_phi)
        current = self.output if self.output is not None else self.pose_model.feature(np.zeros(self.pose_model.k))
        shifted = model.features.shift(model.feature_at(phi, model.t_key), self._offset(model, phi, current))
        return model.features.decode(shifted, self.position, self.yaw)

    def _offset(self, model: ActionModel, phi: np.ndarray, current: np.ndarray) -> np.ndarray:
        """Where on the ground to play `model` so that its start pelvis stands on `current`'s."""
        return _ground(self._pelvis(current)) - model.displacement(phi)[0]

    def _pelvis(self, f: np.ndarray) -> np.ndarray:
        return f[self.pose_model.features.layout["pelvis_position"]]

    def _advance_coordinates(self, model: ActionModel, phi: np.ndarray, last: np.ndarray, base: np.ndarray) -> np.ndarray:
        """Move the character so that the pose-control pelvis (of `base`) stands on the action's
        end pelvis, turned by its turn; return `last` (the pose shown at the end) re-expressed there."""
        _, end, turn = model.displacement(phi)
        origin = self.offset + end - yaw_matrix(turn) @ _ground(self._pelvis(base))
        self.position = self.position + yaw_matrix(self.yaw) @ origin
        self.yaw += turn
        return model.features.reframe(last, origin, turn)
