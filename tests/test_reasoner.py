"""The Reasoner harness: fused ranking on the stock rule base, feedback, caching, export."""
import pytest

from intent.errors import IntentError, SceneError
from intent.reasoner import Reasoner

KNIFE = {"objects": [{"name": "knife", "confidence": 0.97,
                      "parts": {"holdingPart": 0.93, "cuttingPart": 0.88}}]}


@pytest.fixture
def reasoner():
    return Reasoner()


def steps_of(candidate):
    return [(s["action"], s["object"], s["part"]) for s in candidate["steps"]]


def test_knife_first_proposal_is_use_without_profile(reasoner):
    # The paper's Fig. 4: grasp holdingPart(knife), cutWith cuttingPart(knife) comes first.
    best = reasoner.rank(KNIFE)[0]
    assert best["task"] == "use"
    assert steps_of(best) == [("grasp", "knife", "holdingPart"),
                              ("cutWith", "knife", "cuttingPart")]
    assert best["rank"] == 1 and best["objects"] == ["knife"]


def test_candidates_are_ordered_and_carry_mu(reasoner):
    ranked = reasoner.rank(KNIFE)
    bels = [c["bel"] for c in ranked]
    assert bels == sorted(bels, reverse=True)   # β_R = 1 here: signed μ orders like Bel
    assert [c["rank"] for c in ranked] == list(range(1, len(ranked) + 1))
    for c in ranked:
        assert 0.0 <= c["bel"] <= c["pl"] <= 1.0 and 0.0 <= c["mu"] <= 1.0


def test_lower_detection_confidence_lowers_belief(reasoner):
    weak = {"objects": [{"name": "knife", "confidence": 0.5,
                         "parts": {"holdingPart": 0.93, "cuttingPart": 0.88}}]}
    strong = {t["task"]: t["bel"] for t in reasoner.rank(KNIFE)}
    weaker = {t["task"]: t["bel"] for t in reasoner.rank(weak)}
    for task, bel in weaker.items():
        assert bel == pytest.approx(strong[task] * 0.5 / 0.97)


def test_feedback_reweights_without_regrounding(reasoner, monkeypatch):
    calls = []
    compile_ = reasoner.engine.compile
    monkeypatch.setattr(reasoner.engine, "compile",
                        lambda scene: calls.append(1) or compile_(scene))
    reasoner.rank(KNIFE)
    assert calls                                # the first ranking compiles the scene
    calls.clear()
    for _ in range(3):
        report = reasoner.feedback(KNIFE, "grasp")
    assert report["group"] == ["knife"] and report["task"] == "grasp"
    assert report["after"]["grasp"] > max(p for t, p in report["after"].items() if t != "grasp")
    assert reasoner.rank(KNIFE)[0]["task"] == "grasp"
    assert calls == []                          # no recompile: habits only re-weight


def test_feedback_accepts_a_candidate_dict(reasoner):
    ranked = reasoner.rank(KNIFE)
    passing = next(c for c in ranked if c["task"] == "pass")
    report = reasoner.feedback(KNIFE, passing)
    assert report["task"] == "pass" and report["saved"] is None
    assert reasoner.habits(reasoner.scene(KNIFE))[(("knife",), "pass")] == \
        pytest.approx(report["after"]["pass"])


def test_feedback_refuses_foreign_candidate_and_unknown_task(reasoner):
    pair = {"objects": [{"name": "knife", "confidence": 1.0},
                        {"name": "table", "confidence": 1.0}]}
    other = reasoner.rank(pair)[0]
    with pytest.raises(IntentError, match="focus group"):
        reasoner.feedback(KNIFE, other)
    with pytest.raises(IntentError, match="not a task of knife"):
        reasoner.feedback(KNIFE, "pourOut")


def test_export_carries_learned_habits(reasoner):
    before = reasoner.export(KNIFE)
    reasoner.feedback(KNIFE, "push")
    after = reasoner.export(KNIFE)
    assert before != after


def test_task_and_action_modes_shapes(reasoner):
    tasks = reasoner.rank(KNIFE, mode="task")
    assert tasks and all(set(c) >= {"task", "objects", "p"} and "steps" not in c for c in tasks)
    assert "use" in {c["task"] for c in tasks}
    actions = reasoner.rank(KNIFE, mode="action")
    assert actions and all(len(c["steps"]) == 1 and "p" in c for c in actions)
    with pytest.raises(IntentError, match="mode"):
        reasoner.rank(KNIFE, mode="oracle")


def test_bad_scene_dict_is_a_scene_error(reasoner):
    with pytest.raises(SceneError, match="spork"):
        reasoner.rank({"objects": [{"name": "spork", "confidence": 0.9}]})
    with pytest.raises(SceneError):
        reasoner.rank([1, 2])


def test_unsure_flag_follows_threshold():
    sure = Reasoner(unsure_mu=0.0)
    assert not sure.unsure(sure.rank(KNIFE))
    picky = Reasoner(unsure_mu=1.0)
    assert picky.unsure(picky.rank(KNIFE))


def test_profile_path_learner_and_second_reasoner(tmp_path):
    from intent.habits import Eq2Learner
    from intent.profile import Profile
    path = tmp_path / "me.json"
    first = Reasoner(profile=path, learner=Eq2Learner(alpha=0.4))
    report = first.feedback(KNIFE, "pass")
    assert report["saved"] == str(path)
    class_priors = {c["task"]: c["p"] for c in Reasoner().rank(KNIFE, mode="task")}
    assert report["priors"] == pytest.approx(class_priors)  # the group's class priors
    # A second Reasoner on the same file ranks with what the first one learned.
    second = Reasoner(profile=Profile.open(path))
    assert second.habits(second.scene(KNIFE)) == first.habits(first.scene(KNIFE))
    assert second.rank(KNIFE, mode="task")[0]["task"] == "pass"
    with pytest.raises(IntentError, match="own learner"):
        Reasoner(profile=Profile.open(path), learner=Eq2Learner())


def test_prepared_scenes_are_bounded_like_the_engine_cache():
    r = Reasoner()
    r.engine.max_cached = 2
    for name in ("knife", "mug", "chair"):
        r.rank({"objects": [{"name": name, "confidence": 1.0}]})
    assert len(r._prepared) == 2
    assert [key[0][0] for key in r._prepared] == ["mug", "chair"]
