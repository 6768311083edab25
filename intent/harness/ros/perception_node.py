"""The perception node: camera frames in, the scene JSON out each time the dwell selects.

Every frame on ``/camera/image_raw`` goes through one :class:`perception.pipeline.Perceiver`
(:func:`intent.harness.chain.new_perceiver`: the laser spot, the network on a window about it, the class vote, the dwell selector) with
the shipped weights or the ``weights`` parameter's. When a frame's dwell selects an object,
the scene of every object selected so far, in attention order (SPEC §8 JSON), goes out on
``/intent/scene``: pointing at the bottle and then the mug publishes ``bottle`` and then
``bottle+mug``.

A new attention episode (a fresh Perceiver) begins when the reasoner reports ``done`` or
``failed`` on ``/intent/status``: the next pointing is about a new task. A user's "not the
knife" on ``/intent/not_object`` (``{"object": "knife"}``: perception named something the
user did not point at) begins the episode again with a perceiver that never names the
knife (:func:`intent.harness.chain.new_perceiver`'s refusal), until the episode ends; the
user points again.
"""
from __future__ import annotations

from intent.harness.ros.base import ChainNode, String
from intent.harness.ros.images import to_rgb
from intent.harness.ros.runtime import MessageError, dumps, parse_object, qos


class PerceptionNode(ChainNode):
    """``perception``: see the module docstring. ``rulebase``: the parts the ontology gives
    each object (``default_parts``) restrict the reported parts; loaded from the ``logic``
    parameter when not given."""

    def __init__(self, overrides: dict | None = None, context=None, rulebase=None):
        super().__init__("perception", overrides, context)
        from perception.predictor import Predictor
        from intent.rulebase import RuleBase

        weights = self.param("weights", None) or None
        threads = int(self.param("threads", 1))
        self.rulebase = rulebase or RuleBase.load(self.param("logic", None) or None)
        self.predictor = Predictor(weights, threads=threads)
        self.frames = 0
        self.not_objects: list[str] = []     # refused in this attention episode
        self.perceiver = self._new_perceiver()
        self._scenes = self.create_publisher(String, self.topic("scene_topic"), qos("events"))
        reliability = self.param("camera_reliability", "reliable")
        self.subscribe(self._image_type(), "camera_topic", self.on_image,
                       qos("frames", reliability=reliability))
        self.subscribe(String, "status_topic", self.on_status, qos("latched"))
        self.subscribe(String, "not_object_topic", self.on_not_object, qos("events"))

    @staticmethod
    def _image_type():
        from sensor_msgs.msg import Image
        return Image

    def _new_perceiver(self):
        from intent.harness.chain import new_perceiver
        return new_perceiver(self.rulebase, predictor=self.predictor,
                             refused=tuple(self.not_objects))

    def on_image(self, msg) -> None:
        rgb = to_rgb(msg)
        self.frames += 1
        result = self.perceiver.observe(rgb)
        if result.selected is not None:
            scene = self.perceiver.scene()
            self.get_logger().info(f"selected {result.selected}: scene "
                                   f"{'+'.join(o['name'] for o in scene['objects'])}")
            self._scenes.publish(String(data=dumps(scene)))

    def on_status(self, msg) -> None:
        status = parse_object(msg.data, "status", ("state",))
        if status["state"] in ("done", "failed") and (self.perceiver.attention
                                                     or self.not_objects):
            self.not_objects = []
            self.perceiver = self._new_perceiver()

    def on_not_object(self, msg) -> None:
        name = parse_object(msg.data, "not_object", ("object",))["object"]
        if not isinstance(name, str) or name not in self.rulebase.objects:
            raise MessageError(f"not_object.object: unknown object {name!r} "
                               f"(known: {', '.join(self.rulebase.objects)})")
        if name not in self.not_objects:
            self.not_objects = self.not_objects + [name]
        self.get_logger().info(f"not the {name}: attention starts again without it")
        self.perceiver = self._new_perceiver()


__all__ = ["PerceptionNode"]
