"""The performance step gives the poses it gave before it was restructured for speed (issue 15).

tests/data/step_reference.npz holds what main's step at e719ff5 (scipy's rotations, one array
operation per joint group, the examples sampled one by one) gave on the demo project for real
Leap recordings fed sample by sample: every step's controller state, τ, blend weight and planted contacts, a
weighted sum of its joint positions, of its world rotations and of its feature vector, and the
whole pose every STRIDE steps. Rewritten with `python tests/test_step_reference.py`, by the code
the reference is to hold (then say so in the commit).
"""
from pathlib import Path

import numpy as np
import pytest

from studio.project import load_project
from studio.runtime.leap import read_recording

REPO = Path(__file__).resolve().parents[1]
REFERENCE = REPO / "tests" / "data" / "step_reference.npz"
RECORDINGS = {"three-claps": 1500, "flapping": 1500, "wave": 600}  # walks and turns; walking; idle
STRIDE = 100


def _weights(size: int) -> np.ndarray:
    return np.random.default_rng(size).uniform(0.5, 1.5, size)


def trace(built, data: Path, name: str, steps: int) -> dict[str, np.ndarray]:
    """Feed the recording (looped) through the demo's hand driver and controller at 110 Hz."""
    frames, _ = read_recording(data / "hands" / "leapjs-playback" / f"{name}.json")
    span = frames[-1].timestamp - frames[0].timestamp + 0.01
    controller = built.controller()
    driver = built.hand_driver(controller)
    rows = {"state": [], "timing": [], "contacts": [], "positions": [], "rotations": [], "feature": [], "poses": []}
    for i in range(steps):
        frame = frames[i % len(frames)]
        driver.feed(type(frame)(frame.timestamp + (i // len(frames)) * span, frame.left, frame.right))
        out = controller.step(driver.controls(), 1 / 110)
        rows["state"].append(f"{out.state.value} {out.action}")
        rows["timing"].append((out.t, out.blend))
        rows["contacts"].append(out.contacts)
        rows["positions"].append(out.global_positions.ravel() @ _weights(out.global_positions.size))
        rows["rotations"].append(out.pose.global_rotations.ravel() @ _weights(out.pose.global_rotations.size))
        rows["feature"].append(out.feature @ _weights(out.feature.size))
        if i % STRIDE == 0:
            rows["poses"].append(out.global_positions)
    return {key: np.array(value) for key, value in rows.items()}


@pytest.fixture(scope="module")
def demo():
    return load_project(REPO / "projects" / "demo").build()


@pytest.mark.parametrize("name", RECORDINGS)
def test_the_step_gives_the_poses_it_gave_before(demo, data_dir, name):
    reference = np.load(REFERENCE)
    got = trace(demo, data_dir, name, RECORDINGS[name])
    assert (got["state"] == reference[f"{name}.state"]).all()
    assert (got["contacts"] == reference[f"{name}.contacts"]).all()
    np.testing.assert_allclose(got["timing"], reference[f"{name}.timing"], rtol=0, atol=1e-12)  # τ, blend weight
    np.testing.assert_allclose(got["poses"], reference[f"{name}.poses"], rtol=0, atol=1e-9)  # metres
    for key in ("positions", "rotations", "feature"):  # sums of ~60-200 entries weighted 0.5-1.5
        np.testing.assert_allclose(got[key], reference[f"{name}.{key}"], rtol=0, atol=1e-8)


if __name__ == "__main__":
    built = load_project(REPO / "projects" / "demo").build()
    data = REPO.parent / "shared" / "data"
    traces = {f"{name}.{key}": value for name, steps in RECORDINGS.items()
              for key, value in trace(built, data, name, steps).items()}
    np.savez_compressed(REFERENCE, **traces)
    print(f"wrote {REFERENCE} ({REFERENCE.stat().st_size} bytes)")
