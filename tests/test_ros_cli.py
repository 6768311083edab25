"""``intent ros``: a node in its own process, renamed by a ROS parameter, reached over
localhost discovery on a domain of this test run's own, stopped cleanly by Ctrl-C; bad
options are one line; the graph as JSON and as a picture."""
import json
import os
import signal
import subprocess
import sys
import time

import pytest

pytest.importorskip("rclpy", reason="the ros extra is not installed")

from intent.harness.ros import graph  # noqa: E402


def _intent(*args, **kwargs):
    return subprocess.run([sys.executable, "-m", "intent", *args], capture_output=True,
                          text=True, timeout=120, **kwargs)


@pytest.mark.parametrize("args,error", [
    (("ros", "node", "bogus"), "node 'bogus': expected one of perception, reasoner"),
    (("ros", "node", "executor"), "node executor: needs --sim"),
    (("ros", "run", "--domain-id", "999"), "--domain-id 999: must be in 0..232"),
])
def test_bad_options_are_one_line(args, error):
    run = _intent(*args)
    assert run.returncode == 2
    assert run.stderr.strip().splitlines() == [f"intent: error: {error}"] or \
        (run.stderr.count("\n") == 1 and error in run.stderr), run.stderr


def test_the_graph_lists_every_endpoint_and_draws_it(tmp_path):
    png = tmp_path / "graph.png"
    run = _intent("ros", "graph", "--json", "--png", str(png))
    assert run.returncode == 0, run.stderr
    listed = json.loads(run.stdout)
    assert [e["name"] for e in listed["endpoints"]] == [e.name for e in graph.TOPICS]
    assert {e["type"] for e in listed["endpoints"]} >= {
        "sensor_msgs/msg/Image", "std_msgs/msg/String", "std_srvs/srv/SetBool",
        "sensor_msgs/msg/JointState", "trajectory_msgs/msg/JointTrajectory"}
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_graph_picture_gives_every_arrow_a_label_clear_of_the_others(tmp_path):
    from intent.harness.ros.figure import draw_graph, edges
    boxes = draw_graph(tmp_path / "graph.png")
    assert len(boxes) == len(edges())
    crossed = [(i, j) for i, a in enumerate(boxes) for j, b in enumerate(boxes[:i])
               if a.overlaps(b)]
    assert not crossed


@pytest.fixture
def localhost_context():
    import rclpy
    from rclpy.context import Context

    domain = 10 + os.getpid() % 90          # this run's own domain: no cross-talk
    saved = os.environ.get("ROS_AUTOMATIC_DISCOVERY_RANGE")
    os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
    context = Context()
    rclpy.init(context=context, domain_id=domain)
    yield context, domain
    rclpy.try_shutdown(context=context)
    if saved is None:
        os.environ.pop("ROS_AUTOMATIC_DISCOVERY_RANGE", None)
    else:
        os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = saved


def test_a_node_alone_serves_another_process_and_stops_on_ctrl_c(localhost_context, tmp_path):
    from intent.harness.ros.client import ChainClient

    context, domain = localhost_context
    profile = tmp_path / "user.json"
    process = subprocess.Popen(
        [sys.executable, "-m", "intent", "ros", "node", "reasoner", "--domain-id",
         str(domain), "--localhost", "--profile", str(profile),
         "--ros-args", "-p", "scene_topic:=/test/scene"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    client = ChainClient(context, name="cli_test", names={"scene_topic": "/test/scene"})
    try:
        client.wait_matched("scene_topic", timeout=60)
        t = client.publish("scene_topic", {"objects": [{"name": "mug"}]})
        _, proposal = client.wait("proposal_topic", lambda m: m.get("rank") == 1, after=t)
        assert proposal["group"] == ["mug"]
        assert client.answer(True) == (True, "accepted")
        assert json.loads(profile.read_text())["history"][0]["group"] == "mug"
    finally:
        client.close()
        process.send_signal(signal.SIGINT)
        started = time.monotonic()
        out, err = process.communicate(timeout=30)
    assert process.returncode == 0, err
    assert time.monotonic() - started < 15
    assert out == ""
    assert err.strip().splitlines()[-1] == "intent ros: stopped"
    assert "Traceback" not in err
