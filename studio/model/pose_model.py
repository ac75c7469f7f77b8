"""The pose control model: PCA over example standing poses, driven by θ (METHOD §4–5)."""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from .assignment import POSE_AXES, POSE_FINGERS, Assignment, assign, com_shifts, largest_joint_shifts
from .contacts import planted
from .continuity import Anchor, continue_from
from .features import FeatureSpace, Pose
from .mass import centre_of_mass
from .pca import PCA, fit_pca


@dataclass(frozen=True, eq=False)
class PoseModel:
    """θ (k,) in [-1, 1] -> pose. `shifts` (k, 3) is each component's ΔC (Eq. 4) in metres;
    `contact_fit` (k + 1, 4) the examples' contacts as an affine function of the weights
    (`contacts`); `continuity` (k,) each component's |cos| with the previous build's
    (continuity.py; None: built without one); `carried`: it differs from a build without that anchor."""

    features: FeatureSpace
    pca: PCA
    shifts: np.ndarray
    assignment: Assignment
    contact_fit: np.ndarray
    continuity: np.ndarray | None = None
    carried: bool = False

    @property
    def k(self) -> int:
        return self.pca.k

    def feature(self, theta: np.ndarray) -> np.ndarray:
        """Eq. 3 then Eq. 2: (..., k) θ -> (..., D) feature vector."""
        return self.pca.synthesize(self.pca.weights(theta))

    def at(self, theta: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The feature vector (D,) at θ (k,), as `feature`, and (4,) how planted the heels and toes
        are (model.contacts.CONTACT_POINTS): the examples' contacts c_i (on the floor: 1, else 0)
        blended as Eq. 2 blends their poses, the least-squares affine map of the weights
        c ≈ [w, 1]·F, within [0, 1]. Poses that all stand on both feet keep both planted at every
        θ, also where the components together lift a foot off the floor (the examples never do)."""
        w = self.pca.weights(theta)
        contacts = np.minimum(np.maximum(w @ self.contact_fit[:-1] + self.contact_fit[-1], 0.0), 1.0)
        return self.pca.synthesize(w), contacts

    def synthesize(self, theta: np.ndarray, position=(0.0, 0.0, 0.0), yaw: float = 0.0) -> Pose:
        """The pose for θ (k,), placed at `position` (metres) facing `yaw` (radians)."""
        return self.features.decode(self.feature(theta), position, yaw)

    def joint_shifts(self) -> np.ndarray:
        """(k,) how far the pose's farthest-moving joint goes between θ_j = -1 and +1 (m)."""
        return largest_joint_shifts(self.k, lambda theta: self.synthesize(theta).global_positions)


def com_of_features(features: FeatureSpace):
    """(N, D) feature vectors -> (N, 3) centres of mass of their decoded poses."""
    return lambda f: centre_of_mass(features.decode(np.atleast_2d(f)).global_positions, features.character.roles)


def build_pose_model(
    features: FeatureSpace, examples: np.ndarray, k: int = 6, overrides: Mapping[str, int] | None = None,
    anchor: Anchor | None = None,
) -> PoseModel:
    """PCA (Eq. 1) over (N, D) example feature vectors, components assigned by Eq. 4; with the
    previous build's `anchor`, continuing components keep their orientation, DOF and sign."""
    pca, kept = continue_from(fit_pca(examples, k, "pose model"), anchor)
    shifts = com_shifts(pca, com_of_features(features))
    assignment = assign(shifts, POSE_AXES, POSE_FINGERS, overrides, kept.kept)
    fresh = assign(shifts * kept.flips[:, None], POSE_AXES, POSE_FINGERS, overrides)
    contacts = planted(features.contact_points(examples), features.floor).astype(float)
    weights = np.column_stack([pca.project(examples), np.ones(len(examples))])
    contact_fit = np.linalg.lstsq(weights, contacts, rcond=None)[0]
    return PoseModel(features, pca, shifts, assignment, contact_fit, kept.cos, kept.differs(assignment, fresh))
