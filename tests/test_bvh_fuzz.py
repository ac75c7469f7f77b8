"""Mutated real BVH files either load (finite positions, saved and read back to the same numbers)
or raise `BVHError` with a line inside the file: never another exception, never another warning,
never a hang (tests/fuzzing/bvh.py; scripts/fuzz.py runs 10,000 of these)."""
import warnings

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from studio.motion import bvh

from fuzzing import LOADED, REFUSED
from fuzzing import bvh as fuzz


@pytest.fixture(scope="module")
def bases(data_dir):
    return fuzz.bases(data_dir)


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


def test_bases_load_clean(bases, workdir):
    assert len(bases) == len(fuzz.SOURCES)
    for k, data in enumerate(bases):
        (workdir / f"base{k}.bvh").write_bytes(data)
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            assert bvh.load(workdir / f"base{k}.bvh").num_frames == fuzz.ROWS_KEPT


@settings(max_examples=150, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(rng=st.randoms(use_true_random=False))
def test_mutated_file_loads_or_raises_bvherror(bases, workdir, rng):
    assert fuzz.check(fuzz.mutate(rng, rng.choice(bases)), workdir) in (LOADED, REFUSED)
