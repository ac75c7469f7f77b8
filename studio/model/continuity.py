"""Stable controls across rebuilds: a performer's learned mapping must not move under them.

After an edit a model is rebuilt; its new components are compared with those of its previous build
(the *anchor*). New component j continues old component i when |cos(p_j, p_i)| >= MATCH_COS; the
components of one build are orthonormal, so then no other old component can match j, nor another
new one i (cos² ≥ 0.81 leaves at most 0.19 for every other pair). A continuing component takes
the old one's orientation (p_j negated where the cosine is negative, so θ_j = +1 moves the body
the way it did), its hand DOF and the DOF's sign; the other components are assigned by Eq. 4
(METHOD §5) among the DOFs left. Unchanged examples give the very same components (cos = 1), so
their DOFs and signs stay exactly.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .assignment import Assignment
from .pca import PCA

MATCH_COS = 0.9
SAME_COS = 1.0 - 1e-9
"""|cos| at or above which a component counts as unchanged (rounding only)."""


@dataclass(frozen=True, eq=False)
class Anchor:
    """A built model's components (D, k) and per component its hand DOF (None: none) and sign;
    `key` names the inputs it was built from (examples, k, manual DOFs), "" where unknown."""

    components: np.ndarray
    dofs: tuple[str | None, ...]
    signs: tuple[float, ...]
    key: str = ""

    @staticmethod
    def of(pca: PCA, assignment: Assignment, key: str = "") -> "Anchor":
        dofs = tuple(assignment.dof_of(j) for j in range(pca.k))
        return Anchor(pca.components.copy(), dofs, tuple(assignment.sign.get(d, 1.0) if d else 1.0 for d in dofs), key)


def match(old: np.ndarray, new: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Which old component each new one continues. old (D, a), new (D, b) unit columns ->
    (index (b,) of the old component, -1 where none; cos (b,) signed, 0 where none)."""
    if old.shape[0] != new.shape[0] or not old.shape[1] or not new.shape[1]:
        return np.full(new.shape[1], -1), np.zeros(new.shape[1])
    cos = old.T @ new
    best = np.argmax(np.abs(cos), axis=0)
    value = cos[best, np.arange(new.shape[1])]
    matched = np.abs(value) >= MATCH_COS
    return np.where(matched, best, -1), np.where(matched, value, 0.0)


@dataclass(frozen=True)
class Continuation:
    """What a model keeps of its anchor: `flips` (k,) -1 where its component was negated to keep
    the old orientation; `kept` DOF -> (component, sign); `cos` (k,) |cos| of each component with
    its match (0: a new one), None without an anchor."""

    flips: np.ndarray
    kept: dict[str, tuple[int, float]]
    cos: np.ndarray | None

    def differs(self, assignment: Assignment, fresh: Assignment) -> bool:
        """True where the model is not what a build without the anchor gives (a negated
        component, or another DOF or sign than `fresh`, Eq. 4's): only then is it worth saving."""
        return bool((self.flips < 0).any()) or assignment != fresh


def continue_from(pca: PCA, anchor: Anchor | None) -> tuple[PCA, Continuation]:
    """`pca` oriented like the anchor's matching components, and what it keeps of the anchor."""
    if anchor is None:
        return pca, Continuation(np.ones(pca.k), {}, None)
    index, cos = match(anchor.components, pca.components)
    flips = np.where(cos < 0, -1.0, 1.0)
    kept = {anchor.dofs[i]: (j, anchor.signs[i]) for j, i in enumerate(index) if i >= 0 and anchor.dofs[i]}
    return pca.flipped(flips), Continuation(flips, kept, np.abs(cos))


def change_of(cos: np.ndarray | None, j: int) -> str | None:
    """'same', 'changed' (it continues a previous component) or 'new' for component j; None
    when there was no previous build to compare with."""
    if cos is None:
        return None
    return "same" if cos[j] >= SAME_COS else "changed" if cos[j] >= MATCH_COS else "new"
