"""Mutated project files (the small real project and the frozen v1 file, as JSON trees and as
bytes) either load, save, read back equal and build (or refuse to build with a typed error), or
raise `ProjectError` naming project.json and leave it as it was (tests/fuzzing/project.py)."""
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzing import LOADED, REFUSED
from fuzzing import project as fuzz


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz_project")


@pytest.fixture(scope="module")
def bases(data_dir, folder):
    return fuzz.bases(data_dir, folder)


def test_the_bases_load_and_build(bases, folder):
    import json

    assert [fuzz.check(json.dumps(data).encode(), folder) for data in bases] == [LOADED, LOADED]


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(rng=st.randoms(use_true_random=False))
def test_mutated_project_loads_or_raises_project_error(bases, folder, rng):
    assert fuzz.check(fuzz.mutate(rng, rng.choice(bases)), folder) in (LOADED, REFUSED)
