"""Foot contacts detected in real examples, the pelvis shift that lets the legs reach, the foot lock
that keeps a planted foot still in the world, and the transition limiter."""
import numpy as np
import pytest

from studio.model.action_model import DURATION_STEP
from studio.model.contacts import detect_contacts
from studio.model.legs import REACH_MARGIN_M, reach_shift
from studio.runtime.blend_limit import limited_progress
from studio.runtime.foot_lock import FootLock


def _runs(flags):
    edges = np.flatnonzero(np.diff(np.concatenate([[0], flags.astype(int), [0]])))
    return list(zip(edges[::2], edges[1::2]))


def test_a_walk_always_has_a_foot_down_and_swings_each_foot(small_built):
    walk = small_built.action("walk")
    for example in walk.examples:
        contacts = example.contacts  # (T, 4) heel_l, toe_l, heel_r, toe_r
        down = contacts.reshape(-1, 2, 2).any(axis=2)  # per foot
        assert down.any(axis=1).mean() >= 0.8  # walking has no flight phase (heel strikes land fast)
        for side in range(2):
            swings = [b - a for a, b in _runs(~down[:, side])]
            assert max(swings, default=0) * example.frame_time >= 0.2  # each foot swings (> 0.2 s)


def test_contacts_need_a_low_and_slow_point(small_built):
    floor = small_built.features.floor
    t = np.arange(30) / 30
    still = np.tile(np.array([0.0, floor[0], 0.0]), (30, 4, 1)).astype(float)
    still[:, :, 1] = floor
    assert detect_contacts(still, 1 / 30, floor).all()
    lifted = still.copy()
    lifted[:, :, 1] += 0.05  # 5 cm up
    assert not detect_contacts(lifted, 1 / 30, floor).any()
    sliding = still.copy()
    sliding[:, :, 2] = (t * 0.5)[:, None]  # 0.5 m/s along the floor
    assert not detect_contacts(sliding, 1 / 30, floor).any()


def test_reach_shift_lowers_the_pelvis_by_what_a_straight_leg_lacks():
    hips = [(0.1, 0.9, 0.0), (-0.1, 0.9, 0.0)]
    reach = [0.8, 0.8]
    targets = [(0.1, 0.0, 0.0), (-0.1, 0.2, 0.0)]  # the left ankle 10 cm beyond reach, below
    shift = reach_shift(hips, targets, reach)  # the knee kept REACH_MARGIN_M short of straight
    np.testing.assert_allclose(shift, [0.0, -0.1 - REACH_MARGIN_M, 0.0], atol=2e-5)
    assert not any(reach_shift(hips, [(x, y + 0.2, z) for x, y, z in targets], reach))  # both within reach: no shift
    apart = np.array([[0.4, 0.1, 0.3], [-0.3, 0.0, -0.2]])  # both legs short, apart: both reached
    moved = np.array(hips) + reach_shift(hips, apart.tolist(), reach)
    assert (np.linalg.norm(apart - moved, axis=-1) <= np.array(reach) - REACH_MARGIN_M + 1e-6).all()


def test_a_planted_foot_stays_in_the_world_while_the_blend_and_the_coordinates_move(small_built):
    features = small_built.features
    lock = FootLock(features)
    f = small_built.pose.feature(np.zeros(small_built.pose.k))
    position, yaw = np.zeros(3), 0.0
    first = lock.apply(f, np.ones(4), position, yaw, 1 / 60, 1.0)
    ankles = lambda g, p, y: features.decode(g, p, y).global_positions[features.ankles]  # noqa: E731
    planted = ankles(first, position, yaw)
    for i in range(1, 40):
        moved = features.shift(f, [0.004 * i, 0.0, 0.0])  # the blend slides the feet 24 cm/s
        if i == 20:  # the character's coordinates advance and turn (an action that moves the body ended)
            position, yaw = np.array([0.3, 0.0, 0.5]), 0.4
        g = lock.apply(features.reframe(moved, position, yaw) if i >= 20 else moved, np.ones(4), position, yaw,
                       1 / 60, 1.0)
        np.testing.assert_allclose(ankles(g, position, yaw), planted, atol=1e-9)
    last = features.reframe(features.shift(f, [0.156, 0.0, 0.0]), position, yaw)
    shown = planted
    for _ in range(12):  # lifted (after LIFT_S): the feet glide back into the blend, never faster than 1 m/s
        now = ankles(lock.apply(last, np.zeros(4), position, yaw, 1 / 60, 1.0), position, yaw)
        assert np.linalg.norm(now - shown, axis=-1).max() <= 1.0 / 60 + 1e-9
        shown = now
    assert not lock.planted.any() and np.linalg.norm(shown - planted, axis=-1).max() > 0.005


def test_a_transition_slows_where_it_would_fling_a_joint():
    previous = np.zeros((2, 3))
    source, target = np.zeros((2, 3)), np.array([[0.0, 0.0, 0.0], [0.5, 0.0, 0.0]])  # one joint 50 cm away
    assert limited_progress(0.0, 0.1, previous, source, target, 1.0) == 0.1  # 5 cm allowed: the full step
    slow = limited_progress(0.0, 0.1, previous, source, target, 0.02)  # 2 cm allowed
    assert slow == pytest.approx(0.0375) and 0.5 * slow <= 0.02


def test_an_extrapolating_phi_plays_no_joint_faster_than_the_examples(small_built):
    walk = small_built.action("walk")
    body = [j for j in range(small_built.character.skeleton.num_joints) if j not in small_built.features.ancestors]
    for phi in (np.ones(walk.n_phi), -np.ones(walk.n_phi), np.array([1.0, -1.0])):
        duration = walk.duration(phi)
        assert duration >= walk.recorded_duration(phi) >= min(e.duration for e in walk.examples)
        times = np.linspace(0.0, 1.0, 200)
        positions = small_built.features.decode(walk.feature_at(phi, times)).global_positions[:, body]
        speed = np.linalg.norm(np.diff(positions, axis=0), axis=-1).max() / (duration / 199)
        assert speed <= 1.05 * walk.top_speed
    assert walk.duration(np.full(walk.n_phi, 0.3)) == walk.duration(np.full(walk.n_phi, 0.3 + DURATION_STEP / 4))


def test_a_project_of_cmu_takes_stands_its_idle_feet_on_the_floor(data_dir, tmp_path):
    """Captures do not share a floor: CMU 01_01's standing feet are 2.2 cm higher over its y = 0 than
    Bandai's, the Xia retargets' 4.3 cm lower. A project whose character is 01_01 held its idle toes
    2.9-3.4 cm too high (3.2 cm of air under the drawn feet); now its feet stand as Bandai's, their
    lowest joint SOLE_CLEARANCE leg lengths over the floor."""
    from studio.model.character import SOLE_CLEARANCE, character_of
    from studio.motion import bvh
    from studio.motion.units import leg_length
    from studio.project import Project, UndoStack
    from studio.project.importing import import_command, import_motions

    for rel, low, high in (("cmu/jump/01_01.bvh", 1.8, 2.6), ("cmu/walk/xia_neutral_01_000.bvh", -4.7, -3.9),
                           ("bandai/walk/dataset-1_walk_normal_001.bvh", 0.0, 0.0)):
        assert low <= 100 * character_of(bvh.load(data_dir / rel)).lift <= high, rel  # cm; Bandai's as it is
    project = Project(folder=tmp_path)
    files = [data_dir / "cmu/jump/01_01.bvh", data_dir / "cmu/walk/xia_neutral_01_000.bvh"]
    UndoStack().push(import_command(project, import_motions(project, files).clips))
    for frame in (100, 1200, 1450, 2000):  # 01_01 standing between hops
        project.add_pose_example("01_01", frame)
    built = project.build()
    character = built.character
    idle = built.pose.synthesize(np.zeros(built.pose.k)).global_positions
    clearance = SOLE_CLEARANCE * leg_length(character.skeleton, character.roles) * character.metres_per_unit
    for side in "lr":
        lowest = idle[[character.roles[f"ankle_{side}"], character.roles[f"toes_{side}"]], 1].min()
        assert 0 <= lowest - clearance < 0.013  # m; it was 0.029-0.034
