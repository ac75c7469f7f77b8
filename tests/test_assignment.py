"""Eq. 4 assignment of components to hand DOFs on a constructed case."""
import numpy as np
import pytest

from studio.model.assignment import ACTION_DOFS, POSE_AXES, POSE_FINGERS, assign
from studio.model.pca import ModelError

# component:        0: mostly z   1: mostly -x  2: big y     3: small   4: medium   5: large
SHIFTS = np.array([[0.01, 0.02, 0.30], [-0.25, 0.0, 0.05], [0.0, 0.40, 0.0],
                   [0.01, 0.01, 0.0], [0.05, 0.05, 0.05], [0.20, 0.0, 0.20]])


def test_axes_by_largest_com_component_then_fingers_by_size():
    a = assign(SHIFTS, POSE_AXES, POSE_FINGERS)
    # x: |ΔC.x| largest is component 1 (0.25 > 0.20); y: component 2; z: of the rest, 0 (0.30 > 0.20)
    assert a.component == {"right_x": 1, "right_y": 2, "right_z": 0,
                           "right_index": 5, "right_middle": 4, "right_ring": 3}
    assert a.sign["right_x"] == -1.0 and a.sign["right_y"] == 1.0 and a.sign["right_z"] == 1.0


def test_override_is_taken_first_and_the_rest_reassigned():
    a = assign(SHIFTS, POSE_AXES, POSE_FINGERS, {"right_x": 5})
    assert a.component["right_x"] == 5
    assert sorted(a.component.values()) == list(range(6))
    assert a.component["right_y"] == 2 and a.component["right_z"] == 0


def test_action_fingers_by_com_movement():
    a = assign(SHIFTS[:3], (), ACTION_DOFS)
    assert a.component == {"left_index": 2, "left_middle": 0, "left_ring": 1}


def test_fewer_components_leave_dofs_unassigned():
    a = assign(SHIFTS[:2], (), ACTION_DOFS)
    assert list(a.component) == ["left_index", "left_middle"]


@pytest.mark.parametrize("overrides, message", [
    ({"right_x": 9}, "components 0..5"), ({"left_foot": 0}, "unknown hand DOF"),
    ({"right_x": 1, "right_y": 1}, "two hand DOFs"),
])
def test_bad_overrides(overrides, message):
    with pytest.raises(ModelError, match=message):
        assign(SHIFTS, POSE_AXES, POSE_FINGERS, overrides)
