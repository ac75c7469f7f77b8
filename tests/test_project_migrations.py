"""Schema versions: the frozen v1 file loads, the migration chain runs, unknown versions are refused."""
import hashlib
import json
from pathlib import Path

import pytest

from studio.project import PoseExample, ProjectError, load_project, migrations, save_project
from test_project_file import relocated

V1 = Path(__file__).parent / "data" / "project_v1" / "project.json"
V1_SHA256 = "14bd01c591eb96800b75522791a1ee86edd468352b77e5d384303912926495e3"


def test_the_v1_file_is_still_frozen():
    assert hashlib.sha256(V1.read_bytes()).hexdigest() == V1_SHA256


def test_the_frozen_v1_file_loads(data_dir):
    project = load_project(V1)
    assert [c.id for c in project.motions] == ["jab_1", "jab_2", "straight_1", "kick_1", "kick_2", "kick_3",
                                              "walk_normal", "walk_active", "bow_normal", "bow_happy",
                                              "call_normal", "kick_take"]
    jab = project.motion("jab_1")
    assert (jab.trim, jab.key_frame, jab.base_foot, jab.orientation, jab.label) == ((11, 52), 30, "right", "auto",
                                                                                      "left jab")
    assert project.motion("straight_1").orientation == 10.5
    assert project.motion("bow_normal").key_frame is None and project.motion("bow_normal").base_foot == "left"
    assert project.motion_path("kick_2") == data_dir / "bandai" / "kick" / "dataset-1_kick_normal_001.bvh"
    assert project.path(project.character.skeleton).is_file()
    assert (project.character.scale, project.character.joint_roles) == ("cm", {"pelvis": "Hips"})
    assert project.pose_model.examples[2] == PoseExample("call_normal", 164)
    assert (project.pose_model.k, project.pose_model.assignment) == (6, {"right_x": 0, "right_y": 2})
    punch, kick, walk = project.action_models
    assert (punch.examples, punch.no_return, punch.components, punch.assignment) == (
        ("jab_1", "jab_2", "straight_1"), 0.55, 2, {"left_index": 1})
    assert (kick.position, kick.radius, kick.moves_body) == ((0.5, 0.5), 0.6, False)
    assert (walk.moves_body, walk.radius, walk.components, walk.position) == (True, "auto", 3, (0, -0.5))
    settings = project.performance
    assert (settings.filter_window_ms, settings.dead_zone, settings.execution_speed) == (50, 0.1, 1.5)
    assert (settings.transition_in, settings.transition_out, settings.selection_basis) == (0.2, 0.25, "gaussian")
    assert settings.calibration == {"left": {"origin": [0, 180, 40], "range": [120, 90, 80]}}
    assert settings.takes == [{"created": "2024-05-01T10:30:00+00:00", "file": "takes/take_001.bvh",
                               "notes": "first try"}]


def test_the_chain_runs_every_step_in_order_on_a_copy():
    calls = []

    def one_to_two(data):
        calls.append(("1->2", data["schema_version"]))
        data["renamed"] = data.pop("old")
        return data

    def two_to_three(data):
        calls.append(("2->3", data["schema_version"]))
        data["renamed"] *= 10
        return data

    original = {"schema_version": 1, "old": 4}
    lifted = migrations.migrate(original, current=3, registry={1: one_to_two, 2: two_to_three})
    assert lifted == {"schema_version": 3, "renamed": 40}
    assert calls == [("1->2", 1), ("2->3", 2)]
    assert original == {"schema_version": 1, "old": 4}
    assert migrations.migrate({"schema_version": 2, "renamed": 5}, current=3,
                              registry={1: one_to_two, 2: two_to_three}) == {"schema_version": 3, "renamed": 50}


def test_load_lifts_a_v1_file_through_a_registered_migration(tmp_path, monkeypatch, data_dir):
    """A fake schema 2 in which execution_speed is stored in tenths: the step multiplies it by 10."""
    monkeypatch.setattr(migrations, "MIGRATIONS", {})
    monkeypatch.setattr(migrations, "CURRENT_VERSION", 2)

    @migrations.migration(1)
    def speed_in_tenths(data):
        data["performance"]["execution_speed"] *= 10
        return data

    with pytest.raises(ValueError, match="already registered"):
        migrations.migration(1)(speed_in_tenths)
    project = load_project(V1)
    assert project.performance.execution_speed == 15.0
    assert project.motion("jab_1").key_frame == 30
    written = json.loads(save_project(relocated(project, tmp_path), tmp_path).read_text())
    assert written["schema_version"] == 2
    assert load_project(tmp_path).performance.execution_speed == 15.0  # a v2 file is not migrated again


@pytest.mark.parametrize("data, reason", [
    ({"schema_version": 2}, "version 2 is newer than this studio can read (up to 1); open it with a newer studio"),
    ({"schema_version": 99, "motions": "anything"},
     "version 99 is newer than this studio can read (up to 1); open it with a newer studio"),
    ({"schema_version": 0}, "expected an integer >= 1, found 0"),
    ({"schema_version": "1"}, 'expected an integer >= 1, found "1"'),
    ({"schema_version": 1.0}, "expected an integer >= 1, found 1.0"),
    ({"motions": []}, "missing (every project file states its schema version)"),
])
def test_an_unknown_version_is_refused(tmp_path, data, reason):
    file = tmp_path / "project.json"
    file.write_text(json.dumps(data))
    with pytest.raises(ProjectError) as caught:
        load_project(tmp_path)
    assert str(caught.value) == f"{file}: schema_version: {reason}"


def test_a_gap_in_the_chain_is_refused():
    with pytest.raises(ProjectError) as caught:
        migrations.migrate({"schema_version": 1}, current=3, registry={1: lambda data: data})
    assert str(caught.value) == "schema_version: no migration from version 2 to 3"
