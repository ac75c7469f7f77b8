"""The humanoid mapping on skeletons the demo does not use: rebuilt from the T-pose rest offsets and
the humanoid rotations, every mapped joint lands where the character has it."""
from __future__ import annotations

import numpy as np
import pytest

from studio.model.character import Character
from studio.model.features import Pose
from studio.model.humanoid import humanoid
from studio.motion import bvh
from studio.motion.roles import detect_roles
from studio.motion.units import estimate_scale


def _character_and_poses(path):
    motion = bvh.load(path)
    roles = detect_roles(motion.skeleton, positions=motion.global_positions()[:50])
    character = Character(motion.skeleton, roles, estimate_scale(motion.skeleton, roles).metres_per_unit)
    return character, character.transforms(motion, slice(None))


def _rebuild(rig, hips, local):
    """(F, B, 3) bone positions: Hips at `hips`, each child at its parent plus the parent's
    world rotation of its rest offset."""
    positions = np.zeros(local.shape[:-2] + (3,))
    world = np.zeros(local.shape)
    for b, p in enumerate(rig.parents):
        if p < 0:
            positions[:, b], world[:, b] = hips, local[:, b]
        else:
            positions[:, b] = positions[:, p] + np.einsum("fab,b->fa", world[:, p], rig.rest_offsets[b])
            world[:, b] = world[:, p] @ local[:, b]
    return positions


@pytest.mark.parametrize("name, bones", [("other-skeletons/AV_8Walk_Meredith_HVHA_Rep1.bvh", 19),
                                         ("other-skeletons/Boxing_Toes.bvh", 21),
                                         ("other-skeletons/test_freebvh.bvh", 22)])
def test_a_one_to_one_skeleton_rebuilds_within_1mm_on_every_frame(data_dir, name, bones):
    character, (positions, world, local) = _character_and_poses(data_dir / name)
    rig = humanoid(character, Pose(positions[0], world[0], local[0]))
    assert len(rig.names) == bones and rig.names[0] == "Hips" and (rig.aims < 0).all()
    rebuilt = _rebuild(rig, positions[:, rig.joints[0]], rig.local_rotations(positions, world))
    error = np.linalg.norm(rebuilt - positions[:, rig.joints], axis=-1)
    assert error.max() < 1e-3, f"{error.max() * 1000:.4f} mm"


def test_a_bone_reaching_its_child_through_an_unmapped_joint_points_at_it(data_dir):
    """CMU: Neck -> Neck1 -> Head. The Neck is turned onto the Head, so the Head lands on the
    character's within the Neck1 bend's change of length; the hips' own LHipJoint/RHipJoint turns
    move the hip joints, which a humanoid's rigid Hips cannot follow."""
    character, (positions, world, local) = _character_and_poses(data_dir / "cmu/jump/01_01.bvh")
    rig = humanoid(character, Pose(positions[0], world[0], local[0]))
    neck, head = rig.names.index("Neck"), rig.names.index("Head")
    assert rig.aims[neck] == head and character.skeleton.names[rig.joints[neck]] == "Neck"
    rebuilt = _rebuild(rig, positions[:, rig.joints[0]], rig.local_rotations(positions, world))
    reached = rebuilt[:, head] - rebuilt[:, neck]
    wanted = positions[:, rig.joints[head]] - positions[:, rig.joints[neck]]
    cosine = np.sum(reached * wanted, axis=-1) / np.linalg.norm(reached, axis=-1) / np.linalg.norm(wanted, axis=-1)
    assert cosine.min() > 1 - 1e-9
    error = np.linalg.norm(rebuilt - positions[:, rig.joints], axis=-1)
    assert error.max() < 0.025, f"{error.max() * 1000:.1f} mm"
