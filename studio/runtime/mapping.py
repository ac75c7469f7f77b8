"""From per-hand inputs in [-1, 1] to the control parameters of METHOD.md Table 2.

A hand's inputs are 8 degrees of freedom, named "<side>_<dof>" with dof in HAND_DOFS:
x (to the user's right), y (up), z (FORWARD, away from the user: the device's -z, since Leap
/ Ultraleap +z points toward the user), then the five finger bends.

theta = the DOFs listed in theta_dofs (the pose model's component assignment, METHOD.md §5;
components past the list, or listed as None, get 0); phi likewise from phi_dofs;
t = left_z (a forward push; <= 0 is no action); s = (left_x, left_y).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from studio.runtime.controls import Controls
from studio.runtime.hands import FINGERS, SIDES

HAND_DOFS = ("x", "y", "z", *FINGERS)
DOF_NAMES = tuple(f"{side}_{dof}" for side in SIDES for dof in HAND_DOFS)
DEFAULT_THETA_DOFS = (
    "right_x", "right_y", "right_z", "right_index", "right_middle", "right_ring"
)
DEFAULT_PHI_DOFS = ("left_index", "left_middle", "left_ring", "left_pinky", "left_thumb")
DEVICE_TO_FORWARD = np.array([1.0, 1.0, -1.0])  # device axes -> (right, up, forward)


def check_dofs(dofs: Sequence[str | None]) -> tuple[str | None, ...]:
    """The DOF list as a tuple, or ValueError naming an unknown or repeated name."""
    dofs = tuple(dofs)
    for name in dofs:
        if name is not None and name not in DOF_NAMES:
            raise ValueError(f"unknown hand DOF {name!r}; expected one of {DOF_NAMES}")
    named = [d for d in dofs if d is not None]
    if len(set(named)) != len(named):
        raise ValueError(f"a hand DOF is used twice in {dofs}")
    return dofs


def dof_values(position: np.ndarray, bends: np.ndarray) -> np.ndarray:
    """Normalised palm position (3,) in device axes and bends (5,) -> the 8 HAND_DOFS values."""
    return np.concatenate([np.asarray(position, dtype=float) * DEVICE_TO_FORWARD, bends])


def _pick(values: dict[str, float], dofs: Sequence[str | None], n: int) -> np.ndarray:
    picked = [values[d] if d is not None else 0.0 for d in dofs[:n]]
    return np.array(picked + [0.0] * (n - len(picked)))


def map_controls(
    inputs: dict[str, np.ndarray],
    theta_dofs: Sequence[str | None],
    phi_dofs: Sequence[str | None],
    k: int,
    n_phi: int,
) -> Controls:
    """Table 2: inputs {"left": (8,), "right": (8,)} in [-1, 1] -> Controls with k thetas, n_phi phis."""
    values = {
        f"{side}_{dof}": float(v)
        for side in SIDES
        for dof, v in zip(HAND_DOFS, np.clip(inputs[side], -1.0, 1.0))
    }
    return Controls(
        theta=_pick(values, theta_dofs, k),
        phi=_pick(values, phi_dofs, n_phi),
        t=values["left_z"],
        s=np.array([values["left_x"], values["left_y"]]),
        execute=False,
    )
