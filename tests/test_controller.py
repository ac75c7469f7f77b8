"""The performance controller, scripted and frame-exact (METHOD §6–7), on a real small project."""
import numpy as np
import pytest

from studio.model.character import yaw_matrix
from studio.runtime.controller import ActionState
from studio.runtime.controls import Controls
from studio.runtime.foot_lock import MAX_STRETCH_M

DT = 1 / 60
JAB, WALK, TURN = (-0.5, 0.0), (0.5, 0.0), (0.5, 0.8)


@pytest.fixture
def controller(small_built):
    return small_built.controller()


def controls(k, t=0.0, s=(0.0, 0.0), execute=False, theta=None):
    return Controls(np.zeros(k) if theta is None else theta, np.zeros(3), t=t, s=np.array(s), execute=execute)


def run(controller, k, steps, **kw):
    return [controller.step(controls(k, **kw), DT) for _ in range(steps)]


def test_zero_input_for_ten_seconds_is_exactly_the_average_pose(controller, small_built):
    k = small_built.pose.k
    average = small_built.pose.synthesize(np.zeros(k)).global_positions
    outputs = run(controller, k, 600)
    assert all(np.array_equal(o.global_positions, average) for o in outputs)
    assert all(o.state is ActionState.IDLE for o in outputs)
    assert np.array_equal(outputs[-1].position, np.zeros(3)) and outputs[-1].yaw == 0.0


def test_time_moves_at_a_bounded_rate(controller, small_built):
    k, jab = small_built.pose.k, small_built.action("jab")
    outputs = run(controller, k, 30, t=1.0, s=JAB)
    rate = 1.0 / jab.duration(np.zeros(3))
    steps = np.diff([0.0] + [o.t for o in outputs])
    np.testing.assert_allclose(steps[:20], rate * DT, rtol=1e-9)


def test_forward_then_back_before_no_return_reverses_to_idle(controller, small_built):
    k = small_built.pose.k
    forward = run(controller, k, 20, t=0.3, s=JAB)
    assert forward[-1].state is ActionState.EXECUTING and forward[-1].action == "jab"
    assert 0.0 < max(o.t for o in forward) < small_built.action("jab").no_return
    back = run(controller, k, 90, t=0.0, s=JAB)
    times = [o.t for o in back]
    assert all(b <= a for a, b in zip(times, times[1:]))  # it reverses
    assert back[-1].state is ActionState.IDLE and back[-1].t == 0.0
    average = small_built.pose.synthesize(np.zeros(k))
    legs = {j for side in "lr" for j in small_built.character.roles.leg(side) if j is not None}
    upper = [j for j in range(len(average.global_positions)) if j not in legs]
    np.testing.assert_allclose(back[-1].global_positions[upper], average.global_positions[upper], atol=1e-9)
    feet = small_built.features.ankles  # planted where the jab set them down, not slid back under the pose
    np.testing.assert_allclose(back[-1].global_positions[feet], controller.feet.heel_pin, atol=1e-9)


def test_past_no_return_the_action_completes_when_pulled_back(controller, small_built):
    k = small_built.pose.k
    outputs = run(controller, k, 200, t=1.0, s=JAB)
    first_past = next(i for i, o in enumerate(outputs) if o.state is ActionState.PAST_NO_RETURN)
    assert outputs[first_past].t >= 0.6
    back = run(controller, k, 120, t=-1.0, s=JAB)
    states = [o.state for o in outputs[first_past:] + back]
    assert ActionState.TRANSITION in states and back[-1].state is ActionState.IDLE
    times = [o.t for o in outputs[first_past:] + back if o.state is ActionState.PAST_NO_RETURN]
    assert all(b >= a for a, b in zip(times, times[1:]))
    assert max(o.t for o in outputs + back) == 1.0


def _expected_move(model, pose_model, times):
    """Each completion puts the pose-control pelvis P on the action's end pelvis E, turned by the
    action's turn; the action is played shifted so that its start pelvis S stands on P."""
    start, end, turn = model.displacement(np.zeros(3))
    pelvis = pose_model.feature(np.zeros(pose_model.k))[0:3] * [1, 0, 1]
    origin = (pelvis - start) + end - yaw_matrix(turn) @ pelvis
    position, yaw = np.zeros(3), 0.0
    for _ in range(times):
        position = position + yaw_matrix(yaw) @ origin
        yaw += turn
    return position, yaw


def _perform(controller, k, s, times):
    for _ in range(times):
        out = run(controller, k, 400, t=1.0, s=s)  # the takes last 1-5 s
        assert any(o.state is ActionState.TRANSITION for o in out)
        out = run(controller, k, 30, t=0.0, s=s)
        assert out[-1].state is ActionState.IDLE
    return out[-1]


def test_walking_three_times_moves_three_example_displacements_forward(controller, small_built):
    k = small_built.pose.k
    last = _perform(controller, k, WALK, 3)
    position, yaw = _expected_move(small_built.action("walk"), small_built.pose, 3)
    np.testing.assert_allclose(last.position, position, atol=1e-9)
    assert 3.5 < last.position[2] < 4.8  # three strides of ~1.2-1.5 m toward +Z
    assert abs(last.position[0]) < 0.3
    # the pose stands where the walk ended: the pose-control pelvis right above the last one, moved
    # a little where the legs have to reach the feet the walk set down
    pelvis = last.global_positions[small_built.features.pelvis]
    average = small_built.pose.synthesize(np.zeros(k), last.position, last.yaw).global_positions
    np.testing.assert_allclose(controller.output, small_built.pose.feature(np.zeros(k)), atol=1e-12)
    assert np.linalg.norm(pelvis - average[small_built.features.pelvis]) < MAX_STRETCH_M


def test_turning_changes_the_heading_by_the_examples_turn(controller, small_built):
    k = small_built.pose.k
    last = _perform(controller, k, TURN, 1)
    _, yaw = _expected_move(small_built.action("turn"), small_built.pose, 1)
    assert last.yaw == pytest.approx(yaw, abs=1e-12)
    assert -110 < np.degrees(last.yaw) < -80  # the walk-turn-right takes turn by about 95 degrees


def test_selection_switches_only_when_idle(controller, small_built):
    k = small_built.pose.k
    assert run(controller, k, 5, t=0.5, s=JAB)[-1].action == "jab"
    during = run(controller, k, 30, t=0.5, s=WALK)
    assert {o.selected for o in during} == {"jab"} and during[-1].action == "jab"
    after = run(controller, k, 200, t=0.0, s=WALK)
    assert after[-1].state is ActionState.IDLE and after[-1].selected == "walk"


def test_execute_plays_the_action_through(controller, small_built):
    k = small_built.pose.k
    first = controller.step(controls(k, s=JAB, execute=True), DT)
    assert first.state is ActionState.EXECUTING
    rest = run(controller, k, 200, s=JAB)
    assert max(o.t for o in rest) == 1.0 and rest[-1].state is ActionState.IDLE


def test_same_inputs_give_the_same_poses(small_built):
    k = small_built.pose.k
    rng = np.random.default_rng(1)
    script = [controls(k, t=float(t), s=JAB, theta=th) for t, th in
              zip(np.clip(np.sin(np.arange(300) / 30), -1, 1), rng.uniform(-1, 1, (300, k)))]
    a, b = small_built.controller(), small_built.controller()
    for c in script:
        assert np.array_equal(a.step(c, DT).global_positions, b.step(c, DT).global_positions)


def _fastest_step(examples, features, body, dt):
    """The largest distance a joint of the examples moves in dt at their recorded speed."""
    speeds = [np.linalg.norm(np.diff(features.decode(e.features).global_positions[:, body], axis=0), axis=-1).max()
              / e.frame_time for e in examples]
    return max(speeds) * dt


def test_no_joint_jumps_through_start_play_out_chaining_and_blend_out(small_built):
    """Continuity: through every transition no joint moves faster than 1.5x the fastest joint of
    the examples involved (a 2-pi Euler wrap, or a model's frame offset, would jump)."""
    k, features = small_built.pose.k, small_built.features
    body = [j for j in range(small_built.character.skeleton.num_joints) if j not in features.ancestors]
    controller = small_built.controller()
    outputs = run(controller, k, 10, s=WALK)
    while outputs[-1].state is not ActionState.TRANSITION:  # walk to its end
        outputs += run(controller, k, 1, t=1.0, s=WALK)
    outputs += run(controller, k, 1, t=0.0, s=JAB)  # pull back: the selection moves on to the jab
    outputs += run(controller, k, 120, t=1.0, s=JAB)  # and push: the jab starts from the walk's blend-out
    outputs += run(controller, k, 120, t=0.0, s=JAB)
    assert {"walk", "jab"} <= {o.action for o in outputs} and outputs[-1].state is ActionState.IDLE
    positions = np.stack([o.global_positions[body] for o in outputs])
    step = np.linalg.norm(np.diff(positions, axis=0), axis=-1).max()
    examples = small_built.action("walk").examples + small_built.action("jab").examples
    assert step < 1.5 * _fastest_step(examples, features, body, DT)


def test_the_key_pose_preview_is_where_the_action_reaches_its_key_pose(small_built):
    k = small_built.pose.k
    controller = small_built.controller()
    run(controller, k, 5, s=JAB)
    jab = small_built.action("jab")
    preview = controller.key_pose(jab, np.zeros(3)).global_positions
    controller.step(controls(k, s=JAB, execute=True), DT)
    outputs = run(controller, k, 200, s=JAB)
    at_key = min(outputs, key=lambda o: abs(o.t - jab.t_key))
    assert abs(at_key.t - jab.t_key) < 0.02 and at_key.blend == 1.0
    legs = {j for side in "lr" for j in small_built.character.roles.leg(side) if j is not None}
    upper = [j for j in range(len(preview)) if j not in legs]  # the legs stand where the feet are planted
    assert np.linalg.norm(at_key.global_positions[upper] - preview[upper], axis=-1).max() < 0.05  # within a step
