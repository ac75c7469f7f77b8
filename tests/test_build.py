"""`studio build`: the report's numbers, and a clear failure."""
import json

import numpy as np

from studio.cli import main


def test_build_reports_every_model_and_component(small_project, capsys):
    assert main(["build", str(small_project), "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    pose = report["pose_model"]
    assert pose["examples"] == 12 and len(pose["components"]) == 6
    variance = [c["explained_variance"] for c in pose["components"]]
    assert variance == sorted(variance, reverse=True) and 0.5 < sum(variance) <= 1.0
    assert sorted(c["hand_dof"] for c in pose["components"]) == sorted(
        ["right_x", "right_y", "right_z", "right_index", "right_middle", "right_ring"])
    assert all(c["w_min"] < 0 < c["w_max"] for c in pose["components"])
    assert pose["round_trip_max_mm"] < 1.0
    assert [a["name"] for a in report["action_models"]] == ["jab", "walk", "turn"]
    assert all(a["round_trip_max_mm"] < 1.0 and a["dropped"] == 1 for a in report["action_models"])


def test_text_report(small_project, capsys):
    assert main(["build", str(small_project)]) == 0
    out = capsys.readouterr().out
    assert "pose model: 12 examples" in out and "jab: 3 examples" in out


def test_a_model_that_cannot_be_built_exits_non_zero(small_project, tmp_path, capsys):
    data = json.loads((small_project / "project.json").read_text())
    data["pose_model"]["examples"] = data["pose_model"]["examples"][:1]
    (tmp_path / "project.json").write_text(json.dumps(data))  # same depth: the relative paths still resolve
    assert main(["build", str(tmp_path)]) == 1
    assert "pose model: needs at least 2 example poses, has 1" in capsys.readouterr().err


def test_missing_files_leave_out_the_models_that_need_them_and_the_rest_build(small_project, tmp_path, capsys):
    from studio.project import load_project

    data = json.loads((small_project / "project.json").read_text())
    clips = {clip["id"]: clip for clip in data["motions"]}
    clips["walk1"]["path"] = "moved/dataset-1_walk_active_001.bvh"  # a walk example
    clips["pose3"]["path"] = "moved/dataset-1_bow_chimpira_001.bvh"  # one of the 12 example poses
    (tmp_path / "project.json").write_text(json.dumps(data))
    built = load_project(tmp_path).build()
    assert [a.name for a in built.actions] == ["jab", "turn"] and len(built.selection) == 2
    assert built.skipped["walk"] == "not built: file not found: moved/dataset-1_walk_active_001.bvh (walk1)"
    assert len(built.pose_examples) == 11
    assert built.skipped["pose model"] == ("built without 1 of its 12 example poses: file not found: "
                                           "moved/dataset-1_bow_chimpira_001.bvh (pose3)")
    np.testing.assert_array_equal(built.selection.positions, [(-0.5, 0.0), (0.5, 0.8)])
    assert main(["build", str(tmp_path)]) == 1  # the report, and why it is not whole
    captured = capsys.readouterr()
    assert "jab: 3 examples" in captured.out and "walk: 3 examples" not in captured.out
    assert "studio build: walk: not built: file not found: moved/dataset-1_walk_active_001.bvh" in captured.err
