"""The parts of a project document as plain dataclasses; field names are the keys of project.json.

Each serialised field carries its checker (values.py) in its metadata, so one generic `parse` reads
every part from its JSON object, with field paths in the errors, and `to_dict` writes it back.
"""
from __future__ import annotations

from dataclasses import MISSING, dataclass, field, fields, is_dataclass
from typing import Any

from . import values
from .errors import ProjectError
from .values import ACTION_DOFS, POSE_DOFS, SELECTION_BASES, Checker, sub


def checked(check: Checker, omit_empty: bool = False, **options: Any) -> Any:
    """A dataclass field that is read from and written to project.json through ``check``;
    ``omit_empty``: not written while empty (files without it stay readable by older studios)."""
    return field(metadata={"check": check, "omit_empty": omit_empty}, **options)


def part(cls: type) -> Checker:
    """The checker that reads a nested part of type ``cls``."""
    return lambda value, at: parse(cls, value, at)


@dataclass
class Character:
    """The performed character: its skeleton file, its scale and joint-role overrides."""

    skeleton: str | None = checked(values.any_of(values.null, values.relative_path), default=None)
    """BVH file giving the skeleton, relative to the project folder; None until chosen."""
    scale: str | float = checked(values.scale, default="auto")
    """"auto" (estimated from the skeleton), a unit of `studio.motion.units.KNOWN_UNITS`, or metres per file unit."""
    joint_roles: dict[str, str] = checked(values.joint_roles, default_factory=dict)
    """Role (`studio.motion.roles.ROLES`) -> joint name, overriding the automatic role finder."""


@dataclass
class MotionClip:
    """One example motion: a trimmed BVH file with its author's marks (METHOD.md §1)."""

    id: str = checked(values.name)
    path: str = checked(values.relative_path)
    """BVH file relative to the project folder."""
    trim: tuple[int, int] = checked(values.trim)
    """Used frames [start, stop), 0-based rows of the MOTION block."""
    key_frame: int | None = checked(values.any_of(values.null, values.frame), default=None)
    """Frame of the primary key pose, inside `trim`; required once an action model uses the clip."""
    base_foot: str = checked(values.choice("left", "right"), default="left")
    orientation: str | float = checked(values.orientation, default="auto")
    """"auto" or the body's facing yaw in degrees (0 = +Z, positive toward +X)."""
    label: str = checked(values.text, default="")
    notes: str = checked(values.text, default="")
    joint_roles: dict[str, str] = checked(values.joint_roles, omit_empty=True, default_factory=dict)
    """Role (`studio.motion.roles.ROLES`) -> joint name in this file, overriding the automatic role
    finder where the file's skeleton is not the character's (project/fitting.py)."""


@dataclass(frozen=True)
class PoseExample:
    """One example standing pose: a frame of a motion clip, inside its trim."""

    motion: str = checked(values.name)
    frame: int = checked(values.frame)


@dataclass
class PoseModelSpec:
    """What the pose control model is built from (METHOD.md §4, §5)."""

    examples: list[PoseExample] = checked(values.list_of(part(PoseExample)), default_factory=list)
    k: int = checked(values.integer(1, 8), default=6)
    """Number of principal components kept."""
    assignment: dict[str, int] = checked(values.mapping(values.integer(0), POSE_DOFS), default_factory=dict)
    """Hand DOF (`values.POSE_DOFS`) -> component index in [0, k), overriding Eq. 4."""


@dataclass
class ActionModelSpec:
    """What one action control model is built from, and where it sits in the selection space (§6, §7)."""

    name: str = checked(values.name)
    examples: tuple[str, ...] = checked(values.list_of(values.name, 2, 5, into=tuple))
    """Ids of the 2-5 example motion clips."""
    no_return: float = checked(values.number(0, 1), default=0.5)
    """Time of no return, in normalised action time."""
    moves_body: bool = checked(values.flag, default=False)
    """True for walk/turn/step/dash/run: completing the action moves the character's coordinates."""
    position: tuple[float, float] = checked(values.position, default=(0.0, 0.0))
    """s_k in the selection space [-1, 1]^2."""
    radius: str | float = checked(values.radius, default="auto")
    """r_k, or "auto" (from the distance to the nearest neighbours)."""
    components: int = checked(values.integer(1, 5), default=3)
    """n', the number of controllable key-pose components."""
    assignment: dict[str, int] = checked(values.mapping(values.integer(0), ACTION_DOFS), default_factory=dict)
    """Hand DOF (`values.ACTION_DOFS`) -> component index in [0, components)."""


@dataclass
class PerformanceSettings:
    """Run-time settings of the performance, plus the records later work keeps (calibration, takes)."""

    filter_window_ms: float = checked(values.number(0), default=50.0)
    """Moving-average window of the input filter, in milliseconds (0 = no filter)."""
    dead_zone: float = checked(values.number(0, 1, high_open=True), default=0.1)
    execution_speed: float = checked(values.number(0, low_open=True), default=1.0)
    """Bound on the rate of action time, in normalised time per second."""
    transition_in: float = checked(values.number(0), default=0.2)
    """Seconds of blending from pose control into an action."""
    transition_out: float = checked(values.number(0), default=0.2)
    selection_basis: str = checked(values.choice(*SELECTION_BASES), default="gaussian")
    calibration: dict[str, Any] = checked(values.calibration, default_factory=dict)
    """Record of the calibration step: what `Calibration.to_dict` writes (a part left out takes its default)."""
    takes: list[dict[str, Any]] = checked(values.list_of(values.take), default_factory=list)
    """Recorded takes: {"file", "created", "notes", ...}."""


def _specs(cls: type) -> dict[str, Any]:
    return {f.name: f for f in fields(cls) if "check" in f.metadata}


def parse(cls: type, value: Any, at: str) -> Any:
    """Read a part of type ``cls`` from its JSON object; unknown and missing fields are errors."""
    if not isinstance(value, dict):
        values.fail(at, "an object", value)
    specs = _specs(cls)
    for key in value:
        if key not in specs:
            raise ProjectError(f"unknown field, expected one of {', '.join(sorted(specs))}", field=sub(at, key))
    kwargs = {}
    for name, spec in specs.items():
        if name in value:
            kwargs[name] = spec.metadata["check"](value[name], sub(at, name))
        elif spec.default is MISSING and spec.default_factory is MISSING:
            raise ProjectError("missing (required)", field=sub(at, name))
    return cls(**kwargs)


def check_field(cls: type, name: str, value: Any, at: str) -> Any:
    """``value`` checked and in stored form for field ``name`` of ``cls``."""
    return _specs(cls)[name].metadata["check"](value, at)


def to_dict(obj: Any) -> dict[str, Any]:
    """The JSON object of a part: a deep copy, tuples as lists."""
    return {name: _plain(getattr(obj, name)) for name, spec in _specs(type(obj)).items()
            if getattr(obj, name) or not spec.metadata["omit_empty"]}


def _plain(value: Any) -> Any:
    if is_dataclass(value):
        return to_dict(value)
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value
