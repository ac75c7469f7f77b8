"""`studio inspect`: the JSON numbers for a Bandai and a CMU file, and the exit code for a bad file."""
import json

import pytest

from studio.cli import main
from studio.motion.roles import ROLES


def _inspect_json(capsys, path):
    assert main(["inspect", str(path), "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_bandai(data_dir, capsys):
    info = _inspect_json(capsys, data_dir / "bandai" / "walk" / "dataset-1_walk_normal_001.bvh")
    assert (info["frames"], info["frame_time"], info["fps"]) == (195, 0.0333333, 30.0)
    assert (info["unit"], info["metres_per_unit"], info["height_m"]) == ("cm", 0.01, 1.631)
    assert len(info["joints"]) == 22
    assert info["joints"][1] == {
        "name": "Hips", "parent": "joint_Root", "rotation_order": "ZXY",
        "channels": ["Xposition", "Yposition", "Zposition", "Zrotation", "Xrotation", "Yrotation"]}
    assert info["roles"]["pelvis"] == "Hips" and info["roles"]["clavicle_l"] == "Shoulder_L"
    assert len(info["roles"]) == 19 and info["missing_roles"] == [] and info["role_error"] is None
    assert info["warnings"] == []


def test_cmu(data_dir, capsys):
    info = _inspect_json(capsys, data_dir / "cmu" / "jump" / "01_01.bvh")
    assert (info["frames"], info["frame_time"], info["fps"]) == (2752, 0.0083333, 120.0)
    assert info["duration_s"] == pytest.approx(22.933)
    assert (info["unit"], info["metres_per_unit"], info["height_m"]) == ("cmu", 0.056444, 1.701)
    assert info["height_units"] == pytest.approx(30.13, abs=0.01)
    assert len(info["joints"]) == 31 and info["joints"][0]["parent"] is None
    assert info["roles"]["hip_l"] == "LeftUpLeg" and info["roles"]["hand_r"] == "RightHand"


def test_missing_roles_and_reader_warning(data_dir, capsys):
    info = _inspect_json(capsys, data_dir / "other-skeletons" / "test_mocapbank.bvh")
    assert info["missing_roles"] == ["toes_l", "toes_r"] and info["height_m"] == 1.779
    info = _inspect_json(capsys, data_dir / "other-skeletons" / "Boxing_Toes.bvh")
    assert info["frames"] == 3070
    assert info["warnings"] == ["the header declares 3069 frames but 3070 rows are present; all rows were read"]


def test_text_report(data_dir, capsys):
    assert main(["inspect", str(data_dir / "other-skeletons" / "AV_8Walk_Meredith_HVHA_Rep1.bvh")]) == 0
    out = capsys.readouterr().out
    assert "frames      1064, frame time 0.008333 s (120.005 fps)" in out
    assert "height      1.670 m" in out and "unit inch = 0.0254 m" in out
    assert "    upper_arm_l  LeftArm\n" in out and "missing     none" in out


def test_a_file_without_a_skeleton_reports_roles_missing(tmp_path, capsys):
    path = tmp_path / "one_joint.bvh"
    path.write_text("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n"
                    " End Site\n {\n  OFFSET 0 10 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.04\n0 90 0\n")
    info = _inspect_json(capsys, path)
    assert info["missing_roles"] == list(ROLES) and info["roles"] == {}
    assert info["role_error"].startswith("could not find the joint for role(s) pelvis, neck, head")
    assert info["height_m"] is None and info["fps"] == 25.0


def test_bad_file_exits_2_with_the_reader_message(tmp_path, capsys):
    path = tmp_path / "bad.bvh"
    path.write_text("HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 zero\n")
    assert main(["inspect", str(path), "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert f"{path}, line 4: expected an OFFSET value, found 'zero'" in captured.err
    assert "Traceback" not in captured.err
    assert main(["inspect", str(tmp_path / "absent.bvh")]) == 2
    assert "absent.bvh: cannot open" in capsys.readouterr().err
