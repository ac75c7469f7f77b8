"""Hostile project files (issue 12): every one is refused with a `ProjectError` naming the file and
the field or line, before anything is built or saved; stale temporary files of killed saves go."""
import json
import os
import shutil
import time

import numpy as np
import pytest

from studio.model.pca import ModelError
from studio.motion.bvh import BVHError
from studio.project import ProjectError, load_project, save_project
from studio.project.references import missing_motions
from studio.project.atomic import STALE_SECONDS, atomic_write, remove_stale_temporaries
from studio.project.autosave import load_autosave
from studio.json_reading import MAX_DEPTH

from test_project_file import _edit, _v1_data, _write

PUNCH_FRAMES = 224  # rows of dataset-1_punch_normal_001.bvh, the file of motions[0] and [1]


def _refused(folder, data=None, raw=None) -> ProjectError:
    file = folder / "project.json"
    if raw is not None:
        file.write_bytes(raw)
    else:
        _write(folder, data)
    with pytest.raises(ProjectError) as caught:
        load_project(folder)
    error = caught.value
    assert error.file == str(file)
    str(error).encode("utf-8")  # printable
    return error


def test_invalid_utf8_and_utf16_name_the_line(tmp_path):
    text = json.dumps(_v1_data(tmp_path), indent=1)
    at = text.index('"left jab"')
    line = text.count("\n", 0, at) + 1
    raw = text[:at].encode() + b'"left \xff jab"' + text[at + len('"left jab"'):].encode()
    error = _refused(tmp_path, raw=raw)
    assert error.reason == f"not UTF-8 text (byte 0xff) (line {line})"
    error = _refused(tmp_path, raw=text.encode("utf-16"))
    assert error.reason.startswith("UTF-16 text, not UTF-8 (save it as UTF-8)")
    (tmp_path / "project.json").write_bytes(b"\xef\xbb\xbf" + text.encode())  # a BOM is fine
    assert load_project(tmp_path).motions[0].label == "left jab"


def test_json_nested_past_python_s_limit_names_the_line(tmp_path):
    """RecursionError escaped from json.loads."""
    data = _v1_data(tmp_path)
    data["performance"]["calibration"] = {"x": 1234}
    text = json.dumps(data, indent=1).replace("1234", "[" * 100_000 + "]" * 100_000)
    line = text.count("\n", 0, text.index('"x"')) + 1
    error = _refused(tmp_path, raw=text.encode())
    assert error.reason == f"not readable: nested deeper than {MAX_DEPTH} lists and objects (line {line})"


def test_json_nested_past_the_project_limit_names_the_field(tmp_path):
    data = _v1_data(tmp_path)
    data["performance"]["calibration"] = {"x": json.loads("[" * 500 + "]" * 500)}
    error = _refused(tmp_path, data)
    assert error.field == "performance.calibration.x" + "[0]" * (MAX_DEPTH - 3)
    assert error.reason == f"nested deeper than {MAX_DEPTH} lists and objects"


@pytest.mark.parametrize("path, expected", [
    ("motions[0].trim[1]", "expected [start, stop) frames with 0 <= start < stop, found [11, a 5000-digit integer]"),
    ("motions[0].key_frame", "expected null or an integer >= 0, found a 5000-digit integer"),
    ("performance.calibration.x", "expected a number, found a 5000-digit integer"),
])
def test_a_5000_digit_integer_names_its_field(tmp_path, path, expected):
    """int() refuses past 4300 digits: a plain ValueError escaped from json.loads."""
    data = _v1_data(tmp_path)
    _edit(data, path, 1234)
    text = json.dumps(data).replace("1234", "9" * 5000, 1)
    error = _refused(tmp_path, raw=text.encode())
    assert (error.field, error.reason) == (path.rsplit("[1]", 1)[0], expected)


@pytest.mark.parametrize("trim, key_frame", [([11, PUNCH_FRAMES + 1], 30), ([11, 10**12], 30),
                                             ([11, PUNCH_FRAMES + 40], PUNCH_FRAMES + 20)])
def test_a_trim_or_key_frame_past_the_motion_s_end_is_refused_at_load(tmp_path, trim, key_frame):
    """It loaded, then build() raised IndexError (or MemoryError for [0, 10¹²])."""
    data = _v1_data(tmp_path)
    data["motions"][0].update(trim=trim, key_frame=key_frame)
    error = _refused(tmp_path, data)
    assert error.field == "motions[0].trim"
    assert error.reason.startswith(f"expected [start, stop) with stop <= {PUNCH_FRAMES}, the frames of ")
    assert error.reason.endswith(f"found [{trim[0]}, {trim[1]})")
    data["motions"][0].update(trim=[11, PUNCH_FRAMES], key_frame=PUNCH_FRAMES - 1)
    _write(tmp_path, data)
    assert load_project(tmp_path).motions[0].trim == (11, PUNCH_FRAMES)  # the last frame is fine


def test_a_motion_file_shortened_after_loading_is_refused_by_the_build(tmp_path, data_dir):
    data = _v1_data(tmp_path)
    source = data_dir / "bandai" / "punch" / "dataset-1_punch_normal_001.bvh"
    lines = source.read_text().splitlines(keepends=True)
    short = tmp_path / "punch.bvh"
    short.write_text("".join(lines))
    for motion in data["motions"][:2]:
        motion["path"] = "punch.bvh"
    _write(tmp_path, data)
    project = load_project(tmp_path)
    frames_line = next(i for i, line in enumerate(lines) if line.startswith("Frames:"))
    lines[frames_line] = "Frames: 80\n"
    short.write_text("".join(lines[: frames_line + 2 + 80]))
    with pytest.raises(ProjectError) as caught:
        project.build()
    assert caught.value.field == "motions[1].trim" and "stop <= 80" in caught.value.reason


def test_a_lone_surrogate_is_refused_at_load_and_in_edits(tmp_path):
    """A label "\\ud800" loaded, then the project could not be saved (UnicodeEncodeError)."""
    data = _v1_data(tmp_path)
    data["motions"][0]["label"] = "\ud800"
    error = _refused(tmp_path, raw=json.dumps(data).encode())  # ensure_ascii: the file holds \\ud800
    assert (error.field, error.reason) == ("motions[0].label", 'expected a string of Unicode text, found "\\ud800"')
    data["motions"][0]["label"] = ""
    data["performance"]["calibration"] = {"\udfff": 1}
    error = _refused(tmp_path, raw=json.dumps(data).encode())
    assert error.field == "performance.calibration" and "keys of Unicode text" in error.reason
    data["performance"]["calibration"] = {}
    _write(tmp_path, data)
    project = load_project(tmp_path)
    with pytest.raises(ProjectError, match=r"motions\[0\]\.label: expected a string of Unicode text"):
        project.set_label("jab_1", "left \udc80 jab")
    with pytest.raises(ProjectError, match="nested deeper than"):
        project.set_setting("calibration", {"deep": json.loads("[" * 200 + "]" * 200)})
    save_project(project)
    assert load_project(tmp_path) == project


def test_an_integer_too_large_for_a_float_is_refused_in_an_edit(tmp_path):
    """float(10**400) raises OverflowError, which the checkers let out."""
    _write(tmp_path, _v1_data(tmp_path))
    project = load_project(tmp_path)
    with pytest.raises(ProjectError, match=r"performance\.filter_window_ms: expected a number >= 0"):
        project.set_setting("filter_window_ms", 10**400)
    with pytest.raises(ProjectError, match=r"action_models\[1\]\.radius: expected \"auto\" or a number > 0"):
        project.set_selection_radius("kick", -(10**400))


def test_paths_too_long_for_the_file_system_are_refused_or_missing(tmp_path):
    """Found by scripts/fuzz.py: a name or a path too long for the system raised OSError
    (ENAMETOOLONG) out of is_file() in the build."""
    data = _v1_data(tmp_path)
    data["motions"][0]["path"] = "x" * 256 + ".bvh"
    error = _refused(tmp_path, data)
    assert (error.field, error.reason.split(",")[0]) == ("motions[0].path", "expected a path relative to the project folder")
    data["motions"][0]["path"] = "a/" * 3000 + "take.bvh"  # every name short, the whole past PATH_MAX
    _write(tmp_path, data)
    project = load_project(tmp_path)
    assert missing_motions(project) == ["jab_1"]
    with pytest.raises((ModelError, BVHError, ProjectError)):
        project.build()


@pytest.mark.parametrize("calibration, reason", [
    ({"left": []}, "not a calibration: calibration of the left hand must be an object"),
    ({"right": {"palm_range": [1e-320, 1, 1]}}, "not a calibration: calibration palm_range must be at least 0.001"),
    ({"left": {"palm_neutral": [1e308, 0, 0]}}, "not a calibration: calibration palm_neutral must be 3 finite numbers"
                                                " within ±1e+06"),
    ({"left": {"finger_bent_deg": "abc"}}, "not a calibration: could not convert string to float: 'abc'"),
])
def test_a_calibration_the_build_cannot_use_is_refused_at_load(tmp_path, calibration, reason):
    """Found by scripts/fuzz.py: {"left": []} loaded, then the build raised ValueError."""
    data = _v1_data(tmp_path)
    data["performance"]["calibration"] = calibration
    error = _refused(tmp_path, data)
    assert (error.field, error.reason) == ("performance.calibration", reason)


def test_the_autosave_is_read_as_carefully(tmp_path):
    data = _v1_data(tmp_path)
    _write(tmp_path, data)
    (tmp_path / "project.json.autosave").write_bytes(b'{"schema_version": 1, "motions": [' * 2000)
    with pytest.raises(ProjectError) as caught:
        load_autosave(tmp_path)
    assert caught.value.file == str(tmp_path / "project.json.autosave")


def test_stale_temporaries_of_killed_saves_are_removed_by_the_next_save(tmp_path):
    data = _v1_data(tmp_path)
    file = _write(tmp_path, data)
    old, young = tmp_path / ".project.json.0badf00d.tmp", tmp_path / ".project.json.1234abcd.tmp"
    other = [tmp_path / ".project.json.autosave.0badf00d.tmp", tmp_path / ".project.json.notours.tmp"]
    for path in [old, young, *other]:
        path.write_text("{half a proj")
    past = time.time() - STALE_SECONDS - 5
    for path in [old, *other]:
        os.utime(path, (past, past))
    save_project(load_project(tmp_path))
    assert not old.exists() and young.exists() and all(p.exists() for p in other)
    assert remove_stale_temporaries(file, older_than=-1) == [young]
    with atomic_write(tmp_path / "project.json.autosave") as out:
        out.write("{}")
    assert not other[0].exists() and other[1].exists()


def test_the_demo_project_loads_and_its_trims_fit(tmp_path):
    """The frame check reads real motion files (`bvh.frame_count`) and accepts every demo trim."""
    demo = tmp_path / "demo"
    shutil.copytree(os.path.join(os.path.dirname(__file__), "..", "projects", "demo"), demo)
    project = load_project(demo)
    from studio.motion import bvh

    for clip in project.motions:
        frames = bvh.frame_count(project.motion_path(clip.id))
        assert frames == bvh.load(project.motion_path(clip.id)).num_frames
        assert clip.trim[1] <= frames
    assert np.all([clip.trim[0] < clip.trim[1] for clip in project.motions])
