"""The whole chain over ROS 2 loopback with --sim: the sim camera films the user's laser on
the bottle and then the mug, perception selects them, the reasoner proposes, a simulated
user who wants pourOut answers, the MuJoCo Jaco pours, /intent/status reaches done.

Before it, a bad message on every input of the perception, sim camera and executor nodes;
after it, a new pointing (the nodes still serve) and a shutdown in the middle of a motion.
One rclpy context with automatic discovery off: nothing leaves this process.
"""
import json
import time

import pytest

pytest.importorskip("rclpy", reason="the ros extra is not installed")

from intent.harness.ros.client import ChainClient  # noqa: E402
from intent.harness.ros.launch import Chain, ChainConfig, nodes_of  # noqa: E402

pytestmark = pytest.mark.slow

POINTED, WISH = ["bottle", "mug"], "pourOut"


@pytest.fixture(scope="module")
def sim(tmp_path_factory):
    import os
    import rclpy
    from rclpy.context import Context

    saved = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "OFF"
    context = Context()
    rclpy.init(context=context, domain_id=0)
    profile = tmp_path_factory.mktemp("ros_sim") / "user.json"
    chain = Chain(ChainConfig(nodes=nodes_of(True), sim=True, profile=str(profile)),
                  context).start()
    client = ChainClient(context, name="test_user", joint_topics=True)
    client.wait_matched("point_topic")
    client.wait_matched("accepted_topic")
    yield chain, client, profile
    client.close()
    chain.close()
    rclpy.try_shutdown(context=context)
    if saved is None:
        os.environ.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    else:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = saved


def _image(width=8, height=6, encoding="rgb8", step=None, data=None):
    from sensor_msgs.msg import Image
    msg = Image(height=height, width=width, encoding=encoding, step=step or 3 * width)
    msg.data = bytes(data if data is not None else bytes(height * (step or 3 * width)))
    return msg


BAD_IMAGES = [
    (_image(encoding="mono8", step=24), "encoding 'mono8'"),
    (_image(data=bytes(10)), "10 bytes of data"),
    (_image(step=5), "step 5 is less than"),
    (_image(width=0, height=0, data=b""), "is empty"),
]

BAD_STRINGS = [
    ("point_topic", "sim_camera", "{oops", "not valid JSON"),
    ("point_topic", "sim_camera", '{"objects": "bottle"}', "non-empty list of object names"),
    ("point_topic", "sim_camera", '{"objects": ["unicorn"]}', "unicorn not on the table"),
    ("point_topic", "sim_camera", '{"where": 1}', "missing field 'objects'"),
    ("accepted_topic", "executor", "nope", "not valid JSON"),
    ("accepted_topic", "executor", '{"steps": []}', "non-empty list"),
    ("accepted_topic", "executor", '{"steps": [{"action": "grasp"}]}', "field 'object'"),
    ("accepted_topic", "executor",
     '{"steps": [{"action": "grasp", "object": "unicorn", "part": "holdingPart"}]}',
     "'unicorn' is not on the table"),
    ("status_topic", "perception", "{}", "missing field 'state'"),
    ("not_object_topic", "perception", "{}", "missing field 'object'"),
    ("not_object_topic", "perception", '{"object": "unicorn"}', "unknown object 'unicorn'"),
]


def test_bad_messages_on_every_sim_input_are_refused_with_one_line(sim):
    chain, client, _ = sim
    camera = client.publisher("camera_topic", _image_type())
    sent = []
    for msg, error in BAD_IMAGES:
        t = time.perf_counter()
        camera.publish(msg)
        _, refused = client.wait("errors_topic", lambda m, e=error: e in m["error"], after=t)
        sent.append(refused)
        assert refused["node"] == "perception" and refused["input"] == "/camera/image_raw"
    for param, node, text, error in BAD_STRINGS:
        t = client.publish(param, text)
        _, refused = client.wait("errors_topic", lambda m, e=error: e in m["error"], after=t)
        assert refused["node"] == node, refused
        sent.append(refused)
    assert all("\n" not in r["error"] and len(r["error"]) < 400 for r in sent)
    assert chain.nodes["perception"].frames == 0          # no bad frame reached the perceiver
    assert client.received("execution_topic") == []        # nothing was run
    assert client.received("scene_topic") == []


def _image_type():
    from sensor_msgs.msg import Image
    return Image


def test_pointing_at_bottle_then_mug_a_user_who_wants_pour_sees_it_done(sim):
    chain, client, profile = sim
    t = client.publish("point_topic", {"objects": POINTED})
    # The user answers only once both objects are selected (it is still pointing before).
    _, proposal = client.wait("proposal_topic",
                              lambda m: m.get("group") == POINTED and m.get("rank") == 1,
                              after=t, timeout=120)
    answers = []
    while proposal["rank"] is not None and proposal["task"] != WISH:
        answers.append("n")
        ok, text = client.answer(False)
        assert ok
        proposal = json.loads(text)
    assert proposal["rank"] is not None, f"no {WISH} proposal for {POINTED}"
    assert client.answer(True) == (True, "accepted")
    _, accepted = client.wait("accepted_topic", after=t)
    assert accepted["task"] == WISH and accepted["group"] == POINTED
    _, status = client.wait("status_topic", lambda m: m["state"] in ("done", "failed"),
                            after=t, timeout=300)
    results = [r for r in client.received("execution_topic") if r["scene"] == accepted["scene"]]
    assert [r["action"] for r in results] == [s["action"] for s in accepted["steps"]]
    assert all(r["success"] for r in results), results
    assert [r["done"] for r in results] == [False] * (len(results) - 1) + [True]
    assert status == {"state": "done", "reason": None, "scene": accepted["scene"],
                      "group": POINTED}
    # Perception published the scene at each selection: the bottle, then bottle+mug.
    scenes = [[o["name"] for o in s["objects"]] for s in client.received("scene_topic")]
    assert scenes == [["bottle"], POINTED]
    # The yes was learned and saved in the profile.
    history = json.loads(profile.read_text())["history"]
    assert [(h["group"], h["task"]) for h in history] == [("+".join(POINTED), WISH)]
    # The arm's state and one JointTrajectory per motion went out.
    from robot.world import ARM_JOINTS, FINGER_JOINTS
    states = client.received("joint_states_topic")
    assert states and list(states[-1].name) == list(ARM_JOINTS + FINGER_JOINTS)
    trajectories = client.received("trajectory_topic")
    assert len(trajectories) >= len(results)
    for traj in trajectories:
        assert list(traj.joint_names) == list(ARM_JOINTS) and len(traj.points) >= 2
        times = [p.time_from_start.sec + 1e-9 * p.time_from_start.nanosec for p in traj.points]
        assert times == sorted(times) and times[0] == 0.0
    assert chain.nodes["executor"].stream.motions == len(trajectories)


def test_after_done_a_new_pointing_is_a_new_episode(sim):
    _, client, _ = sim
    t = client.publish("point_topic", {"objects": ["mug"]})
    _, scene = client.wait("scene_topic", after=t, timeout=120)
    assert [o["name"] for o in scene["objects"]] == ["mug"]
    client.wait("proposal_topic", lambda m: m.get("group") == ["mug"] and m.get("rank") == 1,
                after=t)


def test_not_the_bottle_starts_the_attention_again_without_it(sim):
    chain, client, _ = sim
    node = chain.nodes["perception"]
    t = client.publish("not_object_topic", {"object": "bottle"})
    deadline = time.monotonic() + 20
    while node.perceiver.refused != ("bottle",):
        assert time.monotonic() < deadline, "the perception node never took the refusal"
        time.sleep(0.05)
    assert node.not_objects == ["bottle"] and not node.perceiver.attention
    t = client.publish("point_topic", {"objects": ["mug"]})
    _, scene = client.wait("scene_topic", after=t, timeout=120)
    assert [o["name"] for o in scene["objects"]] == ["mug"]
    # the episode's end forgets the refusal
    node.on_status(type("Msg", (), {"data": json.dumps({"state": "done"})})())
    assert node.not_objects == [] and node.perceiver.refused == ()


def test_shutting_down_in_the_middle_of_a_motion_stops_it(sim):
    chain, client, _ = sim
    executor = chain.nodes["executor"]
    held = executor.robot.primitives.held          # after the pour: the bottle, if kept
    step = ({"action": "placeOn", "object": held[0], "part": None,
             "target": {"object": "default", "part": None}} if held is not None else
            {"action": "grasp", "object": "remote", "part": "holdingPart", "target": None})
    t = client.publish("accepted_topic", {"scene": -1, "task": "test", "steps": [step]})
    client.wait("trajectory_topic", after=t, timeout=120)     # the arm is moving
    assert executor.busy
    started = time.perf_counter()
    chain.close()
    assert time.perf_counter() - started < 10.0
    assert not executor.busy and executor.stop.is_set()
    assert [r for r in client.received("execution_topic") if r["scene"] == -1] == []
