"""Laser spot detection, the object under it, and dwell selection on small synthetic arrays."""
import numpy as np
import pytest

from perception.laser import (DWELL_FRAMES, DWELL_TOLERANCE, DwellSelector, LaserReading, Spot,
                             SpotDetector, SpotTrack, object_at)
from perception.spot import SpotStyle, draw_spot, wobble_path


def grey(h=120, w=160, v=110):
    return np.full((h, w, 3), v, np.uint8)


def scene_with_shapes():
    """A grey table with a big saturated red block and a bright white block (corners!)."""
    img = grey()
    img[20:70, 20:80] = (220, 25, 20)
    img[80:110, 100:150] = (235, 235, 235)
    return img


@pytest.mark.parametrize("colour, centre", [
    ("red", (40.3, 95.6)), ("green", (40.3, 95.6)), ("red", (130.0, 40.0)),
    ("green", (130.0, 40.0)),
    ("green", (50.2, 45.1)),   # on the red block (a red spot there barely adds red: the
])                             # hand-set rules miss it, the learned verifier is for that)
def test_spot_found_where_drawn(colour, centre):
    style = SpotStyle(colour=colour, core_radius=2.5, glow_sigma=4.5, glow_gain=0.85,
                      core_whiteness=0.8)
    reading = SpotDetector().detect(draw_spot(scene_with_shapes(), centre, style))
    assert reading.status == "spot"
    assert np.hypot(reading.spot.x - centre[0], reading.spot.y - centre[1]) < 1.5
    assert reading.spot.colour == colour


def test_shapes_alone_are_not_spots():
    assert SpotDetector().detect(scene_with_shapes()).status == "none"


def test_small_saturated_patch_is_not_a_spot():
    img = grey()
    img[50:54, 60:64] = (255, 0, 0)     # a remote's red button
    assert SpotDetector().detect(img).status == "none"


def test_two_spots_are_ambiguous():
    style = SpotStyle("red", 2.5, 4.5, 0.85, 0.8)
    img = draw_spot(draw_spot(grey(), (40, 40), style), (120, 80), style)
    reading = SpotDetector().detect(img)
    assert reading.status == "multiple" and len(reading.spots) == 2 and reading.spot is None


def test_spot_partly_outside_frame_does_not_crash():
    style = SpotStyle("green", 3.0, 5.0, 0.9, 0.8)
    reading = SpotDetector().detect(draw_spot(grey(), (-2.0, 60.0), style))
    assert reading.status in ("none", "spot")


def test_object_at_majority_and_background():
    labels = np.zeros((40, 40), np.uint8)
    labels[10:30, 10:30] = 3
    labels[10:30, 19:30] = 5            # the right half is object 5
    assert object_at(labels, 25.0, 20.0, radius=2.0) == 5
    assert object_at(labels, 13.0, 20.0, radius=2.0) == 3
    assert object_at(labels, 2.0, 2.0) == 0
    assert object_at(labels, 10.0, 20.0, radius=3.0, min_fraction=0.9) == 0   # on the edge
    assert object_at(labels, 500.0, 500.0) == 0                                # outside


def test_dwell_selects_after_dwell_frames():
    sel = DwellSelector(dwell_frames=4, tolerance=1)
    out = [sel.update(o) for o in ["mug"] * 6]
    assert out == [None, None, None, "mug", None, None]
    assert sel.attention == ["mug"]


def test_dwell_tolerates_short_wobble_but_not_a_move():
    sel = DwellSelector(dwell_frames=4, tolerance=2)
    seq = ["mug", "mug", None, "knife", "mug", "mug"]      # two frames off, then back
    assert [sel.update(o) for o in seq][-2:] == [None, "mug"]
    sel = DwellSelector(dwell_frames=4, tolerance=1)
    seq = ["mug", "mug", "knife", "knife", "knife", "knife", "knife"]
    out = [sel.update(o) for o in seq]
    assert out == [None] * 5 + ["knife", None]   # knife takes over with its frames 3 and 4
    assert sel.attention == ["knife"]


def test_default_dwell_bridges_three_missed_frames_but_not_four():
    """The defaults (5 frames, tolerance 3): a validation trial that tolerance 2 lost — the
    bowl seen in 8 of 12 frames, the spot missed in 3 frames in a row between — selects; a
    4-frame gap still breaks the dwell."""
    sel = DwellSelector()
    assert (sel.dwell_frames, sel.tolerance) == (DWELL_FRAMES, DWELL_TOLERANCE) == (5, 3)
    seq = ["bowl"] * 3 + [None, "bowl"] + [None] * 3 + ["bowl"] * 4
    assert [sel.update(o) for o in seq].index("bowl") == 8 and sel.attention == ["bowl"]
    narrower = DwellSelector(tolerance=2)
    assert all(narrower.update(o) is None for o in seq) and narrower.attention == []
    sel = DwellSelector()
    for o in ["bowl"] * 4 + [None] * 4 + ["bowl"] * 4:
        sel.update(o)
    assert sel.attention == []


def test_dwell_counts_the_frames_a_newcomer_was_seen_while_taking_over():
    """bottle ×3, can ×3, bottle ×5: the bottle's last five frames are a dwell (the rule of
    the docstring); counting it afresh from the take-over frame would select nothing."""
    sel = DwellSelector(dwell_frames=5, tolerance=2)
    out = [sel.update(o) for o in ["bottle"] * 3 + ["can"] * 3 + ["bottle"] * 5 + ["table"]]
    assert out.index("bottle") == 10 and sel.attention == ["bottle"]
    sel = DwellSelector(dwell_frames=4, tolerance=2)
    out = [sel.update(o) for o in ["mug", "knife", "knife", None, "knife", "knife"]]
    assert out[-1] == "knife" and sel.attention == ["knife"]   # knife's frames 2, 3, 5, 6


def test_dwell_keeps_its_candidate_through_a_flicker():
    """A name flickering in the candidate's frames never takes over (nor gets selected)."""
    sel = DwellSelector(dwell_frames=5, tolerance=2)
    for o in ["mug", "bowl"] * 6:
        sel.update(o)
    assert sel.attention == ["mug"]


def test_dwell_attention_order_without_repeats():
    sel = DwellSelector(dwell_frames=2, tolerance=0)
    for o in ["knife"] * 3 + [None] + ["table"] * 3 + ["knife"] * 3:
        sel.update(o)
    assert sel.attention == ["knife", "table"]


def test_dwell_never_selects_nothing():
    sel = DwellSelector(dwell_frames=2, tolerance=0)
    assert all(sel.update(None) is None for _ in range(10))
    assert sel.attention == []


def test_wobble_path_is_seeded_and_stays_near_aim():
    a = wobble_path((50, 60), 30, np.random.default_rng(1))
    b = wobble_path((50, 60), 30, np.random.default_rng(1))
    assert np.array_equal(a, b)
    assert np.median(np.hypot(a[:, 0] - 50, a[:, 1] - 60)) < 5


class _FixedLogits:
    """A verifier whose log-odds are a function of the candidate's position (decision tests)."""

    def __init__(self, logit_of):
        self.logit_of = logit_of

    def logits(self, rgb, points):
        return np.array([self.logit_of(x, y) for x, y in points], float)


def test_tracking_keeps_a_dim_spot_near_the_last_one_only():
    """A candidate below the verifier threshold is a spot near the previous frame's spot
    (hysteresis), and still not one anywhere else in the frame."""
    style = SpotStyle("red", 2.5, 4.5, 0.85, 0.8)
    img = draw_spot(grey(), (60, 50), style)
    detector = SpotDetector(verifier=_FixedLogits(lambda x, y: 0.0),   # under verifier_logit
                            verifier_logit=1.5, track_logit=-1.0)
    assert detector.detect(img).status == "none"
    near = detector.detect(img, near=(63.0, 54.0))
    assert near.status == "spot" and np.hypot(near.spot.x - 60, near.spot.y - 50) < 1.5
    assert detector.detect(img, near=(100.0, 50.0)).status == "none"
    weak = SpotDetector(verifier=_FixedLogits(lambda x, y: -3.0),      # under track_logit too
                        verifier_logit=1.5, track_logit=-1.0)
    assert weak.detect(img, near=(60.0, 50.0)).status == "none"


def test_perceiver_passes_the_last_spot_as_tracking_hint():
    """Frame 1 finds a confident spot; in frame 2 the same place scores below the threshold
    and is kept by tracking; after a frame without a spot the hint is gone."""
    from perception.labels import LabelSpace
    from perception.pipeline import Perceiver
    from perception.predictor import Prediction

    class _Background:
        """Every pixel background: the spot is on no object (the network is not under test)."""
        labels = LabelSpace(("mug",), ("holdingPart",))

        def predict(self, rgb):
            h, w = rgb.shape[:2]
            return Prediction(np.eye(2, dtype=np.float32)[np.zeros((h, w), int)],
                              np.eye(2, dtype=np.float32)[np.zeros((h, w), int)])

        def predict_window(self, rgb, x, y, size):
            return self.predict(rgb)

    style = SpotStyle("green", 2.5, 4.5, 0.85, 0.8)
    frames = [draw_spot(grey(), (60, 50), style), draw_spot(grey(), (62, 51), style),
              grey(), draw_spot(grey(), (62, 51), style)]
    logits = iter([3.0, 0.5, 0.5])   # one candidate per spot frame, none in the blank one
    perceiver = Perceiver(_Background(), detector=SpotDetector(
        verifier=_FixedLogits(lambda x, y: next(logits)), verifier_logit=1.5, track_logit=-1.0,
        track_frames=0))
    statuses = [perceiver.observe(f).reading.status for f in frames]
    assert statuses == ["spot", "spot", "none", "none"]
    # With a memory of one frame the blank frame does not end the track.
    logits = iter([3.0, 0.5, 0.5])
    perceiver = Perceiver(_Background(), detector=SpotDetector(
        verifier=_FixedLogits(lambda x, y: next(logits)), verifier_logit=1.5, track_logit=-1.0,
        track_frames=1))
    assert [perceiver.observe(f).reading.status for f in frames] == ["spot", "spot", "none", "spot"]


def test_spot_track_keeps_the_hint_for_memory_frames():
    track = SpotTrack(memory=2)
    assert track.hint is None
    track.update(LaserReading("spot", (Spot(10.0, 20.0, "red", 3.0, 9),)))
    assert track.hint == (10.0, 20.0)
    for _ in range(2):
        track.update(LaserReading("none"))
        assert track.hint == (10.0, 20.0)
    track.update(LaserReading("multiple"))   # a third frame without a single spot
    assert track.hint is None


def test_tracking_picks_the_tracked_one_of_two_spots():
    """Two equally strong spots are "multiple"; when one continues the track it is the spot."""
    style = SpotStyle("red", 2.5, 4.5, 0.85, 0.8)
    img = draw_spot(draw_spot(grey(), (40, 40), style), (120, 80), style)
    detector = SpotDetector(verifier=_FixedLogits(lambda x, y: 3.0))
    assert detector.detect(img).status == "multiple"
    tracked = detector.detect(img, near=(118.0, 79.0))
    assert tracked.status == "spot" and np.hypot(tracked.spot.x - 120, tracked.spot.y - 80) < 1.5
    assert detector.detect(img, near=(80.0, 60.0)).status == "multiple"   # near neither


def test_close_maxima_merge_into_one_spot():
    """Two maxima a core's width apart (a saturated plateau) are one spot with merge_px."""
    style = SpotStyle("red", 1.8, 3.0, 0.85, 0.8)
    img = draw_spot(draw_spot(grey(), (60, 50), style), (65, 50), style)
    loose = SpotDetector(verifier=_FixedLogits(lambda x, y: 3.0), merge_px=0.0)
    merged = SpotDetector(verifier=_FixedLogits(lambda x, y: 3.0), merge_px=6.0)
    assert len(loose.detect(img).spots) == 2
    assert merged.detect(img).status == "spot"

