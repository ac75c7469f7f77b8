import json

import numpy as np
import pytest

from studio.runtime.controls import Controls, read_controls_jsonl


def write(tmp_path, lines):
    path = tmp_path / "script.jsonl"
    path.write_text("\n".join(lines) + "\n")
    return path


def test_reads_steps_and_pads_short_lists(tmp_path):
    path = write(tmp_path, [
        '{"dt": 0.0, "theta": [0.5, -0.25, 1, 0, 0, 0], "phi": [0.1, 0.2, 0.3], "t": -1, "s": [0.2, -0.4], "execute": false}',
        "",
        '{"dt": 0.0167, "theta": [1.0], "phi": [], "t": 0.5, "s": [0, 0], "execute": true}',
        '{"dt": 0.0167}',
    ])
    steps = read_controls_jsonl(path)
    assert [dt for dt, _ in steps] == [0.0, 0.0167, 0.0167]
    first, second, third = (c for _, c in steps)
    np.testing.assert_array_equal(first.theta, [0.5, -0.25, 1, 0, 0, 0])
    np.testing.assert_array_equal(second.theta, [1, 0, 0, 0, 0, 0])
    np.testing.assert_array_equal(second.phi, [0, 0, 0])
    assert (second.t, second.execute) == (0.5, True)
    assert third == Controls.neutral(6, 3)
    np.testing.assert_array_equal(read_controls_jsonl(path, k=8, n_phi=5)[0][1].phi, [0.1, 0.2, 0.3, 0, 0])


def test_round_trips_controls_to_dict(tmp_path):
    controls = Controls(theta=[0.1, -0.9], phi=[0.5], t=0.25, s=[-1.0, 1.0], execute=True)
    path = write(tmp_path, [json.dumps({"dt": 0.01, **controls.to_dict()})])
    assert read_controls_jsonl(path) == [(0.01, controls)]


@pytest.mark.parametrize(
    "line, message",
    [
        ('{"dt": 0.1, "theta": [1.5]}', r"theta: expected a list of at most 1 numbers in \[-1, 1\] \(the pose "
                                        r"model's components\), got \[1.5\]$"),
        ('{"theta": [0.1]}', "missing dt"),
        ('{"dt": -0.1}', "dt: expected a number of seconds >= 0, got -0.1$"),
        ('{"dt": "0.1"}', 'dt: expected a number of seconds >= 0, got "0.1"$'),
        ('{"dt": 0.1, "s": [0.1]}', r"s: expected a list of 2 numbers in \[-1, 1\], got \[0.1\]$"),
        ('{"dt": 0.1, "phi": [NaN]}', r"phi: .*, got \[NaN\]$"),
        ('{"dt": 0.1, "theta": "up"}', 'theta: .*, got "up"$'),
        ('{"dt": 0.1, "t": "fast"}', r'^[^ ]*:3: t: expected a number in \[-1, 1\], got "fast"$'),
        ('{"dt": 0.1, "t": true}', r"t: expected a number in \[-1, 1\], got true$"),
        ('{"dt": 0.1, "execute": 1}', "execute: expected true or false, got 1$"),
        ('{"dt": 0.1, "speed": 2}', "unknown keys"),
        ('{"dt": 0.1,', "Expecting"),
        ("[0.1]", "JSON object"),
    ],
)
def test_a_bad_line_names_the_file_and_line(tmp_path, line, message):
    path = write(tmp_path, ['{"dt": 0.0}', "", line])
    with pytest.raises(ValueError, match=message) as error:
        read_controls_jsonl(path)
    assert f"{path}:3:" in str(error.value)


def test_too_long_a_list_for_the_model_is_refused(tmp_path):
    path = write(tmp_path, ['{"dt": 0.0, "theta": [0, 0, 0, 0]}'])
    with pytest.raises(ValueError, match=r"script.jsonl:1: theta: expected a list of at most 3 numbers in \[-1, 1\] "
                                         r"\(the pose model's components\), got 4 values$"):
        read_controls_jsonl(path, k=3)


def test_controls_are_immutable_values():
    controls = Controls.neutral(2, 1)
    with pytest.raises(ValueError):
        controls.theta[0] = 1.0
    assert controls != Controls.neutral(3, 1)
    with pytest.raises(ValueError, match=r"\[-1, 1\]"):
        Controls(theta=[0.0], phi=[], t=2.0)
