"""Detections from another detector → the scene JSON of SPEC §8.

Any detector that reports, per detection, a class name, a score, a box and optionally a
mask — YOLOv8 for objects and Mask R-CNN for functional parts in the paper — can feed the
reasoning through :func:`scene_from_detections`:

* object detections (``kind="object"``) name an object class; part detections
  (``kind="part"``) name a functional part;
* the attended objects are chosen by laser points, in attention order: for each point the
  object detection containing it (its mask if it has one, else its box) with the highest
  score; a point on no detection attends to nothing;
* each part detection belongs to the attended object whose region it overlaps most (mask
  pixels, else box area); a part's confidence is the highest score among its detections;
* if ``allowed_parts(object)`` is given (e.g. a rule base's ``default_parts``), parts the
  ontology does not give the object are dropped, and as in the project's own perceiver
  (:func:`perception.scene_builder.scene_object`) an object with no part detection has no
  ``parts`` (the ontology's default parts), and one with some lists the ontology's other
  parts at ``unseen_parts`` (None: leaves them out).

Malformed detections raise :class:`~perception.errors.PerceptionError` naming the detection and
field; names the rule base does not know are left for :mod:`intent.scene` to reject.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from perception.errors import PerceptionError
from perception.scene_builder import (UNSEEN_PART_CONFIDENCE, check_unseen_confidence,
                                      scene_object)


@dataclass(frozen=True)
class Detection:
    """One detection: ``label`` (class or part name), ``score`` in [0, 1], ``box``
    (x0, y0, x1, y1) in pixels with x1 > x0 and y1 > y0, optional boolean ``mask`` (H×W)."""

    label: str
    score: float
    box: tuple[float, float, float, float]
    mask: np.ndarray | None = None
    kind: str = "object"          # "object" or "part"

    @classmethod
    def from_dict(cls, d, where: str = "detection") -> "Detection":
        """From ``{"label"|"class", "score", "box", "mask"?, "kind"?}`` (e.g. parsed JSON)."""
        if not isinstance(d, dict):
            raise PerceptionError(f"{where}: expected an object, got {type(d).__name__}")
        label = d.get("label", d.get("class"))
        if label is None:
            raise PerceptionError(f"{where}: missing field 'label' (or 'class')")
        det = cls(label=label, score=d.get("score"), box=d.get("box"),
                  mask=None if d.get("mask") is None else np.asarray(d["mask"], bool),
                  kind=d.get("kind", "object"))
        det.validate(where)
        return det

    def validate(self, where: str = "detection") -> None:
        if not isinstance(self.label, str) or not self.label:
            raise PerceptionError(f"{where}: field 'label' must be a non-empty name")
        if self.kind not in ("object", "part"):
            raise PerceptionError(f"{where}: field 'kind' must be 'object' or 'part', got {self.kind!r}")
        if isinstance(self.score, bool) or not isinstance(self.score, (int, float)) \
                or not 0.0 <= float(self.score) <= 1.0:
            raise PerceptionError(f"{where}: field 'score' must be a number in [0, 1], got {self.score!r}")
        try:
            box = [float(v) for v in self.box]
        except (TypeError, ValueError):
            raise PerceptionError(f"{where}: field 'box' must be [x0, y0, x1, y1]") from None
        if len(box) != 4 or not all(np.isfinite(box)) or box[2] <= box[0] or box[3] <= box[1]:
            raise PerceptionError(f"{where}: field 'box' must be [x0, y0, x1, y1] with "
                                  f"x1 > x0 and y1 > y0, got {list(self.box)}")
        if self.mask is not None and (self.mask.ndim != 2 or self.mask.size == 0):
            raise PerceptionError(f"{where}: field 'mask' must be a non-empty H×W array")

    def contains(self, x: float, y: float) -> bool:
        if self.mask is not None:
            h, w = self.mask.shape
            xi, yi = int(np.floor(x)), int(np.floor(y))
            return 0 <= xi < w and 0 <= yi < h and bool(self.mask[yi, xi])
        x0, y0, x1, y1 = self.box
        return x0 <= x < x1 and y0 <= y < y1

    def overlap(self, other: "Detection") -> float:
        """Pixels (masks) or area (boxes) shared with ``other``."""
        if self.mask is not None and other.mask is not None and self.mask.shape == other.mask.shape:
            return float((self.mask & other.mask).sum())
        ax0, ay0, ax1, ay1 = self.box
        bx0, by0, bx1, by1 = other.box
        return max(0.0, min(ax1, bx1) - max(ax0, bx0)) * max(0.0, min(ay1, by1) - max(ay0, by0))


def scene_from_detections(detections, points, allowed_parts=None, digits: int = 3,
                          unseen_parts: float | None = UNSEEN_PART_CONFIDENCE) -> dict:
    """SPEC §8 scene JSON from detections and laser points (x, y) in attention order."""
    unseen_parts = check_unseen_confidence(unseen_parts)
    dets = []
    for i, d in enumerate(detections):
        det = d if isinstance(d, Detection) else Detection.from_dict(d, f"detection {i}")
        det.validate(f"detection {i}")
        dets.append(det)
    objects = [d for d in dets if d.kind == "object"]
    parts = [d for d in dets if d.kind == "part"]
    attended: list[Detection] = []
    for j, point in enumerate(points):
        try:
            x, y = (float(v) for v in point)
        except (TypeError, ValueError):
            raise PerceptionError(f"laser point {j}: expected (x, y), got {point!r}") from None
        hits = [d for d in objects if d.contains(x, y)]
        if not hits:
            continue
        best = max(hits, key=lambda d: d.score)
        if all(best.label != a.label for a in attended):
            attended.append(best)
    out = []
    part_conf: list[dict[str, float]] = [{} for _ in attended]
    for p in parts:
        overlaps = [p.overlap(a) for a in attended]
        if not overlaps or max(overlaps) <= 0:
            continue
        k = int(np.argmax(overlaps))
        part_conf[k][p.label] = max(part_conf[k].get(p.label, 0.0), float(p.score))
    for a, pc in zip(attended, part_conf):
        ontology = () if allowed_parts is None else tuple(allowed_parts(a.label))
        kept = {n: c for n, c in pc.items() if allowed_parts is None or n in ontology}
        out.append(scene_object(a.label, a.score, kept, ontology, unseen_parts, digits))
    return {"objects": out}
