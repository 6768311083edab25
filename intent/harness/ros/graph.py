"""The ROS graph of the chain, as data: every topic and service, its type, QoS and ends.

One table that the nodes take their default names and QoS from, ``intent ros graph`` prints
and draws (:mod:`intent.harness.ros.figure`), and ``docs/ros.md`` describes. A name can be
changed per node through the ROS parameter named in ``param`` (``intent ros run --ros-args
-p scene_topic:=/my/scene``).

QoS kinds:

* ``events`` — reliable, volatile, depth 10: every message matters (scenes, answers, steps);
* ``latched`` — reliable, transient-local, depth 1: the *current* value, so a subscriber
  that starts late (a user interface opened after the proposal was made) still gets it;
* ``frames`` — reliable, volatile, depth 30: camera frames; the dwell needs every one, so
  perception queues a second of them rather than drop (a best-effort camera driver is
  matched with ``camera_reliability:=best_effort``);
* ``state`` — best effort, volatile, depth 10: the arm's joint state, superseded at once.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Endpoint:
    """A topic or a service of the chain's graph."""

    name: str                    # the default name
    type: str                    # ROS interface type, package/kind/Name
    param: str                   # the ROS parameter that renames it
    qos: str                     # one of QOS (services: "service")
    publishers: tuple[str, ...]  # nodes that publish it (services: the server)
    subscribers: tuple[str, ...] # nodes that subscribe it (services: the known clients)
    payload: str                 # what one message carries (JSON keys for String topics)
    service: bool = False


#: The nodes, in the order ``intent ros run`` starts them. ``sim`` ones only with --sim.
NODES = ("perception", "reasoner", "executor", "sim_camera")
SIM_ONLY = ("sim_camera",)
#: Outside the process: who else talks to the graph (drawn, never started).
OUTSIDE = ("camera", "user interface", "arm driver", "other detector")

TOPICS = (
    Endpoint("/camera/image_raw", "sensor_msgs/msg/Image", "camera_topic", "frames",
             ("sim_camera", "camera"), ("perception",),
             "the user's view with the laser spot, rgb8 or bgr8"),
    Endpoint("/intent/point", "std_msgs/msg/String", "point_topic", "events",
             ("user interface",), ("sim_camera",),
             '{"objects": [names, in pointing order]}'),
    Endpoint("/intent/scene", "std_msgs/msg/String", "scene_topic", "events",
             ("perception", "other detector"), ("reasoner",),
             'SPEC §8 scene: {"objects": [{"name", "confidence", "parts": {part: c}}]}'),
    Endpoint("/intent/not_object", "std_msgs/msg/String", "not_object_topic", "events",
             ("user interface",), ("perception",),
             '{"object": name}: not the object pointed at; the attention starts again '
             'and never names it'),
    Endpoint("/intent/proposal", "std_msgs/msg/String", "proposal_topic", "latched",
             ("reasoner",), ("user interface",),
             '{"scene", "group", "rank", "of", "task", "rule", "steps", "interval", "mu", '
             '"unsure"}; rank null: none pending'),
    Endpoint("/intent/answer", "std_srvs/srv/SetBool", "answer_service", "service",
             ("reasoner",), ("user interface",),
             "data true = yes, false = no; response: success, message = the next "
             "proposal's JSON or \"accepted\"", service=True),
    Endpoint("/intent/accepted", "std_msgs/msg/String", "accepted_topic", "events",
             ("reasoner",), ("executor", "arm driver"),
             '{"scene", "group", "rank", "task", "rule", "steps", "interval", "mu"}'),
    Endpoint("/intent/execution", "std_msgs/msg/String", "execution_topic", "events",
             ("executor", "arm driver"), ("reasoner",),
             '{"scene", "step", "of", "action", "success", "reason", "done"}'),
    Endpoint("/intent/status", "std_msgs/msg/String", "status_topic", "latched",
             ("reasoner",), ("perception", "user interface"),
             '{"state": idle|proposing|executing|done|failed, "reason", "scene", "group"}'),
    Endpoint("/intent/errors", "std_msgs/msg/String", "errors_topic", "events",
             ("perception", "reasoner", "executor", "sim_camera"), ("user interface",),
             '{"node", "input", "error"}: one line per refused message'),
    Endpoint("/joint_states", "sensor_msgs/msg/JointState", "joint_states_topic", "state",
             ("executor", "arm driver"), ("user interface",),
             "the Jaco's 6 arm and 3 finger joints: position, velocity"),
    Endpoint("/jaco/joint_trajectory", "trajectory_msgs/msg/JointTrajectory",
             "trajectory_topic", "events", ("executor",), ("arm driver",),
             "one per motion: the arm joints' positions and velocities with time_from_start"),
)

BY_PARAM = {e.param: e for e in TOPICS}


def endpoint(param: str) -> Endpoint:
    return BY_PARAM[param]


def inputs(node: str) -> tuple[Endpoint, ...]:
    """What ``node`` subscribes or serves: the inputs a bad message can arrive on."""
    return tuple(e for e in TOPICS
                 if node in e.subscribers or (e.service and node in e.publishers))


__all__ = ["Endpoint", "NODES", "SIM_ONLY", "OUTSIDE", "TOPICS", "BY_PARAM", "endpoint",
           "inputs"]
