"""The mark proposer on real Bandai takes: a punch take's strikes, a kick's key pose, a walk's cycles
and base foot, a wave's late time of no return; checked against the demo artist's marks and against
the body's own geometry at the proposed frames."""
import numpy as np
import pytest

from studio.model.character import character_of
from studio.model.proposals import model_no_return, propose
from studio.model.tracks import Tracks, angle_between
from studio.motion import bvh
from studio.motion.motion import Motion


def _load(data_dir, rel):
    motion = bvh.load(data_dir / "bandai" / rel)
    return motion, character_of(motion)


@pytest.fixture(scope="module")
def jabs(data_dir):
    motion, character = _load(data_dir, "punch/dataset-1_punch_normal_001.bvh")
    return motion, character, propose(character, motion)


def test_punch_take_splits_into_its_five_jabs(jabs):
    motion, character, proposal = jabs
    assert proposal.kind.value == "reach" and proposal.effector == "left hand"
    trims = [e.trim.value for e in proposal.examples]
    assert len(trims) == 5
    demo = [(11, 52), (52, 94), (94, 137), (137, 180)]  # projects/demo's jab_1..4
    for (a, b), (c, d) in zip(trims, demo):
        assert (min(b, d) - max(a, c)) / max(b - a, d - c) >= 0.8
    assert all(b1 <= a2 for (_, b1), (a2, _) in zip(trims, trims[1:]))  # in order, not overlapping


def test_jab_keys_are_full_extensions_and_the_back_foot_is_the_base(jabs):
    motion, character, proposal = jabs
    tracks = Tracks.of(character, motion)
    arm = np.linalg.norm(tracks.joint("hand_l") - tracks.joint("upper_arm_l"), axis=1)
    keys = [e.key_frame.value for e in proposal.examples]
    assert np.abs(np.array(keys[:4]) - [30, 71, 114, 156]).max() <= 3
    assert arm[keys].min() >= 0.97 * arm.max()  # the arm is straight at every proposed key
    assert {e.base_foot.value for e in proposal.examples} == {"right"}  # the left foot steps in with each jab
    for e in proposal.examples:
        assert abs(e.orientation.value) <= 10  # the fist goes to +Z (the hips point 71-79° away)
        assert e.key_frame.reason and 0 < e.key_frame.confidence <= 1


def test_kick_key_is_the_foot_at_its_highest(data_dir):
    motion, character = _load(data_dir, "kick/dataset-1_kick_normal_001.bvh")
    proposal = propose(character, motion)
    assert proposal.kind.value == "kick" and proposal.effector == "right foot"
    keys = [e.key_frame.value for e in proposal.examples]
    assert np.abs(np.array(keys) - [60, 194, 326]).max() <= 3
    ankle = Tracks.of(character, motion).joint("ankle_r")[:, 1]
    assert ankle[keys].min() > 0.9  # m above the floor
    assert [e.base_foot.value for e in proposal.examples] == ["left"] * 3
    assert all(e.moves_body for e in proposal.examples)  # the spin lands the body elsewhere
    assert "lifted" in proposal.examples[0].base_foot.reason


def test_walk_cycles_start_on_the_planted_left_foot(data_dir):
    motion, character = _load(data_dir, "walk/dataset-1_walk_normal_001.bvh")
    proposal = propose(character, motion)
    assert proposal.kind.value == "gait" and proposal.moves_body
    tracks = Tracks.of(character, motion)
    cycles = [e.trim.value for e in proposal.examples]
    assert len(cycles) == 5 and all(30 <= b - a <= 36 for a, b in cycles)  # 1.1 s strides at 30 fps
    assert all(b == c for (_, b), (c, _) in zip(cycles, cycles[1:]))  # consecutive cycles join
    for e in proposal.examples:
        start, stop = e.trim.value
        assert e.base_foot.value == "left" and tracks.on_ground("l")[start]
        feet = tracks.foot("l") - tracks.foot("r")
        key = e.key_frame.value
        assert feet[key, 2] == pytest.approx(np.max(feet[start:stop, 2]), abs=0.03)  # left foot farthest ahead
        assert abs(e.orientation.value) <= 10  # the take walks along +Z
    second = proposal.examples[1]
    assert second.trim.value == (52, 84) and abs(second.key_frame.value - 76) <= 3  # projects/demo's walk_normal


def test_a_take_ending_on_a_mid_stance_keeps_its_last_whole_cycle(data_dir):
    # walk-right_tired's last frame, 133, has the ankles 1 cm apart along the travel, closing by 8 cm a
    # frame: the right passes the planted left within the frame after it (benchmarks/marks_reference.json)
    motion, character = _load(data_dir, "step/dataset-1_walk-right_tired_001.bvh")
    tracks = Tracks.of(character, motion)
    trims = [e.trim.value for e in propose(character, motion).examples]
    assert len(trims) == 4 and trims[-1] == (trims[-2][1], motion.num_frames)
    assert all(b == c for (_, b), (c, _) in zip(trims, trims[1:]))
    assert abs(np.diff([b - a for a, b in trims])).max() <= 2  # the last cycle is as long as the others
    assert tracks.on_ground("l")[-1]
    # a cut-off cycle is not proposed: ten frames earlier the right ankle is still far behind
    cut = motion.slice(0, motion.num_frames - 10)
    assert [e.trim.value for e in propose(character, cut).examples] == trims[:3]


def test_walking_backward_faces_away_from_the_travel(data_dir):
    motion, character = _load(data_dir, "step/dataset-1_walk-back_active_001.bvh")
    proposal = propose(character, motion)
    tracks = Tracks.of(character, motion)
    travel = tracks.joint("pelvis")[-1] - tracks.joint("pelvis")[0]
    assert np.degrees(np.arctan2(travel[0], travel[2])) == pytest.approx(180, abs=3)
    assert all(abs(e.orientation.value) <= 15 for e in proposal.examples)
    assert "backward" in proposal.examples[0].orientation.reason


def test_turn_is_one_example_holding_the_turn(data_dir):
    motion, character = _load(data_dir, "turn/dataset-2_walk-turn-left_normal_002.bvh")
    proposal = propose(character, motion)
    [turn] = proposal.examples
    start, stop = turn.trim.value
    facing = np.unwrap(Tracks.of(character, motion).facing)
    assert np.degrees(facing[stop - 1] - facing[start]) >= 75  # most of the 90° turn is inside


def test_wave_is_one_example_with_a_late_no_return(data_dir):
    examples = []
    for n in (1, 2):
        motion, character = _load(data_dir, f"wave/dataset-2_wave-right-hand_normal_00{n}.bvh")
        proposal = propose(character, motion)
        assert proposal.kind.value == "raise" and len(proposal.examples) == 1
        examples += proposal.examples
    assert model_no_return(examples).value >= 0.8  # the hand comes down only at the end


def test_no_return_of_jabs_follows_the_key(jabs):
    no_return = model_no_return(jabs[2].examples)
    assert 0.45 <= no_return.value <= 0.7 and "heads back" in no_return.reason


def test_marks_keep_their_time_at_half_the_frame_rate(data_dir, jabs):
    motion, character, proposal = jabs
    half = Motion(motion.skeleton, motion.translations[::2], motion.euler[::2], 2 * motion.frame_time)
    halved = propose(character, half)
    assert len(halved.examples) == len(proposal.examples)
    for a, b in zip(halved.examples, proposal.examples):
        assert abs(2 * a.key_frame.value - b.key_frame.value) <= 2
        assert a.base_foot.value == b.base_foot.value
        assert np.degrees(angle_between(np.radians(a.orientation.value), np.radians(b.orientation.value))) <= 10


def test_a_still_stretch_proposes_nothing(data_dir):
    motion, character = _load(data_dir, "pose/dataset-1_bow_active_001.bvh")
    held = motion.slice(42, 68)  # the bow held at its bottom
    proposal = propose(character, held)
    assert proposal.kind.value == "still" and proposal.examples == ()
    assert propose(character, motion.slice(0, 2)).examples == ()


def test_hops_are_jumps_keyed_at_the_top_of_each_flight(data_dir):
    motion = bvh.load(data_dir / "cmu" / "jump" / "01_01.bvh")  # CMU subject 1: two-foot hops, 120 fps
    character = character_of(motion)
    proposal = propose(character, motion)
    # shared/data/README.md §4: ten hops (4 toward +Z, turn, 3 toward -Z, turn, 3), apexes from its FK scan
    apexes = [249, 445, 616, 805, 1310, 1568, 1800, 2234, 2453, 2655]
    assert proposal.kind.value == "jump" and len(proposal.examples) == 10
    assert np.abs(np.array([e.key_frame.value for e in proposal.examples]) - apexes).max() <= 3
    tracks = Tracks.of(character, motion)
    pelvis = tracks.joint("pelvis")[:, 1]
    airborne = ~tracks.on_ground("l") & ~tracks.on_ground("r")
    for e in proposal.examples:
        key, take_off = e.key_frame.value, e.no_return_frame.value
        assert airborne[key] and airborne[take_off] and not airborne[take_off - 1]  # in the air; leaves at take-off
        assert pelvis[key] >= pelvis[take_off]  # the top of the flight
        start, stop = e.trim.value
        turn = np.degrees(np.ptp(np.unwrap(tracks.facing[start:stop])))
        assert turn < 20 and stop - start < 1.6 / tracks.frame_time  # one hop, no turn-around in it


def test_feet_standing_between_hops_are_on_the_ground(data_dir):
    """01_01's landings press the ankles 3 cm below where they stand; standing still at the first
    turn-around (frames 1185-1240), both feet are on the ground."""
    motion = bvh.load(data_dir / "cmu" / "jump" / "01_01.bvh")
    tracks = Tracks.of(character_of(motion), motion)
    assert tracks.on_ground("l")[1185:1240].all() and tracks.on_ground("r")[1185:1240].all()


def test_a_forward_jump_is_a_jump_not_a_gait(data_dir):
    motion = bvh.load(data_dir / "cmu" / "jump" / "xia_neutral_16_000.bvh")  # travels 0.7 m, one jump
    proposal = propose(character_of(motion), motion)
    assert proposal.kind.value == "jump" and len(proposal.examples) == 1
    example = proposal.examples[0]
    assert abs(example.key_frame.value - 85) <= 3 and abs(example.no_return_frame.value - 63) <= 3  # README §4
    assert angle_between(np.radians(example.orientation.value), np.radians(-90)) < np.radians(15)  # faces -X


def test_a_hop_from_one_foot_in_place_is_a_jump(data_dir):
    """CMU 131_03 "Start Hop Stop" leaps off the right foot onto the left (README §5: take-off 797,
    apex 812, landing 827); a take in place needs no two-footed take-off."""
    motion = bvh.load(data_dir / "other-skeletons" / "cmu-3dsmax_131_03.bvh")
    proposal = propose(character_of(motion), motion)
    assert proposal.kind.value == "jump" and len(proposal.examples) == 1
    example = proposal.examples[0]
    assert abs(example.key_frame.value - 812) <= 3 and abs(example.no_return_frame.value - 797) <= 3


def test_runs_are_gaits_not_jumps(data_dir):
    """A run's flights follow a one-footed push-off: not a jump."""
    for rel in ("run/dataset-2_run_normal_001.bvh", "dash/dataset-1_dash_active_001.bvh"):
        motion, character = _load(data_dir, rel)
        assert propose(character, motion).kind.value == "gait"


def test_a_high_punch_is_a_reach_not_a_raise(data_dir):
    """Xia's depressed left punch ends 10 cm above the head, the arm 21° above the horizontal."""
    motion = bvh.load(data_dir / "cmu" / "punch" / "xia_depressed_18_000.bvh")
    proposal = propose(character_of(motion), motion)
    assert proposal.kind.value == "reach" and proposal.effector == "left hand"
    (example,) = proposal.examples
    assert abs(example.key_frame.value - 47) <= 3  # README §4: full left-arm extension
    assert angle_between(np.radians(example.orientation.value), np.radians(-93)) < np.radians(15)
