"""Stable controls (issue 9, item 5): edits that leave a model's examples alone leave its components,
hand DOFs and signs exactly as they were; edits that change them keep each continuing component's
DOF and sign (|cos| >= 0.9); manual assignments stay; a saved and reopened project keeps them."""
import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from studio.model.continuity import MATCH_COS, change_of, match
from studio.project import ActionModelSpec, load_project, save_project
from studio.project.build import build_project
from studio.project.controls_file import FILE, read_anchors, save_controls

DEMO = Path(__file__).resolve().parents[1] / "projects" / "demo"
GUARD_JAB = 13  # the demo's pose example whose removal re-maps four DOFs under a fresh Eq. 4


@pytest.fixture(scope="module")
def before():
    return build_project(load_project(DEMO), anchors={})


def _models(built):
    return [built.pose, *built.actions]


def _same(a, b):
    """The very same components, weights' range, DOFs and signs (bit for bit)."""
    return (np.array_equal(a.pca.components, b.pca.components) and np.array_equal(a.pca.w_min, b.pca.w_min)
            and np.array_equal(a.pca.w_max, b.pca.w_max) and a.assignment == b.assignment)


def test_adding_an_action_model_leaves_every_model_exactly_as_it_was(before):
    project = load_project(DEMO)
    project.add_action_model(ActionModelSpec(name="jab again", examples=("jab_1", "jab_2", "jab_3"), position=(0.9, 0.9)))
    for anchors in ({}, before.anchors()):  # with or without the previous build: nothing moves
        after = build_project(project, anchors=anchors)
        assert all(_same(a, b) for a, b in zip(_models(before), _models(after)))
    assert after.action("jab again").assignment.component  # and the new model has its fingers
    assert not after.carried  # nothing a build from scratch would not give: no controls.json to save


def test_trimming_one_motion_changes_only_the_model_that_uses_it(before):
    project = load_project(DEMO)
    clip = project.motion("slash_1")
    project.set_trim("slash_1", clip.trim[0] + 4, clip.trim[1] - 4)
    after = build_project(project, anchors=before.anchors())
    for a, b in zip(_models(before), _models(after)):
        if getattr(a, "name", None) == "slash":
            assert not np.array_equal(a.pca.components, b.pca.components)
            assert a.assignment == b.assignment  # its key poses moved a little: it keeps its fingers
            assert all(change_of(b.continuity, j) == "changed" for j in range(b.n_phi))
        else:
            assert _same(a, b)
            assert all(change_of(b.continuity, j) == "same" for j in range(b.pca.k))


def test_removing_a_pose_example_keeps_every_continuing_components_dof_and_sign(before):
    project = load_project(DEMO)
    project.remove_pose_example(GUARD_JAB)
    fresh = build_project(project, anchors={})
    kept = build_project(project, anchors=before.anchors())
    old = before.pose.assignment
    index, cos = match(before.pose.pca.components, fresh.pose.pca.components)
    moved = [d for d, c in fresh.pose.assignment.component.items() if index[c] != old.component[d]]
    assert len(moved) >= 2  # a fresh Eq. 4 re-maps the hand (what the performer suffered)
    assert np.abs(cos).min() >= MATCH_COS  # though every component continues one of before
    new = kept.pose
    for dof, c_old in old.component.items():
        c_new = new.assignment.component[dof]
        p_old, p_new = before.pose.pca.components[:, c_old], new.pca.components[:, c_new]
        assert p_old @ p_new >= MATCH_COS  # the same component, the same way round
        assert new.assignment.sign[dof] == old.sign[dof]
        # θ = +1 on the DOF still moves the centre of mass the way it did (Eq. 4's ΔC)
        a, b = before.pose.shifts[c_old], new.shifts[c_new]
        assert a @ b > 0.8 * np.linalg.norm(a) * np.linalg.norm(b)
    assert [change_of(new.continuity, j) for j in range(new.k)] == ["changed"] * 6
    assert kept.carried and not fresh.carried


def test_a_new_component_gets_a_free_dof_by_eq4_and_the_others_stay(before):
    project = load_project(DEMO)
    project.remove_pose_example(16)  # wave_1: only PC1 continues
    new = build_project(project, anchors=before.anchors()).pose
    changes = [change_of(new.continuity, j) for j in range(new.k)]
    assert changes.count("changed") >= 1 and changes.count("new") >= 1
    index, _ = match(before.pose.pca.components, new.pca.components)
    for j, change in enumerate(changes):
        if change == "changed":
            assert new.assignment.dof_of(j) == before.pose.assignment.dof_of(int(index[j]))
    assert sorted(new.assignment.component.values()) == list(range(6))  # every DOF still drives one component


def test_a_manual_assignment_always_stays(before):
    project = load_project(DEMO)
    project.set_assignment(None, "right_index", 5)
    project.remove_pose_example(GUARD_JAB)
    built = build_project(project, anchors=before.anchors())
    assert built.pose.assignment.component["right_index"] == 5
    again = build_project(project, anchors=built.anchors())
    assert again.pose.assignment == built.pose.assignment and _same(again.pose, built.pose)


def test_a_saved_project_reopens_with_the_controls_it_had(before, tmp_path):
    folder = tmp_path / "demo"
    shutil.copytree(DEMO, folder)
    project = load_project(folder)
    project.remove_pose_example(GUARD_JAB)
    kept = build_project(project, anchors=before.anchors())
    save_project(project)
    assert save_controls(folder, kept.carried, kept.anchors()) == folder / FILE
    reopened = load_project(folder).build()  # reads controls.json
    assert all(_same(a, b) for a, b in zip(_models(kept), _models(reopened)))
    assert reopened.pose.assignment != build_project(load_project(folder), anchors={}).pose.assignment
    save_controls(folder, False, kept.anchors())  # nothing carried: no side file
    assert not (folder / FILE).exists()
    (folder / FILE).write_text("{not json")  # a damaged side file only loses the anchors
    assert read_anchors(folder) == {}
    data = json.loads(json.dumps({"controls_version": 99}))
    (folder / FILE).write_text(json.dumps(data))
    assert read_anchors(folder) == {}


def test_match_follows_the_cosine_threshold_and_the_orientation():
    basis = np.linalg.qr(np.random.default_rng(3).normal(size=(12, 3)))[0]  # (12, 3) orthonormal
    for degrees, matched in ((20.0, True), (30.0, False)):  # cos 20° = 0.940, cos 30° = 0.866
        a = np.radians(degrees)
        turned = basis.copy()
        turned[:, 0] = np.cos(a) * basis[:, 0] + np.sin(a) * basis[:, 1]
        turned[:, 1] = -np.sin(a) * basis[:, 0] + np.cos(a) * basis[:, 1]
        turned[:, 2] = -basis[:, 2]  # the same component, the other way round
        index, cos = match(basis, turned[:, [2, 0, 1]])
        assert index[0] == 2 and cos[0] == pytest.approx(-1.0)
        assert list(index[1:]) == ([0, 1] if matched else [-1, -1])
        assert np.abs(cos[1:]) == pytest.approx([np.cos(a)] * 2 if matched else [0.0, 0.0])


def test_undoing_a_pin_gives_back_the_model_it_had(before):
    project = load_project(DEMO)
    displaced = before.pose.assignment.component["right_x"]
    project.set_assignment(None, "right_y", displaced)  # right_y takes right_x's component
    pinned = build_project(project, anchors=before.anchors())
    assert pinned.pose.assignment.component["right_y"] == displaced
    assert pinned.pose.assignment.component["right_x"] != displaced
    project.set_assignment(None, "right_y", None)  # undo
    earlier = {a.key: a for built in (before, pinned) for a in built.anchors().values()}
    undone = build_project(project, anchors=pinned.anchors(), earlier=earlier)
    assert _same(undone.pose, before.pose)
    # from the last build alone right_y would stay where the pin put it
    assert build_project(project, anchors=pinned.anchors()).pose.assignment != before.pose.assignment
