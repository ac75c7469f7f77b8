"""Every sub-command on bad input: one line that names the file and what is wrong, never a Python
traceback or "[Errno 2]" (found by driving the command line as a user would)."""
import argparse
import os
import subprocess
import sys

import pytest

from studio.cli import _parser, main


def test_a_stdout_closed_early_ends_quietly(data_dir):
    """`studio inspect FILE | head` closes the pipe before studio writes: no BrokenPipeError traceback."""
    read, write = os.pipe()
    os.close(read)  # nobody will read: the first write fails with EPIPE
    try:
        run = subprocess.run([sys.executable, "-m", "studio", "inspect", str(data_dir / "cmu" / "jump" / "01_01.bvh")],
                             stdout=write, stderr=subprocess.PIPE, text=True, timeout=120)
    finally:
        os.close(write)
    assert run.returncode == 1
    assert run.stderr == ""


def test_propose_names_a_missing_file_once(tmp_path, capsys):
    missing = tmp_path / "gone.bvh"
    assert main(["propose", str(missing)]) == 2
    err = capsys.readouterr().err
    assert err.count(str(missing)) == 1 and "cannot open" in err


def test_build_says_what_is_not_a_project(tmp_path, capsys):
    take = tmp_path / "take.bvh"
    take.write_text("HIERARCHY\n")
    assert main(["build", str(tmp_path)]) == 1
    assert capsys.readouterr().err == f"studio build: {tmp_path}: not a studio project folder (it has no project.json)\n"
    assert main(["build", str(take)]) == 1
    assert capsys.readouterr().err == f"studio build: {take}: a file, not a project folder (a folder with a project.json)\n"


def test_perform_names_a_missing_input_without_errno(small_project, tmp_path, capsys):
    missing = tmp_path / "none.jsonl"
    assert main(["perform", str(small_project), "--input", str(missing)]) == 1
    assert capsys.readouterr().err == f"studio perform: {missing}: No such file or directory\n"


def test_perform_refuses_an_output_folder_that_does_not_exist_before_performing(small_project, tmp_path, capsys):
    controls = tmp_path / "c.jsonl"
    controls.write_text('{"dt": 0.1}\n')
    out = tmp_path / "no" / "such" / "take.bvh"
    assert main(["perform", str(small_project), "--input", str(controls), "--output", str(out)]) == 1
    err = capsys.readouterr().err
    assert err == f"studio perform: {out}: the folder {out.parent} does not exist\n" and ".tmp" not in err


@pytest.mark.parametrize("content", [b"5\n", b"\xff\xfe{\"dt\": 1}\n", b"[1, 2]\n"])
def test_perform_on_a_jsonl_with_no_frames_says_so(small_project, tmp_path, capsys, content):
    """A first line that is a number used to raise TypeError (`"dt" in 5`); bytes that are not UTF-8
    were reported without the file; either, with no hand frame at all, performed nothing and exited 0."""
    stream = tmp_path / "bad.jsonl"
    stream.write_bytes(content)
    assert main(["perform", str(small_project), "--input", str(stream)]) == 1
    assert capsys.readouterr().err == f"studio perform: {stream}: no hand frames in it (1 of 1 message(s) malformed)\n"


def test_perform_with_nothing_to_write_says_how_to_get_output(small_project, tmp_path, capsys):
    controls = tmp_path / "c.jsonl"
    controls.write_text('{"dt": 0.5}\n{"dt": 0.5}\n')
    assert main(["perform", str(small_project), "--input", str(controls)]) == 0
    out, err = capsys.readouterr()
    assert out == "" and err == ("studio perform: performed 2 step(s), 0.50 s; nothing written "
                                 "(give --output take.bvh, --report or --vmc)\n")


def test_build_text_numbers_components_from_one_as_the_gui(small_project, capsys):
    assert main(["build", str(small_project)]) == 0
    rows = [line.split()[0] for line in capsys.readouterr().out.splitlines() if line.startswith("  PC")]
    assert rows[:2] == ["PC1", "PC2"] and "PC0" not in rows


def test_every_argument_has_help():
    parser = _parser()
    commands = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction)).choices
    for name, command in commands.items():
        for action in command._actions:
            if not isinstance(action, argparse._HelpAction):
                assert action.help, f"studio {name}: {action.dest} has no help"
