"""A take exported by studio opens in Blender with the motion studio shows (runs where Debian's
`blender` is installed; ARCHITECTURE.md § Testing: import in file-space axes, patch its 'rU' open)."""
import json
import shutil
import subprocess

import numpy as np
import pytest

from studio.motion import bvh
from studio.runtime.controls import Controls
from studio.runtime.performer import perform_controls

SCRIPT = r'''
import builtins, json, sys
import bpy
import io_anim_bvh.import_bvh as importer
_open = builtins.open
importer.open = lambda file, mode="r", *a, **k: _open(file, mode.replace("U", ""), *a, **k)
out, frames, *paths = sys.argv[sys.argv.index("--") + 1:]
results = {}
for path in paths:
    bpy.ops.import_anim.bvh(filepath=path, axis_forward="Y", axis_up="Z", global_scale=1,
                            rotate_mode="QUATERNION", update_scene_fps=True, update_scene_duration=True)
    rig, scene = bpy.context.selected_objects[0], bpy.context.scene
    first, last = rig.animation_data.action.frame_range
    result = results[path] = {"render_fps": scene.render.fps, "fps": scene.render.fps / scene.render.fps_base,
                              "frames": round(last - first) + 1}
    for f in json.loads(frames):
        scene.frame_set(scene.frame_start + f)
        result[f] = {b.name: list(rig.matrix_world @ b.head) for b in rig.pose.bones}
    bpy.data.objects.remove(rig)
json.dump(results, open(out, "w"))
'''


def blender_positions(tmp_path, paths, frames) -> dict:
    """path -> {"render_fps", "fps", "frames", frame -> {bone: head in file space}}, read by one Blender."""
    (tmp_path / "read.py").write_text(SCRIPT)
    subprocess.run(["blender", "-b", "--factory-startup", "--python-exit-code", "1", "--python",
                    str(tmp_path / "read.py"), "--", str(tmp_path / "out.json"), json.dumps(frames),
                    *map(str, paths)], check=True, capture_output=True, timeout=300)
    return json.loads((tmp_path / "out.json").read_text())


@pytest.mark.skipif(shutil.which("blender") is None, reason="Debian's blender is not installed")
def test_blender_opens_a_30_fps_take_at_30_fps_with_the_same_joint_positions(small_built, tmp_path):
    k = small_built.pose.k
    dts = np.random.default_rng(5).uniform(0.008, 0.040, 80)  # display-like ticks
    steps = [(dt, Controls(np.sin(np.arange(k) + i / 10), np.zeros(3), t=0.0, s=np.array([0.5, 0.0])))
             for i, dt in enumerate(dts)]
    take = perform_controls(small_built.controller(), steps)
    path = tmp_path / "take.bvh"
    bvh.save(take.to_motion(small_built.character, 30), path)
    last = round(take.duration * 30)
    frames = [0, last // 2, last]
    seen = blender_positions(tmp_path, [path], frames)[str(path)]
    ours = bvh.load(path)
    assert seen["render_fps"] == 30 and seen["fps"] == pytest.approx(30, abs=1e-5)  # the scene at the take's rate
    assert seen["frames"] == ours.num_frames == last + 1
    assert abs(last / 30 - take.duration) <= 0.5 / 30
    positions = ours.global_positions()
    for f in frames:
        blender = np.array([seen[str(f)][name] for name in ours.skeleton.names])
        assert np.abs(blender - positions[f]).max() < 1e-3  # file units (cm): 0.01 mm


@pytest.mark.skipif(shutil.which("blender") is None, reason="Debian's blender is not installed")
def test_blender_opens_every_retargeted_take_with_studios_joint_positions(small_built, data_dir, tmp_path):
    """A walk exported onto each rig of ../shared/data (`studio perform --target`): Blender reads
    every file with the joint positions studio reads, within 0.01 file units."""
    from studio.model.rig_export import retarget_take, target_rig
    from test_rig_export import RIGS, WALK

    steps = [(s["dt"], Controls(np.zeros(small_built.pose.k), np.zeros(3), t=s["t"], s=np.array(s["s"])))
             for s in WALK]
    take = perform_controls(small_built.controller(), steps).to_motion(small_built.character, 30)
    paths = []
    for name in RIGS:
        path = tmp_path / name.replace("/", "_")
        bvh.save(retarget_take(take, small_built.character, target_rig(data_dir / name)), path)
        paths.append(path)
    frames = [0, take.num_frames // 2, take.num_frames - 1]
    seen = blender_positions(tmp_path, paths, frames)
    for path in paths:
        ours = bvh.load(path)
        positions = ours.global_positions()
        for f in frames:
            blender = np.array([seen[str(path)][str(f)][name] for name in ours.skeleton.names])
            assert np.abs(blender - positions[f]).max() <= 0.01, (path.name, f)  # file units
