"""Mutated Leap WebSocket messages and OSC datagrams between good frames: every message counted
once, no good frame lost or stale, every hand usable, the controls finite, no warning, nothing
printed; streamed live to started devices, the counts equal the offline ones
(tests/fuzzing/devices.py)."""
import json
import random

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

pytest.importorskip("websockets", reason="the ultraleap tests need the websockets package")
pytest.importorskip("pythonosc", reason="the OSC tests need the python-osc package")

from fuzzing import LOADED, REFUSED  # noqa: E402
from fuzzing import devices as fuzz  # noqa: E402

FUZZ = dict(deadline=None, derandomize=True, database=None,
            suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


@pytest.fixture(scope="module")
def frames(data_dir):
    return fuzz.leap_bases(data_dir)


@pytest.fixture(scope="module")
def glove(data_dir):
    return fuzz.glove_bases(data_dir)


@settings(max_examples=150, **FUZZ)
@given(rng=st.randoms(use_true_random=False))
def test_mutated_leap_messages(frames, rng):
    at = rng.randrange(fuzz.AROUND, len(frames) - fuzz.AROUND)
    assert fuzz.check_leap(fuzz.mutate_leap(rng, frames[at]), frames, at) in (LOADED, REFUSED)


@settings(max_examples=150, **FUZZ)
@given(rng=st.randoms(use_true_random=False))
def test_mutated_osc_datagrams(glove, rng):
    at = rng.randrange(fuzz.AROUND, len(glove) - fuzz.AROUND)
    assert fuzz.check_osc(fuzz.mutate_osc(rng, glove[at]), glove, at) in (LOADED, REFUSED)


def test_live_streams_count_as_offline(frames, glove):
    rng = random.Random(7)
    messages, datagrams = [], []
    for _ in range(60):
        at = rng.randrange(fuzz.AROUND, len(frames) - fuzz.AROUND)
        messages += [json.dumps(frames[at - 1]), fuzz.mutate_leap(rng, frames[at])]
        datagrams += fuzz.udp_sized(fuzz.mutate_osc(rng, glove[at])) + [fuzz.osc_bundle(fuzz.osc_frame(glove[at]))]
    for live, offline, printed in (fuzz.live_leap(messages), fuzz.live_osc(datagrams)):
        assert live == offline and printed == ""
        assert offline.frames >= 60 and offline.malformed > 0
