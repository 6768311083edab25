"""From network maps and laser frames to the SPEC §8 scene JSON (no trained weights needed)."""
import numpy as np
import pytest

from perception.errors import PerceptionError
from perception.labels import LabelSpace
from perception.pipeline import Perceiver
from perception.predictor import Prediction
from perception.scene_builder import instance_at
from perception.spot import SpotStyle, draw_spot, wobble_path

LABELS = LabelSpace(("cupX", "toolY"), ("handleP", "bodyQ", "tipR"))
H, W = 96, 128


def label_maps():
    """Object 1 (cupX) on the left with parts 1/2, object 2 (toolY) on the right with 1/3."""
    obj = np.zeros((H, W), np.uint8)
    part = np.zeros((H, W), np.uint8)
    obj[20:70, 10:50] = 1
    part[20:70, 10:40] = 2
    part[20:70, 40:50] = 1
    obj[30:60, 70:120] = 2
    part[30:60, 70:90] = 1
    part[30:60, 90:120] = 3
    return obj, part


def soft(labels, n, p=0.8):
    """Probability maps: ``p`` on the labelled class, the rest spread evenly."""
    prob = np.full(labels.shape + (n,), (1 - p) / (n - 1), np.float32)
    np.put_along_axis(prob, labels[..., None].astype(np.int64), p, axis=2)
    return prob


class FakePredictor:
    """Stands in for the network: always the same maps, whatever the frame."""

    def __init__(self):
        self.labels = LABELS
        obj, part = label_maps()
        self.prediction = Prediction(soft(obj, 3, 0.9), soft(part, 4, 0.7))
        self.spot_verifier = None

    def predict(self, frame, native=False):
        return self.prediction

    def predict_window(self, frame, x, y, size):
        """The fake's maps are the whole frame's, whatever the window (as the real predictor's
        are for a frame smaller than the window)."""
        return self.predict(frame)


def test_instance_at_names_object_and_its_parts():
    pred = FakePredictor().prediction
    inst = instance_at(pred, 25.0, 40.0, LABELS)
    assert inst.name == "cupX"
    assert inst.confidence == pytest.approx(0.9, abs=1e-6)
    assert set(inst.parts) == {"handleP", "bodyQ"}
    assert inst.parts["bodyQ"] == pytest.approx(0.7, abs=1e-6)
    assert inst.box == (10, 20, 50, 70)
    assert instance_at(pred, 60.0, 80.0, LABELS) is None            # background


def test_allowed_parts_drop_parts_the_ontology_does_not_give():
    pred = FakePredictor().prediction
    inst = instance_at(pred, 100.0, 45.0, LABELS, allowed_parts=lambda o: ("tipR",))
    assert inst.name == "toolY" and set(inst.parts) == {"tipR"}


def test_two_instances_of_one_class_are_separate():
    obj, part = label_maps()
    obj[80:90, 100:120] = 1      # a second cupX, far from the first
    pred = Prediction(soft(obj, 3, 0.9), soft(part, 4, 0.7))
    inst = instance_at(pred, 110.0, 85.0, LABELS)
    assert inst.name == "cupX" and inst.box == (100, 80, 120, 90)


def frames_pointing(points_per_object, rng):
    base = np.full((H, W, 3), 100, np.uint8)
    style = SpotStyle("red", 2.5, 4.5, 0.85, 0.85)
    for aim, n in points_per_object:
        if aim is None:
            for _ in range(n):
                yield base
            continue
        for p in wobble_path(aim, n, rng, sigma=0.7, jerk_p=0.0):
            yield draw_spot(base, tuple(p), style)


def test_perceiver_scene_lists_objects_in_attention_order():
    rng = np.random.default_rng(0)
    perceiver = Perceiver(FakePredictor(), dwell_frames=4, tolerance=1)
    frames = frames_pointing([((100, 45), 8), (None, 3), ((25, 45), 8)], rng)
    results = [perceiver.observe(f) for f in frames]
    assert [r.selected for r in results if r.selected] == ["toolY", "cupX"]
    scene = perceiver.scene()
    assert [o["name"] for o in scene["objects"]] == ["toolY", "cupX"]
    first = scene["objects"][0]
    assert first["confidence"] == pytest.approx(0.9, abs=1e-3)
    assert set(first["parts"]) == {"handleP", "tipR"}


def test_an_object_none_of_whose_parts_is_in_sight_has_no_parts_in_the_scene():
    # toolY's part pixels turned to "no part" (its back to the camera): selected, and its
    # parts left to the ontology's defaults (SPEC §8: parts omitted), not reported as none.
    predictor = FakePredictor()
    obj, part = label_maps()
    part[30:60, 70:120] = 0
    predictor.prediction = Prediction(soft(obj, 3, 0.9), soft(part, 4, 0.7))
    perceiver = Perceiver(predictor, dwell_frames=4, tolerance=1)
    frames = frames_pointing([((100, 45), 8), (None, 3), ((25, 45), 8)],
                             np.random.default_rng(0))
    for frame in frames:
        perceiver.observe(frame)
    tool, cup = perceiver.scene()["objects"]
    assert tool["name"] == "toolY" and "parts" not in tool
    assert cup["name"] == "cupX" and set(cup["parts"]) == {"handleP", "bodyQ"}


def test_a_part_the_ontology_gives_that_no_frame_showed_is_reported_at_the_prior():
    # cupX's handle pixels turned to its body (the handle behind the cup): seen without it.
    # The ontology gives cupX a handle, so the scene lists it at UNSEEN_PART_CONFIDENCE;
    # tipR is no part of cupX there, so it is not added; toolY, all of whose parts were
    # seen, is as it was. unseen_parts=None lists what was seen only.
    from perception.scene_builder import UNSEEN_PART_CONFIDENCE

    predictor = FakePredictor()
    obj, part = label_maps()
    part[20:70, 40:50] = 2
    predictor.prediction = Prediction(soft(obj, 3, 0.9), soft(part, 4, 0.7))
    ontology = {"cupX": ("handleP", "bodyQ"), "toolY": ("handleP", "tipR")}
    scenes = {}
    for unseen in (UNSEEN_PART_CONFIDENCE, None):
        perceiver = Perceiver(predictor, dwell_frames=4, tolerance=1,
                              allowed_parts=ontology.__getitem__, unseen_parts=unseen)
        for frame in frames_pointing([((25, 45), 8), (None, 3), ((100, 45), 8)],
                                     np.random.default_rng(0)):
            perceiver.observe(frame)
        scenes[unseen] = perceiver.scene()["objects"]
    cup, tool = scenes[UNSEEN_PART_CONFIDENCE]
    assert 0.0 < UNSEEN_PART_CONFIDENCE < 1.0
    assert cup["parts"] == {"bodyQ": pytest.approx(0.7, abs=1e-3),
                            "handleP": UNSEEN_PART_CONFIDENCE}
    assert set(tool["parts"]) == {"handleP", "tipR"}
    assert tool["parts"]["handleP"] == pytest.approx(0.7, abs=1e-3)
    seen_cup, seen_tool = scenes[None]
    assert set(seen_cup["parts"]) == {"bodyQ"} and seen_tool == tool
    with pytest.raises(PerceptionError, match="unseen_parts: a confidence in"):
        Perceiver(predictor, unseen_parts=1.5)


def test_perceiver_without_spot_or_on_background_selects_nothing():
    rng = np.random.default_rng(1)
    perceiver = Perceiver(FakePredictor(), dwell_frames=3)
    for f in frames_pointing([(None, 5), ((60, 85), 6)], rng):   # (60, 85): background
        perceiver.observe(f)
    assert perceiver.scene() == {"objects": []}


def test_scene_json_validates_against_the_rule_base():
    """The perceiver's output is a valid SPEC §8 scene for names the rule base knows."""
    from intent.rulebase import RuleBase
    from intent.scene import Scene

    rb = RuleBase.load()
    obj, part = rb.objects[0], rb.default_parts(rb.objects[0])
    labels = LabelSpace((obj,), tuple(part))
    o_map, p_map = label_maps()
    o_map = (o_map == 1).astype(np.uint8)
    p_map = np.where(o_map == 1, 1, 0).astype(np.uint8)

    class One(FakePredictor):
        def __init__(self):
            self.labels = labels
            self.prediction = Prediction(soft(o_map, 2, 0.9), soft(p_map, len(part) + 1, 0.8))
            self.spot_verifier = None

    perceiver = Perceiver(One(), dwell_frames=3, allowed_parts=rb.default_parts)
    for f in frames_pointing([((25, 45), 6)], np.random.default_rng(2)):
        perceiver.observe(f)
    scene = Scene.from_dict(perceiver.scene(), rb)
    assert [o.name for o in scene.objects] == [obj]
    assert set(scene.objects[0].parts) <= set(part)


class FlickeringPredictor(FakePredictor):
    """The left object reads as cupX (p 0.9) in even calls, toolY (p 0.55, cupX 0.35) in odd."""

    def __init__(self):
        super().__init__()
        obj, part = label_maps()
        steady = self.prediction
        flipped = soft(np.where(obj == 1, 2, obj), 3, 0.55)
        flipped[obj == 1, 1] = 0.35
        self.sequence = [steady, Prediction(flipped, steady.part_prob)]
        self.calls = 0

    def predict(self, frame, native=False):
        self.calls += 1
        return self.sequence[(self.calls - 1) % 2]


def test_class_vote_names_a_flickering_instance_by_its_evidence():
    """Alternating per-frame names never dwell (tolerance 0); the voted name does."""
    names = {}
    for vote in (True, False):
        perceiver = Perceiver(FlickeringPredictor(), dwell_frames=4, tolerance=0, class_vote=vote)
        frames = frames_pointing([((25, 45), 8)], np.random.default_rng(3))
        names[vote] = [perceiver.observe(f).pointed for f in frames]
        if vote:
            assert perceiver.attention == ("cupX",)
            scene = perceiver.scene()["objects"][0]
            # the confidence is the voted class's mean probability: 0.9 and 0.35 alternating
            assert scene["confidence"] == pytest.approx((0.9 + 0.35) / 2, abs=1e-3)
        else:
            assert perceiver.attention == ()
    assert names[True] == ["cupX"] * 8
    assert names[False] == ["cupX", "toolY"] * 4


def test_class_vote_restarts_on_another_instance():
    from perception.pipeline import ClassVote

    obj, _ = label_maps()
    prob = soft(obj, 3, 0.9)
    vote = ClassVote()
    for _ in range(5):                                   # long evidence for cupX ...
        assert vote.update(prob, obj == 1) == 1
    assert vote.update(prob, obj == 2) == 2              # ... does not carry over to toolY
    half = np.zeros_like(obj, bool)
    half[20:45, 10:50] = True                            # half of cupX's mask: the same instance
    flipped = soft(np.where(obj == 1, 2, obj), 3, 0.6)
    vote = ClassVote()
    vote.update(prob, obj == 1)
    assert vote.update(flipped, half) == 1               # one odd frame does not outvote


def test_the_perceiver_runs_the_network_on_the_window_about_the_spot():
    from perception.pipeline import WINDOW, Perceiver

    class Recording(FakePredictor):
        def predict_window(self, frame, x, y, size):
            self.windows.append((x, y, size))
            return self.predict(frame)

    fake = Recording()
    fake.windows = []
    perceiver = Perceiver(fake, dwell_frames=3)
    for f in frames_pointing([((25, 45), 4)], np.random.default_rng(5)):
        r = perceiver.observe(f)
        if r.reading.spot is not None:
            assert fake.windows.pop() == (r.reading.spot.x, r.reading.spot.y, WINDOW)
    assert perceiver.attention == ("cupX",)
    whole = Perceiver(fake, dwell_frames=3, window=None)   # window=None: the whole frame
    for f in frames_pointing([((25, 45), 4)], np.random.default_rng(5)):
        whole.observe(f)
    assert whole.attention == ("cupX",) and not fake.windows


class WindowFake(FakePredictor):
    """The fake's maps cut to the window about the spot, as the real predictor returns them."""

    def predict_window(self, frame, x, y, size):
        from perception.predictor import window_origin

        x0, y0 = window_origin(frame.shape[:2], x, y, size)
        h, w = size
        full = self.prediction
        return Prediction(full.object_prob[y0:y0 + h, x0:x0 + w],
                          full.part_prob[y0:y0 + h, x0:x0 + w], origin=(x0, y0),
                          frame_shape=frame.shape[:2])


def test_window_maps_give_the_scene_of_whole_frame_maps():
    """Instances, boxes and the class vote read window maps through their origin: with a window
    that holds each object whole (60×64 px here), the scene is the one the same maps give on
    the whole frame, while the window follows the wobble."""
    for aims in ([((100, 45), 8), ((25, 45), 8)], [((110, 50), 10)]):
        scenes = []
        for fake, window in ((FakePredictor(), None), (WindowFake(), (60, 64))):
            perceiver = Perceiver(fake, dwell_frames=4, tolerance=1, window=window)
            results = [perceiver.observe(f)
                       for f in frames_pointing(aims, np.random.default_rng(4))]
            boxes = {r.instance.box for r in results if r.instance is not None}
            scenes.append((perceiver.scene(), boxes))
        assert scenes[0] == scenes[1]
    pred = WindowFake().predict_window(np.zeros((H, W, 3), np.uint8), 100.0, 45.0, (48, 64))
    assert pred.origin == (64, 21)
    inst = instance_at(pred, 100.0, 45.0, LABELS)
    assert inst.name == "toolY" and inst.box == (70, 30, 120, 60)   # frame coordinates
    assert inst.mask.shape == (48, 64)                                # on the window's maps


def test_class_vote_compares_masks_of_windows_at_different_places():
    from perception.pipeline import ClassVote

    obj, _ = label_maps()
    prob = soft(obj, 3, 0.9)
    flipped = soft(np.where(obj == 1, 2, obj), 3, 0.6)
    vote = ClassVote()
    assert vote.update(prob[10:60, 0:60], obj[10:60, 0:60] == 1, origin=(0, 10)) == 1
    # the same cupX seen through a window 8 px further right and down: still one instance
    assert vote.update(flipped[18:68, 8:68], obj[18:68, 8:68] == 1, origin=(8, 18)) == 1
    # a mask of the same shape at a place it does not overlap: another instance, a new vote
    assert vote.update(flipped[18:68, 8:68], obj[18:68, 8:68] == 1, origin=(200, 18)) == 2


def test_without_objects_renormalises_over_the_classes_left():
    prob = np.array([[[0.1, 0.6, 0.3], [0.0, 1.0, 0.0]]], np.float32)     # 1×2 pixels
    pred = Prediction(prob, np.ones((1, 2, 1), np.float32), origin=(3, 4))
    out = pred.without_objects([1])
    assert out.object_prob[0, 0] == pytest.approx([0.25, 0.0, 0.75])
    assert out.object_prob[0, 1] == pytest.approx([1.0, 0.0, 0.0])      # all cupX: background
    assert out.objects.tolist() == [[2, 0]] and out.origin == (3, 4)
    assert pred.without_objects([]) is pred and pred.objects.tolist() == [[1, 1]]


def test_a_refused_name_gives_the_reading_its_runner_up():
    # the left object reads cupX (0.6) over toolY (0.35): refused, it is read as toolY
    predictor = FakePredictor()
    obj, part = label_maps()
    prob = soft(obj, 3, 0.9)
    prob[obj == 1] = (0.05, 0.6, 0.35)
    predictor.prediction = Prediction(prob, soft(part, 4, 0.7))

    def selected(**kwargs):
        perceiver = Perceiver(predictor, dwell_frames=4, tolerance=1, **kwargs)
        for f in frames_pointing([((25, 45), 8)], np.random.default_rng(0)):
            perceiver.observe(f)
        return [o["name"] for o in perceiver.scene()["objects"]]
    assert selected() == ["cupX"]
    assert selected(refused=("cupX",)) == ["toolY"]
    with pytest.raises(Exception, match="'mugZ' is not a class"):
        Perceiver(predictor, refused=("mugZ",))


def test_class_vote_holds_over_slivers_of_a_still_spot():
    """A thin object read as two classes, a different sliver in each frame: the slivers
    overlap in a third of their pixels, and the vote holds while the spot stays still; a
    spot that jumped starts afresh."""
    from perception.pipeline import SPOT_STILL, ClassVote

    obj = np.zeros((H, W), np.uint8)
    left, right = obj.copy(), obj.copy()
    left[40:46, 20:32] = 1                 # frame 1: the left sliver, read cupX (0.6)
    right[40:46, 28:40] = 2                # frame 2: the right sliver, read toolY (0.5)
    p_left, p_right = soft(left, 3, 0.6), soft(right, 3, 0.5)
    p_right[right == 2] = (0.05, 0.45, 0.5)
    for spot_2, expected in (((30.0, 43.0), 1), ((30.0 + SPOT_STILL + 20, 43.0), 2)):
        vote = ClassVote()
        assert vote.update(p_left, left == 1, spot=(29.0, 43.0)) == 1
        assert vote.update(p_right, right == 2, spot=spot_2) == expected
    vote = ClassVote()                     # no spot given: masks alone decide, as before
    vote.update(p_left, left == 1)
    assert vote.update(p_right, right == 2) == 2


def test_a_spot_slipping_onto_the_surface_beneath_does_not_break_the_vote():
    """A 4 px high object on a table, the spot on its lower edge, its class flickering
    (cupX 0.6 or toolY 0.5 over cupX 0.45), and in every third frame the network reads it a
    pixel thinner so that the spot's disc is mostly on the table. Those frames count as
    missed spots, not as the table, so the vote over the object's frames holds and it
    dwells; without the rule each table frame restarts the vote and the flicker never
    dwells."""
    from perception.pipeline import Underneath

    labels = LabelSpace(("cupX", "toolY", "tableZ"), ("handleP",))
    table = np.zeros((H, W), np.uint8)
    table[10:90, 5:125] = 3
    obj, thin = table.copy(), table.copy()
    obj[40:44, 20:60] = 1                  # the object on it
    thin[40:43, 20:60] = 1                 # the same, read a pixel thinner
    parts = soft(np.zeros_like(obj), 2, 0.9)
    as_cup = Prediction(soft(obj, 4, 0.6), parts)
    as_tool = soft(obj, 4, 0.5)
    as_tool[obj == 1] = (0.02, 0.45, 0.5, 0.03)
    cycle = [as_cup, Prediction(soft(thin, 4, 0.6), parts), Prediction(as_tool, parts)]

    class Slipping(FakePredictor):
        def __init__(self):
            self.labels, self.spot_verifier, self.calls = labels, None, 0

        def predict(self, frame, native=False):
            self.calls += 1
            return cycle[(self.calls - 1) % 3]
    base = np.full((H, W, 3), 100, np.uint8)
    frame = draw_spot(base, (40.0, 43.0), SpotStyle("red", 2.5, 4.5, 0.85, 0.85))
    for rule in (True, False):
        perceiver = Perceiver(Slipping(), dwell_frames=5, tolerance=1)
        if not rule:
            perceiver.underneath.check = lambda *args: False
        names = [perceiver.observe(frame).pointed for _ in range(9)]
        if rule:
            assert names == ["cupX", None, "cupX"] * 3 and perceiver.attention == ("cupX",)
        else:
            assert names == ["cupX", "tableZ", "toolY"] * 3 and perceiver.attention == ()
    # the table far from the last object is the table: the user moved onto it
    under = Underneath()
    assert not under.check(obj == 1, (0, 0), 40.0, 43.0)
    assert under.check(thin == 3, (0, 0), 41.0, 43.0)
    assert not under.check(thin == 3, (0, 0), 100.0, 70.0)
