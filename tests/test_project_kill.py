"""SIGKILL during saves (issue 12): after every kill project.json is the old or a new project, never
a broken one, and the temporary files killed saves leave behind go with the next save."""
import os
import random
import signal
import time

import pytest

from studio.project import load_project, save_project
from studio.project.atomic import STALE_SECONDS

from test_project_file import _v1_data, _write

KILLS = 30


def _saver(folder, slow_disk: bool) -> None:
    """The child: save the project over and over, each time with the next no_return; on a slow
    disk each fsync takes 0.1 s, so most kills land inside a write."""
    if slow_disk:
        fsync = os.fsync
        os.fsync = lambda fd: (time.sleep(0.1), fsync(fd))[1]
    project = load_project(folder)
    for i in range(1, 10**6):
        project.set_no_return("punch", i / 10**6)
        save_project(project)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="needs fork")
def test_a_save_killed_at_any_moment_leaves_a_whole_project(tmp_path):
    _write(tmp_path, _v1_data(tmp_path))
    load_project(tmp_path)  # the child inherits the read motion headers
    rng = random.Random(12)
    last, left_temporaries = 0.0, 0
    for kill in range(KILLS):
        pid = os.fork()
        if pid == 0:  # pragma: no cover - the child never returns
            try:
                _saver(tmp_path, slow_disk=kill % 2 == 1)
            finally:
                os._exit(0)
        time.sleep(rng.uniform(0.05, 0.25))
        os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        saved = load_project(tmp_path).action_model("punch").no_return  # loads: old or new, whole
        assert saved == 0.55 or 0 < saved < 1
        last = saved
        left_temporaries = len(list(tmp_path.glob(".project.json.*.tmp")))
    assert last != 0.55  # the children did save
    assert left_temporaries > 0  # killed inside writes
    past = time.time() - STALE_SECONDS - 1
    for temp in tmp_path.glob(".project.json.*.tmp"):
        os.utime(temp, (past, past))
    save_project(load_project(tmp_path))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["project.json"]
