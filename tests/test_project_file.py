"""project.json: save -> load round trip, the written layout, every refused field with its path, atomic save."""
import json
import os
from pathlib import Path

import pytest

from studio.project import Project, ProjectError, load_project, project_to_dict, save_project
from studio.project import store
from studio.project.references import missing_motions

V1 = Path(__file__).parent / "data" / "project_v1"


def relocated(project: Project, folder: Path) -> Project:
    """``project`` with its paths rewritten to reach the same files from ``folder``."""
    for clip in project.motions:
        project.set_motion_path(clip.id, os.path.relpath(project.motion_path(clip.id), folder))
    project.set_skeleton(os.path.relpath(project.path(project.character.skeleton), folder))
    return project


@pytest.fixture
def saved(tmp_path, data_dir):
    """The frozen v1 project saved into tmp_path/demo; returns its project.json."""
    return save_project(relocated(load_project(V1), tmp_path / "demo"), tmp_path / "demo")


def test_save_then_load_gives_an_equal_project(tmp_path, data_dir):
    original = relocated(load_project(V1), tmp_path / "demo")
    original.set_no_return("punch", 0.1 + 0.2)  # a computed float
    file = save_project(original, tmp_path / "demo")
    loaded = load_project(tmp_path / "demo")
    assert loaded == original
    assert loaded.to_dict() == original.to_dict()
    assert loaded.folder == (tmp_path / "demo").absolute() == original.folder
    assert loaded.motion_path("jab_1") == data_dir / "bandai" / "punch" / "dataset-1_punch_normal_001.bvh"
    assert file == tmp_path / "demo" / "project.json"
    first = file.read_bytes()
    save_project(loaded)
    assert file.read_bytes() == first  # a second save writes the same bytes


def test_written_layout_is_sorted_indented_and_short(saved):
    text = saved.read_text()
    data = json.loads(text)
    assert list(data) == sorted(data) and list(data["motions"][0]) == sorted(data["motions"][0])
    assert data["schema_version"] == 1
    assert '\n      "trim": [11, 52]\n' in text  # pairs stay on one line, two-space indents
    assert '"examples": ["jab_1", "jab_2", "straight_1"],' in text
    assert '"filter_window_ms": 50,' in text  # an integer typed in stays an integer
    assert '"transition_out": 0.25\n' in text
    assert '"orientation": 10.5,' in text
    assert text.endswith("}\n")


def test_computed_floats_are_written_short(saved):
    project = load_project(saved)
    project.set_selection_position("kick", 0.1 + 0.2, 1 / 3)
    save_project(project)
    assert '"position": [0.3, 0.333333333333],' in saved.read_text()
    assert load_project(saved).action_model("kick").position == (0.3, 0.333333333333)


def test_load_accepts_the_folder_or_its_file(saved):
    assert load_project(saved) == load_project(saved.parent)


def _v1_data(folder: Path) -> dict:
    """The frozen v1 data with its paths rewritten to reach the same files from ``folder``."""
    data = json.loads((V1 / "project.json").read_text())
    for item, key in [(data["character"], "skeleton")] + [(m, "path") for m in data["motions"]]:
        item[key] = os.path.relpath(os.path.normpath(V1 / item[key]), folder)
    return data


def _edit(data: dict, path: str, value) -> None:
    """Set the value at a dotted path with [i] indices (value DELETE removes the entry)."""
    *parents, last = path.replace("[", ".").replace("]", "").split(".")
    node = data
    for key in parents:
        node = node[int(key)] if isinstance(node, list) else node[key]
    key = int(last) if isinstance(node, list) else last
    if value is DELETE:
        del node[key]
    else:
        node[key] = value


DELETE = object()

BAD_FIELDS = [
    ("action_models[2].no_return", "abc", 'expected a number in [0, 1], found "abc"'),
    ("action_models[0].no_return", 1.5, "expected a number in [0, 1], found 1.5"),
    ("action_models[0].no_return", None, "expected a number in [0, 1], found null"),
    ("action_models[0].examples", ["jab_1"], 'expected a list of 2 to 5 items, found ["jab_1"]'),
    ("action_models[0].examples[1]", "nope", 'no motion with id "nope"'),
    ("action_models[0].examples[1]", "jab_1", 'motion "jab_1" is listed twice'),
    ("action_models[0].examples[0]", "bow_normal",
     'motion "bow_normal" has no key_frame (an action example needs its primary key pose)'),
    ("action_models[1].name", "punch", 'duplicate name "punch" (also action_models[0])'),
    ("action_models[1].name", " kick", 'expected a non-empty string without surrounding spaces, found " kick"'),
    ("action_models[0].position", [0, 2], "expected [x, y] with x and y in [-1, 1], found [0, 2]"),
    ("action_models[0].position", [0.5], "expected [x, y] with x and y in [-1, 1], found [0.5]"),
    ("action_models[1].radius", 0, 'expected "auto" or a number > 0, found 0'),
    ("action_models[0].components", 6, "expected an integer in [1, 5], found 6"),
    ("action_models[0].assignment.left_index", 2, "expected a component index in [0, 2) (components = 2), found 2"),
    ("action_models[0].assignment.right_x", 0, "unknown key, expected one of left_index, left_middle, left_ring"),
    ("action_models[2].moves_body", "yes", 'expected true or false, found "yes"'),
    ("action_models[2].name", DELETE, "missing (required)"),
    ("character.scale", -1, 'expected one of "auto", "m", "cm", "mm", "inch", "cmu" or a number in [1e-06, 1e+06], '
     "found -1"),
    ("character.scale", 1e-320, 'expected one of "auto", "m", "cm", "mm", "inch", "cmu" or a number in [1e-06, '
     "1e+06], found 1e-320"),  # the feature space divided by zero
    ("character.joint_roles.spine", "Spine", "unknown key, expected one of pelvis, neck, head, clavicle_l, "
     "clavicle_r, upper_arm_l, upper_arm_r, forearm_l, forearm_r, hand_l, hand_r, hip_l, hip_r, knee_l, "
     "knee_r, ankle_l, ankle_r, toes_l, toes_r"),
    ("character.joint_roles.pelvis", "", 'expected a non-empty string without surrounding spaces, found ""'),
    ("motions[0].trim", [52, 11], "expected [start, stop) frames with 0 <= start < stop, found [52, 11]"),
    ("motions[0].trim", [1.5, 40], "expected [start, stop) frames with 0 <= start < stop, found [1.5, 40]"),
    ("motions[1].key_frame", 10, 'expected a frame in the trim range [52, 94) of motion "jab_2", found 10'),
    ("motions[1].key_frame", 94, 'expected a frame in the trim range [52, 94) of motion "jab_2", found 94'),
    ("motions[1].key_frame", 71.0, "expected null or an integer >= 0, found 71.0"),
    ("motions[0].base_foot", "middle", 'expected one of "left", "right", found "middle"'),
    ("motions[2].orientation", 200, 'expected "auto" or a number in [-180, 180], found 200'),
    ("motions[0].id", DELETE, "missing (required)"),
    ("motions[3].id", "jab_1", 'duplicate id "jab_1" (also motions[0])'),
    ("motions[0].trimm", [0, 1], "unknown field, expected one of base_foot, id, joint_roles, key_frame, label, notes, "
     "orientation, path, trim"),
    ("motions[0].path", "/tmp/x.bvh", 'expected a path relative to the project folder, found "/tmp/x.bvh"'),
    ("motions[0].label", 3, "expected a string of Unicode text, found 3"),
    ("motions", {}, "expected a list of items, found {}"),
    ("pose_model.k", 9, "expected an integer in [1, 8], found 9"),
    ("pose_model.k", True, "expected an integer in [1, 8], found true"),
    ("pose_model.k", 2, "expected a component index in [0, 2) (k = 2), found 2"),
    ("pose_model.assignment.right_z", 0, "component 0 is already assigned to right_x"),
    ("pose_model.assignment.right_q", 1, "unknown key, expected one of right_x, right_y, right_z, right_index, "
     "right_middle, right_ring"),
    ("pose_model.examples[1].motion", "nope", 'no motion with id "nope"'),
    ("pose_model.examples[0].frame", 500, 'expected a frame in the trim range [0, 138) of motion "bow_normal", '
     "found 500"),
    ("pose_model.examples[1]", {"motion": "bow_normal", "frame": 137}, "the same pose as pose_model.examples[0]"),
    ("performance.dead_zone", 1, "expected a number in [0, 1), found 1"),
    ("performance.execution_speed", 0, "expected a number > 0, found 0"),
    ("performance.filter_window_ms", float("nan"), "expected a number >= 0, found NaN"),
    ("performance.selection_basis", "cubic",
     'expected one of "gaussian", "inverse_multiquadric", "wendland", found "cubic"'),
    ("performance.calibration", [], "expected an object, found []"),
    ("performance.takes[0].created", "yesterday", 'expected an ISO 8601 date and time, found "yesterday"'),
    ("performance.takes[0].file", DELETE, "missing (required)"),
    ("extra", 1, "unknown field, expected one of action_models, character, motions, performance, pose_model"),
]


@pytest.mark.parametrize("path, value, reason", BAD_FIELDS, ids=[f"{p}={v!r}" for p, v, _ in BAD_FIELDS])
def test_a_bad_field_is_refused_with_file_and_field_path(tmp_path, data_dir, path, value, reason):
    data = _v1_data(tmp_path)
    assert load_project(_write(tmp_path, data)).motions  # the unedited data loads
    _edit(data, path, value)
    file = _write(tmp_path, data)
    with pytest.raises(ProjectError) as caught:
        load_project(tmp_path)
    error = caught.value
    field = "pose_model.assignment.right_y" if (path, value) == ("pose_model.k", 2) else path  # breaks right_y: 2
    assert isinstance(error, ValueError)
    assert (error.file, error.field, error.reason) == (str(file), field, reason)
    assert str(error) == f"{file}: {field}: {reason}"


def _write(folder: Path, data: dict) -> Path:
    file = folder / "project.json"
    file.write_text(json.dumps(data))
    return file


def test_a_project_with_missing_files_opens_and_names_them(tmp_path, saved):
    data = json.loads(saved.read_text())
    data["motions"][4]["path"] = "motions/gone.bvh"
    data["character"]["skeleton"] = "skel.bvh"
    saved.write_text(json.dumps(data))
    project = load_project(saved)  # opens: the motion list marks it, the build says what it leaves out
    assert missing_motions(project) == [project.motions[4].id]
    assert project.character.skeleton == "skel.bvh"
    save_project(project)  # the paths are kept as they are
    assert json.loads(saved.read_text())["motions"][4]["path"] == "motions/gone.bvh"


def test_unreadable_and_malformed_files_are_named(tmp_path):
    with pytest.raises(ProjectError) as caught:
        load_project(tmp_path / "none")
    assert str(caught.value) == f"{tmp_path / 'none' / 'project.json'}: cannot read: No such file or directory"
    bad = tmp_path / "bad.json"
    bad.write_text('{"schema_version": 1,\n  "motions": [}\n')
    with pytest.raises(ProjectError) as caught:
        load_project(bad)
    assert str(caught.value) == f"{bad}: not valid JSON: Expecting value (line 2, column 15)"
    bad.write_text("[1, 2]")
    with pytest.raises(ProjectError, match=r"bad\.json: expected a JSON object at the top level, found \[1, 2\]$"):
        load_project(bad)


def test_save_refuses_what_load_would_refuse_before_touching_the_disk(tmp_path, data_dir):
    project = load_project(V1)
    project.motions[0].trim = (40, 52)  # bypassing the mutators: key frame 30 falls outside
    with pytest.raises(ProjectError, match=r"project\.json: motions\[0\]\.key_frame: expected a frame in the trim"):
        save_project(project)
    with pytest.raises(ProjectError, match="no folder yet"):
        save_project(Project())


@pytest.mark.parametrize("failing", ["os.replace", "os.fsync", "studio.project.store.dumps"])
def test_an_interrupted_save_leaves_the_old_file_and_no_temporary(saved, monkeypatch, failing):
    before = saved.read_bytes()
    project = load_project(saved)
    project.set_no_return("punch", 0.75)

    def broken(*args, **kwargs):
        raise OSError("disk full")

    module, name = failing.rsplit(".", 1)
    monkeypatch.setattr(store if module.endswith("store") else os, name, broken)
    with pytest.raises(OSError, match="disk full"):
        save_project(project)
    monkeypatch.undo()
    assert saved.read_bytes() == before
    assert sorted(p.name for p in saved.parent.iterdir()) == ["project.json"]
    save_project(project)
    assert load_project(saved).action_model("punch").no_return == 0.75


def test_project_to_dict_states_the_schema_version():
    data = project_to_dict(Project())
    assert data["schema_version"] == 1
    assert data["performance"]["filter_window_ms"] == 50.0 and data["pose_model"]["k"] == 6
