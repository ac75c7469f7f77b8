"""PCA (Eq. 1) against an independent SVD, Eq. 2–3 synthesis, degenerate inputs."""
import numpy as np
import pytest

from studio.model.pca import ModelError, fit_pca


@pytest.fixture
def examples():
    rng = np.random.default_rng(7)
    basis = rng.normal(size=(4, 30))
    return rng.normal(size=(15, 4)) * [3.0, 2.0, 1.0, 0.5] @ basis + rng.normal(size=30)


def test_components_match_svd_of_centred_data(examples):
    pca = fit_pca(examples, 4)
    centred = examples - examples.mean(axis=0)
    _, singular, vt = np.linalg.svd(centred, full_matrices=False)
    np.testing.assert_allclose(pca.eigenvalues, singular[:4] ** 2 / (len(examples) - 1), rtol=1e-10)
    for j in range(4):  # same axes up to sign
        assert abs(abs(pca.components[:, j] @ vt[j]) - 1.0) < 1e-10
    np.testing.assert_allclose(pca.components.T @ pca.components, np.eye(4), atol=1e-12)
    assert pca.total_variance == pytest.approx(np.trace(np.cov(examples.T)))


def test_eq1_diagonalises_the_covariance(examples):
    pca = fit_pca(examples, 4)
    covariance = np.cov(examples.T)
    np.testing.assert_allclose(pca.components.T @ covariance @ pca.components, np.diag(pca.eigenvalues), atol=1e-9)


def test_zero_controls_give_the_average_exactly(examples):
    pca = fit_pca(examples, 3)
    assert np.array_equal(pca.synthesize(pca.weights(np.zeros(3))), examples.mean(axis=0))


def test_eq3_maps_plus_minus_one_to_the_example_extremes(examples):
    pca = fit_pca(examples, 3)
    w = (examples - pca.mean) @ pca.components
    assert pca.w_min.max() < 0 < pca.w_max.min()
    np.testing.assert_allclose(pca.weights(np.ones(3)), w.max(axis=0))
    np.testing.assert_allclose(pca.weights(-np.ones(3)), w.min(axis=0))
    np.testing.assert_allclose(pca.weights([0.5, -0.5, 0.0]), [0.5 * w.max(0)[0], 0.5 * w.min(0)[1], 0.0])


def test_fewer_variance_directions_than_k_are_dropped_and_counted(examples):
    pca = fit_pca(examples[:3], 3)  # 3 examples span 2 dimensions
    assert (pca.k, pca.dropped) == (2, 1)
    assert np.isfinite(pca.components).all()


@pytest.mark.parametrize("data, message", [
    (np.zeros((1, 5)), "at least 2 example poses, has 1"),
    (np.ones((4, 5)), "all 4 example poses are identical"),
    (np.array([[0.0, np.nan], [1.0, 2.0]]), "NaN"),
])
def test_degenerate_input_is_a_clear_model_error(data, message):
    with pytest.raises(ModelError, match=message):
        fit_pca(data, 6)
