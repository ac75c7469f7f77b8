"""Motion core: skeleton, motion, rotations, forward kinematics, BVH I/O, joint roles (no Qt)."""
