"""Where a trial broke: the failure stages, from the pure rules to whole trials whose
perception stage (standing in for the networks) sees the wrong thing."""
import pytest

from intent.harness import chain
from intent.harness.e2e import stages as S
from intent.harness.e2e.rows import check_row
from intent.harness.e2e.trial import Context, Setting, run_trial
from intent.reasoner import Reasoner


@pytest.mark.parametrize("pointed, selected, stage", [
    (("knife", "table"), ("knife", "table"), None),
    (("knife", "table"), ("table",), S.NO_OBJECT),
    (("knife", "table"), (), S.NO_OBJECT),
    (("knife", "table"), ("table", "knife"), S.WRONG_OBJECT),
    (("bottle", "mug"), ("can", "mug"), S.WRONG_OBJECT),
    (("mug",), ("mug", "cup"), S.WRONG_OBJECT),
])
def test_perception_stage(pointed, selected, stage):
    assert S.perception_stage(pointed, selected) == stage


def test_proposal_sequence_and_execution_stages():
    assert S.proposal_stage(True, False) is None
    assert S.proposal_stage(False, True) == S.NOT_PROPOSED
    assert S.proposal_stage(False, False) == S.WRONG_PARTS
    a = [{"action": "grasp", "object": "knife", "part": "holdingPart", "target": None}]
    b = [dict(a[0], part="cuttingPart")]
    assert S.sequence_stage(a, a) is None and S.sequence_stage(b, a) == S.WRONG_PARTS
    ok, bad = {"action": "grasp", "success": True}, {"action": "cutWith", "success": False}
    assert S.execution_stage([ok, ok]) == (None, None)
    assert S.execution_stage([ok, bad, dict(bad, action="push")]) == ("execution: cutWith", 2)
    assert S.stage_order({"error", "execution: push", S.WRONG_PARTS, S.NO_OBJECT}) == [
        S.NO_OBJECT, S.WRONG_PARTS, "execution: push", "error"]


def seeing(objects_by_target):
    """A perception stage that 'sees' the given object dicts for each pointing's targets."""
    def perceive(world, targets, seed, attempt, refused=()):
        return chain.Perception({"objects": objects_by_target(targets)}, [], [], {}, 0.0)
    return perceive


@pytest.fixture(scope="module")
def reasoner():
    return Reasoner()


def trial(reasoner, objects, task, perceive):
    from robot.world import available_objects
    catalogue = available_objects()
    row = check_row(objects, task, reasoner.rulebase, catalogue, reasoner, "test")
    context = Context(reasoner.rulebase, catalogue, Setting(trials=1, seed=3, perception=perceive,
                                                             execute=False))
    return run_trial(row, 0, context)


def test_a_missing_part_that_hides_the_wish_is_wrong_parts(reasoner):
    # the knife seen without its blade: no use proposal at all
    record = trial(reasoner, ("knife",), "use", seeing(lambda targets: [
        {"name": "knife", "confidence": 0.9, "parts": {"holdingPart": 0.8}}]))
    assert record["stage"] == S.WRONG_PARTS and "not among the" in record["reason"]


def test_a_missing_part_that_changes_the_grasp_is_wrong_parts(reasoner):
    # the knife seen without its blade: pass is proposed, but by the handle (r5, not r7)
    record = trial(reasoner, ("knife",), "pass", seeing(lambda targets: [
        {"name": "knife", "confidence": 0.9, "parts": {"holdingPart": 0.8}}]))
    assert record["accepted"]["task"] == "pass" and record["right_part"] is False
    assert record["stage"] == S.WRONG_PARTS and "instead of" in record["reason"]


def test_a_look_alike_taken_for_the_pointed_object_is_wrong_object(reasoner):
    record = trial(reasoner, ("bottle", "mug"), "pourOut", seeing(lambda targets: [
        {"name": "can"}, {"name": "mug"}]))
    assert record["stage"] == S.WRONG_OBJECT and record["pointings"] == 3
    assert record["selected"] == ["can", "mug"]


def test_nothing_seen_at_the_second_pointing_is_no_object(reasoner):
    def objects(targets):
        return [] if len(targets) == 1 and targets[0] != "mug" else [{"name": "mug"}]
    record = trial(reasoner, ("mug",), "pourIn", seeing(objects))
    assert record["request"].startswith("To pourIn the mug I need a container to pour from")
    assert record["stage"] == S.NO_OBJECT and "second pointing" in record["reason"]


def test_a_perfect_perception_passes_every_check_before_the_arm(reasoner):
    record = trial(reasoner, ("chair",), "place", seeing(
        lambda targets: [{"name": t} for t in targets]))
    assert record["success"] and record["right_part"] and record["second"]
    assert record["accepted"]["completed"]["objects"] == [record["second"], "chair"]
    assert record["pointings"] == 2 and record["proposals"] >= 1


def test_a_refused_reading_is_ruled_out_of_the_next_pointing(reasoner):
    # the bottle read as the can: the user refuses "can", and the next reading (with the
    # can ruled out) names its runner-up, the bottle
    calls = []

    def perceive(world, targets, seed, attempt, refused=()):
        calls.append(refused)
        first = "bottle" if "can" in refused else "can"
        return chain.Perception({"objects": [{"name": first}, {"name": "mug"}]},
                                [], [], {}, 0.0)
    record = trial(reasoner, ("bottle", "mug"), "pourOut", perceive)
    assert calls == [(), ("can",)]
    assert record["success"] and record["pointings"] == 2
    assert record["shown"] == [[["can", "mug"], ["bottle", "mug"]]]


def test_a_pointed_object_is_never_refused():
    # the table shown alone when the knife and the table were pointed at: nothing to refuse
    seen = iter([("table",), ("toothbrush", "table"), ("knife", "table")])
    calls = []

    def perceive(attempt, refused):
        calls.append(refused)
        return chain.Perception({"objects": [{"name": n} for n in next(seen)]}, [], [], {}, 0.0)
    last, shown = chain.point(perceive, ("knife", "table"), attempts=3)
    assert calls == [(), (), ("toothbrush",)]
    assert shown == [("table",), ("toothbrush", "table"), ("knife", "table")]
    assert last.selected == ("knife", "table")


def test_a_pointed_object_hidden_behind_the_arm_is_staged_again(reasoner):
    # trial seed 6401 puts the cup behind the parked arm (a fifth of it shows): the user
    # could not point at it, so the placements are drawn again before anything else
    from intent.harness.e2e.trial import POINTABLE

    seen = []

    def perceive(world, targets, seed, attempt, refused=()):
        seen.append(chain.visible_fractions(world, targets))
        return chain.Perception({"objects": [{"name": "cup", "confidence": 0.9}]},
                                [], [], {}, 0.0)
    from robot.world import available_objects
    catalogue = available_objects()
    row = check_row(("cup",), "pass", reasoner.rulebase, catalogue, reasoner, "test")
    context = Context(reasoner.rulebase, catalogue, Setting(trials=2, seed=6400,
                                                            perception=perceive, execute=False))
    kept, hidden = run_trial(row, 0, context), run_trial(row, 1, context)
    assert kept["restaged"] == 0 and hidden["restaged"] == 1
    assert all(share["cup"] >= POINTABLE for share in seen)
