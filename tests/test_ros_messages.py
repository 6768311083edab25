"""The ROS layer's pieces without a graph: JSON and image decoding with one-line errors,
the JointTrajectory of a motion, the motion segmentation of the arm's step hook."""
import threading

import numpy as np
import pytest

pytest.importorskip("rclpy", reason="the ros extra is not installed")

from intent.harness.ros import graph  # noqa: E402
from intent.harness.ros.executor_node import ArmStream, Cancelled, trajectory_message  # noqa: E402
from intent.harness.ros.images import from_rgb, to_rgb  # noqa: E402
from intent.harness.ros.runtime import (MessageError, RosError, parse_json,  # noqa: E402
                                        parse_object, prepare_environment)


@pytest.mark.parametrize("text,error", [
    ("{", "point:1: not valid JSON (Expecting property name"),
    ("[" * 50000 + "]" * 50000, "point: JSON nested deeper than 64 levels"),
    ('{"a": NaN}', "point: field a: NaN is not a JSON number"),
    ('{"a": -Infinity}', "-Infinity is not a JSON number"),
    ('{"a": 1, "a": 2}', "duplicate key 'a'"),
    ("1" * 5000, "an integer of 5000 digits"),
    ("x" * 1_000_001, "1000001 characters, more than 1000000"),
])
def test_bad_json_is_one_short_line(text, error):
    with pytest.raises(MessageError) as info:
        parse_json(text, "point")
    message = str(info.value)
    assert error in message and "\n" not in message and len(message) < 300


def test_json_objects_need_their_fields():
    assert parse_object('{"objects": []}', "scene", ("objects",)) == {"objects": []}
    with pytest.raises(MessageError, match=r"scene: expected a JSON object, got list"):
        parse_object("[]", "scene")
    with pytest.raises(MessageError, match=r"scene: missing field 'objects'"):
        parse_object("{}", "scene", ("objects",))
    with pytest.raises(MessageError, match=r"scene: expected JSON text, got bytes"):
        parse_json(b"{}", "scene")


def test_images_round_trip_and_bgr_and_padded_rows():
    rgb = np.random.default_rng(0).integers(0, 256, (5, 7, 3), dtype=np.uint8)
    assert np.array_equal(to_rgb(from_rgb(rgb)), rgb)
    msg = from_rgb(rgb[..., ::-1])
    msg.encoding = "bgr8"
    assert np.array_equal(to_rgb(msg), rgb)
    padded = np.zeros((5, 7 * 3 + 3), dtype=np.uint8)
    padded[:, :21] = rgb.reshape(5, 21)
    msg.encoding, msg.step, msg.data = "rgb8", 24, padded.tobytes()
    assert np.array_equal(to_rgb(msg), rgb)


@pytest.mark.parametrize("field,value,error", [
    ("encoding", "mono16", "encoding 'mono16' is not one of rgb8, bgr8"),
    ("step", 20, "step 20 is less than 3 x width 7"),
    ("height", 4, "105 bytes of data, height x step is 84"),
    ("width", 0, "size 0x5 is empty"),
])
def test_bad_images_are_refused_naming_the_field(field, value, error):
    msg = from_rgb(np.zeros((5, 7, 3), dtype=np.uint8))
    setattr(msg, field, value)
    with pytest.raises(MessageError, match=error.replace("(", r"\(")):
        to_rgb(msg)


def test_a_trajectory_carries_positions_velocities_and_times():
    points = np.array([[0.0, 1.0], [0.1, 1.0], [0.3, 0.9]])
    msg = trajectory_message(("a", "b"), points, 0.5)
    assert list(msg.joint_names) == ["a", "b"]
    assert [list(p.positions) for p in msg.points] == points.tolist()
    times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in msg.points]
    assert times == pytest.approx([0.0, 0.5, 1.0])
    assert list(msg.points[1].velocities) == pytest.approx([0.3, -0.1])   # central difference
    assert list(msg.points[-1].velocities) == [0.0, 0.0]                   # ends at rest


class _Arm:
    """What ArmStream reads of an arm: ``q`` and ``fingers``."""

    def __init__(self):
        self.q = np.zeros(2)
        self.fingers = np.zeros(3)


def test_the_step_hook_publishes_one_trajectory_per_motion():
    arm, states, trajectories = _Arm(), [], []
    stop = threading.Event()
    stream = ArmStream(arm, 0.01, ("a", "b"), ("f1", "f2", "f3"),
                       lambda q, f: states.append(q), lambda n, p, dt: trajectories.append((p, dt)),
                       stop, dt=0.02, state_rate=0)
    path = [0.0] * 4 + [0.1 * k for k in range(1, 6)] + [0.5] * 10 + [0.5 - 0.1 * k for k in range(1, 4)]
    for x in path:
        arm.q = np.array([x, 0.0])
        stream()
        stream()                     # two physics steps per sample (dt 0.02 of 0.01 steps)
    stream.flush()                   # the end of the step: the second motion is still open
    assert stream.motions == len(trajectories) == 2
    first, dt = trajectories[0]
    assert dt == pytest.approx(0.02)
    assert first[:, 0].tolist() == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5])
    assert trajectories[1][0][:, 0].tolist() == pytest.approx([0.5, 0.4, 0.3, 0.2])
    assert len(states) == len(path)  # state_rate 0: every sample
    stop.set()
    with pytest.raises(Cancelled):
        stream()


def test_every_node_input_is_a_graph_endpoint():
    assert {e.name for e in graph.inputs("reasoner")} == {
        "/intent/scene", "/intent/answer", "/intent/execution"}
    assert {e.name for e in graph.inputs("perception")} == {"/camera/image_raw",
                                                           "/intent/status",
                                                           "/intent/not_object"}
    assert {e.name for e in graph.inputs("executor")} == {"/intent/accepted"}
    assert {e.name for e in graph.inputs("sim_camera")} == {"/intent/point"}
    with pytest.raises(RosError, match=r"--domain-id 300: must be in 0..232"):
        prepare_environment(300)
