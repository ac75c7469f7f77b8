"""Forward kinematics of loaded BVH files against computations that share no code with the reader.

(a) a 3-joint chain whose world positions are worked out by hand (cos/sin), and
(b) real files, with the hierarchy and frame rows read here by plain text splitting and each
joint's rotation composed one channel at a time with scipy Rotation objects (parent * local).
"""
import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from studio.motion import bvh

CHAIN = """\
HIERARCHY
ROOT A
{
  OFFSET 1 2 3
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT B
  {
    OFFSET 0 2 0
    CHANNELS 4 Yposition Zrotation Xrotation Yrotation
    JOINT C
    {
      OFFSET 0 0 3
      CHANNELS 1 Yrotation
      End Site
      {
        OFFSET 1 0 0
      }
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.04
10 20 30 0 0 0 2 0 0 0 0
10 20 30 90 0 0 2 0 90 0 90
1 -2 0.5 30 20 -10 5 15 40 25 60
"""


def _rx(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _rz(deg):
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


@pytest.fixture
def chain(tmp_path):
    path = tmp_path / "chain.bvh"
    path.write_text(CHAIN)
    return bvh.load(path)


def test_chain_rest_frame_positions_channels_replace_offsets(chain):
    # Frame 0: no rotation; the root's position channels (10, 20, 30) replace its OFFSET (1, 2, 3),
    # B's Yposition 2 replaces its offset's y (also 2).
    p = chain.global_positions()[0]
    np.testing.assert_allclose(p, [[10, 20, 30], [10, 22, 30], [10, 22, 33]], atol=1e-12)
    np.testing.assert_allclose(chain.end_site_positions()[0], [[11, 22, 33]], atol=1e-12)
    assert chain.frame_time == 0.04
    assert chain.rotation_orders == ["ZXY", "ZXY", "YXZ"]


def test_chain_quarter_turns_by_hand(chain):
    # Frame 1: root Rz(90) maps (x, y, z) -> (-y, x, z); B adds Rx(90): (x, y, z) -> (x, -z, y);
    # C adds Ry(90): (x, y, z) -> (z, y, -x).
    # B = A + Rz90 (0, 2, 0) = A + (-2, 0, 0)
    # C = B + Rz90 Rx90 (0, 0, 3) = B + Rz90 (0, -3, 0) = B + (3, 0, 0)
    # E = C + Rz90 Rx90 Ry90 (1, 0, 0) = C + Rz90 Rx90 (0, 0, -1) = C + Rz90 (0, 1, 0) = C + (-1, 0, 0)
    p = chain.global_positions()[1]
    np.testing.assert_allclose(p, [[10, 20, 30], [8, 20, 30], [11, 20, 30]], atol=1e-12)
    np.testing.assert_allclose(chain.end_site_positions()[1], [[10, 20, 30]], atol=1e-12)


def test_chain_general_angles_by_hand(chain):
    # Frame 2: A at (1, -2, 0.5), R_A = Rz(30) Rx(20) Ry(-10); B local translation (0, 5, 0)
    # (Yposition 5 replaces the offset's y), R_B = Rz(15) Rx(40) Ry(25); C: Ry(60).
    ra = _rz(30) @ _rx(20) @ _ry(-10)
    rb = ra @ _rz(15) @ _rx(40) @ _ry(25)
    rc = rb @ _ry(60)
    a = np.array([1, -2, 0.5])
    b = a + ra @ [0, 5, 0]
    c = b + rb @ [0, 0, 3]
    e = c + rc @ [1, 0, 0]
    positions, rotations = chain.global_transforms()
    np.testing.assert_allclose(positions[2], [a, b, c], rtol=0, atol=1e-12)
    np.testing.assert_allclose(rotations[2], [ra, rb, rc], rtol=0, atol=1e-12)
    np.testing.assert_allclose(chain.end_site_positions()[2], [e], rtol=0, atol=1e-12)
    # B's world y spelled out: R_A's second column is (-sin30 cos20, cos30 cos20, sin20)
    # after the Ry(-10) (which leaves the y axis alone), so B.y = -2 + 5 cos30 cos20.
    assert positions[2, 1, 1] == pytest.approx(-2 + 5 * math.cos(math.radians(30)) * math.cos(math.radians(20)))


def _read_text(path):
    """Hierarchy and rows by plain line splitting: names, parents, offsets, channels, rows."""
    names, parents, offsets, channels, stack = [], [], [], [], []
    lines = path.read_text().splitlines()
    in_end_site = False
    for i, line in enumerate(lines):
        words = line.split()
        if not words:
            continue
        if words[0] in ("ROOT", "JOINT"):
            parents.append(stack[-1] if stack else -1)
            names.append(" ".join(words[1:]))
            stack.append(len(names) - 1)
        elif words[0] == "End":
            in_end_site = True
        elif words[0] == "OFFSET" and not in_end_site:
            offsets.append([float(w) for w in words[1:4]])
        elif words[0] == "CHANNELS":
            channels.append(words[2:])
        elif words[0] == "}":
            if in_end_site:
                in_end_site = False
            else:
                stack.pop()
        elif words[0] == "Frame" and words[1] == "Time:":
            rows = [[float(w) for w in row.split()] for row in lines[i + 1:] if row.strip()]
            return names, parents, np.array(offsets), channels, np.array(rows)
    raise AssertionError("no Frame Time line")


def _reference_positions(parents, offsets, channels, row):
    """World positions of one frame: G_j = G_parent * [R_j | t_j], one Rotation per channel."""
    world_rot, world_pos = [], []
    column = 0
    for j, p in enumerate(parents):
        t = np.array(offsets[j], dtype=float)
        r = Rotation.identity()
        for ch in channels[j]:
            value = row[column]
            column += 1
            axis = "xyz".index(ch[0].lower())
            if ch.endswith("position"):
                t[axis] = value
            else:
                r = r * Rotation.from_euler(ch[0].lower(), value, degrees=True)
        if p < 0:
            world_rot.append(r)
            world_pos.append(t)
        else:
            world_rot.append(world_rot[p] * r)
            world_pos.append(world_pos[p] + world_rot[p].apply(t))
    return np.array(world_pos)


@pytest.mark.parametrize(
    "relpath, orders",
    [
        ("bandai/punch/dataset-1_punch_normal_001.bvh", {"ZXY"}),
        ("cmu/jump/xia_neutral_16_000.bvh", {"ZYX"}),
        ("other-skeletons/cmu-3dsmax_131_03.bvh", {"ZYX", "ZXY"}),
    ],
)
def test_real_file_fk_matches_reference(data_dir, relpath, orders):
    path = data_dir / relpath
    motion = bvh.load(path)
    names, parents, offsets, channels, rows = _read_text(path)
    skeleton = motion.skeleton
    assert skeleton.names == names
    assert skeleton.parents.tolist() == parents
    np.testing.assert_array_equal(skeleton.offsets, offsets)
    assert [list(c) for c in skeleton.channels] == channels
    assert set(motion.rotation_orders) == orders
    assert motion.num_frames == len(rows)
    positions = motion.global_positions()
    n = motion.num_frames
    for frame in sorted({0, 1, n // 3, n // 2, n - 1}):
        expected = _reference_positions(parents, offsets, channels, rows[frame])
        scale = np.abs(expected).max()
        assert scale > 10  # a real pose, not a degenerate one
        np.testing.assert_allclose(positions[frame], expected, rtol=0, atol=1e-9 * scale)
    # the pose moves: the last frame differs from the first by centimetres, not noise
    assert np.abs(positions[-1] - positions[0]).max() > 1.0
