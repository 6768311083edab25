"""Camera frames in, the scene JSON of SPEC §8 out: laser, network, dwell, instances.

Per frame (:meth:`Perceiver.observe`): find the laser spot (:class:`~perception.laser.
SpotDetector`, told where the last frame's spot was: tracking hysteresis); if there is exactly one, run the network
(:class:`~perception.predictor.Predictor`) and take the object instance under the spot (:func:`~perception.scene_builder.instance_at`) and feed its name —
or None for no spot, two spots, or a spot on the background — to the
:class:`~perception.laser.DwellSelector`. An object's part and object confidences are
averaged over the frames the spot was on it. :meth:`Perceiver.scene` lists the selected
objects in the order they were selected.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.frames import as_rgb_uint8
from perception.laser import DwellSelector, LaserReading, SpotDetector, SpotTrack
from perception.scene_builder import InstanceRules, ObjectInstance, instance_at


@dataclass
class FrameResult:
    """What one frame told the perceiver."""

    reading: LaserReading
    pointed: str | None            # the object under the spot (None: none / ambiguous / background)
    selected: str | None           # the object this frame's dwell selected, if any
    instance: ObjectInstance | None = None


class _Running:
    """Running means of an object's confidence and part confidences."""

    def __init__(self):
        self.n, self.conf, self.parts = 0, 0.0, {}

    def add(self, inst: ObjectInstance) -> None:
        self.n += 1
        self.conf += inst.confidence
        for p, c in inst.parts.items():
            s, k = self.parts.get(p, (0.0, 0))
            self.parts[p] = (s + c, k + 1)

    def to_dict(self, name: str, digits: int = 3) -> dict:
        return {"name": name, "confidence": round(self.conf / self.n, digits),
                "parts": {p: round(s / k, digits) for p, (s, k) in self.parts.items()}}


class Perceiver:
    """Stateful frame-by-frame perception of what the user attends to (see module docstring).

    ``allowed_parts(object) -> parts`` (e.g. a rule base's ``default_parts``) restricts the
    reported parts to those the ontology gives the object.
    """

    def __init__(self, predictor, detector: SpotDetector | None = None, dwell_frames: int = 5,
                 tolerance: int = 2, allowed_parts=None, rules: InstanceRules = InstanceRules()):
        self.predictor = predictor
        if detector is None:   # the spot verifier shipped with the weights, if any
            detector = SpotDetector(verifier=getattr(predictor, "spot_verifier", None))
        self.detector = detector
        self.dwell = DwellSelector(dwell_frames, tolerance)
        self.allowed_parts = allowed_parts
        self.rules = rules
        self._seen: dict[str, _Running] = {}
        self.track = SpotTrack(detector.track_frames)   # the tracking hint (laser module)

    @property
    def attention(self) -> tuple[str, ...]:
        return tuple(self.dwell.attention)

    def observe(self, frame) -> FrameResult:
        rgb = as_rgb_uint8(frame, "frame")
        reading = self.detector.detect(rgb, near=self.track.hint)
        self.track.update(reading)
        instance = None
        if reading.spot is not None:   # the network only runs when there is a spot to look under
            s = reading.spot
            prediction = self.predictor.predict(rgb)
            instance = instance_at(prediction, s.x, s.y, self.predictor.labels,
                                   self.allowed_parts, self.rules)
        pointed = instance.name if instance is not None else None
        if instance is not None:
            self._seen.setdefault(instance.name, _Running()).add(instance)
        selected = self.dwell.update(pointed)
        return FrameResult(reading, pointed, selected, instance)

    def scene(self) -> dict:
        """SPEC §8 scene JSON: the selected objects in attention order."""
        return {"objects": [self._seen[name].to_dict(name) for name in self.dwell.attention]}


def perceive_frames(frames, predictor, **kwargs) -> dict:
    """The scene JSON of a sequence of frames (a convenience over :class:`Perceiver`)."""
    perceiver = Perceiver(predictor, **kwargs)
    for frame in frames:
        perceiver.observe(frame)
    return perceiver.scene()
