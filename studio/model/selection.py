"""Action model selection in a 2D space with radial basis functions (METHOD.md §7, Eq. 9).

Each action model k sits at s_k with radius r_k; for a control point s

    d_k = B(|s - s_k| / r_k)                                             (Eq. 9)

and the model with the largest d_k is current. Every basis here is 1 at u = 0 and non-increasing
in u, so d_k is a score in [0, 1]. Ties (the Wendland basis is exactly 0 beyond u = 1, so far from
every model all scores tie at 0) go to the model with the smallest normalised distance u_k, then
to the lowest index.

Automatic radius **[ours]**: r_k = the distance from s_k to its nearest other model, so two
neighbouring models' Gaussian scores cross between them in proportion to their radii. A model
with no other model beside it (a single model, or all models at one point) gets
DEFAULT_RADIUS, which is half the width of the [-1, 1]² selection space.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

DEFAULT_RADIUS = 1.0


def _gaussian(u: np.ndarray) -> np.ndarray:
    return np.exp(-0.5 * u * u)


def _inverse_multiquadric(u: np.ndarray) -> np.ndarray:
    return 1.0 / np.sqrt(1.0 + u * u)


def _wendland(u: np.ndarray) -> np.ndarray:
    # Wendland's C2 function (1 - u)^4 (4u + 1) on [0, 1], 0 beyond.
    v = np.clip(1.0 - u, 0.0, None)
    return v**4 * (4.0 * u + 1.0)


BASES: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "gaussian": _gaussian,  # B(u) = exp(-u²/2)
    "inverse_multiquadric": _inverse_multiquadric,  # B(u) = 1/sqrt(1 + u²)
    "wendland": _wendland,  # B(u) = (1 - u)⁴(4u + 1) for u < 1, else 0
}


def auto_radii(positions: np.ndarray) -> np.ndarray:
    """Nearest-neighbour radius of every model.

    positions: (K, 2) model positions s_k. Returns (K,) r_k = min over j != k of |s_k - s_j|,
    or DEFAULT_RADIUS where that distance is 0 or there is no other model.
    """
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    dist = np.linalg.norm(positions[:, None, :] - positions[None, :, :], axis=-1)
    dist[dist == 0.0] = np.inf  # itself, and any model at the very same point
    nearest = dist.min(axis=1) if len(positions) else np.empty(0)
    return np.where(np.isfinite(nearest), nearest, DEFAULT_RADIUS)


def free_position(positions: np.ndarray | Sequence[Sequence[float]], step: float = 0.05,
                  margin: float = 0.1) -> tuple[float, float]:
    """Where a new model goes **[ours]**: the point of a grid (spacing ``step``) over
    [-1 + margin, 1 - margin]² farthest from every existing s_k, positions (K, 2); the one nearest
    the origin among equals, the origin itself when there is no model yet."""
    positions = np.asarray(positions, dtype=float).reshape(-1, 2)
    axis = np.round(np.arange(-1.0 + margin, 1.0 - margin + step / 2, step), 6)
    grid = np.stack(np.meshgrid(axis, axis), axis=-1).reshape(-1, 2)
    grid = grid[np.lexsort((grid[:, 0], grid[:, 1], np.round(np.linalg.norm(grid, axis=1), 6)))]
    if not len(positions):
        return (0.0, 0.0)
    nearest = np.linalg.norm(grid[:, None] - positions[None], axis=-1).min(axis=1)
    x, y = grid[np.argmax(np.round(nearest, 6))]
    return (round(float(x), 3), round(float(y), 3))


class SelectionSpace:
    """The models' positions and radii, and Eq. 9 over points or a whole grid.

    positions: (K, 2) s_k. radii: (K,) r_k, an entry None (or NaN) meaning automatic; None for
    all automatic. basis: a key of BASES.
    """

    def __init__(
        self,
        positions: np.ndarray | Sequence[Sequence[float]],
        radii: Sequence[float | None] | np.ndarray | None = None,
        basis: str = "gaussian",
    ) -> None:
        self.positions = np.asarray(positions, dtype=float).reshape(-1, 2)
        if not np.isfinite(self.positions).all():
            raise ValueError("selection positions must be finite")
        k = len(self.positions)
        if basis not in BASES:
            raise ValueError(f"unknown basis {basis!r}; expected one of {sorted(BASES)}")
        self.basis = basis
        if radii is None:
            radii = [None] * k
        if len(radii) != k:
            raise ValueError(f"{len(radii)} radii for {k} models")
        manual = np.array([np.nan if r is None else float(r) for r in radii], dtype=float)
        if (manual[np.isfinite(manual)] <= 0).any() or np.isinf(manual).any():
            raise ValueError("a manual radius must be a positive finite number")
        self.radii = np.where(np.isnan(manual), auto_radii(self.positions), manual)

    def __len__(self) -> int:
        return len(self.positions)

    def _normalised_distances(self, points: np.ndarray) -> np.ndarray:
        """points (..., 2) -> u (..., K) = |s - s_k| / r_k."""
        diff = points[..., None, :] - self.positions
        return np.sqrt(np.add.reduce(diff * diff, axis=-1)) / self.radii  # norm's arithmetic, without its checks

    def _winner(self, u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """u (..., K) -> (winner index (...), its score d (...)): every basis is non-increasing in
        u, so the smallest u_k has the largest d_k (Eq. 9) and wins its ties, then the lowest index."""
        winner = np.argmin(u, axis=-1)
        return winner, BASES[self.basis](np.take_along_axis(u, winner[..., None], axis=-1)[..., 0])

    def scores(self, s: np.ndarray | Sequence[float]) -> np.ndarray:
        """Eq. 9: s (2,) -> d (K,), d_k = B(|s - s_k| / r_k)."""
        return BASES[self.basis](self._normalised_distances(np.asarray(s, dtype=float)))

    def select(self, s: np.ndarray | Sequence[float]) -> int:
        """Eq. 9: the index of the current model at s (2,), argmax_k d_k."""
        if not len(self):
            raise ValueError("no action model to select")
        return int(np.argmin(self._normalised_distances(np.asarray(s, dtype=float))))  # _winner's index

    def field(self, xs: np.ndarray, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Eq. 9 over a grid, for drawing: xs (W,), ys (H,) -> winner (H, W) int, score (H, W).

        Cell [i, j] is the point (xs[j], ys[i]); score is the winner's d_k there.
        """
        if not len(self):
            raise ValueError("no action model to select")
        gx, gy = np.meshgrid(np.asarray(xs, dtype=float), np.asarray(ys, dtype=float))
        return self._winner(self._normalised_distances(np.stack([gx, gy], axis=-1)))


class Selector:
    """The current model, held while an action executes (METHOD.md §7: no switching then)."""

    def __init__(self, space: SelectionSpace) -> None:
        self.space = space
        self.current: int | None = None
        self._asked: tuple[bytes, int] | None = None  # the last point selected at, and its model

    def update(self, s: np.ndarray | Sequence[float], executing: bool) -> int:
        """The current model index after control point s (2,); unchanged while executing."""
        if self.current is None or not executing:
            self.current = self.select(s)
        return self.current

    def select(self, s: np.ndarray | Sequence[float]) -> int:
        """`space.select(s)`, remembered for the last point (a performance step asks twice: the
        hand driver for φ's fingers, then the controller)."""
        key = np.asarray(s, dtype=float).tobytes()
        if self._asked is None or self._asked[0] != key:
            self._asked = (key, self.space.select(s))
        return self._asked[1]
