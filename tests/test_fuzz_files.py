"""Mutated controls files, studio hand streams and Leap recordings (made from a real recording):
read, or refused by their reader's error naming the file; never another exception or a warning
(tests/fuzzing/files.py)."""
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from fuzzing import LOADED, REFUSED
from fuzzing import files as fuzz
from fuzzing.mutate import HOSTILE


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz_files")


@pytest.fixture(scope="module")
def bases(data_dir, folder):
    return fuzz.bases(data_dir, folder)


def test_the_bases_read(bases, folder):
    assert [fuzz.check(kind, bases[kind], folder) for kind in fuzz.KINDS] == [LOADED] * 4


@settings(max_examples=200, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(rng=st.randoms(use_true_random=False))
def test_mutated_files_read_or_raise_their_error(bases, folder, rng):
    kind = rng.choice(fuzz.KINDS)
    assert fuzz.check(kind, fuzz.mutate(rng, bases[kind]), folder) in (LOADED, REFUSED)


def test_a_case_is_the_same_alone_or_after_others(bases):
    """The regression: mutate_tree put HOSTILE's own lists into the trees and later edits changed
    them, so from case 106 on a case depended on the cases before it (`--seed S --cases 1` did not
    replay it) and `fuzz.py files` case 5,746 looped for good, growing to 21 GB."""
    def case(seed):
        rng = random.Random(seed)
        kind = rng.choice(fuzz.KINDS)
        return fuzz.mutate(rng, bases[kind])

    hostile = repr(HOSTILE)
    after_others = [case(seed) for seed in range(400)]
    assert repr(HOSTILE) == hostile
    assert [case(seed) for seed in (399, 250, 106)] == [after_others[seed] for seed in (399, 250, 106)]
