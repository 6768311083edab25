"""Detections from another detector (class, score, box, mask) → SPEC §8 scene JSON."""
import numpy as np
import pytest

from perception.errors import PerceptionError
from perception.adapters import Detection, scene_from_detections


def test_objects_in_laser_order_with_their_parts():
    mask = np.zeros((50, 80), bool)
    mask[10:30, 40:70] = True
    dets = [
        {"label": "objA", "score": 0.9, "box": [0, 0, 30, 30]},
        {"label": "objB", "score": 0.8, "box": [40, 10, 70, 30], "mask": mask},
        {"label": "partP", "score": 0.7, "box": [2, 2, 12, 12], "kind": "part"},
        {"label": "partP", "score": 0.75, "box": [5, 5, 20, 20], "kind": "part"},
        {"label": "partQ", "score": 0.6, "box": [45, 12, 60, 28], "kind": "part"},
        {"label": "partQ", "score": 0.6, "box": [200, 200, 210, 210], "kind": "part"},  # on nothing
    ]
    scene = scene_from_detections(dets, [(50, 20), (10, 10), (50, 20)])
    assert scene == {"objects": [
        {"name": "objB", "confidence": 0.8, "parts": {"partQ": 0.6}},
        {"name": "objA", "confidence": 0.9, "parts": {"partP": 0.75}}]}


def test_mask_decides_over_box_and_best_score_wins():
    mask = np.zeros((40, 40), bool)
    mask[0:10, 0:10] = True
    dets = [Detection("objA", 0.5, (0, 0, 40, 40), mask),      # box covers (20, 20), mask not
            Detection("objB", 0.6, (10, 10, 30, 30)),
            Detection("objC", 0.9, (15, 15, 25, 25))]
    assert [o["name"] for o in scene_from_detections(dets, [(20, 20)])["objects"]] == ["objC"]
    assert scene_from_detections(dets, [(35, 35)]) == {"objects": []}


def test_allowed_parts_filter():
    dets = [Detection("objA", 0.9, (0, 0, 10, 10)),
            Detection("partP", 0.8, (0, 0, 5, 5), kind="part"),
            Detection("partQ", 0.8, (5, 5, 10, 10), kind="part")]
    scene = scene_from_detections(dets, [(1, 1)], allowed_parts=lambda o: ("partQ",))
    assert scene["objects"][0]["parts"] == {"partQ": 0.8}


def test_parts_not_detected_are_the_ontologys_defaults_or_listed_at_the_prior():
    # As the project's own perceiver: no part detected on objA leaves its parts to the
    # ontology (no "parts"); partP detected on objB lists objB's other part, partQ, at the
    # prior; unseen_parts=None lists what was detected only.
    from perception.scene_builder import UNSEEN_PART_CONFIDENCE

    dets = [Detection("objA", 0.9, (0, 0, 10, 10)),
            Detection("objB", 0.7, (20, 0, 30, 10)),
            Detection("partP", 0.8, (20, 0, 25, 5), kind="part")]
    ontology = {"objA": ("partP",), "objB": ("partP", "partQ")}.__getitem__
    a, b = scene_from_detections(dets, [(1, 1), (21, 1)], allowed_parts=ontology)["objects"]
    assert a == {"name": "objA", "confidence": 0.9}
    assert b["parts"] == {"partP": 0.8, "partQ": UNSEEN_PART_CONFIDENCE}
    _, b = scene_from_detections(dets, [(1, 1), (21, 1)], allowed_parts=ontology,
                                 unseen_parts=None)["objects"]
    assert b["parts"] == {"partP": 0.8}
    with pytest.raises(PerceptionError, match="unseen_parts: a confidence in"):
        scene_from_detections(dets, [(1, 1)], unseen_parts=-0.1)


@pytest.mark.parametrize("bad, fragment", [
    ({"score": 0.5, "box": [0, 0, 1, 1]}, "missing field 'label'"),
    ({"label": "a", "score": 1.5, "box": [0, 0, 1, 1]}, "'score'"),
    ({"label": "a", "score": "high", "box": [0, 0, 1, 1]}, "'score'"),
    ({"label": "a", "score": 0.5, "box": [0, 0, 1]}, "'box'"),
    ({"label": "a", "score": 0.5, "box": [5, 0, 1, 1]}, "'box'"),
    ({"label": "a", "score": 0.5, "box": None}, "'box'"),
    ({"label": "a", "score": 0.5, "box": [0, 0, 1, 1], "kind": "thing"}, "'kind'"),
    ({"label": "a", "score": 0.5, "box": [0, 0, 1, 1], "mask": []}, "'mask'"),
    ("not a dict", "expected an object"),
])
def test_bad_detections_name_index_and_field(bad, fragment):
    with pytest.raises(PerceptionError) as err:
        scene_from_detections([{"label": "ok", "score": 0.5, "box": [0, 0, 1, 1]}, bad], [(0, 0)])
    assert "detection 1" in str(err.value) and fragment in str(err.value)


def test_bad_laser_point():
    with pytest.raises(PerceptionError, match="laser point 0"):
        scene_from_detections([], [("x",)])
