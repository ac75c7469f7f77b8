"""Principal component analysis of feature vectors and Eq. 2–3 synthesis (METHOD §4)."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np


class ModelError(ValueError):
    """A model that cannot be built from its examples; the message says why."""


RELATIVE_TOLERANCE = 1e-9


@dataclass(frozen=True)
class PCA:
    """mean (D,) = f_average; components (D, k) = columns p_j; eigenvalues (k,) = λ_j;
    total_variance = trace C; w_min, w_max (k,) = the examples' extreme weights (Eq. 3);
    dropped = how many of the requested components had no variance."""

    mean: np.ndarray
    components: np.ndarray
    eigenvalues: np.ndarray
    total_variance: float
    w_min: np.ndarray
    w_max: np.ndarray
    dropped: int = 0

    @property
    def k(self) -> int:
        return self.components.shape[1]

    @property
    def explained(self) -> np.ndarray:
        """(k,) fraction of the total variance each component explains."""
        return self.eigenvalues / self.total_variance

    def project(self, f: np.ndarray) -> np.ndarray:
        """(..., D) feature vectors -> (..., k) weights w = Pᵀ (f − f_average)."""
        return (f - self.mean) @ self.components

    def weights(self, theta: np.ndarray) -> np.ndarray:
        """Eq. 3: (..., k) controls θ in [-1, 1] -> weights, w_max·θ for θ ≥ 0, −w_min·θ below
        (w_min < 0, so θ = −1 gives w_min)."""
        theta = np.asarray(theta, dtype=float)
        return np.where(theta >= 0, self.w_max * theta, -self.w_min * theta)

    def synthesize(self, weights: np.ndarray) -> np.ndarray:
        """Eq. 2: f = Σ_j w_j p_j + f_average, (..., k) -> (..., D)."""
        return np.asarray(weights) @ self.components.T + self.mean

    def flipped(self, signs: np.ndarray) -> "PCA":
        """The same model with component j negated where signs[j] < 0: p_j -> -p_j, and its
        example weights' range [w_min, w_max] -> [-w_max, -w_min] (Eq. 3 stays the examples' range)."""
        negate = np.asarray(signs) < 0
        return replace(self, components=np.where(negate, -self.components, self.components),
                       w_min=np.where(negate, -self.w_max, self.w_min), w_max=np.where(negate, -self.w_min, self.w_max))


def fit_pca(examples: np.ndarray, k: int, what: str = "model") -> PCA:
    """Eq. 1 on (N, D) example feature vectors: eigen-decomposition of the covariance C of
    f'_i = f_i − f_average by an exact symmetric solver (LAPACK through numpy.linalg.eigh),
    keeping the k largest components (fewer, and `dropped` says how many, where the examples
    span fewer dimensions). Each component's sign makes its largest entry positive."""
    examples = np.asarray(examples, dtype=float)
    if examples.ndim != 2 or examples.shape[0] < 2:
        raise ModelError(f"{what}: needs at least 2 example poses, has {examples.shape[0] if examples.ndim == 2 else 0}")
    if not np.isfinite(examples).all():
        raise ModelError(f"{what}: the example feature vectors contain NaN or infinity")
    mean = examples.mean(axis=0)
    centred = examples - mean
    covariance = centred.T @ centred / (examples.shape[0] - 1)
    eigenvalues, vectors = np.linalg.eigh(covariance)
    order = np.argsort(eigenvalues)[::-1]
    eigenvalues, vectors = eigenvalues[order], vectors[:, order]
    total = float(eigenvalues.clip(min=0).sum())
    if total <= 0:
        raise ModelError(f"{what}: all {examples.shape[0]} example poses are identical")
    usable = int(np.sum(eigenvalues > RELATIVE_TOLERANCE * total))
    kept = min(k, usable)
    vectors = vectors[:, :kept]
    signs = np.sign(vectors[np.argmax(np.abs(vectors), axis=0), np.arange(kept)])
    vectors = vectors * signs
    w = centred @ vectors
    return PCA(mean, vectors, eigenvalues[:kept], total, w.min(axis=0), w.max(axis=0), dropped=k - kept)
