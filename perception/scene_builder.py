"""From network maps and laser spots to object instances and the scene JSON of SPEC §8.

Instance at a spot. The class ``c`` under the spot is the majority object class in the disc
of the spot's core (:func:`perception.laser.object_at`); the instance mask ``M`` is the
connected region of pixels of class ``c`` that overlaps that disc most (objects of one class
elsewhere in the frame are other instances). The object's confidence is the mean softmax
probability of ``c`` over ``M``.

Parts. For each part class ``p``, ``R_p = M ∩ {argmax part = p}``; a part with at least
``min_part_px`` pixels (and ``min_part_fraction`` of ``M``) is reported, with confidence
``mean_{R_p} softmax_p`` — the mean part probability over its predicted region. When the
ontology's default parts of the object are given (``allowed_parts``), parts outside them are
dropped: the rule base knows no affordance for them on that object.

Scene JSON: ``{"objects": [{"name", "confidence", "parts": {part: confidence}}]}`` in
attention order (the order the laser dwelled on the objects). Not seeing a part is no
evidence that the object lacks it (:func:`scene_object`): an object none of whose parts was
seen has no ``parts`` (SPEC §8: the ontology's default parts), and once some were seen, a
part the ontology gives the object that was not is listed at ``UNSEEN_PART_CONFIDENCE``.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from perception.errors import PerceptionError
from perception.labels import LabelSpace
from perception.laser import object_at


#: The confidence of a functional part the ontology gives the object that was not seen
#: while others of its parts were: the ontology says the part is there and the camera has
#: not confirmed it (a mug's handle behind its body shows a few pixels or none), so it goes
#: in at even odds. The reasoning then keeps the part's sequences (the mug poured from by
#: its handle, not by its body) at a lower μ than those of a part in sight.
UNSEEN_PART_CONFIDENCE = 0.5


def check_unseen_confidence(value: float | None, name: str = "unseen_parts") -> float | None:
    """``value`` if it is None or a confidence in [0, 1]; else a one-line error naming it."""
    if value is not None and not (isinstance(value, (int, float)) and 0.0 <= value <= 1.0):
        raise PerceptionError(f"{name}: a confidence in [0, 1] or None, got {value!r}")
    return value


def scene_object(name: str, confidence: float, parts: dict, ontology_parts=(),
                 unseen_confidence: float | None = UNSEEN_PART_CONFIDENCE,
                 digits: int = 3) -> dict:
    """One object of the scene JSON from the ``parts`` seen (part → confidence). None seen
    (a chair seen from behind, its seat hidden by the table): no ``parts``, which SPEC §8
    reads as the ontology's default parts. Some seen: each of ``ontology_parts`` (the
    ontology's parts of the object) not seen is listed at ``unseen_confidence``, or left
    out (the scene then says the object lacks it) when that is None."""
    out = {"name": name, "confidence": round(float(confidence), digits)}
    if parts:
        listed = {p: round(float(c), digits) for p, c in parts.items()}
        if unseen_confidence is not None:
            listed.update((p, unseen_confidence) for p in ontology_parts if p not in listed)
        out["parts"] = listed
    return out


@dataclass
class ObjectInstance:
    """One attended object as the camera saw it."""

    name: str
    confidence: float
    parts: dict[str, float]
    mask: np.ndarray = field(repr=False)             # on the prediction's maps (a window's)
    box: tuple[int, int, int, int] = (0, 0, 0, 0)    # frame x0, y0, x1, y1 (exclusive)

    def to_dict(self, digits: int = 3) -> dict:
        return {"name": self.name, "confidence": round(float(self.confidence), digits),
                "parts": {p: round(float(c), digits) for p, c in self.parts.items()}}


@dataclass(frozen=True)
class InstanceRules:
    """Thresholds of :func:`instance_at` (pixels are frame pixels)."""

    spot_radius: float = 2.5
    min_part_px: int = 4
    min_part_fraction: float = 0.02


def instance_at(prediction, x: float, y: float, labels: LabelSpace,
                allowed_parts=None, rules: InstanceRules = InstanceRules()) -> ObjectInstance | None:
    """The object instance under the spot at (x, y), or None if the spot is on background."""
    region = instance_region(prediction, x, y, rules)
    if region is None:
        return None
    c, mask = region
    return describe_instance(prediction, c, mask, labels, allowed_parts, rules)


def instance_region(prediction, x: float, y: float,
                    rules: InstanceRules = InstanceRules()) -> tuple[int, np.ndarray] | None:
    """``(c, M)``: the class under the spot at frame pixel (x, y) and its instance mask
    (module docstring) on the prediction's maps (a window's, if the prediction is of one:
    ``prediction.origin``), or None if the spot is on background."""
    import cv2

    x0, y0 = getattr(prediction, "origin", (0, 0))
    x, y = x - x0, y - y0
    classes = prediction.objects
    c = object_at(classes, x, y, rules.spot_radius)
    if c == 0:
        return None
    n, comp = cv2.connectedComponents((classes == c).astype(np.uint8), connectivity=8)
    h, w = classes.shape
    r = int(np.ceil(rules.spot_radius))
    y0, y1 = max(0, int(y) - r), min(h, int(y) + r + 2)
    x0, x1 = max(0, int(x) - r), min(w, int(x) + r + 2)
    under = comp[y0:y1, x0:x1]
    under = under[under > 0]
    if under.size == 0:
        return None
    return c, comp == np.bincount(under).argmax()


def describe_instance(prediction, c: int, mask: np.ndarray, labels: LabelSpace,
                      allowed_parts=None, rules: InstanceRules = InstanceRules(),
                      confidence: float | None = None) -> ObjectInstance:
    """The instance of class ``c`` (1-based object class) over ``mask``: its confidence (the
    mean probability of ``c`` over the mask, unless the caller has a better one) and parts
    (module docstring)."""
    name = labels.object_name(c)
    if confidence is None:
        confidence = float(prediction.object_prob[..., c][mask].mean())
    parts: dict[str, float] = {}
    part_classes = prediction.parts
    area = int(mask.sum())
    allowed = None if allowed_parts is None else set(allowed_parts(name))
    for p, part in enumerate(labels.parts, start=1):
        if allowed is not None and part not in allowed:
            continue
        region = mask & (part_classes == p)
        k = int(region.sum())
        if k >= rules.min_part_px and k >= rules.min_part_fraction * area:
            parts[part] = float(prediction.part_prob[..., p][region].mean())
    ys, xs = np.nonzero(mask)
    x0, y0 = getattr(prediction, "origin", (0, 0))
    box = (int(xs.min()) + x0, int(ys.min()) + y0, int(xs.max()) + 1 + x0, int(ys.max()) + 1 + y0)
    return ObjectInstance(name, confidence, parts, mask, box)


def scene_dict(instances) -> dict:
    """SPEC §8 scene JSON of instances already in attention order."""
    return {"objects": [inst.to_dict() for inst in instances]}
