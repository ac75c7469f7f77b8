"""Action models (METHOD §6, Eq. 5–8): affine blend, key-pose reproduction in mm, time warp."""
import numpy as np
import pytest

from studio.model.action_model import warp


@pytest.fixture(params=["jab", "walk", "turn"])
def model(request, small_built):
    return small_built.action(request.param)


def test_three_examples_span_two_components_and_the_third_is_reported(model):
    assert len(model.examples) == 3
    assert (model.n_phi, model.pca.dropped) == (2, 1)
    assert list(model.assignment.component) == ["left_index", "left_middle"]  # the ring finger does nothing


def test_zero_phi_gives_the_uniform_blend_and_a_real_pose(model):
    np.testing.assert_allclose(model.blend(np.zeros(3)), np.full(3, 1 / 3), atol=1e-12)
    pose = model.key_pose(np.zeros(3))
    assert np.isfinite(pose.global_positions).all()
    assert pose.global_positions[:, 1].max() > 1.2  # a standing body, not a heap of zeros


def test_blend_weights_are_affine_for_any_phi(model):
    rng = np.random.default_rng(5)
    for phi in rng.uniform(-1, 1, (20, 3)):
        assert model.blend(phi).sum() == pytest.approx(1.0, abs=1e-12)


def test_each_examples_own_weights_reproduce_its_key_pose_within_1mm(model, small_built):
    features = small_built.features
    body = [j for j in range(small_built.character.skeleton.num_joints) if j not in features.ancestors]
    for i, example in enumerate(model.examples):
        phi = model.phi_of_weights(model.example_weights[i])
        assert np.abs(phi).max() <= 1.0 + 1e-12
        np.testing.assert_allclose(model.blend(phi), np.eye(3)[i], atol=1e-9)
        shaped = model.pose_at(phi, model.t_key).global_positions
        own = features.decode(example.features[example.key]).global_positions
        assert 1000 * np.linalg.norm(shaped[body] - own[body], axis=-1).max() < 1.0


def test_phi_plus_minus_one_moves_the_key_pose(model):
    base = model.key_pose(np.zeros(3)).global_positions
    for j in range(model.n_phi):
        phi = np.zeros(3)
        phi[j] = 1.0
        plus = model.key_pose(phi).global_positions
        phi[j] = -1.0
        minus = model.key_pose(phi).global_positions
        assert np.linalg.norm(plus - minus, axis=-1).max() > 0.02  # visibly different (> 2 cm)
        assert not np.allclose(plus, base)


def test_time_warp_aligns_start_key_and_end():
    assert warp(0.0, 0.4, 30, 101) == 0.0
    assert warp(0.4, 0.4, 30, 101) == pytest.approx(30.0)
    assert warp(1.0, 0.4, 30, 101) == pytest.approx(100.0)
    assert warp(0.2, 0.4, 30, 101) == pytest.approx(15.0)
    assert warp(0.7, 0.4, 30, 101) == pytest.approx(65.0)
    assert warp(1.5, 0.4, 30, 101) == pytest.approx(100.0)  # clamped


def test_every_example_is_at_its_key_pose_at_t_key(model):
    for e in model.examples:
        assert warp(model.t_key, model.t_key, e.key, len(e.features)) == pytest.approx(e.key)


def test_one_time_gives_what_a_batch_of_times_gives(model):
    """A performance step samples one time on floats (action_model._frames_at); previews sample
    arrays of times through warp and _sample: the same poses and contacts, to rounding."""
    times = np.concatenate([[-0.5, 0.0, model.t_key, 1.0, 1.5], np.linspace(0.0, 1.0, 41)])
    for phi in (np.zeros(model.n_phi), np.ones(model.n_phi), np.linspace(-1.0, 1.0, model.n_phi)):
        poses, contacts = model.at(phi, times)
        for t, pose, contact in zip(times, poses, contacts):
            one_pose, one_contact = model.at(phi, float(t))
            np.testing.assert_allclose(one_pose, pose, rtol=0, atol=1e-12)
            np.testing.assert_allclose(one_contact, contact, rtol=0, atol=1e-12)
