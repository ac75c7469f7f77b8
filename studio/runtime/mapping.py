"""From per-hand inputs in [-1, 1] to the control parameters of METHOD.md Table 2.

A hand's inputs are 8 degrees of freedom, named "<side>_<dof>" with dof in HAND_DOFS:
x (to the user's right), y (up), z (FORWARD, away from the user: the device's -z, since Leap
/ Ultraleap +z points toward the user), then the five finger bends.

theta = the DOFs listed in theta_dofs (the pose model's component assignment, METHOD.md §5;
components past the list, or listed as None, get 0); phi likewise from phi_dofs;
t = left_z (a forward push; <= 0 is no action); s = (left_x, left_y).
"""
from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import NamedTuple

from studio.runtime.hands import FINGERS, SIDES, clamp

HAND_DOFS = ("x", "y", "z", *FINGERS)
DOF_NAMES = tuple(f"{side}_{dof}" for side in SIDES for dof in HAND_DOFS)
DEFAULT_THETA_DOFS = (
    "right_x", "right_y", "right_z", "right_index", "right_middle", "right_ring"
)
DEFAULT_PHI_DOFS = ("left_index", "left_middle", "left_ring", "left_pinky", "left_thumb")
DEVICE_TO_FORWARD = (1.0, 1.0, -1.0)  # device axes -> (right, up, forward)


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


@functools.lru_cache(maxsize=64)
def _indices(dofs: tuple[str | None, ...], n: int) -> tuple[int, ...]:
    """Where each of n values comes from in [left inputs, right inputs, 0]: a DOF's index, or the
    trailing 0 for None and for components past the list."""
    zero = len(DOF_NAMES)
    return tuple([DOF_NAMES.index(d) if d is not None else zero for d in dofs[:n]] + [zero] * (n - len(dofs[:n])))


LEFT_X, LEFT_Y, LEFT_Z = (DOF_NAMES.index(f"left_{axis}") for axis in "xyz")


class Mapped(NamedTuple):
    """Table 2's values before they become Controls: k thetas, n_phi phis, t, s (Python floats)."""

    theta: list[float]
    phi: list[float]
    t: float
    s: list[float]


def map_inputs(
    inputs: dict[str, Sequence[float]],
    theta_dofs: Sequence[str | None],
    phi_dofs: Sequence[str | None],
    k: int,
    n_phi: int,
) -> Mapped:
    """Table 2: inputs {"left": (8,), "right": (8,)} in [-1, 1] -> k thetas, n_phi phis, t, s, each
    clamped to [-1, 1] (16 values picked as Python floats, not by numpy indexing)."""
    values = [*map(clamp, inputs["left"]), *map(clamp, inputs["right"]), 0.0]
    theta = [values[i] for i in _indices(tuple(theta_dofs), k)]
    phi = [values[i] for i in _indices(tuple(phi_dofs), n_phi)]
    return Mapped(theta, phi, float(values[LEFT_Z]), [values[LEFT_X], values[LEFT_Y]])
