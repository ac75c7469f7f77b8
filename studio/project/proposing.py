"""Proposed marks into the document: accept a motion's proposal, split a take into its proposed
examples, take a model's proposed time of no return. Each is one undoable command, and none
overwrites the artist's own marks: a mark is the artist's once it differs from what import gives
(the whole file, no key pose, the left foot, the automatic orientation; a model's no return 0.5).
The proposals themselves come from `studio.model.proposals` (read the file, `propose`).
"""
from __future__ import annotations

import warnings
from collections.abc import Mapping, Sequence
from dataclasses import replace

from studio.model.character import Character
from studio.model.proposals import ExampleProposal, MotionProposal, model_no_return, propose
from studio.motion import bvh

from . import commands
from .commands import Command, Macro
from .fitting import on_character
from .importing import unique_id
from .parts import ActionModelSpec, MotionClip
from .project import Project
from .references import uses_of

DEFAULT_NO_RETURN = ActionModelSpec.__dataclass_fields__["no_return"].default


def propose_file(path, character: Character, joint_roles: Mapping[str, str] | None = None) -> MotionProposal:
    """Read a motion file and propose its marks for `character` (a file of another skeleton mapped
    onto it by its joint roles, `joint_roles` overriding them); raises BVHError, OSError, ValueError
    for a file that does not fit the character."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bvh.BVHWarning)
        motion = bvh.load(path)
    return propose(character, on_character(character, motion, dict(joint_roles or {})))


LOW_CONFIDENCE = 0.5
"""A proposed mark less sure than this is shown as a guess to check (the trim of a take without a
whole gait cycle, a jump's base foot)."""


def matching_example(proposal: MotionProposal, clip: MotionClip) -> ExampleProposal | None:
    """The proposed example a clip stands for: the one holding its key frame; else, of those lying
    inside its trim (a whole take holds them all), the most confident (`weakest`; the first of
    equals); else the one sharing most frames with its trim. None when the proposal has none."""
    if not proposal.examples:
        return None
    if clip.key_frame is not None:
        for example in proposal.examples:
            start, stop = example.trim.value
            if start <= clip.key_frame < stop:
                return example
    inside = examples_within(proposal, clip)
    if inside:
        return max(inside, key=lambda example: example.weakest[1].confidence)

    def shared(example: ExampleProposal) -> int:
        start, stop = example.trim.value
        return max(0, min(stop, clip.trim[1]) - max(start, clip.trim[0]))

    return max(proposal.examples, key=shared)


def describe_accept(proposal: MotionProposal, clip: MotionClip) -> str:
    """What Accept takes for a clip, in words: which example of how many, and how sure the proposer
    is of it ("example 2 of 13 · confidence 0.50, low: base foot"); "" when it has none."""
    example = matching_example(proposal, clip)
    if example is None:
        return ""
    inside = examples_within(proposal, clip)
    which = (f"example {inside.index(example) + 1} of {len(inside)}" if len(inside) > 1 and example in inside
             else f"example {proposal.examples.index(example) + 1} of {len(proposal.examples)}")
    name, weakest = example.weakest
    low = f", low: {name.replace('_', ' ')}" if weakest.confidence < LOW_CONFIDENCE else ""
    return f"{which} · confidence {weakest.confidence:.2f}{low}"


def unset_marks(clip: MotionClip, frames: int) -> set[str]:
    """The clip's marks still as import left them: "trim" (the whole file), "key_frame", "base_foot",
    "orientation"."""
    unset = {"key_frame"} if clip.key_frame is None else set()
    if tuple(clip.trim) == (0, frames):
        unset.add("trim")
    if clip.base_foot == "left":
        unset.add("base_foot")
    if clip.orientation == "auto":
        unset.add("orientation")
    return unset


def _degrees(example: ExampleProposal) -> float:
    return float(min(max(round(example.orientation.value, 1), -180.0), 180.0))


def accept_command(project: Project, motion_id: str, proposal: MotionProposal) -> Command | None:
    """Set the motion's unset marks to its matching proposed example's, as one step; None when there
    is nothing to set (no example, or every mark is the artist's or already the proposed value)."""
    clip = project.motion(motion_id)
    example = matching_example(proposal, clip)
    if example is None:
        return None
    unset = unset_marks(clip, proposal.frames)
    start, stop = trim = example.trim.value
    steps: list[Command] = []
    kept = [clip.key_frame] if clip.key_frame is not None else []
    kept += [e.frame for e in project.pose_model.examples if e.motion == motion_id]
    if "trim" in unset and trim != tuple(clip.trim) and all(start <= f < stop for f in kept):
        steps.append(commands.set_trim(project, motion_id, start, stop))
    else:
        start, stop = clip.trim
    if "key_frame" in unset and start <= example.key_frame.value < stop:
        steps.append(commands.set_key_frame(project, motion_id, example.key_frame.value))
    if "base_foot" in unset and example.base_foot.value != clip.base_foot:
        steps.append(commands.set_base_foot(project, motion_id, example.base_foot.value))
    if "orientation" in unset:
        steps.append(commands.set_orientation(project, motion_id, _degrees(example)))
    if not steps:
        return None
    return Macro(f"Accept proposed marks of {motion_id}", steps)


def accept_all_command(project: Project, proposals: Mapping[str, MotionProposal]) -> Command | None:
    """`accept_command` for every motion with a proposal (motion id -> proposal), as one step."""
    steps = [c for motion_id, p in proposals.items() if (c := accept_command(project, motion_id, p)) is not None]
    if not steps:
        return None
    return Macro(f"Accept proposed marks of {len(steps)} motion(s)", steps)


class Split(Macro):
    """The steps of a split; `new_ids` are the motions it adds, in order."""

    def __init__(self, text: str, children: list[Command], new_ids: list[str]) -> None:
        super().__init__(text, children)
        self.new_ids = new_ids


def examples_within(proposal: MotionProposal, clip: MotionClip) -> list[ExampleProposal]:
    """The proposed examples that lie mostly (more than half their frames) inside the clip's trim."""
    def inside(example: ExampleProposal) -> bool:
        start, stop = example.trim.value
        return 2 * max(0, min(stop, clip.trim[1]) - max(start, clip.trim[0])) > stop - start

    return [e for e in proposal.examples if inside(e)]


def split_command(project: Project, motion_id: str, proposal: MotionProposal) -> Split | None:
    """One new motion per proposed example inside the motion's trim (the same file, its own trim and
    marks), as one step; the original goes when nothing uses it and it holds no mark of the artist's,
    else it stays beside them. None when fewer than two examples lie inside it."""
    clip = project.motion(motion_id)
    examples = examples_within(proposal, clip)
    if len(examples) < 2:
        return None
    replace_it = not uses_of(project, motion_id) and len(unset_marks(clip, proposal.frames)) == 4
    taken = [c.id for c in project.motions if not (replace_it and c.id == motion_id)]
    steps: list[Command] = []
    index = project.motions.index(clip) + (0 if replace_it else 1)
    if replace_it:
        steps.append(commands.remove_motion(project, motion_id))
    for i, example in enumerate(examples):
        new_id = unique_id(f"{motion_id}_{i + 1}", taken)
        taken.append(new_id)
        notes = f"proposed {proposal.kind.value} example {i + 1} of {len(examples)}"
        new = MotionClip(id=new_id, path=clip.path, trim=example.trim.value, key_frame=example.key_frame.value,
                         base_foot=example.base_foot.value, orientation=_degrees(example), label=clip.label,
                         notes=notes)
        steps.append(commands.add_motion(project, new, index + i))
    return Split(f"Split {motion_id} into {len(examples)} examples", steps, taken[-len(examples):])


def proposed_moves_body(project: Project, motion_ids: Sequence[str],
                        proposals: Mapping[str, MotionProposal]) -> bool:
    """Whether a model of these motions moves the body: most of their matching proposed examples
    travel or turn (a walk's cycles do, a punch's do not); False where a motion has no proposal."""
    matched = [matching_example(p, project.motion(i)) if (p := proposals.get(i)) is not None else None
               for i in motion_ids]
    return all(e is not None for e in matched) and 2 * sum(e.moves_body for e in matched) > len(matched)


def proposed_no_return(project: Project, model: str, proposals: Mapping[str, MotionProposal]):
    """The proposed time of no return (`Proposed`) of an action model from its examples' matching
    proposed examples (motion id -> proposal of its file); None when an example has no proposal."""
    matched = []
    for motion_id in project.action_model(model).examples:
        proposal = proposals.get(motion_id)
        example = None if proposal is None else matching_example(proposal, project.motion(motion_id))
        if example is None:
            return None
        clip = project.motion(motion_id)
        key = clip.key_frame if clip.key_frame is not None else example.key_frame.value
        matched.append(_as_marked(example, clip, key))
    return model_no_return(matched)


def _as_marked(example: ExampleProposal, clip: MotionClip, key: int) -> ExampleProposal:
    """The example with the clip's own trim and key (the no-return frame kept inside them)."""
    start, stop = clip.trim
    frame = min(max(example.no_return_frame.value, key), stop - 1)
    return replace(example, trim=replace(example.trim, value=(start, stop)),
                   key_frame=replace(example.key_frame, value=key),
                   no_return_frame=replace(example.no_return_frame, value=frame))


def no_return_command(project: Project, model: str, proposals: Mapping[str, MotionProposal]) -> Command | None:
    """Set the model's time of no return to the proposed one while it is the default (0.5)."""
    proposed = proposed_no_return(project, model, proposals)
    spec = project.action_model(model)
    if proposed is None or spec.no_return != DEFAULT_NO_RETURN or proposed.value == spec.no_return:
        return None
    return commands.set_no_return(project, model, proposed.value)
