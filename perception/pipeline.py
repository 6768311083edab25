"""Camera frames in, the scene JSON of SPEC §8 out: laser, network, dwell, instances.

Per frame (:meth:`Perceiver.observe`): find the laser spot (:class:`~perception.laser.
SpotDetector`, told where the last frame's spot was: tracking hysteresis); if there is
exactly one, run the network (:class:`~perception.predictor.Predictor`) on the ``WINDOW``
about it, take the object instance under the spot
(:func:`~perception.scene_builder.instance_region`), name it by the class voted over the
frames the spot has stayed on that instance (:class:`ClassVote`; the
evidence is the network's and, if the weights have one, the second look's), and
feed the name — or None for no spot, two spots, or a spot on the background — to the
:class:`~perception.laser.DwellSelector`. An object's part and object confidences are
averaged over the frames the spot was on it; with a second look
(:mod:`perception.second_look`), a frame's object confidence is the weighted mean of the
network's and the second look's probability of the class, ``(v_t(c) + w·q_t(c)) / (1 + w)``.
:meth:`Perceiver.scene` lists the selected objects in the order they were selected.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.frames import as_rgb_uint8
from perception.laser import (DWELL_FRAMES, DWELL_TOLERANCE, DwellSelector, LaserReading,
                             SpotDetector, SpotTrack)
from perception.scene_builder import (UNSEEN_PART_CONFIDENCE, InstanceRules, ObjectInstance,
                                      describe_instance, instance_region, scene_object,
                                      check_unseen_confidence)


#: px (h, w): the network runs on this window about the spot, at the frame's own resolution,
#: not on the whole frame. It is the size of the training crops and holds any object but the
#: table and the chair (at most about 64 px long at 240×192) around a spot on it.
WINDOW = (128, 160)

#: px: a spot that moved less than this since the last frame's instance was held still on
#: it (the hand's wobble is about 1 px a frame; moving to another object is a jump of tens).
SPOT_STILL = 6.0
#: An instance this many times larger than the one the spot was just on, about it, is the
#: surface beneath it (the table about a knife, 30-60 px against thousands).
SURFACE_RATIO = 8.0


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

    def to_dict(self, name: str, ontology_parts=(), unseen_confidence: float | None = None,
                digits: int = 3) -> dict:
        """The scene entry (:func:`~perception.scene_builder.scene_object`) of the means."""
        return scene_object(name, self.conf / self.n,
                            {p: s / k for p, (s, k) in self.parts.items()},
                            ontology_parts, unseen_confidence, digits)


class ClassVote:
    """The class of the instance the spot stays on, voted over the frames it stayed there.

    The network's class of one object can flicker from frame to frame (the laser's glare and
    the sensor noise change; a mug read as a bowl in every third frame), and a flickering
    name never dwells. Each frame ``t`` with an instance mask ``M_t`` adds the instance's mean
    class probabilities ``v_t(c) = mean_{M_t} P(c)``; the voted class is

        ĉ = argmax_{c ≠ background} Σ_t v_t(c)

    over the frames since the vote began. The vote begins afresh when the spot is on another
    instance: ``|M_t ∩ M_prev| < min_overlap · min(|M_t|, |M_prev|)`` for the last mask
    ``M_prev`` (frames without an instance between the two do not break it: a missed spot).
    While the spot stays within ``SPOT_STILL`` px of the last instance's spot and neither
    mask is ``SURFACE_RATIO`` times the other (the surface an object lies on, see
    :class:`Underneath`), ``M_t`` grown by ``border`` px stands in for ``M_t``: a thin
    object's few pixels are read as one class in one frame and another in the next, each
    reading a different sliver of it, and the slivers only touch.

    With the second look (:mod:`perception.second_look`), its class distribution ``q_t`` of
    the frame's instance joins the vote: ``v_t(c) + look_weight · q_t(c)``.
    """

    def __init__(self, min_overlap: float = 0.5, look_weight: float = 1.0, border: int = 2):
        self.min_overlap = min_overlap
        self.look_weight = look_weight
        self.border = border
        self._spot: tuple[float, float] | None = None
        #: the last frame's evidence ``v_t(c) + look_weight · q_t(c)`` (index c − 1)
        self.frame: np.ndarray | None = None
        self._sum: np.ndarray | None = None
        self._mask: np.ndarray | None = None
        self._origin: tuple[int, int] = (0, 0)

    def update(self, object_prob: np.ndarray, mask: np.ndarray, look: np.ndarray | None = None,
               origin: tuple[int, int] = (0, 0), spot: tuple[float, float] | None = None
               ) -> int:
        """Add one frame's instance (h×w×(1+n) probabilities, its h×w bool mask whose pixel
        (0, 0) is frame pixel ``origin`` = (x0, y0), the second look's n class
        probabilities if any, the spot's frame pixel if known); return ĉ (1-based)."""
        v = object_prob[mask].mean(axis=0)[1:]
        if look is not None:
            v = v + self.look_weight * look
        self.frame = v
        if self._mask is None or not self._same_instance(mask, origin, spot):
            self._sum = np.zeros_like(v)
        self._sum += v
        self._mask, self._origin, self._spot = mask, tuple(origin), spot
        return int(np.argmax(self._sum) + 1)

    def _same_instance(self, mask: np.ndarray, origin: tuple[int, int], spot) -> bool:
        sizes = (int(mask.sum()), int(self._mask.sum()))
        smaller = min(sizes)
        if _still(spot, self._spot) and max(sizes) < SURFACE_RATIO * smaller:
            mask = _grown(mask, self.border)
        return _overlap(mask, origin, self._mask, self._origin) >= self.min_overlap * smaller


def _overlap(a: np.ndarray, origin_a, b: np.ndarray, origin_b) -> int:
    """Pixels set in both masks, each placed in the frame at its ``origin`` (x0, y0)."""
    (ax, ay), (bx, by) = origin_a, origin_b
    x0, y0 = max(ax, bx), max(ay, by)
    x1, y1 = min(ax + a.shape[1], bx + b.shape[1]), min(ay + a.shape[0], by + b.shape[0])
    if x0 >= x1 or y0 >= y1:
        return 0
    return int((a[y0 - ay:y1 - ay, x0 - ax:x1 - ax] & b[y0 - by:y1 - by, x0 - bx:x1 - bx]).sum())


def _still(spot, last, max_move: float = SPOT_STILL) -> bool:
    """Whether the spot at ``spot`` (x, y) is less than ``max_move`` px from ``last``
    (None for either: not known to be still)."""
    return (spot is not None and last is not None
            and float(np.hypot(spot[0] - last[0], spot[1] - last[1])) < max_move)


def _grown(mask: np.ndarray, px: int) -> np.ndarray:
    """``mask`` dilated by ``px`` pixels (a square neighbourhood)."""
    import cv2

    return cv2.dilate(mask.astype(np.uint8), np.ones((2 * px + 1, 2 * px + 1), np.uint8)) > 0


class Underneath:
    """Whether a frame's instance is the surface the last instance lies on.

    A spot on a thin object (a scoop, a toothbrush: a few pixels wide) straddles its edge,
    and in some frames the majority under it is the table around it: the vote over the
    object's frames would restart and its dwell break. A frame's instance ``M_t`` is taken
    for the surface beneath the last one ``M_prev`` when the spot has moved less than
    ``max_move`` px since ``M_prev``'s frame, ``M_t`` is at least ``ratio`` times larger,
    hardly overlaps it (``|M_t ∩ M_prev| ≤ ¼ |M_prev|``: another region, not a bigger
    reading of the same object) and surrounds it (``M_t`` grown by ``border`` px covers at
    least half of ``M_prev``): the frame counts as a missed spot. A user who means the table
    moves the laser onto it, away from the object.
    """

    def __init__(self, max_move: float = SPOT_STILL, ratio: float = SURFACE_RATIO,
                 border: int = 2):
        self.max_move, self.ratio, self.border = max_move, ratio, border
        self._last = None          # (mask, origin, (x, y)) of the last frame's instance

    def check(self, mask: np.ndarray, origin, x: float, y: float) -> bool:
        """True when this frame's instance is the surface beneath the last one (which stays
        the last); else it becomes the last and the answer is False."""
        origin = tuple(origin)
        if self._last is not None:
            last, last_origin, last_spot = self._last
            size = int(last.sum())
            if (_still((x, y), last_spot, self.max_move) and mask.sum() >= self.ratio * size
                    and 4 * _overlap(mask, origin, last, last_origin) <= size
                    and 2 * _overlap(_grown(mask, self.border), origin, last,
                                     last_origin) >= size):
                return True
        self._last = (mask, origin, (x, y))
        return False


class Perceiver:
    """Stateful frame-by-frame perception of what the user attends to (see module docstring).

    ``allowed_parts(object) -> parts`` (e.g. a rule base's ``default_parts``) restricts the
    reported parts to those the ontology gives the object; of those, a part no frame showed
    is reported at ``unseen_parts`` (:data:`~perception.scene_builder.
    UNSEEN_PART_CONFIDENCE`) once another part of
    the object was seen, or left out for ``unseen_parts=None`` (the parts seen, as
    :mod:`perception.staged_eval` scores them). ``class_vote=False`` names each
    frame's instance by its own evidence (no :class:`ClassVote` over frames).
    ``second_look``: True for the predictor's :class:`~perception.second_look.SecondLook`
    (the one trained with its weights, if any), False or None for none, or an object with
    its ``probabilities(rgb, object_prob, mask, x, y)``; ``look_weight`` is its weight in the vote.
    ``window``: the (h, w) the network sees about the spot (``predictor.predict_window``), or
    None for the whole frame (``predictor.predict``).
    ``refused``: object names the user has said this pointing is not (the robot showed
    "remote", the user answered no and points again). Their classes are ruled out of the
    network's object probabilities (:meth:`~perception.predictor.Prediction.without_objects`)
    and of the second look's before the instance under the spot is found and voted, so a
    reading that named a refused object names its next most likely one.
    """

    def __init__(self, predictor, detector: SpotDetector | None = None,
                 dwell_frames: int = DWELL_FRAMES, tolerance: int = DWELL_TOLERANCE,
                 allowed_parts=None, rules: InstanceRules = InstanceRules(),
                 class_vote: bool = True, second_look=True, look_weight: float = 1.0,
                 window: tuple[int, int] | None = WINDOW, refused=(),
                 unseen_parts: float | None = UNSEEN_PART_CONFIDENCE):
        self.predictor = predictor
        self.refused = tuple(refused)
        self._ruled_out = [predictor.labels.object_index(name) for name in self.refused]
        if detector is None:   # the spot verifier shipped with the weights, if any
            detector = SpotDetector(verifier=getattr(predictor, "spot_verifier", None))
        self.detector = detector
        self.dwell = DwellSelector(dwell_frames, tolerance)
        self.allowed_parts = allowed_parts
        self.unseen_parts = check_unseen_confidence(unseen_parts)
        self.rules = rules
        self._seen: dict[str, _Running] = {}
        self.track = SpotTrack(detector.track_frames)   # the tracking hint (laser module)
        if second_look is True:
            second_look = getattr(predictor, "second_look", None)
        self.second_look = second_look or None
        self.look_weight = look_weight
        self.vote = ClassVote(look_weight=look_weight) if class_vote else None
        self.window = window
        self.underneath = Underneath()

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
            prediction = (self.predictor.predict(rgb) if self.window is None
                          else self.predictor.predict_window(rgb, s.x, s.y, self.window))
            prediction = prediction.without_objects(self._ruled_out)
            region = instance_region(prediction, s.x, s.y, self.rules)
            if region is not None and self.underneath.check(region[1], prediction.origin,
                                                            s.x, s.y):
                region = None          # the spot slipped onto what the object lies on
            if region is not None:
                c, mask = region
                look = None if self.second_look is None else self._second_look(rgb, prediction,
                                                                                mask, s)
                vote = self.vote
                if vote is None and look is not None:   # no vote over frames: this frame decides
                    vote = ClassVote(look_weight=self.look_weight)
                confidence = None
                if vote is not None:
                    c = vote.update(prediction.object_prob, mask, look, prediction.origin,
                                    (s.x, s.y))
                    if look is not None:   # the frame's evidence for c, network and second look
                        confidence = float(vote.frame[c - 1]) / (1 + self.look_weight)
                instance = describe_instance(prediction, c, mask, self.predictor.labels,
                                             self.allowed_parts, self.rules, confidence)
        pointed = instance.name if instance is not None else None
        if instance is not None:
            self._seen.setdefault(instance.name, _Running()).add(instance)
        selected = self.dwell.update(pointed)
        return FrameResult(reading, pointed, selected, instance)

    def _second_look(self, rgb, prediction, mask, spot):
        """The second look's class probabilities of the instance (it reads frame-sized maps)."""
        whole = prediction.full()
        if whole is not prediction:
            x0, y0 = prediction.origin
            frame_mask = np.zeros(whole.object_prob.shape[:2], bool)
            frame_mask[y0:y0 + mask.shape[0], x0:x0 + mask.shape[1]] = mask
            mask = frame_mask
        q = self.second_look.probabilities(rgb, whole.object_prob, mask, spot.x, spot.y)
        if self._ruled_out:
            q = q.copy()
            q[[c - 1 for c in self._ruled_out]] = 0.0
            total = q.sum()
            q = q / total if total > 0 else q
        return q

    def scene(self) -> dict:
        """SPEC §8 scene JSON: the selected objects in attention order."""
        return {"objects": [self._entry(name) for name in self.dwell.attention]}

    def _entry(self, name: str) -> dict:
        ontology_parts = () if self.allowed_parts is None else self.allowed_parts(name)
        return self._seen[name].to_dict(name, ontology_parts, self.unseen_parts)


def perceive_frames(frames, predictor, **kwargs) -> dict:
    """The scene JSON of a sequence of frames (a convenience over :class:`Perceiver`)."""
    perceiver = Perceiver(predictor, **kwargs)
    for frame in frames:
        perceiver.observe(frame)
    return perceiver.scene()
