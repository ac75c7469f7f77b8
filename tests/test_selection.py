import numpy as np
import pytest

from studio.model.selection import DEFAULT_RADIUS, SelectionSpace, Selector, auto_radii


def test_gaussian_scores_follow_eq9():
    space = SelectionSpace([[0.0, 0.0], [1.0, 0.0]], radii=[0.5, 2.0])
    d = space.scores([0.5, 0.0])
    # u = 0.5/0.5 = 1 and 0.5/2 = 0.25; B(u) = exp(-u²/2)
    np.testing.assert_allclose(d, [np.exp(-0.5), np.exp(-0.5 * 0.0625)], rtol=1e-12)
    assert space.select([0.5, 0.0]) == 1  # the wider model wins half way
    assert space.select([0.1, 0.0]) == 0


@pytest.mark.parametrize(
    "basis, u1_value",
    [("gaussian", np.exp(-0.5)), ("inverse_multiquadric", 1 / np.sqrt(2)), ("wendland", 0.0)],
)
def test_bases_are_one_at_the_centre(basis, u1_value):
    space = SelectionSpace([[0.0, 0.0]], radii=[1.0], basis=basis)
    np.testing.assert_allclose(space.scores([0.0, 0.0]), [1.0])
    np.testing.assert_allclose(space.scores([0.0, 1.0]), [u1_value], atol=1e-15)


def test_wendland_far_from_all_goes_to_the_nearest_in_radii():
    space = SelectionSpace([[-1.0, 0.0], [1.0, 0.0]], radii=[0.1, 0.1], basis="wendland")
    assert space.scores([0.5, 0.9]).max() == 0.0
    assert space.select([0.5, 0.9]) == 1
    assert space.select([-0.2, 0.9]) == 0


def test_auto_radius_is_nearest_neighbour_distance():
    positions = np.array([[0.0, 0.0], [0.3, 0.4], [2.0, 0.0]])
    np.testing.assert_allclose(auto_radii(positions), [0.5, 0.5, np.hypot(1.7, 0.4)])
    space = SelectionSpace(positions, radii=[None, 0.25, None])
    np.testing.assert_allclose(space.radii, [0.5, 0.25, np.hypot(1.7, 0.4)])


def test_single_or_coincident_models_get_the_default_radius():
    assert SelectionSpace([[0.2, 0.2]]).radii.tolist() == [DEFAULT_RADIUS]
    assert auto_radii(np.array([[0.1, 0.1], [0.1, 0.1]])).tolist() == [DEFAULT_RADIUS] * 2


def test_bad_settings_are_refused():
    with pytest.raises(ValueError, match="positive"):
        SelectionSpace([[0, 0]], radii=[0.0])
    with pytest.raises(ValueError, match="basis"):
        SelectionSpace([[0, 0]], basis="cubic")
    with pytest.raises(ValueError, match="2 radii for 1"):
        SelectionSpace([[0, 0]], radii=[1.0, 1.0])


def test_field_matches_select_point_by_point():
    space = SelectionSpace([[-0.5, -0.5], [0.5, -0.2], [0.0, 0.6]], radii=[None, 0.3, None])
    xs = np.linspace(-1, 1, 7)
    ys = np.linspace(-1, 1, 5)
    winner, score = space.field(xs, ys)
    assert winner.shape == (5, 7) and score.shape == (5, 7)
    for i, y in enumerate(ys):
        for j, x in enumerate(xs):
            assert winner[i, j] == space.select([x, y])
            assert score[i, j] == pytest.approx(space.scores([x, y]).max(), rel=1e-12)
    assert set(np.unique(winner)) == {0, 1, 2}


def test_selector_holds_the_model_while_executing():
    selector = Selector(SelectionSpace([[-0.5, 0.0], [0.5, 0.0]]))
    assert selector.update([-0.6, 0.0], executing=False) == 0
    assert selector.update([0.6, 0.0], executing=True) == 0
    assert selector.update([0.6, 0.0], executing=True) == 0
    assert selector.update([0.6, 0.0], executing=False) == 1
